#!/usr/bin/python3
"""LIGGGHTS's neighbour bins: dem_proc's choice (cfddem/case/neighbour_bins.hpp) against
LIGGGHTS's own (half the neighbour cut-off over the whole box, `dem.bin_size` set to it),
side by side in one run, alternating, `--repeats` each, on
- one 100 um grain settling in a 1 x 1 x 6 cm column (cases/validation/fine_settling.yaml);
- the quick specimen's generation (cases/quick/specimen.yaml, 975 grains, 0.05 s).
Prints the largest process's peak memory and dem_proc's time per exchange (fastest).

usage: scripts/bench_bins.py [--repeats 2]"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
p = argparse.ArgumentParser()
p.add_argument("--repeats", type=int, default=2)
p.add_argument("--cfddem", default=os.path.join(root, "build/bin/cfddem"))
args = p.parse_args()

# (label, case, overrides, DEM steps, LIGGGHTS's own bin size: half the largest diameter plus the skin)
scenes = [
    ("100 um grain, 1 x 1 x 6 cm column", "cases/validation/fine_settling.yaml", [], 0.02 / 5e-7,
     0.5 * (1e-4 + 2.5e-5)),
    ("quick specimen, generation", "cases/quick/specimen.yaml",
     ["stages=[{name: generate, duration: 0.05, fluid: false, friction: 0}]", "confining_pressures=[]"], 0.05 / 4e-6,
     0.5 * (0.012 + 0.0005)),
]

# A fresh interpreter per run: the peak memory of its children is that run's alone.
MEASURE = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True, capture_output=True); "
           "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")


def run(case, sets, folder):
    """(peak memory of the run's largest process [MB], dem_proc's wall time [s])."""
    command = [args.cfddem, "run", os.path.join(root, case), "--out", folder] + [x for s in sets for x in ("--set", s)]
    peak_kb = int(subprocess.run([sys.executable, "-c", MEASURE] + command, check=True, capture_output=True,
                                 text=True).stdout)
    with open(os.path.join(folder, "summary.json")) as f:
        stage = next(iter(json.load(f)["stages"].values()))
    return peak_kb / 1024, stage["dem_wall_time"]


print(f"{'scene':36} {'bins':16} {'peak memory':>12} {'dem_proc per 1000 steps':>24}")
with tempfile.TemporaryDirectory() as work:
    for label, case, sets, steps, liggghts_size in scenes:
        best = {}
        for repeat in range(args.repeats):
            for name, extra in (("dem_proc's", []), ("LIGGGHTS's own", [f"dem.bin_size={liggghts_size}"])):
                memory, dem_time = run(case, sets + extra, os.path.join(work, f"{label[:5]}_{name[:5]}_{repeat}"))
                old = best.get(name, (memory, dem_time))
                best[name] = (min(old[0], memory), min(old[1], dem_time))
        for name, (memory, dem_time) in best.items():
            print(f"{label:36} {name:16} {memory:9.0f} MB {dem_time / steps * 1e6:21.1f} ms")
