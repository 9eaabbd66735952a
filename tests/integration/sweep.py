"""cfddem sweep on the settling scene: coupling interval 1, 10 and 100 DEM steps, explicit
and implicit forces, two runs at a time. Every variant reaches the drag law's terminal
velocity (the grain's relaxation time, 40 ms, is far beyond the longest interval, 1 ms),
so each differs from the reference (interval 1, implicit) by well under 1 %; the CSV has
a row per variant with the varied values, and the chart is drawn. A second sweep into the
same folder runs nothing again; a misspelt key stops the sweep before any run."""
import csv
import os
import shutil
import subprocess

import matplotlib.image
import numpy as np

import harness

args = harness.arguments()
checks = harness.Checks()
case = os.path.join(args.root, "cases/validation/settling.yaml")
reference = "coupling.interval=1,fluid.force_treatment=implicit"
shutil.rmtree(args.work, ignore_errors=True)  # a sweep keeps completed variants: start from none


def sweep(*extra, out=args.work):
    return subprocess.run([args.cfddem, "sweep", case, "--vary", "coupling.interval=1,10,100", "--vary",
                           "fluid.force_treatment=explicit,implicit", "--jobs", "2", "--reference", reference,
                           "--out", out, *extra], capture_output=True, text=True, timeout=600)


p = sweep()
checks.true("sweep completes", p.returncode == 0, (p.stdout + p.stderr)[-1500:])
with open(os.path.join(args.work, "sweep.csv")) as f:
    rows = list(csv.DictReader(f))
checks.true("a row per variant, all completed", len(rows) == 6 and all(r["status"] == "completed" for r in rows),
            f"({[(r['variant'], r['status']) for r in rows]})")
checks.true("the varied values are columns",
            sorted((r["coupling.interval"], r["fluid.force_treatment"]) for r in rows)
            == sorted((i, t) for i in ("1", "10", "100") for t in ("explicit", "implicit")))
d, rho_p, rho, mu, g = 0.002, 2720.0, 1000.0, 1.0e-3, 9.81
weight = (rho_p - rho) * g * np.pi * d ** 3 / 6
velocities = {}
u_t = harness.bisect(lambda u: harness.di_felice_total_force(d, 1.0, u, rho, mu) - weight, 1e-6, 10.0)
for r in rows:
    checks.near(f"{r['variant']}: terminal velocity [m/s]", -float(r["mean_vertical_velocity"]), u_t, 0.02)
    velocities[f"{r['variant']}.terminal_velocity"] = -float(r["mean_vertical_velocity"])
    difference = float(r["mean_vertical_velocity.relative_difference"])
    if r["variant"] == reference:
        checks.true(f"{r['variant']}: is the reference, difference 0", r["reference"] == "True" and difference == 0)
    else:
        checks.true(f"{r['variant']}: within 1 % of the reference", difference < 0.01, f"({difference:.2e})")
checks.reference("sweep", velocities)
image = matplotlib.image.imread(os.path.join(args.work, "sweep.png"))[..., :3]
checks.true("chart drawn and not blank", image.shape[0] > 300 and image.std() > 0.02)

again = sweep()
checks.true("a second sweep into the folder runs nothing again",
            again.returncode == 0 and again.stdout.count("completed before, kept") == 6, again.stdout[-600:])

typo = os.path.join(os.path.dirname(args.work), "sweep_typo")
p = subprocess.run([args.cfddem, "sweep", case, "--vary", "coupling.intervall=1,2", "--out", typo],
                   capture_output=True, text=True, timeout=120)
checks.true("a misspelt key: exit 2, named, nothing run",
            p.returncode == 2 and "coupling.intervall" in p.stderr and not os.path.exists(typo), p.stderr[-500:])
checks.finish()
