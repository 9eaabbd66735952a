#!/usr/bin/python3
"""Where each coupling method is stable: exchange interval x force treatment x fluid cell
size, on a 2 mm grain settling in a fluid of 0.1 Pa s (relaxation time 5.2 ms, 520 DEM
steps) in a 12 x 12 x 60 mm column. One `cfddem sweep`; each run either completes or is
stopped by the coupler's run-time checks, whose message says which limit it crossed.

    scripts/stability_map.py [OUT]      (default runs/stability_map; about 5 min on 2 cores)

Writes OUT/stability_map.png and OUT/stability_map.md (docs/stability_map.md has them): per
cell size a table of interval against treatment, each entry the outcome (the settling
velocity's difference from interval 10 implicit on the same cells, or the limit that
stopped it) and how long the run took."""
import json
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
CFDDEM = ROOT / "build" / "bin" / "cfddem"
INTERVALS = [10, 100, 300, 1000, 3000]
TREATMENTS = ["explicit", "implicit"]
CELLS = {"4 mm": "[3,3,15]", "2 mm": "[6,6,30]", "1 mm": "[12,12,60]", "0.5 mm": "[24,24,120]"}
SCENE = ["fluid.viscosity=0.1", "dem.domain={min: [0, 0, 0], max: [0.012, 0.012, 0.06]}",
         "dem.particles[0].positions=[[0.006, 0.006, 0.055]]", "stages[0].duration=0.3"]
# What stopped a run, from the coupler's message.
REASONS = [("porosity field holds", "porosity clipped"), ("exchange interval", "explicit forces unstable"),
           ("Courant", "Courant > 1"), ("a grain moves", "grain runs away"), ("no longer finite", "NaN")]


def variant(interval, treatment, cells):
    return f"coupling.interval={interval},fluid.force_treatment={treatment},fluid.cells={cells}"


def outcome(folder):
    summary = json.loads((folder / "summary.json").read_text())
    if summary["status"] == "completed":
        last = list(summary["stages"].values())[-1]["mean_last_fifth"]
        return "stable", last["particles.mean_velocity.z"], summary["wall_time"]
    error = summary.get("error", "")
    reason = next((label for text, label in REASONS if text in error), "failed")
    return reason, None, summary["wall_time"]


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "runs" / "stability_map"
    command = [str(CFDDEM), "sweep", str(ROOT / "cases/validation/settling.yaml"), "--out", str(out), "--jobs", "2",
               "--vary", "coupling.interval=" + ",".join(map(str, INTERVALS)),
               "--vary", "fluid.force_treatment=" + ",".join(TREATMENTS),
               "--vary", "fluid.cells=" + ",".join(CELLS.values())]
    for s in SCENE:
        command += ["--set", s]
    subprocess.run(command)  # exit 1: some variants stopped, which is what the map shows
    results = {(i, t, c): outcome(out / variant(i, t, c).replace(" ", ""))
               for i in INTERVALS for t in TREATMENTS for c in CELLS.values()}
    lines = ["| cells | treatment | " + " | ".join(f"interval {i}" for i in INTERVALS) + " |",
             "|---|---|" + "---|" * len(INTERVALS)]
    fig, axes = plt.subplots(1, len(CELLS), figsize=(3.2 * len(CELLS), 3.2), sharey=True)
    colours = {"stable": "#4c9a2a", "porosity clipped": "#8e44ad", "explicit forces unstable": "#c0392b"}
    for ax, (size, cells) in zip(axes, CELLS.items()):
        reference = results[(INTERVALS[0], "implicit", cells)][1]
        for row, treatment in enumerate(TREATMENTS):
            entries = []
            for col, interval in enumerate(INTERVALS):
                state, velocity, wall = results[(interval, treatment, cells)]
                if state == "stable" and reference:
                    text = f"{abs(velocity / reference - 1):.1e}"
                else:
                    text = state
                entries.append(f"{text} ({wall:.0f} s)")
                ax.add_patch(plt.Rectangle((col, row), 1, 1, color=colours.get(state, "#7f8c8d")))
                ax.text(col + 0.5, row + 0.5, "ok" if state == "stable" else state.replace(" ", "\n"),
                        ha="center", va="center", fontsize=6, color="white")
            lines.append(f"| {size} | {treatment} | " + " | ".join(entries) + " |")
        ax.set(xlim=(0, len(INTERVALS)), ylim=(0, len(TREATMENTS)), title=f"cells {size}",
               xticks=[k + 0.5 for k in range(len(INTERVALS))], xticklabels=INTERVALS,
               yticks=[0.5, 1.5], yticklabels=TREATMENTS, xlabel="interval [DEM steps]")
    fig.tight_layout()
    fig.savefig(out / "stability_map.png", dpi=110)
    (out / "stability_map.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
