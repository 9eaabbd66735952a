#!/usr/bin/python3
"""`cfddem analyse FOLDER`: the paper's results from cfddem runs: plots, a table and the
numbers behind them.

FOLDER is one run folder (results.h5, summary.json, case.yaml) or a folder of run
folders (a campaign, `cfddem campaign`, which calls this). Writes into FOLDER:
  fig05_erosion.png       fines left in the specimen and cumulative erosion ratio vs time
  fig06_final_erosion.png final erosion ratio vs hydraulic gradient, per fines content
  fig07_contacts.png      strong and weak contacts by class, before and after seepage
  fig08_void_ratio.png    void ratio after preparation, seepage and consolidation
  fig09_permeability.png  permeability k = Q / (A i) vs seepage time
  fig10_deviatoric.png    deviatoric stress vs axial strain (each confining pressure)
  fig12_volumetric.png    volumetric strain vs axial strain
  fig13_friction_void.png peak friction angle vs void ratio after erosion, linear fit,
                          and the paper's model phi = (1 - n) / (1 - n0) phi0
  table3.md               friction angles per pressure, Mohr-Coulomb envelopes (phi, c, R2)
  analysis.json           every number above
Void ratios are those of the inner measurement region (specimen.void_ratio_measured),
away from the looser packing at the walls; analysis.json also has the whole box's."""
import json
import math
import pathlib
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

import cfddem  # noqa: E402


def fines_content(case):
    for group in case["dem"]["particles"]:
        if "fines_content" in group:
            return group["fines_content"]["mass_fraction"]
    return 0.0


def last(series, key):
    return float(series[key][-1]) if key in series and len(series[key]) else math.nan


def contact_counts(series):
    out = {}
    for key in series:
        parts = key.split(".")
        if len(parts) == 4 and parts[:2] == ["dem", "contacts"] and parts[3] in ("strong", "weak"):
            out.setdefault(parts[2], {})[parts[3]] = last(series, key)
    return out


def envelope(points):
    """Mohr-Coulomb envelope through the failure circles: t = c cos(phi) + s sin(phi),
    s = (s1 + s3) / 2, t = (s1 - s3) / 2, least squares over the pressures."""
    s = np.array([(p[0] + p[1]) / 2 for p in points])
    t = np.array([(p[0] - p[1]) / 2 for p in points])
    if len(points) == 1:
        return {"phi": math.degrees(math.asin(t[0] / s[0])), "c": 0.0, "r2": None, "points": 1}
    slope, intercept = np.polyfit(s, t, 1)
    phi = math.asin(min(1.0, max(-1.0, slope)))
    fitted = intercept + slope * s
    spread = float(np.sum((t - t.mean()) ** 2))
    r2 = 1 - float(np.sum((t - fitted) ** 2)) / spread if spread > 0 else 1.0
    return {"phi": math.degrees(phi), "c": float(intercept / math.cos(phi)), "r2": r2, "points": len(points)}


def shear_result(series, summary):
    strain, q = series["triaxial.axial_strain"], series["triaxial.deviatoric_stress"]
    s3 = series["triaxial.mean_stress"] - q / 3  # p = s3 + q / 3
    peak = int(np.argmax(q))
    tail = strain >= 0.9 * strain[-1]
    return {
        "peak": (float(q[peak] + s3[peak]), float(s3[peak])),
        "residual": (float(np.mean(q[tail] + s3[tail])), float(np.mean(s3[tail]))),
        "summary": summary,
        "strain": strain, "q": q, "volumetric": series["triaxial.volumetric_strain"],
    }


def stage_roles(run):
    """The prepared specimen's stage (the last shared stage before seepage, or the last
    shared one without seepage), the seepage stage, and the first per-pressure stage's
    name in the case."""
    shared = [label for label in run.labels if not run.stage(label).branch]
    seepage = run.stages_with("seepage")
    seepage = seepage[0] if seepage else None
    before = shared[:shared.index(seepage.label)] if seepage else shared
    branches = [run.stage(label) for label in run.labels if run.stage(label).branch]
    return before[-1] if before else None, seepage, branches[0].name if branches else None


def pressure_key(stage):
    """A branch's key in analysis.json and campaign.csv, from its pressure: 100kPa."""
    return f"{stage.confining_pressure / 1e3:g}kPa"


