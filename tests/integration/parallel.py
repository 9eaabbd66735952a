"""dem_proc on two MPI ranks (`processes.dem.ranks: 2`: the coupler starts it under
mpirun; LIGGGHTS splits the domain; each rank writes its own grains into the shared
segment by tag; rank 0 answers the coupler with the ranks' sums).
Known answers: before chaos sets in, two ranks are one rank: over the pour's first
0.045 s (grains falling and the first contacts on the floor and across the ranks'
boundary) the mean height, kinetic energy and vertical stress of one seed agree within
1e-6 (measured 1e-15 to 1e-9; the force sums' order differs from the first step and the
difference grows tenfold every 2-3 ms once grains collide, to 1e-8..5e-6 by 0.05 s);
past chaos (the consolidated void ratios of one seed on one and two ranks differ by
0.3-1.7 %, as much as different seeds'), the shear lands within the scatter of different
seeds on one rank (three seeds, peak friction angle and the void ratio after
consolidation); every grain is in the segment once (the counts and the fluid force agree);
the fluidised bed on two ranks carries its buoyant weight as on one, so the fluid forces
reach every rank's grains; a rank killed mid-run ends the run within 5 s with nothing of
it left (mpirun, ranks, segment, MPI's shared-memory files).
The decomposed OpenFOAM solver is tested in parallel_fluid.py."""
import os

import numpy as np
import harness

args = harness.arguments()
checks = harness.Checks()
triaxial = "cases/validation/triaxial.yaml"
seeds = [15485863, 32452843, 49979687]


def shear_result(name, ranks, seed):
    out = os.path.join(args.work, name)
    rc, err, _ = harness.run(args, triaxial, out, f"processes.dem.ranks={ranks}", f"dem.particles[0].seed={seed}")
    checks.true(f"{name}: completed", rc == 0, err[-800:])
    if rc:
        checks.finish()
    s = harness.summary(out)["stages"]
    return s["shear"]["triaxial"]["peak_friction_angle"], s["consolidate"]["final"]["specimen.void_ratio"], s, out


serial = [shear_result(f"serial_{seed}", 1, seed) for seed in seeds]
parallel = [shear_result(f"two_ranks_{seed}", 2, seed) for seed in seeds[:2]]
with open(os.path.join(parallel[0][3], "logs", "dem_proc.log")) as f:
    checks.true("two ranks: LIGGGHTS splits the domain in two", "1 by 1 by 2 MPI processor grid" in f.read())
for label, index in (("peak friction angle [deg]", 0), ("void ratio after consolidation", 1)):
    values = [r[index] for r in serial]
    low, high = min(values), max(values)
    margin = 0.25 * (high - low)
    for seed, r in zip(seeds, parallel):
        checks.true(f"two ranks, seed {seed}: {label} within the serial seeds' scatter",
                    low - margin <= r[index] <= high + margin,
                    f"({r[index]:.4g}; serial {', '.join(f'{v:.4g}' for v in values)})")
for seed, r, one in zip(seeds, parallel, serial):
    early = {}
    for name, run in (("one", one), ("two", r)):
        rows = harness.series(run[3], "pour")
        before = rows["time"] <= 0.045 + 1e-9
        early[name] = {k: rows[k][before] for k in ("time", "particles.mean_z", "dem.kinetic_energy", "specimen.stress.z")}
    same_rows = np.array_equal(early["one"]["time"], early["two"]["time"]) and len(early["one"]["time"]) > 10
    checks.true(f"two ranks, seed {seed}: the pour's rows to 0.045 s at the times of one rank's", same_rows)
    for key in ("particles.mean_z", "dem.kinetic_energy", "specimen.stress.z") if same_rows else ():
        a, b = early["one"][key], early["two"][key]
        worst = np.max(np.abs(b - a) / np.maximum(np.abs(a), 1e-300))
        checks.true(f"two ranks, seed {seed}: {key} over the pour's first 0.045 s as on one rank within 1e-6",
                    worst < 1e-6 and np.abs(a[-1]) > 0, f"(worst {worst:.1e})")
    pour, pour_one = r[2]["pour"]["final"], one[2]["pour"]["final"]
    checks.true(f"two ranks, seed {seed}: every grain once in the segment", pour["dem.particles"] == 450
                and pour["particles.volume"] == pour_one["particles.volume"],
                f"({pour['dem.particles']}, volume {pour['particles.volume']:.6g} vs {pour_one['particles.volume']:.6g})")
    checks.near(f"two ranks, seed {seed}: mean height after the pour as on one rank [m]", pour["particles.mean_z"],
                pour_one["particles.mean_z"], 0.01)

# The fluidised bed: the fluid's force on every rank's grains carries their weight.
fluidised = ["stages[1].duration=0.05"] + [f"stages[{i}].skip=true" for i in range(2, 6)]
rho_p, g = 2720.0, 9.81
carried = {}
for ranks in (1, 2):
    out = os.path.join(args.work, f"fluidised_{ranks}")
    rc, err, _ = harness.run(args, "cases/validation/fluidisation.yaml", out, f"processes.dem.ranks={ranks}",
                             *fluidised)
    checks.true(f"fluidised bed on {ranks} rank(s): completed", rc == 0, err[-800:])
    if rc == 0:
        s = harness.series(out, "flow_80mm_s")
        late = s["time"] > s["time"][0] + 0.15
        # Model A: the fluid force includes buoyancy, so a suspended bed feels its full weight.
        weight = rho_p * g * np.mean(s["particles.volume"][late])
        carried[ranks] = np.mean(s["particles.fluid_force.z"][late])
        checks.near(f"fluidised bed on {ranks} rank(s): the fluid carries the bed's weight [N]", carried[ranks],
                    weight, 0.05)
if len(carried) == 2:
    checks.near("fluidised bed: two ranks carry what one does [N]", carried[2], carried[1], 0.03)
checks.reference("parallel", {
    **{f"{ranks}_rank_seed_{seed}.{name}": r[index] for ranks, runs in (("one", serial), ("two", parallel))
       for seed, r in zip(seeds, runs) for name, index in (("peak_friction_angle", 0), ("void_ratio", 1))},
    **{f"fluidised_{ranks}_rank.fluid_force": force for ranks, force in carried.items()}})


# A rank killed mid-run.
harness.kill_a_rank(args, checks, "killed_rank", triaxial,
                    ["processes.dem.ranks=2", "stages[2].duration=5", "supervision.checkpoint_interval=1"], "dem_proc")
checks.finish()
