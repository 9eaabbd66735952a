#!/usr/bin/python3
"""Tables of a convergence study (docs/convergence.md): the triaxial results and the
erosion of every run folder given, one row per run and shear or seepage stage, with the
settings that differ between the runs (from each run's resolved case), and the change
from the previous row of the same stage.

    python3 scripts/convergence.py RUN [RUN ...] [--chart FILE.png --x KEY]

A chart plots the peak friction angle of each shear stage against KEY (a resolved-case
key such as stages.4.dem.youngs_modulus), on a log axis; `--x stiffness_number` plots it
against (E / p)^(2/3), E the shear's modulus and p its branch's confining pressure (both
from its stage summary)."""
import argparse
import json
import pathlib

import matplotlib

import cfddem

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def flatten(node, prefix=""):
    if isinstance(node, dict):
        return {k: v for key, child in node.items() for k, v in flatten(child, f"{prefix}{key}.").items()}
    if isinstance(node, list):
        return {k: v for i, child in enumerate(node) for k, v in flatten(child, f"{prefix}{i}.").items()}
    return {prefix[:-1]: node}


def load(folder):
    run = cfddem.Run(folder)
    return flatten(run.case), run


def differing(cases):
    keys = sorted({k for c in cases for k in c})
    return [k for k in keys if len({json.dumps(c.get(k)) for c in cases}) > 1 and "seed" not in k]


def chart_x(key, case, stage):
    if key != "stiffness_number":
        return float(case[key])
    # What the stage ran at (a stiffness number gives each branch its own).
    modulus = stage.summary.get("youngs_modulus") or stage.spec["dem"]["youngs_modulus"]
    return (modulus / stage.confining_pressure) ** (2 / 3)


def inner_dilation(stages, label, final):
    """The volumetric strain of the inner box (one measurement inset from the walls) over
    the shear, from the void ratio the stage run before it ended at: the walls' box also
    counts the gaps that open where rigid walls meet a shear band."""
    labels = list(stages)
    before = stages[labels[labels.index(label) - 1]].get("final", {}) if labels.index(label) > 0 else {}
    if "specimen.void_ratio_measured" not in before:
        return ""
    start = before["specimen.void_ratio_measured"]
    return f"{(final['specimen.void_ratio_measured'] - start) / (1 + start):.4f}"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+", type=pathlib.Path)
    p.add_argument("--chart", type=pathlib.Path)
    p.add_argument("--x", help="the resolved-case key along the chart's axis")
    args = p.parse_args()
    loaded = [(folder, *load(folder)) for folder in args.runs if cfddem.is_run(folder)]
    keys = differing([c for _, c, _ in loaded])
    short = [k.replace("stages.", "s").replace(".dem.", ".") for k in keys]
    shear_rows, seepage_rows, previous, curves = [], [], {}, {}
    for _, case, run in loaded:
        settings = [f"{case.get(k)}" for k in keys]
        summaries = {label: run.stage(label).summary for label in run.labels}
        for label, stage in summaries.items():
            tri, final = stage.get("triaxial"), stage.get("final", {})
            if tri:
                peak = tri["peak_friction_angle"]
                change = f"{peak - previous[label]:+.2f}" if label in previous else ""
                previous[label] = peak
                if args.x:
                    curves.setdefault(label, []).append((chart_x(args.x, case, run.stage(label)), peak))
                shear_rows.append(settings + [label, f"{peak:.2f}", change, f"{tri['residual_friction_angle']:.2f}",
                                              f"{tri['axial_strain_at_peak']:.4f}",
                                              f"{tri['largest_contraction'] - tri['final_volumetric_strain']:.4f}",
                                              inner_dilation(summaries, label, final),
                                              f"{stage['wall_time']:.0f}"])
            elif "seepage.permeability_cm_per_s" in final:
                seepage_rows.append(settings + [label, f"{final['erosion.ratio']:.4f}",
                                                f"{final['seepage.permeability_cm_per_s']:.3f}",
                                                f"{final['specimen.void_ratio_measured']:.4f}", stage["ended_by"],
                                                f"{stage['wall_time']:.0f}"])
    for head, rows in (("peak phi [deg] | d peak | residual phi [deg] | strain at peak | dilation | inner dilation | "
                        "wall [s]",
                        shear_rows),
                       ("erosion ratio | permeability [cm/s] | void ratio (inner box) | ended by | wall [s]",
                        seepage_rows)):
        if not rows:
            continue
        cols = " | ".join(short + ["stage"]) + " | " + head
        print(f"| {cols} |\n|" + " --- |" * (cols.count("|") + 1))
        for row in rows:
            print("| " + " | ".join(row) + " |")
        print()
    if args.chart and curves:
        fig, ax = plt.subplots(figsize=(6, 4))
        for label, points in sorted(curves.items()):
            points.sort()
            ax.plot([x for x, _ in points], [y for _, y in points], "o-", label=label)
        ax.set_xscale("log")
        ax.set_xlabel("stiffness number (E/p)^(2/3)" if args.x == "stiffness_number" else args.x)
        ax.set_ylabel("peak friction angle [deg]")
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.chart, dpi=120)


if __name__ == "__main__":
    main()
