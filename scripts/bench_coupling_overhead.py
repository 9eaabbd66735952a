#!/usr/bin/python3
"""Coupled run against LIGGGHTS alone on the same DEM scene, side by side in one run.

Runs a case through cfddem, then the same DEM scene with Debian's `liggghts` binary:
the set-up script that dem_proc wrote, each stage begun with the commands dem_proc gave
LIGGGHTS for it (dem/stages.liggghts) and run for the steps it took in one `run`, but
each fluid stage's force held fixed at the coupled run's mean fluid force per unit solid
volume (`fix addforce` per particle group, by grain volume), and no exchanges.

Default scene: the packed bed, the fair one because its grains are held in the fluid
stages, so the DEM work does not depend on the forces (a fluidised bed under fixed mean
forces would rise or sink instead, and cost something else). Each side is run
`--repeats` times, alternating; the fastest of each is compared.

With --from-stage NAME only the stages from NAME on are compared: LIGGGHTS alone starts
from the checkpoint the coupled run wrote when the stage before NAME ended, the coupled
side is those stages' wall time in the run's summary. With --run DIR the coupled run in
DIR is used (made there once if DIR does not exist) and only LIGGGHTS alone is repeated:
for scenes whose preparation takes long (cases/benchmark/paper_dense.yaml).

usage: scripts/bench_coupling_overhead.py [--case cases/validation/packed_bed.yaml]
           [--set coupling.interval=100 ...] [--repeats 2] [--from-stage NAME] [--run DIR]
           [--alone-command 'LIGGGHTS command' ...]
"""
import argparse
import json
import math
import os
import re
import subprocess
import tempfile
import time

import yaml

import cfddem

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
p = argparse.ArgumentParser()
p.add_argument("--case", default=os.path.join(root, "cases/validation/packed_bed.yaml"))
p.add_argument("--cfddem", default=os.path.join(root, "build/bin/cfddem"))
p.add_argument("--set", action="append", default=[], help="case override for the coupled run, key=value")
p.add_argument("--repeats", type=int, default=2)
p.add_argument("--from-stage", help="compare the stages from this one on (LIGGGHTS alone from the checkpoint before it)")
p.add_argument("--run", help="the coupled run's folder: reused if it holds a completed run, else made once")
p.add_argument("--alone-command", action="append", default=[],
               help="a LIGGGHTS command for LIGGGHTS alone after the set-up, e.g. 'atom_modify sort 1000 0'")
args = p.parse_args()
work = tempfile.mkdtemp(prefix="cfddem-bench-")
os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"


def timed(cmd, **kwargs):
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL, **kwargs)
    return time.perf_counter() - start


def run_coupled(run_dir):
    overrides = [a for o in args.set for a in ("--set", o)]
    return timed([args.cfddem, "run", args.case, "--out", run_dir, *overrides])


def completed(run_dir):
    path = os.path.join(run_dir, "summary.json")
    return os.path.exists(path) and json.load(open(path)).get("status") == "completed"


def stage_commands(run_dir):
    """dem_proc's commands at the start of each stage, by stage name."""
    commands, current = {}, None
    for line in open(os.path.join(run_dir, "dem", "stages.liggghts")).read().splitlines():
        if line.startswith("# stage "):
            current = commands.setdefault(line[len("# stage "):], [])
        else:
            current.append(line)
    return commands


def set_up_script(run_dir, checkpoint):
    """dem_proc's set-up without its fluid hook; from a restart file, the same set-up as
    dem_proc's own for a restart (the particles, groups and walls come from the file)."""
    setup = [line for line in open(os.path.join(run_dir, "dem", "setup.liggghts")).read().splitlines()
             if "external" not in line]
    if checkpoint is None:
        return setup
    from_data = ("atom_modify", "atom_style", "boundary", "units", "read_data", "group ")
    return [setup[0], f"read_restart {checkpoint}"] + [line for line in setup if not line.startswith(from_data)]


def fixed_force_commands(case, series):
    """The stage's mean fluid force per unit solid volume, on every grain by its volume."""
    per_volume = (series["particles.fluid_force.z"][:] / series["particles.volume"][:]).mean()
    return [f"fix fixed_fluid_force_{g['name']} g_{g['name']} addforce 0 0 "
            f"{per_volume * math.pi / 6 * g['diameter'] ** 3:.9g}" for g in case["dem"]["particles"]]


