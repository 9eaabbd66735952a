#!/usr/bin/python3
"""The erosion study's set-ups (docs/erosion.md), each run from one prepared specimen's
checkpoint so that only the seepage differs, and their table and figure.

    python3 scripts/erosion_study.py run SPECIMEN_RUN --out DIR [--jobs 2] [--only NAME ...] [--duration 0.6]
    python3 scripts/erosion_study.py table DIR [DIR ...] [--figure FILE.png]

`run` takes a run folder that completed generate and prepare (e.g. a campaign's specimen)
and runs, from its checkpoint at the end of prepare, the seepage in each set-up for 0.6 s (--duration),
downward flow until erosion stops (`until_erosion_stops`, rate 0.01 /s over 0.02 s):
  down_i0.8, down_i3.2   flow down, the screen at the bottom, the walls fixed;
  up_i0.8, up_i3.2       flow up, the screen on top (the outlet), the walls fixed;
  down_loaded_i0.8/3.2, up_loaded_i3.2
                         the other end wall held at 100 kPa by its servo, first in a stage
                         without fluid or gravity that loads it (an oedometer's top
                         platen), then through the seepage;
  gravity                the fines' fall alone (i = 0.001: the water, no flow);
  e<E>_down_i3.2, e<E>_frictional_down_i3.2
                         from the same run's generated packing, prepared instead to the
                         wall box's void ratio E (target_void_ratio) without and with the
                         grains' friction, E 0.025 and 0.045 below what the run's own
                         preparation left (rounded to 0.01; FC 10 % quick: 0.846, so 0.82
                         and 0.80), then flow down at i = 3.2.
`run --map` runs instead the map of what decides the erosion (docs/erosion.md, "The map"):
the fines' contacts (the coarse-fine and fine-fine pairs' sliding friction and rolling
resistance at 0, 0.5 and 1 times the case's) against the gradient (gravity alone, 0.8,
1.6, 3.2) and the direction (down, up), each until its erosion stops (rate 0.01 /s over
0.1 s; upward below i = 1.6 its whole duration) or --duration: fines<SCALE>_<DIRECTION>_i<GRADIENT>; and at 0.5 and 1 times the
case's, confined: every wall but the screen held at 100 kPa by its servo, first in a
stage without fluid or gravity, then through the seepage (fines<SCALE>_<DIRECTION>_confined_i<GRADIENT>).
`run ... --replicas 0.19 0.21` runs each chosen set-up again with its seepage at those
fractions of the Rayleigh step instead of 0.2: replicas on the same prepared specimen.
`map DIR --figure FILE.png` prints the map's table (the runs of `run --map` in DIR) and draws
it, a panel per direction: the erosion ratio (solid) and the interior's (dashed)
against the gradient, a line per set of the fines' contacts.
`table` prints one row per run folder (a Markdown table) and writes erosion_study.csv
beside the first DIR; --figure plots the erosion ratio against time, a panel per
specimen."""
import argparse
import copy
import csv
import json
import os
import pathlib
import subprocess
from concurrent.futures import ThreadPoolExecutor

import matplotlib
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import cfddem  # noqa: E402

# $CFDDEM: a copy of the build's bin/cfddem, so that a rebuild does not pull the
# binaries from under a long study.
CFDDEM = pathlib.Path(os.environ.get("CFDDEM", pathlib.Path(__file__).resolve().parent.parent / "build" / "bin" / "cfddem"))
LOAD = 1.0e5  # [Pa], the paper's validation test's confining pressure
DEM = {"youngs_modulus": 3.2e9, "rayleigh_fraction": 0.2}  # the seepage's (cases/quick)


def seepage(gradient, direction, servo=None, duration=0.6, window=None):
    stage = {"name": "seepage", "duration": duration, "screen": True, "dem": dict(DEM),
             "seepage": {"hydraulic_gradient": gradient, "flow_direction": direction}}
    # Upward, the fines near the screen leave at once and the others only later, against
    # gravity: the end rule took the pause between for the end (0.1 % eroded in 0.04 s),
    # so upward flow takes it only where asked (`window`).
    if direction == "down" or window:
        stage["until_erosion_stops"] = {"rate": 0.01, "window": window or 0.02}
    if servo:
        stage["servo"] = servo
    return stage


