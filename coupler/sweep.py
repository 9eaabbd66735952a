#!/usr/bin/python3
"""`cfddem sweep CASE --vary KEY=V1,V2,... [--vary ...]`: one run per combination of the
values (several --vary multiply, or with --together change in step), each compared with
a reference run, and what each costs against how far it lands from the reference.

    cfddem sweep cases/validation/settling.yaml --vary coupling.interval=1,10,100 \\
        --vary fluid.force_treatment=explicit,implicit --jobs 2 [--out DIR] [--reference NAME]

The reference is the variant that took the longest (the most expensive settings), or the
one named by --reference (a variant's name, as in the CSV). Observables are what the
applications register (cfddem.applications; the suffusion programme's: a seepage stage's
erosion-ratio curve, largest and final difference, final permeability and void-ratio
change; a shear stage's q - axial strain curve, largest difference relative to the
reference's peak, and peak and residual friction angles), then the engine's own: the mean
vertical particle velocity over the last fifth of the last stage (the settling scene's
terminal velocity). Writes into DIR (default runs/sweep-<case name>): one run
folder per variant, sweep.csv (a row per variant: the varied values, status, wall time,
each observable and its difference from the reference) and sweep.png (wall time against
the headline difference, a point per variant, a line per combination of the other keys,
along the first key). Variants already completed in DIR are not run again.

    cfddem sweep cases/quick/specimen.yaml --from runs/quick_specimen --stage prepare \
        --vary stages[shear].dem.youngs_modulus=3.2e9,1.28e10 --set stages[shear].dem.rayleigh_fraction=0.2

starts every variant from one kept run's checkpoint at the end of a stage, so that the
specimen is the same for all and only the settings of the stages after it differ (a
stage's own `dem` settings take effect as it begins; docs/convergence.md)."""
import argparse
import csv
import itertools
import math
import pathlib
import sys
from concurrent.futures import ThreadPoolExecutor

import matplotlib
import numpy as np

import cfddem
import cfddem.applications as applications
import cfddem_runs as runs

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

# The applications' observers first: the first difference they give is the headline.
applications.load()


def fail(message):
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def split_values(text):
    """V1,V2,... split at the commas outside brackets: fluid.cells=[6,6,30],[12,12,60]."""
    values, depth, current = [], 0, ""
    for ch in text:
        depth += (ch in "[{") - (ch in "]}")
        if ch == "," and depth == 0:
            values.append(current)
            current = ""
        else:
            current += ch
    return [v.strip() for v in values + [current] if v.strip()]


def parse_vary(text):
    key, _, values = text.partition("=")
    if not key or not values:
        fail(f"--vary {text}: expected KEY=V1,V2,... (for example coupling.interval=10,100)")
    return key, split_values(values)


def variant_name(values):
    return ",".join(f"{k}={v}" for k, v in values.items())


def settings(values, extra):
    """A variant's overrides: every --set first, then its varied values, so that a varied key
    wins over a --set of the section it is in."""
    return extra + list(values.items())


def run_variant(case, out, values, extra, start):
    """Runs one variant unless it completed before; returns its folder."""
    folder = out / variant_name(values).replace("/", "_").replace(" ", "")
    runs.run_case(case, folder, settings(values, extra), variant_name(values), resume=False, start=start)
    return folder


@applications.observer
def settling(run, seen):
    """The engine's own: the grains' mean vertical velocity over the last stage's last
    fifth (the settling scene's terminal velocity)."""
    last = run.stage(run.labels[-1]).summary["mean_last_fifth"] if run.labels else {}
    if "particles.mean_velocity.z" in last:
        seen.scalars["mean_vertical_velocity"] = (last["particles.mean_velocity.z"], "relative")


def observe(folder):
    """The run's summary and what the observers see of it (cfddem.applications.Observed)."""
    run = cfddem.Run(folder)
    return run.summary, applications.observe(run)


def curve_difference(curve, reference):
    """Largest and final |difference| on the reference's x, within both curves' range."""
    (x, y), (rx, ry) = curve, reference
    keep = (rx >= x.min()) & (rx <= x.max())
    if not keep.any():
        return math.nan, math.nan
    diff = np.abs(np.interp(rx[keep], x, y) - ry[keep])
    return float(diff.max()), float(diff[-1])


def compare(obs, ref):
    """Differences from the reference: curves compared absolutely first (the headline is
    the first), then scalars, then curves relative to their peak."""
    seen, expected = obs[1], ref[1]
    out = {}
    curves = [(k, v) for k, v in seen.curves.items() if k in expected.curves]
    for key, (x, y, how) in curves:
        if how == "absolute":
            out[f"{key}.max_difference"], out[f"{key}.final_difference"] = curve_difference(
                (x, y), expected.curves[key][:2])
    for key, (value, how) in seen.scalars.items():
        if key not in expected.scalars:
            continue
        r = expected.scalars[key][0]
        if how == "absolute":
            out[f"{key}.difference"] = abs(value - r)
        else:
            out[f"{key}.relative_difference"] = abs(value - r) / abs(r) if r else math.nan
    for key, (x, y, how) in curves:
        if how == "relative_to_peak":
            rx, ry = expected.curves[key][:2]
            out[f"{key}.max_relative_difference"] = curve_difference((x, y), (rx, ry))[0] / np.abs(ry).max()
    return out