def analyse_run(folder):
    run = cfddem.Run(folder)
    if run.status != "completed":
        print(f"{folder.name}: skipped, its run {run.status}: {run.summary.get('error', '')[:200]}")
        return None
    prepared, seepage, consolidation = stage_roles(run)
    stages = {label: run.stage(label).arrays() for label in run.labels}
    spec = {"name": folder.name, "fines_content": fines_content(run.case),
            "hydraulic_gradient": seepage.spec["seepage"]["hydraulic_gradient"] if seepage else None,
            "void_ratio": {}, "void_ratio_whole_box": {}, "shear": {}, "contacts": {}}
    # Void ratio after preparation, after seepage, and after each consolidation.
    for name, series in stages.items():
        if name in (prepared, seepage and seepage.label) or run.stage(name).name == consolidation:
            spec["void_ratio"][name] = last(series, "specimen.void_ratio_measured")
            spec["void_ratio_whole_box"][name] = last(series, "specimen.void_ratio")
    if prepared:
        spec["contacts"]["after preparation"] = contact_counts(stages[prepared])
    if seepage:
        s = stages[seepage.label]
        spec["contacts"]["after seepage"] = contact_counts(s)
        spec["seepage"] = {
            "time": s["time"] - s["time"][0], "erosion_ratio": s["erosion.ratio"],
            "fines_in_specimen_mass": s["erosion.fines_in_specimen_mass"],
            "permeability": s["seepage.permeability_cm_per_s"],
            "final_erosion_ratio": last(s, "erosion.ratio"), "eroded_count": last(s, "erosion.eroded_count"),
            "final_permeability_cm_per_s": last(s, "seepage.permeability_cm_per_s"),
        }
    after = seepage.label if seepage else prepared
    spec["void_ratio_after_erosion"] = spec["void_ratio"].get(after, math.nan)
    spec["initial_void_ratio"] = spec["void_ratio"].get(prepared, math.nan)
    for name, series in stages.items():
        if "triaxial.deviatoric_stress" in series:
            stage = run.stage(name)
            spec["shear"][pressure_key(stage)] = shear_result(series, stage.triaxial) | {
                "confining_pressure": stage.confining_pressure}
    if spec["shear"]:
        spec["peak_envelope"] = envelope([r["peak"] for r in spec["shear"].values()])
        spec["residual_envelope"] = envelope([r["residual"] for r in spec["shear"].values()])
    return spec


def label(spec):
    i = spec["hydraulic_gradient"]
    return f"FC{spec['fines_content'] * 100:.0f} " + (f"i={i:g}" if i else "before erosion")


def save(fig, path, legend=None, fontsize=8):
    if legend is not None:
        legend.legend(fontsize=fontsize)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_seepage(specs, out):
    eroded = [s for s in specs if "seepage" in s]
    if not eroded:
        return
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for s in eroded:
        sp = s["seepage"]
        a.plot(sp["time"], sp["fines_in_specimen_mass"] * 1e3, label=label(s))
        b.plot(sp["time"], sp["erosion_ratio"], label=label(s))
    a.set(xlabel="seepage time [s]", ylabel="fines left in the specimen [g]", title="(a) fines in the specimen")
    b.set(xlabel="seepage time [s]", ylabel="cumulative erosion ratio [-]", title="(b) cumulative erosion ratio")
    save(fig, out / "fig05_erosion.png", legend=b)

    fig, ax = plt.subplots(figsize=(5, 4))
    for fc in sorted({s["fines_content"] for s in eroded}):
        group = sorted((s for s in eroded if s["fines_content"] == fc), key=lambda s: s["hydraulic_gradient"])
        ax.plot([s["hydraulic_gradient"] for s in group], [s["seepage"]["final_erosion_ratio"] for s in group], "o-",
                label=f"FC{fc * 100:.0f}")
    ax.set(xlabel="hydraulic gradient [-]", ylabel="final cumulative erosion ratio [-]")
    save(fig, out / "fig06_final_erosion.png", legend=ax)

    fig, ax = plt.subplots(figsize=(5, 4))
    for s in eroded:
        ax.plot(s["seepage"]["time"], s["seepage"]["permeability"], label=label(s))
    ax.set(xlabel="seepage time [s]", ylabel="permeability k = Q / (A i) [cm/s]")
    save(fig, out / "fig09_permeability.png", legend=ax)