def held(*walls):
    return {"controller": "adaptive", "walls": list(walls), "target_stress": LOAD, "max_wall_speed": 0.1}


def loading(*walls):
    # Without gravity, as the preparation: a dry stage under gravity lets the fines fall.
    return {"name": "load", "duration": 0.3, "fluid": False, "gravity": False, "dem": dict(DEM), "servo": held(*walls),
            "until": {"stress_tolerance": 0.01, "kinetic_energy_ratio": 1e-5}}


def confining(screen):
    """Every wall but the screen: an all-round stress in a cell the fluid sees."""
    return [w for w in ("x_min", "x_max", "y_min", "y_max", "z_min", "z_max") if w != screen]


def to_void_ratio(prepare, void_ratio, frictional):
    # Frictionless, the grains rearrange into the denser packing (and fines may rattle
    # into layers); with friction the walls squeeze the generated one (0.7-2.3 MPa on
    # the quick specimens).
    stage = {k: v for k, v in prepare.items() if k not in ("servo", "until")}
    stage["target_void_ratio"] = {"void_ratio": void_ratio}
    if not frictional:
        stage["friction"] = 0
    return stage


def set_ups(case, duration, prepared_void_ratio):
    """{name: (resolved case of the variant, the stage its run starts after)};
    `prepared_void_ratio`: the wall box's at the end of the specimen's preparation."""
    generate, prepare = case["stages"][:2]

    def flow(gradient, direction, servo=None):
        return seepage(gradient, direction, servo, duration)

    plans = {
        "down_i0.8": ("z_min", [flow(0.8, "down")]), "down_i3.2": ("z_min", [flow(3.2, "down")]),
        "up_i0.8": ("z_max", [flow(0.8, "up")]), "up_i3.2": ("z_max", [flow(3.2, "up")]),
        "down_loaded_i0.8": ("z_min", [loading("z_max"), flow(0.8, "down", held("z_max"))]),
        "down_loaded_i3.2": ("z_min", [loading("z_max"), flow(3.2, "down", held("z_max"))]),
        "up_loaded_i3.2": ("z_max", [loading("z_min"), flow(3.2, "up", held("z_min"))]),
        "gravity": ("z_min", [flow(0.001, "down")]),
    }
    def variant(screen, stages):
        v = copy.deepcopy(case)
        v["dem"]["screen"]["face"] = screen
        v["stages"], v["confining_pressures"] = stages, []
        return v

    variants = {name: (variant(screen, [generate, prepare] + stages), "prepare")
                for name, (screen, stages) in plans.items()}
    for e in (round(prepared_void_ratio - drop, 2) for drop in (0.025, 0.045)):
        for frictional in (False, True):
            stages = [generate, to_void_ratio(prepare, e, frictional), flow(3.2, "down")]
            name = f"e{e:.2f}{'_frictional' if frictional else ''}_down_i3.2"
            variants[name] = (variant("z_min", stages), "generate")
    return variants


def scaled_fines_pairs(contact, scale):
    """The contact's friction and rolling resistance with the pairs that hold a fine scaled
    by `scale` (the case's resolved tables name every pair; the first group is the skeleton)."""
    out = {}
    for key in ("friction", "rolling_friction"):
        table = contact[key]
        skeleton = next(iter(table)).split("-")[0]
        out[key] = {pair: (v if pair == f"{skeleton}-{skeleton}" else scale * v) for pair, v in table.items()}
    return out