def chart(rows, keys, headline, reference, path):
    fig, ax = plt.subplots(figsize=(7, 5), dpi=100)
    first, others = keys[0], keys[1:]
    lines = {}
    for row in rows:
        # The reference differs from itself by zero, off a log scale: it is named instead.
        if row["status"] == "completed" and row.get(headline, 0) > 0:
            lines.setdefault(tuple(row[k] for k in others), []).append(row)
    for method, points in lines.items():
        label = ", ".join(f"{k}={v}" for k, v in zip(others, method)) or first
        x = [p["wall_time"] for p in points]
        y = [p[headline] for p in points]
        ax.plot(x, y, "o-", label=label)
        for p, xi, yi in zip(points, x, y):
            ax.annotate(f"{p[first]}", (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set(xlabel="wall time [s]", ylabel=f"{headline}\nfrom the reference",
           title=f"points labelled by {first}; reference {reference}")
    ax.title.set_fontsize(9)
    if lines:
        ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def parse_arguments():
    parser = argparse.ArgumentParser(prog="cfddem sweep", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", type=pathlib.Path)
    parser.add_argument("--vary", action="append", required=True, help="KEY=V1,V2,... (repeatable)")
    parser.add_argument("--set", action="append", default=[], help="KEY=VALUE for every variant (repeatable)")
    parser.add_argument("--out", type=pathlib.Path)
    parser.add_argument("--from", dest="start_run", type=pathlib.Path,
                        help="every variant starts from this run's checkpoint at the end of --stage (one "
                             "prepared specimen for all; each variant's settings apply from the next stage on)")
    parser.add_argument("--stage", help="the stage of --from to start after (its label, e.g. prepare)")
    parser.add_argument("--jobs", type=int, default=1, help="variants run at the same time")
    parser.add_argument("--reference", help="the variant to compare with (default: the longest run)")
    parser.add_argument("--together", action="store_true",
                        help="the --vary keys change together (their n-th values make variant n) instead of "
                             "multiplying, e.g. a stiffness with the DEM step it allows")
    args = parser.parse_args()
    if not args.case.is_file():
        fail(f"{args.case}: no such case file")
    if bool(args.start_run) != bool(args.stage):
        fail("--from and --stage go together")
    return args


def plan_variants(args, extra):
    """The variants' {key: value}, each checked before any runs: a typo costs nothing. (A
    stability limit crossed is no reason to stop: finding where methods fail is what
    sweeps are for.)"""
    varied = dict(parse_vary(v) for v in args.vary)
    if args.together:
        counts = {k: len(v) for k, v in varied.items()}
        if len(set(counts.values())) != 1:
            fail(f"--together: every --vary needs as many values ({counts})")
        combos = zip(*varied.values())
    else:
        combos = itertools.product(*varied.values())
    variants = [dict(zip(varied, combo)) for combo in combos]
    for values in variants:
        error = runs.input_error(args.case, settings(values, extra))
        if error:
            fail(f"variant {variant_name(values)}: {error}")
    return list(varied), variants


def tabulate(variants, folders, chosen, out):
    """sweep.csv's rows (each variant's status, observables and differences from the
    reference), the reference, and the first difference (the chart's headline)."""
    rows, observed = [], {}
    for values, folder in zip(variants, folders):
        name = variant_name(values)
        status = runs.status_of(folder) or "failed"
        rows.append({"variant": name, **values, "status": status})
        if status == "completed":
            observed[name] = observe(folder)
            rows[-1]["wall_time"] = observed[name][0]["wall_time"]
    if not observed:
        fail("no variant completed; see the logs in " + str(out))
    reference = chosen or max(observed, key=lambda n: observed[n][0]["wall_time"])
    if reference not in observed:
        fail(f"--reference {reference}: no completed variant of that name (variants: {', '.join(observed)})")
    headline = None
    for row in rows:
        if row["variant"] in observed:
            row.update({k: value for k, (value, _) in observed[row["variant"]][1].scalars.items()})
            differences = compare(observed[row["variant"]], observed[reference])
            headline = headline or next(iter(differences), None)
            row.update(differences)
        row["reference"] = row["variant"] == reference
    return rows, len(observed), reference, headline


def main():
    args = parse_arguments()
    start = (args.start_run.resolve(), args.stage) if args.start_run else None
    extra = [tuple(s.split("=", 1)) for s in args.set]
    keys, variants = plan_variants(args, extra)
    out = args.out or pathlib.Path("runs") / f"sweep-{args.case.stem}"
    runs.stop_on_signals()
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        folders = list(pool.map(lambda v: run_variant(args.case, out, v, extra, start), variants))
    rows, completed, reference, headline = tabulate(variants, folders, args.reference, out)
    columns = list(dict.fromkeys(k for row in rows for k in row))
    with open(out / "sweep.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    if headline:
        chart(rows, keys[:1] if args.together else keys, headline, reference, out / "sweep.png")
    print(f"sweep: {completed} of {len(variants)} variants completed; reference {reference}; "
          f"{out / 'sweep.csv'}" + (f", {out / 'sweep.png'} ({headline})" if headline else ""))
    return 0 if completed == len(variants) else 1

if __name__ == "__main__":
    sys.exit(main())