def plot_contacts(specs, out):
    rows = [(s, when) for s in specs for when in s["contacts"]]
    if not rows:
        return
    classes = sorted({c for s, when in rows for c in s["contacts"][when]})
    fig, axes = plt.subplots(1, 2, figsize=(max(8, 1.6 * len(rows)), 4.5))
    x = np.arange(len(rows))
    width = 0.8 / len(classes)
    for ax, kind in zip(axes, ("strong", "weak")):
        for k, c in enumerate(classes):
            ax.bar(x + (k - (len(classes) - 1) / 2) * width, [s["contacts"][when].get(c, {}).get(kind, 0)
                                                              for s, when in rows], width, label=c)
        ax.set_xticks(x, [f"{label(s)}\n{when}" for s, when in rows], fontsize=6, rotation=60)
        ax.set(ylabel="contacts", title=f"{kind} contacts (normal force {'above' if kind == 'strong' else 'below'} "
                                        "the mean)")
    save(fig, out / "fig07_contacts.png", legend=axes[0], fontsize=7)


def plot_void_ratio(specs, out):
    if not any(s["void_ratio"] for s in specs):
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for s in specs:
        names = list(s["void_ratio"])  # in the order the stages ran
        ax.plot(range(len(names)), [s["void_ratio"][n] for n in names], "o-", label=label(s))
        for k, n in enumerate(names):
            ax.annotate(n, (k, s["void_ratio"][n]), fontsize=6)
    ax.set(xlabel="stage", ylabel="void ratio (inner region) [-]")
    save(fig, out / "fig08_void_ratio.png", legend=ax)


def by_pressure(specs):
    """The branches' keys (100kPa, ...) over the specimens, by their confining pressure."""
    pressures = {p: r["confining_pressure"] for s in specs for p, r in s["shear"].items()}
    return sorted(pressures, key=pressures.get)


def plot_shear(specs, out):
    sheared = [s for s in specs if s["shear"]]
    if not sheared:
        return
    pressures = by_pressure(sheared)
    for key, ylabel, name in (("q", "deviatoric stress q [kPa]", "fig10_deviatoric.png"),
                              ("volumetric", "volumetric strain (compression +) [-]", "fig12_volumetric.png")):
        fig, axes = plt.subplots(1, len(pressures), figsize=(4.5 * len(pressures), 4), squeeze=False)
        for ax, p in zip(axes[0], pressures):
            for s in sheared:
                if p in s["shear"]:
                    r = s["shear"][p]
                    ax.plot(r["strain"], r[key] / (1e3 if key == "q" else 1), label=label(s))
            ax.set(xlabel="axial strain [-]", ylabel=ylabel, title=f"confining {p}")
        save(fig, out / name, legend=axes[0][-1])


def line_fit(x, y):
    slope, intercept = np.polyfit(x, y, 1)
    spread = float(np.sum((y - y.mean()) ** 2))
    r2 = 1 - float(np.sum((y - intercept - slope * x) ** 2)) / spread if spread > 0 else 1.0
    return {"slope_deg": float(slope), "intercept_deg": float(intercept), "r2": r2}


def friction_against_void_ratio(specs, out):
    """Peak friction angle against the void ratio after erosion: from each confining
    pressure's peak (c = 0) and from the Mohr-Coulomb envelope over the pressures, each
    with a linear fit, and the paper's model phi = (1 - n) / (1 - n0) phi0 (n0, phi0 of
    the same fines content before erosion)."""
    points = [s for s in specs if "peak_envelope" in s]
    if not points:
        return {}
    pressures = by_pressure(points)
    measures = {f"peak at {p}": {s["name"]: phi_of(s["shear"][p]["peak"]) for s in points if p in s["shear"]}
                for p in pressures}
    measures["peak envelope"] = {s["name"]: s["peak_envelope"]["phi"] for s in points}
    void_ratio = {s["name"]: s["void_ratio_after_erosion"] for s in points}
    result = {}
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for k, (measure, phi) in enumerate(measures.items()):
        names = list(phi)
        e, angle = np.array([void_ratio[n] for n in names]), np.array([phi[n] for n in names])
        entry = {"phi": phi}
        colour = f"C{k}"
        ax.plot(e, angle, "o", color=colour, label=measure)
        if len(names) >= 2 and np.ptp(e) > 0:
            entry["linear_fit"] = fit = line_fit(e, angle)
            line = np.linspace(e.min(), e.max(), 10)
            ax.plot(line, fit["intercept_deg"] + fit["slope_deg"] * line, "-", color=colour,
                    label=f"  fit {fit['slope_deg']:.0f} deg per unit e, R2 {fit['r2']:.2f}")
        model = {}
        for s in points:
            ref = next((r for r in points if r["hydraulic_gradient"] is None and r["fines_content"] == s["fines_content"]
                        and r["name"] in phi), None)
            if ref is not None and s["name"] in phi and ref is not s:
                n, n0 = (void_ratio[x["name"]] / (1 + void_ratio[x["name"]]) for x in (s, ref))
                model[s["name"]] = (1 - n) / (1 - n0) * phi[ref["name"]]
        if model:
            entry["model"] = model
            ax.plot([void_ratio[n] for n in model], list(model.values()), "x", color=colour, markersize=9)
        result[measure] = entry
    ax.plot([], [], "kx", label="x: (1-n)/(1-n0) phi0")
    ax.set(xlabel="void ratio after erosion (inner region) [-]", ylabel="peak friction angle [deg]")
    save(fig, out / "fig13_friction_void.png", legend=ax, fontsize=7)
    return result


