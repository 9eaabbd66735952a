#!/usr/bin/python3
"""Coupled run against LIGGGHTS alone on the same DEM scene, side by side in one run.

Runs the packed-bed scene through cfddem, then the same DEM scene with Debian's
`liggghts` binary: the set-up script that dem_proc wrote, the same stages and steps
(a held bed stays held), but each fluid stage's force held fixed at the mean fluid
force per particle that the coupled run measured in it (`fix addforce`), and no
exchanges. The packed bed is the fair scene: its grains are held in the fluid stages,
so the DEM work does not depend on the forces (a fluidised bed under fixed mean forces
would rise or sink instead, and cost something else). Each is run `--repeats` times,
alternating; the fastest of each is compared. Prints both, their ratio and where the
coupled time went.

usage: scripts/bench_coupling_overhead.py [--case cases/validation/packed_bed.yaml]
                                          [--set coupling.interval=100 ...] [--repeats 2]
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

import h5py
import yaml

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
p = argparse.ArgumentParser()
p.add_argument("--case", default=os.path.join(root, "cases/validation/packed_bed.yaml"))
p.add_argument("--cfddem", default=os.path.join(root, "build/bin/cfddem"))
p.add_argument("--set", action="append", default=[], help="case override for the coupled run, key=value")
p.add_argument("--repeats", type=int, default=2)
args = p.parse_args()
work = tempfile.mkdtemp(prefix="cfddem-bench-")


def timed(cmd, **kwargs):
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL, **kwargs)
    return time.perf_counter() - start


def run_coupled(run_dir):
    overrides = [a for o in args.set for a in ("--set", o)]
    return timed([args.cfddem, "run", args.case, "--out", run_dir, *overrides])


def liggghts_alone_script(run_dir):
    """dem_proc's scene with the fluid replaced by each stage's mean force, held fixed."""
    with open(os.path.join(run_dir, "case.yaml")) as f:
        stages = {s["name"]: s for s in yaml.safe_load(f)["stages"]}
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    setup = open(os.path.join(run_dir, "dem", "setup.liggghts")).read().splitlines()
    script = [line for line in setup if "external" not in line] + ["thermo 100000", "run 0"]
    integrating, forced = True, False
    with h5py.File(os.path.join(run_dir, "results.h5"), "r") as f:
        for name, stage in summary["stages"].items():
            series = f[f"stages/{name}/series"]
            if forced:
                script.append("unfix fixed_fluid_force")
            forced = "fluid.fluid_time" in series
            if forced:
                per_particle = series["particles.fluid_force.z"][:].mean() / series["dem.particles"][-1]
                script.append(f"fix fixed_fluid_force all addforce 0 0 {per_particle:.9g}")
            if stages[name]["integrate"] != integrating:
                integrating = stages[name]["integrate"]
                script += ["fix integration all nve/sphere"] if integrating else \
                    ["unfix integration", "velocity all set 0 0 0"]
            script.append(f"run {stage['steps']}")
    path = os.path.join(work, "alone.liggghts")
    with open(path, "w") as out:
        out.write("\n".join(script) + "\n")
    return path, summary


run_dir = os.path.join(work, "coupled")
coupled, alone = [], []
for _ in range(args.repeats):
    coupled.append(run_coupled(run_dir))
    script, summary = liggghts_alone_script(run_dir)
    alone.append(timed(["liggghts", "-in", script, "-log", "none", "-screen", os.devnull], cwd=work))

with open(os.path.join(run_dir, "case.yaml")) as f:
    interval = yaml.safe_load(f)["coupling"]["interval"]
dem = sum(s["dem_wall_time"] for s in summary["stages"].values())
fluid = sum(s["fluid_wall_time"] for s in summary["stages"].values())
steps = sum(s["steps"] for s in summary["stages"].values())
with h5py.File(os.path.join(run_dir, "results.h5"), "r") as f:
    particles = int(f[f"stages/{list(summary['stages'])[-1]}/series/dem.particles"][-1])
print(f"scene: {os.path.relpath(args.case, root)} {' '.join(args.set)}, {particles} particles, {steps} DEM steps, "
      f"exchange every {interval} steps; fastest of {args.repeats}")
print(f"LIGGGHTS alone (fixed fluid forces): {min(alone):8.2f} s   (all: {', '.join(f'{t:.2f}' for t in alone)})")
print(f"coupled (cfddem run):                {min(coupled):8.2f} s   (all: {', '.join(f'{t:.2f}' for t in coupled)})"
      f"   ratio {min(coupled) / min(alone):.2f}")
print(f"  last coupled run, waiting for dem_proc:  {dem:8.2f} s")
print(f"  last coupled run, waiting for the fluid: {fluid:8.2f} s")
print(f"  last coupled run, the rest:              {coupled[-1] - dem - fluid:8.2f} s")
