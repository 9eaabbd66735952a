"""The quick specimen (cases/quick/specimen.yaml) before erosion, from scratch: generated,
prepared by the top wall's servo, consolidated at 100 kPa and sheared to 12 % axial strain.
It is the fixture the programme and campaign tests start from at the end of preparation
(`cfddem run --from`), and their specimen before erosion (intact_a).
Known answers: preparation ends by its `until` rule, before its duration, with the top
wall within 1 % of 10 kPa and the kinetic energy ratio below 1e-4; no grain is lost from
the box while it is generated and prepared (the screen is closed until seepage); the
grains grown in their box without gravity reach their full diameters and masses; the
prepared specimen is a mixture: each of its five layers holds its share of the fines
within 25 % (the counting noise of about 140 fines a layer is 8 %); segregation.py
checks that the same figure flags the generation the project had before.
And the cost that predicts: every stage's summary holds its measured core-hours beside
the expected ones; scripts/measure_rates.py makes a rate file of the run, and `cfddem
check` with it expects the same case's preparation (which ends by its rule, checked
above) and consolidation (whose rule may not fire here) to run as long as they did, at
what they cost, and the shear (which has no rule) its whole duration, while a smaller specimen's preparation is "extrapolated"."""
import json
import os
import re
import shutil
import subprocess

import numpy as np

import harness

args = harness.arguments()
shutil.rmtree(args.work, ignore_errors=True)
out = harness.prepared_specimen(args)
rc, err, _ = harness.run(args, harness.QUICK_CASE, out, *harness.QUICK_INTACT, timeout=600)
checks = harness.Checks()
checks.true("the specimen before erosion completed", rc == 0, err[-1500:] if rc else "")
if rc:
    checks.finish()

stages = harness.summary(out)["stages"]
prepared = harness.series(out, "prepare")
checks.true("preparation ends by its until rule, before its duration of 0.4 s",
            prepared["time"][-1] - prepared["time"][0] < 0.4 - 1e-9,
            f"({prepared['time'][-1] - prepared['time'][0]:.3f} s)")
top = prepared["servo.z_max.stress"][-1]
checks.near("preparation: the top wall holds 10 kPa [Pa]", top, 1e4, 0.01)
final = stages["prepare"]["final"]
mean_stress = sum(final[f"specimen.stress.{a}"] for a in "xyz") / 3
ratio = final["dem.kinetic_energy"] / (mean_stress * final["dem.solid_volume"])
checks.true("preparation: kinetic energy ratio below 1e-4 at its end", 0 <= ratio < 1e-4, f"({ratio:.2g})")
generated = harness.series(out, "generate")
for group in ("coarse", "fine"):
    checks.true(f"no {group} grain lost while generated and prepared",
                prepared[f"dem.count.{group}"][-1] == generated[f"dem.count.{group}"][0],
                f"({generated[f'dem.count.{group}'][0]:.0f} -> {prepared[f'dem.count.{group}'][-1]:.0f})")
placed, grown = generated["dem.solid_volume"][0], generated["dem.solid_volume"][-1]
checks.near("the grains were placed at 0.75 of their diameters: solid volume 0.75^3 of the grown [-]",
            placed / grown, 0.75 ** 3, 1e-9)
for group, diameter in (("coarse", 0.012), ("fine", 0.002)):
    full = generated[f"dem.count.{group}"][-1] * 2720 * np.pi / 6 * diameter ** 3
    checks.near(f"grown {group} grains have their full mass [kg]", generated[f"dem.mass.{group}"][-1], full, 1e-9)
deviation = final["specimen.fines_deviation"]
layers = [final[f"specimen.layer.{i}.fines_fraction"] for i in range(5)]
checks.true("the prepared specimen is a mixture: every layer's fines within 25 % of the mean layer's",
            0 <= deviation < 0.25, f"(deviation {deviation:.3f}; fines mass fraction per layer {np.round(layers, 3)})")

for label, stage in stages.items():
    cost = stage["cost"]
    checks.near(f"{label}: measured core-hours = wall time x cores [h]", cost["core_hours"],
                stage["wall_time"] * cost["cores"] / 3600, 1e-9)
    checks.true(f"{label}: the expected core-hours are beside them, at most the upper bound",
                0 < cost["expected_core_hours"] <= cost["upper_bound_core_hours"] * (1 + 1e-9), f"({cost})")

rates = os.path.join(args.work, "rates.json")
subprocess.run(["/usr/bin/python3", os.path.join(args.root, "scripts/measure_rates.py"), out, "--out", rates,
                "--cfddem", args.cfddem], check=True, capture_output=True)
sets = [w for o in harness.QUICK_INTACT for w in ("--set", o)]


def expected(*more):
    """{stage: (expected seconds, expected core-hours, basis)} from `cfddem check`'s cost lines."""
    err = subprocess.run([args.cfddem, "check", os.path.join(args.root, harness.QUICK_CASE), *sets, *more,
                          "--rates", rates], capture_output=True, text=True).stderr
    lines = re.findall(r"stage (\S+): .* core-h at most; expected ([\d.e+-]+) s: .*, ([\d.e+-]+) core-h; (.*)", err)
    return {label: (float(seconds), float(core_hours), basis) for label, seconds, core_hours, basis in lines}


same = expected()
for label in ("prepare", "consolidate_100kPa"):
    ran = stages[label]["steps"] * stages[label]["timestep"]
    checks.near(f"check expects {label} ({stages[label]['ended_by']}) to run as long as it ran [s]", same[label][0],
                ran, 0.001)
    checks.near(f"check expects {label} to cost what it cost [core-h]", same[label][1],
                stages[label]["cost"]["core_hours"], 0.01)
    checks.true(f"{label}: measured at this size", same[label][2].startswith("measured at this size"), same[label][2])
checks.near("check expects the shear, which has no rule, to run its whole duration [s]", same["shear_100kPa"][0],
            0.3, 1e-9)
smaller = expected("--set", "dem.particles[0].fills.specimen_size=[0.03, 0.03, 0.04]")
checks.true("a smaller specimen's preparation is extrapolated from this one",
            smaller["prepare"][2].startswith("extrapolated: measured at"), smaller["prepare"][2])
checks.reference("prepared_specimen", {
    "prepare.length": prepared["time"][-1] - prepared["time"][0],
    "prepare.void_ratio_measured": final["specimen.void_ratio_measured"],
    "consolidate_100kPa.void_ratio_measured": stages["consolidate_100kPa"]["final"]["specimen.void_ratio_measured"],
    "shear_100kPa.peak_friction_angle": stages["shear_100kPa"]["triaxial"]["peak_friction_angle"],
})

checks.finish()
