#!/usr/bin/python3
"""The paper's numbers beside a run of its specimen (docs/paper.md).

    python3 scripts/paper_comparison.py RUN [--intact RUN] [--figure FILE.png]

RUN is a run of cases/paper/specimen.yaml through seepage, and for the strength rows
through a consolidation and shear; --intact is the same prepared specimen consolidated
and sheared without seepage (`--from RUN --stage prepare --set stages[seepage].skip=true`).
Prints, as Markdown, the paper's figures beside the run's, and the run's cost stage by
stage beside what `cfddem check` estimates for the run's own case.yaml; --figure draws
the erosion ratio, the permeability, the void ratios, the fines per layer and the
q- and volumetric-strain curves, with the paper's figures marked."""
import argparse
import math
import pathlib
import re
import subprocess

import matplotlib
import numpy as np
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import cfddem  # noqa: E402

CFDDEM = pathlib.Path(__file__).resolve().parent.parent / "build" / "bin" / "cfddem"

# What the paper's text states (the seed, sections 4.1-4.3), by (fines content, gradient).
PAPER = {
    (0.1, 3.2): {"erosion_ratio": 0.733, "fines_lost": 12137, "fines": 16560, "void_ratio_rise": 0.062,
                 "permeability_cm_per_s": 0.93, "seepage_s": 30.0},
    (0.1, 0.8): {"permeability_cm_per_s": 0.10, "seepage_s": 30.0},
    (0.3, 3.2): {"erosion_ratio": 0.451, "fines_lost": 28814, "fines": 63870, "void_ratio_rise": 0.117,
                 "permeability_cm_per_s": 0.47, "seepage_s": 30.0},
}


class Run:
    def __init__(self, folder):
        self.folder = pathlib.Path(folder)
        run = cfddem.Run(self.folder)
        self.case, self.summary = run.case, run.summary
        self.series = {label: run.stage(label).arrays() for label in run.labels}

    def stage(self, role):
        """The first stage whose name starts with `role` (seepage, consolidate, shear)."""
        return next((n for n in self.series if n.startswith(role)), None)

    def last(self, stage, key):
        return float(self.series[stage][key][-1])

    def first(self, stage, key):
        return float(self.series[stage][key][0])

    @property
    def fines_content(self):
        return next(p["fines_content"]["mass_fraction"] for p in self.case["dem"]["particles"] if "fines_content" in p)

    @property
    def gradient(self):
        stage = next(st for st in self.case["stages"] if st["name"] == self.stage("seepage"))
        return stage["seepage"]["hydraulic_gradient"]


def seepage_rows(run, paper):
    s = run.stage("seepage")
    t = run.series[s]["time"] - run.series[s]["time"][0]
    ratio = run.series[s]["erosion.ratio"]
    k = run.series[s]["seepage.permeability_cm_per_s"]
    final = ratio[-1]
    t90 = next(tt for tt, r in zip(t, ratio) if r >= 0.9 * final)
    k_settled = next(tt for tt, kk in zip(t, k) if abs(kk - k[-1]) <= 0.05 * k[-1] and tt > 0)
    ended = run.summary["stages"][s].get("ended_by", "")
    box0, box1 = run.first(s, "specimen.void_ratio"), run.last(s, "specimen.void_ratio")
    in0, in1 = run.first(s, "specimen.void_ratio_measured"), run.last(s, "specimen.void_ratio_measured")
    lost = run.fines_content * paper.get("erosion_ratio", math.nan)
    rows = [
        ("erosion ratio", paper.get("erosion_ratio"), f"{final:.3f}"),
        ("fines lost", paper.get("fines_lost") and f"{paper['fines_lost']:,} of {paper['fines']:,}",
         f"{run.last(s, 'erosion.eroded_count'):,.0f} of {run.first(s, 'dem.count.fine'):,.0f}"),
        ("seepage [s]", paper.get("seepage_s"), f"{t[-1]:.3f} (ended by {ended}); 90 % of the erosion at {t90:.3f}"),
        ("void ratio rise, wall box / inner", paper.get("void_ratio_rise"),
         f"{box1 - box0:+.3f} ({box0:.3f} to {box1:.3f}) / {in1 - in0:+.3f} ({in0:.3f} to {in1:.3f})"),
        ("void ratio rise the paper's erosion ratio gives at constant volume, from this e0",
         "", f"{(1 + box0) * lost / (1 - lost):.3f}" if not math.isnan(lost) else ""),
        ("permeability [cm/s]", paper.get("permeability_cm_per_s"),
         f"{k[-1]:.2f}; within 5 % of it from {k_settled:.3f} s"),
        ("Ergun's permeability for this packing [cm/s], measured / Ergun's",
         "", f"{run.last(s, 'seepage.ergun_permeability_cm_per_s'):.2f}, {run.last(s, 'seepage.permeability_over_ergun'):.2f}"),
        ("Reynolds number, Ergun's inertial share", "",
         f"{run.last(s, 'seepage.reynolds_number'):.0f}, {run.last(s, 'seepage.ergun_inertial_share'):.2f}"),
        ("fines deviation between layers, before / after seepage", "",
         f"{run.first(s, 'specimen.fines_deviation'):.3f} / {run.last(s, 'specimen.fines_deviation'):.3f}"),
    ]
    return rows