def map_set_ups(case, duration):
    """The map's variants: the fines' contacts x gradient x direction, from prepare."""
    generate, prepare = case["stages"][:2]
    variants = {}
    for scale in (0, 0.5, 1):
        for direction, screen in (("down", "z_min"), ("up", "z_max")):
            for confined in (False, True):
                for gradient in (0.001, 0.8, 1.6, 3.2) if not confined or scale else ():
                    walls = confining(screen)
                    # Upward at low gradients the first fines leave the top at once and the rest
                    # much later: the end rule took the pause for the end (0.13 s confined at
                    # i = 0.8); those run their whole duration.
                    window = 0.1 if direction == "down" or gradient >= 1.6 else None
                    stage = seepage(gradient, direction, held(*walls) if confined else None, duration, window=window)
                    stage.update(scaled_fines_pairs(case["dem"]["contact"], scale))
                    v = copy.deepcopy(case)
                    v["dem"]["screen"]["face"] = screen
                    stages = [generate, prepare] + ([loading(*walls)] if confined else []) + [stage]
                    v["stages"], v["confining_pressures"] = stages, []
                    name = f"fines{scale:g}_{direction}{'_confined' if confined else ''}_i{gradient:g}"
                    variants[name] = (v, "prepare")
    return variants


def replica(variant, fraction):
    """The variant with its seepage at another fraction of the Rayleigh step: a replica on
    the same prepared specimen, whose grains follow other paths (the step is not what
    moves the erosion, docs/convergence.md)."""
    case, start = copy.deepcopy(variant)
    for stage in case["stages"]:
        if stage["name"] == "seepage":
            stage["dem"] = {"youngs_modulus": stage["dem"]["youngs_modulus"], "rayleigh_fraction": fraction}
    return case, start


def run(args):
    specimen = pathlib.Path(args.specimen).resolve()
    case = yaml.safe_load((specimen / "case.yaml").read_text())
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    prepared = json.loads((specimen / "summary.json").read_text())["stages"]["prepare"]["final"]["specimen.void_ratio"]
    family = map_set_ups(case, args.duration) if args.map else set_ups(case, args.duration, prepared)
    variants = {n: v for n, v in family.items() if not args.only or n in args.only}
    if args.replicas:
        variants = {f"{n}_r{fraction:g}": replica(v, fraction) for n, v in variants.items() for fraction in args.replicas}

    def one(name):
        folder = out / name
        summary = folder / "summary.json"
        if summary.is_file() and json.loads(summary.read_text()).get("status") == "completed":
            return name, 0
        variant, start = variants[name]
        path = out / f"{name}.yaml"
        path.write_text(yaml.safe_dump(variant))
        with open(out / f"{name}.log", "w") as log:
            rc = subprocess.call([str(CFDDEM), "run", str(path), "--out", str(folder), "--from", str(specimen),
                                  "--stage", start], stdout=log, stderr=subprocess.STDOUT)
        return name, rc

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for name, rc in pool.map(one, variants):
            print(f"{name}: {'completed' if rc == 0 else f'failed ({rc})'}", flush=True)


def seepage_series(folder):
    return cfddem.Run(folder).stage("seepage").arrays()


def pair_of_fines(stage, key):
    """A stage's coefficient between the skeleton and the fines (its table's second pair)."""
    table = stage.get(key)
    return list(table.values())[1] if isinstance(table, dict) and len(table) > 1 else table


def row(folder):
    s = seepage_series(folder)

    def at(column, index):
        return s[column][index] if column in s else float("nan")

    case = yaml.safe_load((folder / "case.yaml").read_text())
    stages = {st["name"]: st for st in case["stages"]}
    spec = stages["seepage"]
    fines = next(p for p in case["dem"]["particles"] if "fines_content" in p)["fines_content"]["mass_fraction"]
    t, ratio = s["time"] - s["time"][0], s["erosion.ratio"]
    final = ratio[-1]
    # The time scale: when 90 % of the final erosion had happened.
    t90 = next((tt for tt, r in zip(t, ratio) if r >= 0.9 * final), t[-1]) if final > 0 else float("nan")
    flow = spec["seepage"]
    return {
        "run": folder.name, "fines_content": fines, "direction": flow["flow_direction"],
        "load_kPa": spec["servo"]["target_stress"] / 1e3 if "servo" in spec else 0,
        "hydraulic_gradient": flow["hydraulic_gradient"],
        "void_ratio_before": s["specimen.void_ratio_measured"][0],
        "erosion_ratio": final, "t90_s": t90, "seepage_s": t[-1], "duration_s": spec["duration"],
        "void_ratio_change": s["specimen.void_ratio_measured"][-1] - s["specimen.void_ratio_measured"][0],
        "permeability_cm_per_s": s["seepage.permeability_cm_per_s"][-1],
        "over_ergun": s["seepage.permeability_over_ergun"][-1],
        "reynolds_number": s["seepage.reynolds_number"][-1],
        "ergun_inertial_share": s["seepage.ergun_inertial_share"][-1],
        # What holds the fines (runs before these columns give NaN).
        "interior_erosion_ratio": at("erosion.interior_ratio", -1), "ends_share": at("erosion.ends_share", -1),
        "still_rising": bool(s["erosion.rate"][-1] >= 0.01),
        "fines_joined_before": at("throats.fines_joined_share", 0), "fines_joined_end": at("throats.fines_joined_share", -1),
        "fines_moved_share": at("fines.moved_share", -1), "fines_stress_share_before": at("fines.stress_share", 0),
        "fines_friction": pair_of_fines(spec, "friction"), "fines_rolling_friction": pair_of_fines(spec, "rolling_friction"),
    }


