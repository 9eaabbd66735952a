"""The suffusion programme's part in the engine's tools (cfddem.applications): what
`cfddem sweep` compares of a run (the erosion curve, the final erosion ratio and
permeability, the void ratio's change in seepage; each shear's friction angles and
q - axial strain curve), and what `cfddem campaign` does when its specimens have run
(`cfddem analyse`'s figures and tables, and each specimen's headline results in
campaign.csv), the stage `cfddem render` draws a run around (its seepage) and the picture
it adds (the fines' layer profile), and the triaxial figures `cfddem report` shows.
Installed beside the tools as cfddem_app_suffusion.py."""
import numpy as np

import cfddem.applications as applications
import cfddem_analyse as analysis


@applications.observer
def erosion(run, seen):
    for stage in run.stages_with("seepage"):
        series = stage.series
        t = series.index.to_numpy()
        seen.curves["erosion_ratio"] = (t - t[0], series["erosion.ratio"].to_numpy(), "absolute")
        final = stage.summary["final"]
        seen.scalars["final_erosion_ratio"] = (final["erosion.ratio"], "relative")
        seen.scalars["final_permeability_cm_per_s"] = (final["seepage.permeability_cm_per_s"], "relative")
        seen.scalars["void_ratio_change"] = (final["specimen.void_ratio"] - series["specimen.void_ratio"].iloc[0],
                                             "absolute")


@applications.observer
def shear(run, seen):
    for label in run.labels:
        stage = run.stage(label)
        if stage.triaxial:
            for angle in ("peak_friction_angle", "residual_friction_angle"):
                seen.scalars[f"{label}.{angle}"] = (stage.triaxial[angle], "absolute")  # degrees
            series = stage.series
            seen.curves[f"{label}.q"] = (series["triaxial.axial_strain"].to_numpy(),
                                         series["triaxial.deviatoric_stress"].to_numpy(), "relative_to_peak")


@applications.picture_window
def seepage(run):
    stages = run.stages_with("seepage")
    return (stages[0], "seepage") if stages else None


@applications.report_table
def triaxial(run):
    figures = run.triaxial
    return None if figures.empty else ("Triaxial figures", figures, "label")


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


@applications.campaign_analysis
def paper_figures(folder):
    """cfddem analyse's figures and tables over the campaign, and each specimen's columns."""
    return {spec["name"]: headline(spec) for spec in analysis.analyse(folder) or []}


def headline(spec):
    row = {key: spec[key] for key in ("fines_content", "hydraulic_gradient", "initial_void_ratio",
                                      "void_ratio_after_erosion")}
    seepage = spec.get("seepage", {})
    row["final_erosion_ratio"] = seepage.get("final_erosion_ratio")
    row["final_permeability_cm_per_s"] = seepage.get("final_permeability_cm_per_s")
    for pressure, shear_result in spec["shear"].items():
        row[f"peak_friction_angle_{pressure}"] = shear_result["summary"].get("peak_friction_angle")
        row[f"residual_friction_angle_{pressure}"] = shear_result["summary"].get("residual_friction_angle")
    for kind in ("peak", "residual"):
        if f"{kind}_envelope" in spec:
            row[f"{kind}_envelope_friction_angle"] = spec[f"{kind}_envelope"]["phi"]
            row[f"{kind}_envelope_cohesion"] = spec[f"{kind}_envelope"]["c"]
    return row
