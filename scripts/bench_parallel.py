#!/usr/bin/python3
"""One process against two MPI ranks of it, side by side in one run, on the 20,000-grain
column (cases/benchmark/column.yaml, 14,580 fluid cells) settling for `--duration` s:
- dem_proc on 1 and 2 ranks (`processes.dem.ranks`), dry (DEM only) and with the native
  fluid (exchange every 10 steps): the coupler's time waiting for dem_proc;
- the OpenFOAM solver on 1 and 2 ranks (`processes.fluid.ranks`, its mesh decomposed),
  dem_proc on one: the coupler's time waiting for the fluid.
Runs alternate, `--repeats` each; prints the fastest of each and the speed-up.

usage: scripts/bench_parallel.py [--duration 0.1] [--repeats 2] [--only dem|fluid]"""
import argparse
import json
import os
import subprocess
import tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
p = argparse.ArgumentParser()
p.add_argument("--duration", type=float, default=0.1)
p.add_argument("--repeats", type=int, default=2)
p.add_argument("--only", choices=["dem", "fluid"])
p.add_argument("--cfddem", default=os.path.join(root, "build/bin/cfddem"))
args = p.parse_args()
case = os.path.join(root, "cases/benchmark/column.yaml")

# (label, the process on ranks, the summary's time of it, overrides)
comparisons = [
    ("DEM, dry", "dem", "dem_wall_time", ["stages[0].fluid=false"]),
    ("DEM, with the native fluid", "dem", "dem_wall_time", []),
    ("OpenFOAM fluid", "fluid", "fluid_wall_time", ["fluid.solver=openfoam"]),
]


def run(sets, folder):
    sets = sets + [f"stages[0].duration={args.duration}", f"stages[0].output_interval={args.duration / 4}"]
    command = [args.cfddem, "run", case, "--out", folder] + [x for s in sets for x in ("--set", s)]
    subprocess.run(command, check=True, capture_output=True)
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)["stages"]["settle"]


with tempfile.TemporaryDirectory() as work:
    for label, process, timed, sets in comparisons:
        if args.only and args.only != process:
            continue
        best = {}
        for repeat in range(args.repeats):
            for ranks in (1, 2):
                folder = os.path.join(work, f"{process}{ranks}_{len(sets)}_{repeat}")
                stage = run(sets + [f"processes.{process}.ranks={ranks}"], folder)
                if ranks not in best or stage[timed] < best[ranks][timed]:
                    best[ranks] = stage
        for ranks, stage in sorted(best.items()):
            print(f"{label}, {process} on {ranks} rank(s): DEM {stage['dem_wall_time']:.2f} s for {stage['steps']} "
                  f"steps of 20,000 grains ({20000 * stage['steps'] / stage['dem_wall_time']:.3g} particle-steps/s), "
                  f"fluid {stage['fluid_wall_time']:.2f} s")
        print(f"{label}: speed-up of 2 {process} ranks {best[1][timed] / best[2][timed]:.2f}", flush=True)
