#!/usr/bin/python3
"""Coupled run against LIGGGHTS alone on the same DEM scene, side by side in one run.

Runs the fluidisation scene through cfddem, then the same DEM scene with Debian's
`liggghts` binary: the set-up script that dem_proc wrote, the same stages and steps,
but each fluid stage's force held fixed at the mean fluid force per particle that the
coupled run measured in it (`fix addforce`), and no exchanges. Prints both wall times,
their ratio and where the coupled time went.

usage: scripts/bench_coupling_overhead.py [--case cases/validation/fluidisation.yaml]
                                          [--set coupling.interval=100 ...]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import h5py

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
p = argparse.ArgumentParser()
p.add_argument("--case", default=os.path.join(root, "cases/validation/fluidisation.yaml"))
p.add_argument("--cfddem", default=os.path.join(root, "build/bin/cfddem"))
p.add_argument("--set", action="append", default=[], help="case override for the coupled run, key=value")
args = p.parse_args()
work = tempfile.mkdtemp(prefix="cfddem-bench-")
run_dir = os.path.join(work, "coupled")

start = time.perf_counter()
overrides = [a for o in args.set for a in ("--set", o)]
subprocess.run([args.cfddem, "run", args.case, "--out", run_dir, *overrides], check=True, stderr=subprocess.DEVNULL)
coupled = time.perf_counter() - start
with open(os.path.join(run_dir, "summary.json")) as f:
    summary = json.load(f)

# The same scene for LIGGGHTS alone.
setup = open(os.path.join(run_dir, "dem", "setup.liggghts")).read().splitlines()
script = [line for line in setup if "external" not in line]
script += ["thermo 100000", "run 0"]
with h5py.File(os.path.join(run_dir, "results.h5"), "r") as f:
    for name, stage in summary["stages"].items():
        series = f[f"stages/{name}/series"]
        if "fluid.fluid_time" in series:
            per_particle = series["particles.fluid_force.z"][:].mean() / series["dem.particles"][-1]
            script += [f"fix fixed_fluid_force all addforce 0 0 {per_particle:.9g}"]
        else:
            script += ["unfix fixed_fluid_force"] if any("addforce" in s for s in script) else []
        script += [f"run {stage['steps']}"]
script_path = os.path.join(work, "alone.liggghts")
with open(script_path, "w") as f:
    f.write("\n".join(script) + "\n")
start = time.perf_counter()
subprocess.run(["liggghts", "-in", script_path, "-log", "none", "-screen", os.devnull], check=True, cwd=work)
alone = time.perf_counter() - start

def summary_interval(folder):
    for line in open(os.path.join(folder, "case.yaml")):
        if line.strip().startswith("interval:"):
            return int(line.split(":")[1])


dem = sum(s["dem_wall_time"] for s in summary["stages"].values())
fluid = sum(s["fluid_wall_time"] for s in summary["stages"].values())
particles = 0
with h5py.File(os.path.join(run_dir, "results.h5"), "r") as f:
    particles = int(f[f"stages/{list(summary['stages'])[-1]}/series/dem.particles"][-1])
steps = sum(s["steps"] for s in summary["stages"].values())
print(f"scene: {os.path.relpath(args.case, root)} {' '.join(args.set)}, {particles} particles, {steps} DEM steps, "
      f"exchange every {summary_interval(run_dir)} steps")
print(f"LIGGGHTS alone (fixed fluid forces): {alone:8.2f} s")
print(f"coupled (cfddem run):                {coupled:8.2f} s   ratio {coupled / alone:.2f}")
print(f"  of which waiting for dem_proc:     {dem:8.2f} s")
print(f"  of which waiting for the fluid:    {fluid:8.2f} s")
print(f"  start-up, coupler and output:      {coupled - dem - fluid:8.2f} s")