def friction_angle(series, index):
    q = series["triaxial.deviatoric_stress"][index]
    s3 = series["triaxial.mean_stress"][index] - q / 3
    return math.degrees(math.asin(q / (q + 2 * s3)))


def shear_figures(run):
    """Void ratio after consolidation, peak and end-of-shear friction angles, their strains."""
    c, s = run.stage("consolidate"), run.stage("shear")
    if not s:
        return None
    sh = run.series[s]
    q = sh["triaxial.deviatoric_stress"]
    peak = int(np.argmax(q))
    return {"consolidated": run.last(c, "specimen.void_ratio_measured"),
            "peak": friction_angle(sh, peak), "peak_strain": float(sh["triaxial.axial_strain"][peak]),
            "end": friction_angle(sh, -1), "end_strain": float(sh["triaxial.axial_strain"][-1]),
            "q_end_over_peak": float(q[-1] / q[peak]), "volumetric_end": float(sh["triaxial.volumetric_strain"][-1])}


def strength_rows(run, intact):
    mine = shear_figures(run)
    if mine is None:
        return []
    rows = [("void ratio after consolidation, inner", "", f"{mine['consolidated']:.3f}"),
            ("peak friction angle [deg], axial strain", "table 3",
             f"{mine['peak']:.2f} at {mine['peak_strain']:.3f}"),
            (f"friction angle at the end of shear [deg] ({mine['end_strain']:.2f} axial strain), q there / peak q",
             "", f"{mine['end']:.2f}, {mine['q_end_over_peak']:.2f}"),
            ("volumetric strain at the end of shear (compression +)", "", f"{mine['volumetric_end']:+.3f}")]
    ref = shear_figures(intact) if intact else None
    if ref:
        n, n0 = (e / (1 + e) for e in (run.last(run.stage("seepage"), "specimen.void_ratio_measured"),
                                       intact.last(intact.stage("prepare"), "specimen.void_ratio_measured")))
        rows += [("intact specimen: peak [deg], end of shear [deg], void ratio after consolidation", "",
                  f"{ref['peak']:.2f}, {ref['end']:.2f}, {ref['consolidated']:.3f}"),
                 ("phi-n model (1 - n) / (1 - n0) phi0 for the eroded peak [deg]", "eq. 8",
                  f"{(1 - n) / (1 - n0) * ref['peak']:.2f} (measured {mine['peak']:.2f})")]
    return rows


def estimates(run):
    """`cfddem check`'s estimate per stage for the run's own case, in core-hours."""
    out = subprocess.run([str(CFDDEM), "check", str(run.folder / "case.yaml")], capture_output=True, text=True)
    found = re.findall(r"stage (\S+): ([\d.e+]+) DEM steps x (\d+) particles .*?, ([\d.e+]+) core-h", out.stdout + out.stderr)
    return {name: (float(steps), int(particles), float(core_h)) for name, steps, particles, core_h in found}


def ranks_of(run, stage):
    """DEM ranks the stage ran on: the run's own, or those of the run it started from."""
    source = run.summary.get("started_from")
    case = run.case
    if source and list(run.summary["stages"]).index(stage) <= list(run.summary["stages"]).index(source["stage"]):
        case = yaml.safe_load((pathlib.Path(source["run"]) / "case.yaml").read_text())
    return case.get("processes", {}).get("dem", {}).get("ranks", 1)