def phi_of(point):
    s1, s3 = point
    return math.degrees(math.asin((s1 - s3) / (s1 + s3)))


def write_table(specs, out):
    lines = ["| specimen | e after erosion | erosion ratio | k [cm/s] | confining | peak phi [deg] | "
             "residual phi [deg] | peak envelope phi, c [kPa], R2 | residual envelope phi, c [kPa], R2 |",
             "|---|---|---|---|---|---|---|---|---|"]
    fmt_env = lambda e: (f"{e['phi']:.1f}, {e['c'] / 1e3:.1f}, " +  # noqa: E731
                         (f"{e['r2']:.3f}" if e["r2"] is not None else "-"))
    for s in specs:
        erosion = s.get("seepage", {})
        for k, (p, r) in enumerate(s["shear"].items()):
            first = k == 0
            lines.append("| " + " | ".join([
                label(s) if first else "", f"{s['void_ratio_after_erosion']:.3f}" if first else "",
                f"{erosion['final_erosion_ratio']:.3f}" if first and erosion else "",
                f"{erosion['final_permeability_cm_per_s']:.2f}" if first and erosion else "",
                p, f"{phi_of(r['peak']):.1f}", f"{phi_of(r['residual']):.1f}",
                fmt_env(s["peak_envelope"]) if first else "", fmt_env(s["residual_envelope"]) if first else ""]) + " |")
    (out / "table3.md").write_text("\n".join(lines) + "\n")


def json_ready(spec):
    out = {k: v for k, v in spec.items() if k not in ("seepage", "shear")}
    if "seepage" in spec:
        out["seepage"] = {k: v for k, v in spec["seepage"].items() if not isinstance(v, np.ndarray)}
    out["shear"] = {p: {"confining_pressure": r["confining_pressure"], "peak_friction_angle": phi_of(r["peak"]), "residual_friction_angle": phi_of(r["residual"]),
                        "peak_principal_stresses": r["peak"], "residual_principal_stresses": r["residual"],
                        **r["summary"]} for p, r in spec["shear"].items()}
    return out


def analyse(folder):
    """Writes the plots, table3.md and analysis.json into `folder`; returns the analysed
    specimens (None when there is no completed run)."""
    runs = [folder] if cfddem.is_run(folder) else sorted(p for p in folder.iterdir() if cfddem.is_run(p))
    specs = [s for s in (analyse_run(r) for r in runs) if s is not None]
    if not specs:
        return None
    plot_seepage(specs, folder)
    plot_contacts(specs, folder)
    plot_void_ratio(specs, folder)
    plot_shear(specs, folder)
    trend = friction_against_void_ratio(specs, folder)
    write_table(specs, folder)
    (folder / "analysis.json").write_text(json.dumps(
        {"specimens": [json_ready(s) for s in specs], "friction_against_void_ratio": trend}, indent=2) + "\n")
    return specs


def main():
    if len(sys.argv) != 2 or sys.argv[1].startswith("-"):
        sys.exit(__doc__)
    folder = pathlib.Path(sys.argv[1])
    if not folder.is_dir():
        sys.exit(f"error: {folder}: no such folder")
    if analyse(folder) is None:
        sys.exit(f"error: {folder}: no completed run (summary.json) here or in its subfolders")
    print((folder / "table3.md").read_text())
    print(f"plots, table3.md and analysis.json in {folder}")


if __name__ == "__main__":
    main()
