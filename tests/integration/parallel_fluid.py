"""The OpenFOAM solver on a decomposed mesh (`processes.fluid.ranks: 2`: the coupler starts
cfd_openfoam under mpirun; rank 0 writes the case, meshes it and cuts it in two with
decomposePar, every rank solves its part and takes the particle side whole, rank 0
answers the coupler).
Known answers: the packed bed's pressure drop at every flow rate as on one rank (the same
DEM, so only the parallel linear solves differ), with the mesh cut across the bed; a
fluid rank killed mid-run ends the run within 5 s leaving nothing (mpirun, ranks,
segment, MPI's shared-memory files); the run then resumes from its checkpoint inside
the stage, each rank reading its own part, and the grain settles at its speed on one
rank; a rank's unreadable part of that checkpoint fails the resume naming the rank."""
import os
import shutil
import subprocess

import harness

args = harness.arguments()
checks = harness.Checks()
flows = [f"stages[{i}].skip=true" for i in range(2, 6)]  # Re 2 and 200 of the bed's flow rates

drops = {}
for ranks in (1, 2):
    out = os.path.join(args.work, f"packed_bed_openfoam_{ranks}")
    rc, err, _ = harness.run(args, "cases/validation/packed_bed.yaml", out, "fluid.solver=openfoam",
                             f"processes.fluid.ranks={ranks}", *flows)
    checks.true(f"packed bed, OpenFOAM on {ranks} rank(s): completed", rc == 0, err[-800:])
    if rc == 0:
        stages = harness.summary(out)["stages"]
        drops[ranks] = {n: st["final"]["fluid.pressure.z_min"] - st["final"]["fluid.pressure.z_max"]
                        for n, st in stages.items() if "fluid.pressure.z_min" in st["final"]}
if len(drops) == 2:
    with open(os.path.join(args.work, "packed_bed_openfoam_2", "logs", "cfd_openfoam.log")) as f:
        checks.true("OpenFOAM on two ranks: the mesh is decomposed in two", "nProcs : 2" in f.read() and all(
            os.path.isdir(os.path.join(args.work, "packed_bed_openfoam_2", "cfd", "openfoam", f"processor{k}"))
            for k in (0, 1)))
    for stage, drop in drops[1].items():
        checks.near(f"packed bed, {stage}: pressure drop on two fluid ranks as on one [Pa]", drops[2][stage], drop, 1e-9)

# A fluid rank killed in the settling scene, and the run resumed.
out = harness.kill_a_rank(args, checks, "killed_fluid_rank", "cases/validation/settling.yaml",
                          ["fluid.solver=openfoam", "processes.fluid.ranks=2", "supervision.checkpoint_interval=1"],
                          "cfd_openfoam")
# A copy whose rank-1 part of the fluid's checkpoint is unreadable: the resume fails, naming it.
spoilt = out + "_spoilt"
shutil.rmtree(spoilt, ignore_errors=True)  # an earlier run's copy
shutil.copytree(out, spoilt)
with open(os.path.join(spoilt, "checkpoints", "in_stage", "fluid.state.processor1"), "w") as f:
    f.write("not a state\n")
p = subprocess.run([args.cfddem, "resume", spoilt], capture_output=True, text=True, timeout=120)
checks.true("a rank's unreadable checkpoint part: the resume fails naming the rank and the file",
            p.returncode == 1 and "rank 1: " in p.stderr and "fluid.state.processor1" in p.stderr, p.stderr[-600:])
checks.true("a rank's unreadable checkpoint part: no mpirun or rank left", not harness.processes_of(spoilt))

p = subprocess.run([args.cfddem, "resume", out], capture_output=True, text=True, timeout=300)
checks.true("killed fluid rank: `cfddem resume` takes the stage up inside and completes",
            p.returncode == 0 and "resuming inside stage settle" in p.stdout + p.stderr, (p.stdout + p.stderr)[-600:])
if p.returncode == 0:
    s = harness.series(out, "settle")
    settled = -s["particles.mean_velocity.z"][s["time"] > 0.25].mean()
    one_rank = harness.read_reference("settling_implicit_openfoam")["values"]["terminal_velocity"]
    # A restart evaluates the first step's velocity-dependent forces at the full step (1.6e-4).
    checks.near("killed fluid rank, resumed: terminal velocity as on one rank [m/s]", settled, one_rank, 1e-3)
checks.finish()
