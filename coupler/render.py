#!/usr/bin/python3
"""Pictures of a run from its snapshots, without a display (`cfddem render RUN_FOLDER`).

Reads RUN_FOLDER/results.h5 (the snapshots in stages/<stage>/snapshots/) and case.yaml,
and writes into RUN_FOLDER/pictures/:
  specimen_before_seepage.png   the grains coloured by group, as seepage starts
  specimen_after_seepage.png    the same when it ends
  strong_contacts_after_seepage.png  the strong-contact network (normal force above the
                                mean) when seepage ends, line width by normal force,
                                colour by class (coarse-coarse, coarse-fine, ...)
  fluid_during_seepage.png      porosity and pressure on the vertical cut through the
                                fluid grid's middle, halfway through seepage
  fines_profile.png             the fines' mass fraction and the void ratio layer by layer
                                along z as seepage starts, halfway and as it ends: where
                                the fines went (out, or down into a clogged layer)
A run without a seepage stage gets the same pictures of its first and last snapshots
(named ..._start, ..._end, fluid_<stage>.png). Uses matplotlib (Agg), which the
project's packages already bring: no ParaView or X server is needed."""
import pathlib
import sys

import h5py
import matplotlib
import numpy as np
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402

SIZE = (6.4, 6.4)  # inches
DPI = 100          # so every picture is 640 x 640 pixels


def fail(message):
    """Bad input: say what and where, exit 2 as cfddem does."""
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def snapshots(h5):
    """Every snapshot as (timeline, stage label, group), in timeline order."""
    out = []
    for stage, group in h5["stages"].items():
        for snap in group.get("snapshots", {}).values():
            out.append((float(snap.attrs["timeline"]), stage, snap))
    return sorted(out, key=lambda s: s[0])


def seepage_window(case, snaps):
    """The snapshot before seepage starts and the seepage stage's own snapshots."""
    names = [s["name"] for s in case["stages"] if s.get("seepage") and not s.get("skip")]
    inside = [i for i, s in enumerate(snaps) if s[1] in names]
    if not inside:
        return None
    before = snaps[inside[0] - 1] if inside[0] > 0 else snaps[inside[0]]
    return before, [snaps[i] for i in inside]


