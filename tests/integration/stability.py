"""Where methods fail, the failure is predicted and caught, not hidden: `cfddem check`
flags the limit before the run (exit 1), and the run stops in the interval after its
last row (none of the rows before shows the quantity past its limit), with a message that says what happened, which limit the case crosses and what to change; the
rows written until then stay readable. Four limits:
  explicit forces past their stable interval (a grain in a viscous fluid, interval 3.5
    relaxation times: the velocity overshoots and grows from interval to interval; with
    implicit forces the same interval settles steadily, slipping past the fluid at the
    drag law's speed; and at 1.9 relaxation times in a narrow column of coarse cells,
    where the fluid oscillates with the grain and only the grain's slip past it shows it);
  a DEM step past the Rayleigh step (the packed bed's pour at 1.1 Rayleigh steps);
  a fluid Courant number above 1 in the native solver (explicit convection);
  fluid cells much smaller than the particles (the packed bed's 2 mm grains in 0.5 mm
    cells: cells inside a grain fill up, the porosity floor clips them, and the fluid
    sees 10 % less solid than there is; on 1 mm cells, 2.7 %, the run goes on)."""
import os
import re
import subprocess

import h5py
import numpy as np

import harness

args = harness.arguments()
checks = harness.Checks()
settling = ["fluid.viscosity=0.1", "coupling.interval=1800"]  # relaxation time 5.2 ms, interval 18 ms


measured = {}


def attempt(label, case, overrides, limit_line, advice, detected_before, limit=None):
    """Runs a case past one limit. The run must stop in the interval after its last row,
    and, given limit = (row key, bound) that the rows show, no row before the last may be
    past the bound: the check stops the run within one interval of the first row past it."""
    case = os.path.join(args.root, case)
    sets = [x for o in overrides for x in ("--set", o)]
    p = subprocess.run([args.cfddem, "check", case, *sets], capture_output=True, text=True, timeout=60)
    said = p.stdout + p.stderr
    flagged = [line for line in said.splitlines() if limit_line in line]
    checks.true(f"{label}: cfddem check flags '{limit_line}' (exit 1)",
                p.returncode == 1 and flagged and "NOT OK" in flagged[0], f"({p.returncode}: {flagged})")
    out = os.path.join(args.work, label)
    rc, err, _ = harness.run(args, case, out, *overrides, timeout=120)
    checks.true(f"{label}: the run stops with exit 1", rc == 1, f"(got {rc})")
    checks.true(f"{label}: says it became unstable, the limit and what to change",
                "became unstable" in err and limit_line in err and advice in err, f"({err.strip()[-700:]})")
    summary = harness.summary(out)
    checks.true(f"{label}: summary says failed", summary["status"] == "failed")
    with h5py.File(os.path.join(out, "results.h5"), "r") as f:
        stage = list(summary["stages"])[-1] if summary["stages"] else None
        names = list(f["stages"])
        rows = sorted((t, n, i) for n in names for i, t in enumerate(f[f"stages/{n}/series/time"][:]))
        last = rows[-1][0]
        spacing = min(b[0] - a[0] for a, b in zip(rows, rows[1:]) if b[0] > a[0])
        # (A stage without the fluid has no fluid quantities to be past a limit.)
        past = [t for t, n, i in rows if limit and limit[0] in f[f"stages/{n}/series"]
                and f[f"stages/{n}/series/{limit[0]}"][i] > limit[1]]
    stopped = re.search(r"became unstable at t = ([\d.e+-]+) s", err)
    stopped = float(stopped.group(1)) if stopped else float("inf")
    checks.true(f"{label}: stopped in the interval after its last row", last < stopped <= last + spacing + 1e-9,
                f"(at {stopped:.6g} s, last row {last:.6g} s, rows {spacing:.3g} s apart)")
    if limit:
        checks.true(f"{label}: no row but the last past the limit ({limit[0]} > {limit[1]:g})", all(t == last for t in past),
                    f"(rows past it at {past})")
    checks.true(f"{label}: caught by t = {detected_before} s, rows so far readable", 0 < last <= detected_before,
                f"(last row at {last:.4g} s; stages {names}, finished {stage})")
    measured[f"{label}.last_row_time"] = last