def liggghts_alone_script(run_dir, summary, stages):
    with open(os.path.join(run_dir, "case.yaml")) as f:
        case = yaml.safe_load(f)
    names = [s["name"] for s in case["stages"] if not s.get("skip")]
    checkpoint = None
    if args.from_stage:
        before = names[names.index(args.from_stage) - 1]
        checkpoint = os.path.join(run_dir, "checkpoints", f"{before}.restart")
    # Grains through an open screen leave the box instead of being removed at dem_proc's
    # removal distance (twice as far) between runs.
    script = set_up_script(run_dir, checkpoint) + args.alone_command + \
        ["thermo 100000", "thermo_modify lost ignore", "run 0"]
    begun = stage_commands(run_dir)
    forced = []
    run = cfddem.Run(run_dir)
    for name in stages:
        series = run.stage(name).arrays()
        script += [f"unfix {fix.split()[1]}" for fix in forced] + begun[name]
        forced = fixed_force_commands(case, series) if "fluid.fluid_time" in series else []
        script += forced + [f"run {summary['stages'][name]['steps']}"]
    path = os.path.join(work, "alone.liggghts")
    script = without_undoing_the_unmade(script)
    with open(path, "w") as out:
        out.write("\n".join(script) + "\n")
    return path


def without_undoing_the_unmade(script):
    """Leaves out `unfix ID` and `region ID delete` of what the script never made: from a
    checkpoint written with a screen open, dem_proc starts with every wall closed, so the
    commands with which the continuous run closed the screen have nothing to undo."""
    made, kept = set(), []
    for line in script:
        words = line.split()
        if words[:1] == ["fix"] or words[:1] == ["region"] and words[2:3] != ["delete"]:
            made.add(words[1])
        undoes = words[:1] == ["unfix"] or words[:1] == ["region"] and words[2:3] == ["delete"]
        if undoes and words[1] not in made:
            continue
        if undoes:
            made.discard(words[1])
        kept.append(line)
    return kept


def loop_times(log):
    """Seconds LIGGGHTS spent in each `run` of the script, as its log reports them."""
    return [float(t) for t in re.findall(r"^Loop time of ([0-9.eE+-]+) on", open(log).read(), re.M)]


def measured_stages(summary):
    names = list(summary["stages"])
    return names[names.index(args.from_stage):] if args.from_stage else names


run_dir = args.run or os.path.join(work, "coupled")
reuse = args.run is not None
if reuse and not completed(run_dir):
    print(f"making the coupled run once in {run_dir} ...", flush=True)
    run_coupled(run_dir)

coupled, alone, alone_loop = [], [], []
for _ in range(args.repeats):
    if not reuse:
        coupled.append(run_coupled(run_dir))
    summary = json.load(open(os.path.join(run_dir, "summary.json")))
    stages = measured_stages(summary)
    if args.from_stage:
        coupled.append(sum(summary["stages"][s]["wall_time"] for s in stages))
    log = os.path.join(work, "alone.log")
    alone.append(timed(["liggghts", "-in", liggghts_alone_script(run_dir, summary, stages), "-log", log,
                        "-screen", os.devnull], cwd=work))
    alone_loop.append(sum(loop_times(log)[1:]))  # the first is the set-up's `run 0`

with open(os.path.join(run_dir, "case.yaml")) as f:
    interval = yaml.safe_load(f)["coupling"]["interval"]
dem = sum(summary["stages"][s]["dem_wall_time"] for s in stages)
fluid = sum(summary["stages"][s]["fluid_wall_time"] for s in stages)
steps = sum(summary["stages"][s]["steps"] for s in stages)
results = cfddem.Run(run_dir)
particles = int(results.stage(stages[0]).column("dem.particles").iloc[0])
particle_steps = sum(results.stage(s).column("dem.particles").mean() * summary["stages"][s]["steps"] for s in stages)
scene = " ".join([os.path.relpath(args.case, root)] + args.set)
scope = f"stages {', '.join(stages)}, " if args.from_stage else ""
print(f"scene: {scene}, {scope}{particles} particles, {steps} DEM steps, exchange every {interval} steps; "
      f"fastest of {len(alone)} alone, {len(coupled)} coupled")
print(f"LIGGGHTS alone (fixed fluid forces): {min(alone):8.2f} s   (all: {', '.join(f'{t:.2f}' for t in alone)}; "
      f"in its runs: {min(alone_loop):.2f} s)")
if args.from_stage:
    label = "coupled (the stages' wall time):"
else:
    label = "coupled (cfddem run):           "
print(f"{label}     {min(coupled):8.2f} s   (all: {', '.join(f'{t:.2f}' for t in coupled)})"
      f"   ratio {min(coupled) / (min(alone_loop) if args.from_stage else min(alone)):.3f}")
print(f"  last coupled run, waiting for dem_proc:  {dem:8.2f} s")
print(f"  last coupled run, waiting for the fluid: {fluid:8.2f} s")
print(f"  last coupled run, the rest:              {coupled[-1] - dem - fluid:8.2f} s")
print(f"particle-steps per second: LIGGGHTS alone {particle_steps / min(alone_loop):.3g} (in its runs), "
      f"dem_proc {particle_steps / dem:.3g} (waited for), coupled {particle_steps / min(coupled):.3g}")