def box_limits(ax, positions, radius):
    lo, hi = (positions - radius[:, None]).min(axis=0), (positions + radius[:, None]).max(axis=0)
    half = 0.5 * (hi - lo).max()
    centre = 0.5 * (hi + lo)
    for axis, c in zip("xyz", centre):
        getattr(ax, f"set_{axis}lim")(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    return 2 * half


def specimen(snap, groups, title, path):
    p = snap["particles"]
    pos, radius, kind = p["position"][:], p["radius"][:], p["type"][:]
    fig = plt.figure(figsize=SIZE, dpi=DPI)
    ax = fig.add_subplot(projection="3d")
    span = box_limits(ax, pos, radius)
    # Marker area in points^2 from the grain's diameter as a share of the view.
    points_per_metre = 0.55 * SIZE[0] * 72 / span
    colours = plt.cm.tab10.colors
    largest = max(radius) if len(radius) else 0
    for t, name in enumerate(groups, start=1):
        mine = kind == t
        if mine.any():
            # The largest grains see-through, so the finer ones between them show.
            ax.scatter(*pos[mine].T, s=(2 * radius[mine] * points_per_metre) ** 2, color=colours[(t - 1) % 10],
                       label=f"{name} ({mine.sum()})", edgecolors="none",
                       alpha=0.25 if radius[mine].max() == largest and len(groups) > 1 else 0.9)
    legend = ax.legend(loc="upper left")
    for handle in getattr(legend, "legend_handles", None) or legend.legendHandles:
        handle.set_sizes([60])
        handle.set_alpha(0.9)
    ax.set_title(title)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def strong_contacts(snap, title, path):
    p, c = snap["particles"], snap["contacts"]
    pos, radius = p["position"][:], p["radius"][:]
    fig = plt.figure(figsize=SIZE, dpi=DPI)
    ax = fig.add_subplot(projection="3d")
    box_limits(ax, pos, radius)
    force, strong, klass = c["normal_force"][:], c["strong"][:].astype(bool), c["class"][:]
    names = c.attrs["classes"]
    names = (names.decode() if isinstance(names, bytes) else str(names)).split(",")
    colours = plt.cm.Dark2.colors
    for k, name in enumerate(names):
        mine = strong & (klass == k)
        if mine.any():
            ends = pos[c["connectivity"][:][mine]]
            width = 0.3 + 4.0 * force[mine] / force[strong].max()
            ax.add_collection3d(Line3DCollection(ends, linewidths=width, colors=colours[k % 8],
                                                 label=f"{name} ({mine.sum()})"))
    if strong.any():
        ax.legend(loc="upper left")
    ax.set_title(f"{title}\n{strong.sum()} strong of {len(force)} contacts; width by normal force "
                 f"(max {force.max() if len(force) else 0:.3g} N)")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fluid_cut(snap, fluid, title, path):
    f = snap["fluid"]
    nx, ny, nz = fluid["cells"]
    lo, hi = np.array(fluid["domain"]["min"]), np.array(fluid["domain"]["max"])
    j = ny // 2
    extent = (lo[0], hi[0], lo[2], hi[2])
    fig, axes = plt.subplots(1, 2, figsize=SIZE, dpi=DPI)
    for ax, name, unit, cmap in zip(axes, ("porosity", "pressure"), ("-", "Pa above hydrostatic"),
                                    ("viridis", "coolwarm")):
        image = ax.imshow(f[name][:, j, :], origin="lower", extent=extent, cmap=cmap, aspect="equal")
        fig.colorbar(image, ax=ax, shrink=0.8, label=f"{name} [{unit}]")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("z [m]")
        ax.set_title(name)
    y = lo[1] + (j + 0.5) * (hi[1] - lo[1]) / ny
    fig.suptitle(f"{title}, cut at y = {y:.4g} m")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def layer_profile(h5, case, name):
    """(heights, fines fractions, void ratios) of each row of a stage's series."""
    series = h5[f"stages/{name}/series"]
    n = case["dem"]["measurement_layers"]
    if f"specimen.layer.{n - 1}.fines_fraction" not in series:
        return None
    inset = case["dem"]["measurement_inset"]
    bottom = series["dem.wall_position.z_min"][:] + inset
    height = (series["dem.wall_position.z_max"][:] - inset - bottom) / n
    z = bottom[:, None] + (np.arange(n)[None, :] + 0.5) * height[:, None]
    fines = np.stack([series[f"specimen.layer.{i}.fines_fraction"][:] for i in range(n)], axis=1)
    # A layer that held no grain in a stage's first row has no void-ratio column.
    missing = np.full(len(bottom), np.nan)
    voids = np.stack([series[f"specimen.layer.{i}.void_ratio"][:] if f"specimen.layer.{i}.void_ratio" in series
                      else missing for i in range(n)], axis=1)
    return series["time"][:], z, fines, voids


def whole_rows(profile):
    """The rows whose time and every layer's fines are known (a rebuilt damaged file has
    NaN rows: results.damaged.h5)."""
    t, _, fines, _ = profile
    return np.flatnonzero(np.isfinite(t) & np.isfinite(fines).all(axis=1))


def fines_profile(h5, case, path):
    """The layers as seepage starts, halfway and at its end (or the run's first and last
    rows without a seepage stage)."""
    stages = [s["name"] for s in case["stages"] if not s.get("skip") and s["name"] in h5["stages"]]
    seepage = [s["name"] for s in case["stages"] if s.get("seepage") and s["name"] in stages]
    if seepage:
        profile = layer_profile(h5, case, seepage[0])
        whole = whole_rows(profile) if profile is not None else []
        if not len(whole):
            return False
        rows, title = [whole[0], whole[len(whole) // 2], whole[-1]], seepage[0]
        moments = [profile] * 3
    else:
        first, last = layer_profile(h5, case, stages[0]), layer_profile(h5, case, stages[-1])
        if first is None or last is None or not len(whole_rows(first)) or not len(whole_rows(last)):
            return False
        rows = [whole_rows(first)[0], whole_rows(last)[-1]]
        title, moments = f"{stages[0]} start, {stages[-1]} end", [first, last]
    fig, (ax_f, ax_e) = plt.subplots(1, 2, figsize=(SIZE[0] * 1.5, SIZE[1]), sharey=True)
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
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return True


def label(entry):
    timeline, stage, snap = entry
    return f"{stage}, t = {float(snap.attrs['time']):.4g} s"


def render(folder):
    case = yaml.safe_load((folder / "case.yaml").read_text())
    groups = [g["name"] for g in case["dem"]["particles"]]
    out = folder / "pictures"
    out.mkdir(exist_ok=True)
    written = []
    with h5py.File(folder / "results.h5", "r") as h5:
        snaps = snapshots(h5)
        if not snaps:
            fail(f"{folder / 'results.h5'} has no snapshots (written by runs since snapshots exist)")
        window = seepage_window(case, snaps)
        if window:
            (first, seepage), tag = window, "seepage"
            last, with_fluid = seepage[-1], [s for s in seepage if "fluid" in s[2]]
            names = ("specimen_before_seepage", "specimen_after_seepage", "strong_contacts_after_seepage")
        else:
            first, last, tag = snaps[0], snaps[-1], None
            with_fluid = [s for s in snaps if "fluid" in s[2]]
            names = ("specimen_start", "specimen_end", "strong_contacts_end")
        jobs = [(specimen, first, names[0], (groups,)), (specimen, last, names[1], (groups,)),
                (strong_contacts, last, names[2], ())]
        for draw, entry, name, extra in jobs:
            path = out / f"{name}.png"
            draw(entry[2], *extra, label(entry), path)
            written.append(path)
        if with_fluid:
            entry = with_fluid[len(with_fluid) // 2]
            path = out / (f"fluid_during_{tag}.png" if tag else f"fluid_{entry[1]}.png")
            fluid_cut(entry[2], case["fluid"], label(entry), path)
            written.append(path)
        if fines_profile(h5, case, out / "fines_profile.png"):
            written.append(out / "fines_profile.png")
    for path in written:
        print(path)


def main():
    if len(sys.argv) != 2:
        fail("usage: cfddem render RUN_FOLDER")
    folder = pathlib.Path(sys.argv[1])
    for needed in ("results.h5", "case.yaml"):
        if not (folder / needed).is_file():
            fail(f"{folder}: no {needed} here; expected a run folder of `cfddem run`")
    render(folder)


if __name__ == "__main__":
    main()