attempt("explicit_past_its_interval", "cases/validation/settling.yaml", ["fluid.force_treatment=explicit"] + settling,
        "exchange interval / particle relaxation time", "fluid.force_treatment: implicit", 0.1)
# The same grain in a narrow column of coarse cells: the fluid it drags along oscillates
# with it, so only its slip past the fluid shows the blow-up (this ran to the end once).
narrow = ["fluid.viscosity=0.1", "coupling.interval=1000", "fluid.cells=[3, 3, 15]", "stages[0].duration=0.3",
          "dem.domain={min: [0, 0, 0], max: [0.012, 0.012, 0.06]}", "dem.particles[0].positions=[[0.006, 0.006, 0.055]]"]
attempt("explicit_dragging_its_fluid", "cases/validation/settling.yaml", ["fluid.force_treatment=explicit"] + narrow,
        "exchange interval / particle relaxation time", "fluid.force_treatment: implicit", 0.1)
attempt("dem_step_past_rayleigh", "cases/validation/packed_bed.yaml", ["dem.timestep=1e-4"],
        "DEM step / Rayleigh step", "lower dem.timestep", 0.1,
        limit=("dem.max_particle_speed", 0.1 * 0.5 * 0.002 / 1e-4))  # the watchdog's: a tenth of a radius a step
attempt("courant_above_one", "cases/validation/packed_bed.yaml", ["fluid.timestep=0.01", "coupling.interval=1000"],
        "fluid Courant number", "lower fluid.timestep", 0.45, limit=("fluid.courant", 1.0))

attempt("cells_much_smaller_than_grains", "cases/validation/packed_bed.yaml",
        ["fluid.cells=[40, 40, 160]", "stages[1].duration=0.005"] + [f"stages[{i}].skip=true" for i in range(2, 7)],
        "cell volume / largest particle volume", "porosity floor clips", 0.26,
        limit=("fluid.clipped_solid_share", 0.05))
# The control: the same bed on cells half the grain's size keeps under the floor's 5 %.
rc, err, _ = harness.run(args, "cases/validation/packed_bed.yaml", os.path.join(args.work, "cells_half_the_grain"),
                         "fluid.cells=[20, 20, 80]", "stages[1].duration=0.005",
                         *[f"stages[{i}].skip=true" for i in range(2, 7)])
checks.true("cells half the grain's size: the run goes on", rc == 0, err[-500:])

# The control: the same interval with implicit forces settles at the drag law's speed.
d, rho_p, rho, mu, g = 0.002, 2720.0, 1000.0, 0.1, 9.81
weight = (rho_p - rho) * g * np.pi * d ** 3 / 6
u_t = harness.bisect(lambda u: harness.di_felice_total_force(d, 1.0, u, rho, mu) - weight, 1e-6, 10.0)
out = os.path.join(args.work, "implicit_same_interval")
rc, err, _ = harness.run(args, os.path.join(args.root, "cases/validation/settling.yaml"), out,
                         "fluid.force_treatment=implicit", *settling)
checks.true("implicit at the same interval: completes", rc == 0, err[-600:])
if rc == 0:
    s = harness.series(out, "settle")
    late = s["time"] > 0.25
    v = -s["particles.mean_velocity.z"][late]
    checks.true("implicit at the same interval: steady (spread under 2 %)", np.ptp(v) < 0.02 * v.mean(),
                f"(spread {np.ptp(v):.2e} of {v.mean():.4f} m/s)")
    # The viscous fluid in the grain's cell moves with it: the drag law holds for the slip.
    slip = v.mean() - s["fluid.max_fluid_speed"][late].mean()
    checks.near("implicit at the same interval: slip against the fluid = the drag law's speed [m/s]", slip, u_t, 0.05)
    measured["implicit_same_interval.slip"] = slip
checks.reference("stability", measured)
checks.finish()