def table(args):
    folders = sorted(pathlib.Path(p) / n.name for p in args.dirs for n in pathlib.Path(p).iterdir()
                     if (n / "summary.json").is_file()
                     and json.loads((n / "summary.json").read_text()).get("status") == "completed")
    rows = [row(f) for f in folders]
    if not rows:
        raise SystemExit("no completed run folder in " + ", ".join(args.dirs))
    with open(pathlib.Path(args.dirs[0]) / "erosion_study.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("| FC | run | e before | erosion ratio | t90 [s] | seepage [s] | void ratio change | k [cm/s] "
          "| k / Ergun's | Re | Ergun inertial share |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['fines_content']:.0%} | {r['run']} | {r['void_ratio_before']:.3f} | {r['erosion_ratio']:.3f} "
              f"| {r['t90_s']:.3f} | {r['seepage_s']:.3f} | {r['void_ratio_change']:+.3f} "
              f"| {r['permeability_cm_per_s']:.2f} | {r['over_ergun']:.2f} | {r['reynolds_number']:.0f} "
              f"| {r['ergun_inertial_share']:.2f} |")
    if args.figure:
        figure(folders, rows, args.figure)


def figure(folders, rows, path):
    panels = sorted({r["fines_content"] for r in rows})
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 4.5), squeeze=False)
    for folder, r in zip(folders, rows):
        ax = axes[0][panels.index(r["fines_content"])]
        s = seepage_series(folder)
        ax.plot(s["time"] - s["time"][0], s["erosion.ratio"], label=r["run"],
                linestyle="--" if r["direction"] == "up" else "-")
    for ax, fc in zip(axes[0], panels):
        ax.set(title=f"FC {fc:.0%}", xlabel="seepage time [s]", ylabel="erosion ratio [-]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def map_rows(directory):
    """The map's completed runs in `directory`: {name: row}, with the fines' contact scale
    and whether the cell was confined, from the run's name."""
    rows = {}
    for folder in sorted(pathlib.Path(directory).iterdir()):
        summary = folder / "summary.json"
        if not (folder.name.startswith("fines") and summary.is_file()
                and json.loads(summary.read_text()).get("status") == "completed"):
            continue
        r = row(folder)
        r["scale"] = float(folder.name[len("fines"):].split("_")[0])
        r["confined"] = "_confined_" in folder.name
        r["replica"] = "_r" in folder.name
        rows[folder.name] = r
    return rows


def map_cell(runs):
    """One set-up at one gradient: its erosion ratio / interior's, t90 and whether it ran to its
    cap still eroding; over replicas their mean with the range."""
    if not runs:
        return ""
    whole = [r["erosion_ratio"] for r in runs]
    interior = [r["interior_erosion_ratio"] for r in runs]
    text = f"{sum(whole) / len(whole):.3f} / {sum(interior) / len(interior):.3f}"
    if len(runs) > 1:
        text += f" ({len(runs)} runs, {min(whole):.3f}-{max(whole):.3f})"
    first = runs[0]
    if first["erosion_ratio"] > 0.005:
        capped = first["seepage_s"] >= 0.99 * first["duration_s"] and first["t90_s"] > 0.8 * first["seepage_s"]
        text += f", t90 {first['t90_s']:.2f} s{' (cap)' if capped else ''}"
    return text


def draw_map(args):
    rows = map_rows(args.dir)
    if not rows:
        raise SystemExit(f"no completed map run in {args.dir}")
    # Every run's row in map.csv beside the runs; a cell per set-up and gradient here.
    with open(pathlib.Path(args.dir) / "map.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["name"] + list(next(iter(rows.values()))))
        w.writeheader()
        w.writerows({"name": n, **r} for n, r in rows.items())
    print("Erosion ratio / interior erosion ratio, and t90 (\"cap\": still eroding when the run's duration ended, "
          "t90 in its last fifth); replicas: the mean and the range")
    print("| fines' contacts | flow | cell | gravity alone | i = 0.8 | i = 1.6 | i = 3.2 |")
    print("|---|---|---|---|---|---|---|")
    for scale, direction, confined in sorted({(r["scale"], r["direction"], r["confined"]) for r in rows.values()}):
        cells = []
        for gradient in (0.001, 0.8, 1.6, 3.2):
            runs = [r for r in rows.values() if (r["scale"], r["direction"], r["confined"]) == (scale, direction, confined)
                    and abs(r["hydraulic_gradient"] - gradient) < 1e-9]
            cells.append(map_cell(runs))
        print(f"| {scale:g} x the case's | {direction} | {'100 kPa all round' if confined else 'fixed walls'} | "
              + " | ".join(cells) + " |")
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.5), sharey=True)
    for ax, direction in zip(axes, ("down", "up")):
        lines = sorted({(r["scale"], r["confined"]) for r in rows.values() if r["direction"] == direction})
        palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        scales = sorted({r["scale"] for r in rows.values()})
        for scale, confined in lines:
            colour = palette[scales.index(scale) % len(palette)]  # one colour per set of contacts in both panels
            # Replicas of a point: their mean, and their range as a bar.
            points = {}
            for r in rows.values():
                if r["direction"] == direction and r["scale"] == scale and r["confined"] == confined:
                    points.setdefault(r["hydraulic_gradient"], []).append((r["erosion_ratio"], r["interior_erosion_ratio"]))
            g = sorted(points)
            x = [v if v > 0.01 else 0 for v in g]
            label = f"fines' contacts x {scale:g}" + (", 100 kPa all round" if confined else "")
            for column, style, marker, part in ((0, ":" if confined else "-", "s" if confined else "o", "whole"),
                                                (1, "-." if confined else "--", "x", "interior")):
                values = [[p[column] for p in points[v]] for v in g]
                mean = [sum(v) / len(v) for v in values]
                spread = [[m - min(v) for m, v in zip(mean, values)], [max(v) - m for m, v in zip(mean, values)]]
                ax.errorbar(x, mean, yerr=spread, fmt=style, marker=marker, color=colour, capsize=3,
                            alpha=1 if column == 0 else 0.7, label=f"{label} ({part})")
        ax.set(title=f"flow {direction}", xlabel="hydraulic gradient (0: gravity alone)", ylabel="erosion ratio [-]")
        ax.set_ylim(0, 1.05)
        ax.grid(alpha=0.3)
    # One legend under both panels: inside either it hides points.
    handles, labels = axes[1].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.2, 1, 1))
    fig.savefig(args.figure, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("specimen")
    r.add_argument("--out", required=True)
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--only", nargs="*")
    r.add_argument("--duration", type=float, default=0.6, help="the longest seepage [s]")
    r.add_argument("--map", action="store_true", help="the map's set-ups instead of the paper's")
    r.add_argument("--replicas", nargs="*", type=float,
                   help="replicas of each set-up at these fractions of the Rayleigh step (name_r<FRACTION>)")
    m = sub.add_parser("map")
    m.add_argument("dir")
    m.add_argument("--figure", required=True)
    t = sub.add_parser("table")
    t.add_argument("dirs", nargs="+")
    t.add_argument("--figure")
    args = p.parse_args()
    {"run": run, "map": draw_map, "table": table}[args.command](args)


if __name__ == "__main__":
    main()
