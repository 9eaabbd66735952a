#!/usr/bin/python3
"""Wall time per coupling interval of each fluid solver, side by side in one run.

Runs each scene with `fluid.solver=native` and `fluid.solver=openfoam`, alternating,
`--repeats` times, and reports for each the fastest repeat's fluid time per coupling
interval (time spent waiting for the fluid process, over the stages with fluid) and, for
comparison, the DEM's. Scenes: the packed bed (1150 grains, 1000 cells) and a
90 x 90 x 225 mm column of 20,000 grains (14,580 cells).

usage: scripts/bench_solvers.py [--repeats 2]
"""
import argparse
import json
import os
import subprocess
import tempfile

import yaml

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
p = argparse.ArgumentParser()
p.add_argument("--cfddem", default=os.path.join(root, "build/bin/cfddem"))
p.add_argument("--repeats", type=int, default=2)
args = p.parse_args()
scenes = {"packed bed": "cases/validation/packed_bed.yaml", "column 90 x 90 x 225 mm": "cases/benchmark/column.yaml"}
solvers = ["native", "openfoam"]
work = tempfile.mkdtemp(prefix="cfddem-bench-solvers-")


def per_interval(case_path, solver, out):
    subprocess.run([args.cfddem, "run", case_path, "--out", out, "--set", f"fluid.solver={solver}"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(case_path) as f:
        case = yaml.safe_load(f)
    fluid_stages = [s["name"] for s in case["stages"] if s.get("fluid", True)]
    stages = [summary["stages"][name] for name in fluid_stages]
    intervals = sum(s["steps"] for s in stages) / case["coupling"]["interval"]
    return (sum(s["fluid_wall_time"] for s in stages) / intervals, sum(s["dem_wall_time"] for s in stages) / intervals)


best = {}
for repeat in range(args.repeats):
    for scene, case in scenes.items():
        for solver in solvers if repeat % 2 == 0 else reversed(solvers):
            fluid, dem = per_interval(os.path.join(root, case), solver, os.path.join(work, f"{solver}-{repeat}"))
            key = (scene, solver)
            best[key] = min(best.get(key, (fluid, dem)), (fluid, dem))

print(f"{'scene':26} {'solver':9} {'fluid ms/interval':>18} {'DEM ms/interval':>16}")
for scene in scenes:
    for solver in solvers:
        fluid, dem = best[(scene, solver)]
        print(f"{scene:26} {solver:9} {1e3 * fluid:18.2f} {1e3 * dem:16.2f}")
    ratio = best[(scene, "openfoam")][0] / best[(scene, "native")][0]
    print(f"{scene:26} openfoam / native fluid time: {ratio:.2f}")
print(f"(fastest of {args.repeats} alternating repeats; run folders in {work})")
