#!/usr/bin/python3
"""dem_proc on one and on two MPI ranks (`processes.dem.ranks`), side by side in one run:
the 20,000-grain column (cases/benchmark/column.yaml) settling for `--duration` s, dry
(DEM only) and with the fluid (native, exchange every 10 steps). Runs alternate,
`--repeats` each; prints the fastest DEM time of each (the coupler's time waiting for
dem_proc, from summary.json), particle-steps per second, and the speed-up.

usage: scripts/bench_parallel.py [--duration 0.1] [--repeats 2]"""
import argparse
import json
import os
import subprocess
import tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
p = argparse.ArgumentParser()
p.add_argument("--duration", type=float, default=0.1)
p.add_argument("--repeats", type=int, default=2)
p.add_argument("--cfddem", default=os.path.join(root, "build/bin/cfddem"))
args = p.parse_args()
case = os.path.join(root, "cases/benchmark/column.yaml")


def run(ranks, fluid, folder):
    sets = [f"processes.dem.ranks={ranks}", f"stages[0].duration={args.duration}",
            f"stages[0].fluid={'true' if fluid else 'false'}", f"stages[0].output_interval={args.duration / 4}"]
    command = [args.cfddem, "run", case, "--out", folder] + [x for s in sets for x in ("--set", s)]
    subprocess.run(command, check=True, capture_output=True)
    with open(os.path.join(folder, "summary.json")) as f:
        stage = json.load(f)["stages"]["settle"]
    return stage["dem_wall_time"], stage["fluid_wall_time"], stage["steps"]


with tempfile.TemporaryDirectory() as work:
    for fluid in (False, True):
        best = {}
        for repeat in range(args.repeats):
            for ranks in (1, 2):
                dem, fl, steps = run(ranks, fluid, os.path.join(work, f"r{ranks}_{fluid}_{repeat}"))
                if ranks not in best or dem < best[ranks][0]:
                    best[ranks] = (dem, fl, steps)
        label = "with the fluid" if fluid else "dry"
        for ranks, (dem, fl, steps) in sorted(best.items()):
            print(f"{label}, {ranks} rank(s): DEM {dem:.2f} s for {steps} steps of 20,000 grains "
                  f"({20000 * steps / dem:.3g} particle-steps/s), fluid {fl:.2f} s")
        print(f"{label}: DEM speed-up of 2 ranks {best[1][0] / best[2][0]:.2f}")
