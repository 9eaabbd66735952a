"""A preparation to a void ratio (stage key `target_void_ratio`), from the prepared_specimen
fixture's generated packing, at a soft and a stiff modulus. Known answers: the top wall
closes until the wall box's void ratio is the target and the stage ends by that rule,
grains at rest, at the same void ratio whatever the modulus; the walls carry what the
packing holds there, more at the stiffer modulus (the same overlaps at 16 times the
stiffness), and at the target, denser than the fixture's preparation to 10 kPa at the soft
modulus, more than those 10 kPa; no grain is lost; a target the domain's box already
holds is refused before anything runs, naming the key; a stage that begins denser than its
target stops the run with a message that says so, and leaves no process or segment."""
import os
import shutil

import yaml

import harness

TARGET = 0.83

args = harness.arguments()
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
checks = harness.Checks()
fixture = harness.prepared_specimen(args)
with open(os.path.join(args.root, harness.QUICK_CASE)) as f:
    case = yaml.safe_load(f)
prepare = case["stages"][1]
for key in ("servo", "until"):
    del prepare[key]
prepare["target_void_ratio"] = {"void_ratio": TARGET}
path = os.path.join(args.work, "to_void_ratio.yaml")
with open(path, "w") as f:
    yaml.safe_dump(case, f)
only_prepare = ["stages[confine].skip=true", "stages[seepage].skip=true", "stages[consolidate].skip=true", "stages[shear].skip=true", "confining_pressures=[]",
                "stages[consolidate].servo.target_stress=1000", "stages[shear].servo.target_stress=1000"]

reached = {}
for modulus, step in ((2.0e8, 4.0e-6), (3.2e9, 1.0e-6)):
    out = os.path.join(args.work, f"E{modulus:g}")
    rc, err, _ = harness.run(args, path, out, *only_prepare,
                             f'stages[1].dem={{"youngs_modulus": {modulus}, "timestep": {step}}}',
                             start=(fixture, "generate"))
    checks.true(f"E = {modulus:g} Pa: the preparation to a void ratio ran", rc == 0, err[-1500:] if rc else "")
    if rc:
        checks.finish()
    stage = harness.summary(out)["stages"]["prepare"]
    rows = harness.series(out, "prepare")
    checks.true(f"E = {modulus:g} Pa: ended by its target_void_ratio rule before its 0.4 s",
                stage["ended_by"] == "target_void_ratio" and rows["time"][-1] - rows["time"][0] < 0.4 - 1e-9,
                f"({stage['ended_by']} after {rows['time'][-1] - rows['time'][0]:.3f} s)")
    checks.near(f"E = {modulus:g} Pa: the wall box's void ratio is the target [-]",
                rows["specimen.void_ratio"][-1], TARGET, 2e-4)
    final = stage["final"]
    mean_stress = sum(final[f"specimen.stress.{a}"] for a in "xyz") / 3
    ratio = final["dem.kinetic_energy"] / (mean_stress * final["dem.solid_volume"])
    checks.true(f"E = {modulus:g} Pa: grains at rest (kinetic energy ratio below 1e-5)", 0 <= ratio < 1e-5,
                f"({ratio:.2g})")
    checks.true(f"E = {modulus:g} Pa: no grain lost", rows["dem.particles"][-1] == rows["dem.particles"][0])
    reached[modulus] = stage["target_void_ratio"]["wall_stress"]

fixture_prepared = harness.summary(fixture)["stages"]["prepare"]["final"]["specimen.void_ratio"]
checks.true("the target is denser than the fixture's preparation to 10 kPa at 2e8 Pa",
            TARGET < fixture_prepared, f"({TARGET} against {fixture_prepared:.4f})")
checks.true("at 2e8 Pa the walls carry more than the fixture's 10 kPa there",
            reached[2.0e8] > 1e4, f"({reached[2.0e8]:.0f} Pa)")
checks.near("at the same void ratio, the same overlaps: 16 times the stiffness, 16 times the walls' stress [-]",
            reached[3.2e9] / reached[2.0e8], 16, 0.25)

rc, err, _ = harness.run(args, path, os.path.join(args.work, "loose"), *only_prepare,
                         "stages[1].target_void_ratio.void_ratio=0.9", start=(fixture, "generate"))
checks.true("a target the domain already holds is refused, naming the key",
            rc != 0 and "target_void_ratio.void_ratio" in err and "below the domain's" in err, err[-400:])

# From the fixture's preparation (0.835), a later stage asked for 0.84: the walls only close.
denser = os.path.join(args.work, "denser")
rc, err, _ = harness.run(args, path, denser, *only_prepare, "stages[seepage]={name: seepage, duration: 0.1, fluid: false, "
                         "gravity: false, target_void_ratio: {void_ratio: 0.84}}", start=(fixture, "prepare"))
checks.true("a stage that begins denser than its target stops the run, saying so",
            rc != 0 and "stage seepage" in err and "below its target_void_ratio 0.84" in err, err[-400:])
checks.true("and leaves no process of the run", not harness.processes_of(denser), f"({harness.processes_of(denser)})")
checks.true("its summary says it failed", harness.summary(denser)["status"] == "failed")
checks.finish()
