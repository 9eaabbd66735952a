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
checks that the same figure flags the generation the project had before."""
import os
import shutil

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

checks.finish()
