"""What `cfddem render` draws of a suffusion run (cfddem.applications): the pictures
around its seepage, and the fines' layer profile."""
import numpy as np

import cfddem.applications as applications


@applications.picture_window
def seepage(run):
    stages = run.stages_with("seepage")
    return (stages[0], "seepage") if stages else None


def layer_profile(stage, case):
    """(times, heights, fines fractions, void ratios) of each row of a stage's series."""
    series = stage.series
    n = case["dem"]["measurement_layers"]
    if f"specimen.layer.{n - 1}.fines_fraction" not in series:
        return None
    inset = case["dem"]["measurement_inset"]
    bottom = series["dem.wall_position.z_min"].to_numpy() + inset
    height = (series["dem.wall_position.z_max"].to_numpy() - inset - bottom) / n
    z = bottom[:, None] + (np.arange(n)[None, :] + 0.5) * height[:, None]
    fines = np.stack([series[f"specimen.layer.{i}.fines_fraction"].to_numpy() for i in range(n)], axis=1)
    # A layer that held no grain in a stage's first row has no void-ratio column.
    missing = np.full(len(bottom), np.nan)
    voids = np.stack([series[f"specimen.layer.{i}.void_ratio"].to_numpy() if f"specimen.layer.{i}.void_ratio" in series
                      else missing for i in range(n)], axis=1)
    return series.index.to_numpy(), z, fines, voids


def whole_rows(profile):
    """The rows whose time and every layer's fines are known (a rebuilt damaged file has
    NaN rows: results.damaged.h5)."""
    t, _, fines, _ = profile
    return np.flatnonzero(np.isfinite(t) & np.isfinite(fines).all(axis=1))


@applications.picture
def fines_profile(run, folder):
    """fines_profile.png: the fines' mass fraction and the void ratio layer by layer along
    z as the picture window's stage (the seepage) starts, halfway and as it ends, where the
    fines went (out, or down into a clogged layer); or the run's first and last rows
    without one."""
    import matplotlib.pyplot as plt  # the tool that draws has chosen its backend

    found = applications.window_of(run)
    if found:
        profile = layer_profile(found[0], run.case)
        whole = whole_rows(profile) if profile is not None else []
        if not len(whole):
            return []
        rows, title = [whole[0], whole[len(whole) // 2], whole[-1]], found[0].label
        moments = [profile] * 3
    else:
        first, last = (layer_profile(run.stage(label), run.case) for label in (run.labels[0], run.labels[-1]))
        if first is None or last is None or not len(whole_rows(first)) or not len(whole_rows(last)):
            return []
        rows = [whole_rows(first)[0], whole_rows(last)[-1]]
        title, moments = f"{run.labels[0]} start, {run.labels[-1]} end", [first, last]
    fig, (ax_f, ax_e) = plt.subplots(1, 2, figsize=(9.6, 6.4), sharey=True)
    for (t, z, fines, voids), row in zip(moments, rows):
        text = f"t = {t[row]:.3g} s"
        ax_f.plot(fines[row], z[row] * 1e3, "o-", label=text)
        ax_e.plot(voids[row], z[row] * 1e3, "o-", label=text)
    ax_f.set_xlabel("fines mass fraction of the layer [-]")
    ax_e.set_xlabel("void ratio of the layer [-]")
    ax_f.set_ylabel("layer centre z [mm]")
    ax_f.legend()
    fig.suptitle(f"layers along the flow, {title}")
    fig.tight_layout()
    path = folder / "fines_profile.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return [path]
