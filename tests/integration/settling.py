"""Settling: one 2 mm grain reaches the terminal velocity of the drag law at n = 1."""
import glob
import os

import numpy as np

import harness

args = harness.arguments({"--treatment": {"choices": ["implicit", "explicit"], "required": True}})
checks, out = harness.run_scene(args, "cases/validation/settling.yaml",
                                  f"fluid.force_treatment={args.treatment}")

d, rho_p, rho, mu, g = 0.002, 2720.0, 1000.0, 1.0e-3, 9.81
weight = (rho_p - rho) * g * np.pi * d ** 3 / 6
u_t = harness.bisect(lambda u: harness.di_felice_total_force(d, 1.0, u, rho, mu) - weight, 1e-6, 10.0)

checks.true("completed, with no socket left in the run folder", not glob.glob(os.path.join(out, "*.ipc"))
            and harness.summary(out)["status"] == "completed")
s = harness.series(out, "settle")
t, v = s["time"], -s["particles.mean_velocity.z"]
late = t > 0.25
measured = v[late].mean()
checks.near("terminal velocity [m/s]", measured, u_t, 0.02)
checks.true("velocity steady at the end", np.ptp(v[late]) < 0.005 * u_t, f"(spread {np.ptp(v[late]):.2e} m/s)")
# A relaxation time of tens of ms: at 0.05 s the grain is well on its way but not there.
early = v[np.searchsorted(t, 0.05)]
checks.true("accelerates over tens of ms", 0.5 * u_t < early < 0.95 * u_t, f"(v(0.05 s) = {early:.4f} m/s)")
checks.true("water stays nearly still", s["fluid.max_fluid_speed"].max() < 0.05 * u_t,
            f"(max {s['fluid.max_fluid_speed'].max():.2e} m/s)")
checks.reference(harness.reference_name(args, f"settling_{args.treatment}"), {"terminal_velocity": measured})
checks.finish()
