#!/usr/bin/python3
"""Pictures of a run from its snapshots, without a display (`cfddem render RUN_FOLDER`).

Reads the run's snapshots (through the cfddem package) and writes into RUN_FOLDER/pictures/
pictures around the stage an application names (cfddem.applications.picture_window; the
suffusion programme's is its seepage, WORD = seepage):
  specimen_before_WORD.png      the grains coloured by group, as the stage starts
  specimen_after_WORD.png       the same when it ends
  strong_contacts_after_WORD.png  the strong-contact network (normal force above the
                                mean) when it ends, line width by normal force,
                                colour by class (coarse-coarse, coarse-fine, ...)
  fluid_during_WORD.png         porosity and pressure on the vertical cut through the
                                fluid grid's middle, halfway through it
and then the pictures the applications draw (cfddem.applications.picture; the suffusion
programme's fines_profile.png).
A run without such a stage gets the same pictures of its first and last snapshots
(named ..._start, ..._end, fluid_<stage>.png). Uses matplotlib (Agg), which the
project's packages already bring: no ParaView or X server is needed."""
import pathlib
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402

import cfddem  # noqa: E402
import cfddem.applications as applications  # noqa: E402

applications.load()

SIZE = (6.4, 6.4)  # inches
DPI = 100          # so every picture is 640 x 640 pixels


def fail(message):
    """Bad input: say what and where, exit 2 as cfddem does."""
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def snapshots(run):
    """Every snapshot in timeline order."""
    return sorted((snap for label in run.labels for snap in run.stage(label).snapshots), key=lambda s: s.timeline)


def window(run, snaps):
    """The snapshot before the applications' picture window opens, its stage's own
    snapshots and the window's word (applications.picture_window), or None."""
    found = applications.window_of(run)
    if not found:
        return None
    stage, word = found
    inside = [i for i, s in enumerate(snaps) if s.stage.label == stage.label]
    if not inside:
        return None
    before = snaps[inside[0] - 1] if inside[0] > 0 else snaps[inside[0]]
    return before, [snaps[i] for i in inside], word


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
    p = snap.particles
    pos, radius, kind = p[["x", "y", "z"]].to_numpy(), p["radius"].to_numpy(), p["group"].to_numpy()
    fig = plt.figure(figsize=SIZE, dpi=DPI)
    ax = fig.add_subplot(projection="3d")
    span = box_limits(ax, pos, radius)
    # Marker area in points^2 from the grain's diameter as a share of the view.
    points_per_metre = 0.55 * SIZE[0] * 72 / span
    colours = plt.cm.tab10.colors
    largest = max(radius) if len(radius) else 0
    for t, name in enumerate(groups):
        mine = kind == name
        if mine.any():
            # The largest grains see-through, so the finer ones between them show.
            ax.scatter(*pos[mine].T, s=(2 * radius[mine] * points_per_metre) ** 2, color=colours[t % 10],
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
    p, c = snap.particles, snap.contacts
    pos, radius = p[["x", "y", "z"]], p["radius"].to_numpy()
    fig = plt.figure(figsize=SIZE, dpi=DPI)
    ax = fig.add_subplot(projection="3d")
    box_limits(ax, pos.to_numpy(), radius)
    force, strong = c["normal_force"].to_numpy(), c["strong"].to_numpy()
    colours = plt.cm.Dark2.colors
    for k, name in enumerate(c["class"].cat.categories):
        mine = strong & (c["class"] == name).to_numpy()
        if mine.any():
            ends = np.stack([pos.loc[c["a"][mine]].to_numpy(), pos.loc[c["b"][mine]].to_numpy()], axis=1)
            width = 0.3 + 4.0 * force[mine] / force[strong].max()
            ax.add_collection3d(Line3DCollection(ends, linewidths=width, colors=colours[k % 8],
                                                 label=f"{name} ({mine.sum()})"))
    if strong.any():
        ax.legend(loc="upper left")
    ax.set_title(f"{title}\n{strong.sum()} strong of {len(force)} contacts; width by normal force "
                 f"(max {force.max() if len(force) else 0:.3g} N)")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def fluid_cut(snap, title, path):
    f = snap.fluid
    cut = f.isel(y=f.sizes["y"] // 2)
    domain = snap.stage.run.case["fluid"]["domain"]
    extent = (domain["min"][0], domain["max"][0], domain["min"][2], domain["max"][2])
    fig, axes = plt.subplots(1, 2, figsize=SIZE, dpi=DPI)
    for ax, name, cmap in zip(axes, ("porosity", "pressure"), ("viridis", "coolwarm")):
        image = ax.imshow(cut[name].transpose("z", "x").to_numpy(), origin="lower", extent=extent, cmap=cmap,
                          aspect="equal")
        fig.colorbar(image, ax=ax, shrink=0.8, label=f"{name} [{f[name].attrs['units']}]")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("z [m]")
        ax.set_title(name)
    fig.suptitle(f"{title}, cut at y = {float(cut.y):.4g} m")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def label(snap):
    return f"{snap.stage.label}, t = {snap.time:.4g} s"


def render(folder):
    run = cfddem.Run(folder)
    groups = [g["name"] for g in run.case["dem"]["particles"]]
    out = folder / "pictures"
    out.mkdir(exist_ok=True)
    written = []
    snaps = snapshots(run)
    if not snaps:
        fail(f"{run.results} has no snapshots (written by runs since snapshots exist)")
    opened = window(run, snaps)
    if opened:
        first, inside, tag = opened
        last, with_fluid = inside[-1], [s for s in inside if s.has_fluid]
        names = (f"specimen_before_{tag}", f"specimen_after_{tag}", f"strong_contacts_after_{tag}")
    else:
        first, last, tag = snaps[0], snaps[-1], None
        with_fluid = [s for s in snaps if s.has_fluid]
        names = ("specimen_start", "specimen_end", "strong_contacts_end")
    jobs = [(specimen, first, names[0], (groups,)), (specimen, last, names[1], (groups,)),
            (strong_contacts, last, names[2], ())]
    for draw, snap, name, extra in jobs:
        path = out / f"{name}.png"
        draw(snap, *extra, label(snap), path)
        written.append(path)
    if with_fluid:
        snap = with_fluid[len(with_fluid) // 2]
        path = out / (f"fluid_during_{tag}.png" if tag else f"fluid_{snap.stage.label}.png")
        fluid_cut(snap, label(snap), path)
        written.append(path)
    return written + applications.draw_pictures(run, out)


def main():
    if len(sys.argv) != 2:
        fail("usage: cfddem render RUN_FOLDER")
    folder = pathlib.Path(sys.argv[1])
    for needed in ("results.h5", "case.yaml"):
        if not (folder / needed).is_file():
            fail(f"{folder}: no {needed} here; expected a run folder of `cfddem run`")
    for path in render(folder):
        print(path)


if __name__ == "__main__":
    main()
