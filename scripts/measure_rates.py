#!/usr/bin/python3
"""Measures the DEM rates `cfddem check` estimates costs with, from finished runs: per
stage, DEM steps x mean particles / the stage's wall time, summed separately over the
stages without and with fluid (the dense ones: a generation's falling grains are far
cheaper per particle and are left out). Writes the rate file check reads.

    python3 scripts/measure_rates.py RUN [RUN ...] [--out FILE]

FILE defaults to $CFDDEM_RATES, else ~/.local/share/cfddem/rates.json. One DEM rank per
run is assumed (the rates are per DEM core)."""
import argparse
import json
import os
import pathlib
import sys

import h5py
import numpy as np
import yaml


def default_path():
    if os.environ.get("CFDDEM_RATES"):
        return pathlib.Path(os.environ["CFDDEM_RATES"])
    data = os.environ.get("XDG_DATA_HOME") or os.path.join(os.path.expanduser("~"), ".local/share")
    return pathlib.Path(data) / "cfddem/rates.json"


def stage_spec(case, label):
    """The case's stage a label runs (a per-pressure stage's label is NAME_<p>kPa)."""
    for stage in case["stages"]:
        if label == stage["name"] or label.startswith(stage["name"] + "_"):
            return stage
    raise KeyError(label)


def dense_stages(run):
    """(particle-steps, wall seconds, with fluid) of each dense stage of a run."""
    case = yaml.safe_load((run / "case.yaml").read_text())
    if case.get("processes", {}).get("dem", {}).get("ranks", 1) != 1:
        sys.exit(f"error: {run}: the DEM ran on several ranks; rates are measured on one")
    summary = json.loads((run / "summary.json").read_text())
    out = []
    with h5py.File(run / "results.h5", "r") as results:
        for label, stage in summary["stages"].items():
            spec = stage_spec(case, label)
            if spec["name"] == case["stages"][0]["name"] or not stage.get("steps"):
                continue  # the generation: grains falling apart from each other
            particles = float(np.mean(results[f"stages/{label}/series/dem.particles"][()]))
            out.append((stage["steps"] * particles, stage["wall_time"], bool(spec.get("fluid"))))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=default_path())
    args = parser.parse_args()
    stages = [s for run in args.runs for s in dense_stages(run)]
    rates = {}
    for kind, fluid in (("dry", False), ("with_fluid", True)):
        chosen = [s for s in stages if s[2] == fluid]
        if not chosen:
            sys.exit(f"error: no stage {kind.replace('_', ' ')} in {', '.join(map(str, args.runs))}")
        rates[kind] = sum(s[0] for s in chosen) / sum(s[1] for s in chosen)
    rates["measured_on"] = ", ".join(str(r) for r in args.runs)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rates, indent=2) + "\n")
    print(f"{args.out}: {rates['dry']:.3g} particle-steps/s dry, {rates['with_fluid']:.3g} with fluid")


if __name__ == "__main__":
    main()