def cost_rows(run):
    estimate = estimates(run)
    rows = []
    for name, st in run.summary["stages"].items():
        particles = run.series[name]["dem.particles"]
        ranks = ranks_of(run, name)
        rate = st["steps"] * float(np.mean(particles)) / st["dem_wall_time"] / ranks
        est = estimate.get(name)
        rows.append((name, f"{st['steps']:,}", f"{particles[0]:,.0f} to {particles[-1]:,.0f}", ranks,
                     f"{st['wall_time']:,.0f}", f"{st['wall_time'] * ranks / 3600:.3f}", f"{rate:.2e}",
                     f"{est[0]:,.0f} steps, {est[2]:.3f}" if est else "", st.get("ended_by", "")))
    return rows


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    lines += ["| " + " | ".join("" if v is None else str(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def figure(run, intact, paper, path):
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    s = run.stage("seepage")
    se = run.series[s]
    t = se["time"] - se["time"][0]
    a = axes[0][0]
    a.plot(t, se["erosion.ratio"], label="this run")
    if "erosion_ratio" in paper:
        a.axhline(paper["erosion_ratio"], ls="--", color="k", label=f"paper, after {paper['seepage_s']:.0f} s")
    a.set(xlabel="seepage time [s]", ylabel="erosion ratio [-]", title="(a) erosion")
    a.legend(fontsize=8)
    a = axes[0][1]
    a.plot(t, se["seepage.permeability_cm_per_s"], label="measured k = U / i")
    a.plot(t, se["seepage.ergun_permeability_cm_per_s"], ":", label="Ergun's, same packing and U")
    if "permeability_cm_per_s" in paper:
        a.axhline(paper["permeability_cm_per_s"], ls="--", color="k", label="paper, final")
    # Ergun's secant k at the first rows' vanishing flow is its viscous limit, off the scale.
    top = 1.5 * max(se["seepage.permeability_cm_per_s"].max(), paper.get("permeability_cm_per_s", 0))
    a.set(xlabel="seepage time [s]", ylabel="permeability [cm/s]", title="(b) permeability", ylim=(0, top))
    a.legend(fontsize=8)
    a = axes[0][2]
    stages = [n for n in run.series if not n.startswith(("generate", "shear"))]
    for r, label in ((run, "eroded"), (intact, "intact")):
        if r is None:
            continue
        names = [n for n in stages if n in r.series]
        x = [stages.index(n) for n in names]
        a.plot(x, [r.last(n, "specimen.void_ratio_measured") for n in names], "o-", label=f"{label}, inner")
        a.plot(x, [r.last(n, "specimen.void_ratio") for n in names], "s--", label=f"{label}, wall box")
    a.set_xticks(range(len(stages)), stages, fontsize=7)
    if "void_ratio_rise" in paper:
        e0 = run.last("prepare", "specimen.void_ratio_measured")
        a.errorbar([1], [e0 + paper["void_ratio_rise"]], fmt="k*", markersize=10, label="prepared + the paper's rise")
    a.set(ylabel="void ratio at the stage's end [-]", title="(c) void ratio")
    a.legend(fontsize=7)
    a = axes[1][0]
    layers = sorted(k for k in se if k.startswith("specimen.layer.") and k.endswith(".fines_fraction"))
    z = range(len(layers))
    a.plot([se[k][0] for k in layers], z, "o-", label="seepage begins")
    a.plot([se[k][-1] for k in layers], z, "s-", label="seepage ends")
    a.set(xlabel="fines mass fraction [-]", ylabel="layer (0 = bottom)", title="(d) fines per layer", xlim=(0, None))
    a.legend(fontsize=8)
    for a, key, ylabel, title in ((axes[1][1], "triaxial.deviatoric_stress", "q [kPa]", "(e) deviatoric stress"),
                                  (axes[1][2], "triaxial.volumetric_strain", "volumetric strain (compression +) [-]",
                                   "(f) volumetric strain")):
        for r, label in ((run, "eroded"), (intact, "intact")):
            if r is None or not r.stage("shear"):
                continue
            sh = r.series[r.stage("shear")]
            a.plot(sh["triaxial.axial_strain"], sh[key] / (1e3 if key.endswith("stress") else 1), label=label)
        a.set(xlabel="axial strain [-]", ylabel=ylabel, title=f"{title}, {run.stage('shear') or 'no shear'}")
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run")
    p.add_argument("--intact")
    p.add_argument("--figure")
    args = p.parse_args()
    run = Run(args.run)
    intact = Run(args.intact) if args.intact else None
    paper = PAPER.get((run.fines_content, run.gradient), {})
    print(f"FC {run.fines_content:.0%}, i = {run.gradient:g}: {run.folder}\n")
    rows = [(name, "" if v is None else v, mine) for name, v, mine in seepage_rows(run, paper) + strength_rows(run, intact)]
    print(table(("quantity", "the paper", "this run"), rows) + "\n")
    header = ("stage", "DEM steps", "grains", "DEM ranks", "wall time [s]", "core-h (wall x ranks)",
              "particle-steps/s per rank", "cfddem check: steps, core-h", "ended by")
    for r in (run, intact) if intact else (run,):
        print(f"{r.folder}:\n\n" + table(header, cost_rows(r)) + "\n")
    if args.figure:
        figure(run, intact, paper, args.figure)


if __name__ == "__main__":
    main()
