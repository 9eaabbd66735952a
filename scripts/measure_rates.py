#!/usr/bin/python3
"""Measures what `cfddem check` estimates costs with, from finished runs, and writes the
rate file it reads:

- the DEM rates: per stage, DEM steps x mean particles / the stage's wall time / its DEM
  ranks, summed separately over the stages without and with fluid (the dense ones: a
  generation's falling grains are far cheaper per particle and are left out); the runs
  on one DEM rank give `dry` and `with_fluid`, those on more ranks `per_rank`;
- the stage lengths: how long each stage ran, whether its end rule ended it, its rate per
  DEM core, and the settings and size `cfddem check --stage-settings` gives it, so that
  check expects a stage of the same settings to run as long and as fast (at the nearest
  size measured).

    python3 scripts/measure_rates.py RUN [RUN ...] [--out FILE] [--cfddem PATH]

FILE defaults to $CFDDEM_RATES, else ~/.local/share/cfddem/rates.json."""
import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys

import cfddem


def default_path():
    if os.environ.get("CFDDEM_RATES"):
        return pathlib.Path(os.environ["CFDDEM_RATES"])
    data = os.environ.get("XDG_DATA_HOME") or os.path.join(os.path.expanduser("~"), ".local/share")
    return pathlib.Path(data) / "cfddem/rates.json"


def read_run(folder, cfddem_executable):
    """(DEM ranks, [(particle-steps, wall seconds, with fluid)] of its dense stages, [stage lengths])."""
    run = cfddem.Run(folder)
    ranks = run.case.get("processes", {}).get("dem", {}).get("ranks", 1)
    planned = json.loads(subprocess.run([cfddem_executable, "check", str(folder / "case.yaml"), "--stage-settings"],
                                        check=True, capture_output=True, text=True).stdout)
    # A run started from another's checkpoint holds that run's stages up to it, not run here.
    copied = run.summary.get("started_from", {}).get("stage")
    dense, lengths = [], []
    for label in run.labels:
        if copied:
            copied = None if label == copied else copied
            continue
        stage = run.stage(label)
        summary = stage.summary
        if not summary.get("steps") or label not in planned:
            continue
        # Per DEM core, on the case's particles as check counts them.
        rate = summary["steps"] * planned[label]["particles"] / (summary["wall_time"] * ranks)
        lengths.append({**planned[label], "length": summary["steps"] * summary["timestep"],
                        "ended_by": summary["ended_by"], "run": f"{folder}:{label}", "ranks": ranks, "rate": rate})
        if stage.name == run.case["stages"][0]["name"]:
            continue  # the generation: grains falling apart from each other
        particles = float(stage.column("dem.particles").mean())
        dense.append((summary["steps"] * particles, summary["wall_time"] * ranks, bool(stage.spec.get("fluid"))))
    return ranks, dense, lengths


def rates_of(stages):
    """Particle-steps per DEM core-second, dry and with fluid; None where no stage is of that kind."""
    out = {}
    for kind, fluid in (("dry", False), ("with_fluid", True)):
        chosen = [s for s in stages if s[2] == fluid]
        out[kind] = sum(s[0] for s in chosen) / sum(s[1] for s in chosen) if chosen else None
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=default_path())
    parser.add_argument("--cfddem", default=shutil.which("cfddem") or str(pathlib.Path(__file__).parents[1] / "build/bin/cfddem"))
    args = parser.parse_args()
    by_ranks, lengths = {}, []
    for run in args.runs:
        ranks, dense, measured = read_run(run, args.cfddem)
        by_ranks.setdefault(ranks, []).extend(dense)
        lengths += measured
    if 1 not in by_ranks:
        sys.exit("error: no run on one DEM rank: the rates dry and with fluid are measured on one")
    rates = rates_of(by_ranks.pop(1))
    for kind in [k for k, rate in rates.items() if rate is None]:
        print(f"note: no stage {kind.replace('_', ' ')} on one DEM rank: check takes that rate from the dense "
              "paper specimen", file=sys.stderr)
        del rates[kind]
    if not rates:
        sys.exit("error: no dense stage on one DEM rank")
    per_rank = {str(n): rates_of(stages) for n, stages in sorted(by_ranks.items())}
    rates["per_rank"] = {n: r for n, r in per_rank.items() if None not in r.values()}
    rates["measured_on"] = ", ".join(str(r) for r in args.runs)
    rates["stage_lengths"] = lengths
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rates, indent=2) + "\n")
    extra = "".join(f"; on {n} ranks {r['dry']:.3g} and {r['with_fluid']:.3g} per core" for n, r in rates["per_rank"].items())
    measured = ", ".join(f"{rates[k]:.3g} {k.replace('_', ' ')}" for k in ("dry", "with_fluid") if k in rates)
    print(f"{args.out}: particle-steps/s per DEM core {measured}{extra}; {len(lengths)} stage lengths")


if __name__ == "__main__":
    main()
