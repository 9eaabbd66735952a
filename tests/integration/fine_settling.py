"""Fine settling: one 100 um grain (fine sand) in a 1 x 1 x 6 cm column reaches the
terminal velocity of the drag law at n = 1 (Re_p about 0.8, near the Stokes regime),
with dem_proc's neighbour bins (LIGGGHTS's own would be 2e8 here, 880 MB)."""
import numpy as np

import harness

args = harness.arguments()
checks, out = harness.run_scene(args, "cases/validation/fine_settling.yaml")

d, rho_p, rho, mu, g = 1.0e-4, 2720.0, 1000.0, 1.0e-3, 9.81
weight = (rho_p - rho) * g * np.pi * d ** 3 / 6
u_t = harness.bisect(lambda u: harness.di_felice_total_force(d, 1.0, u, rho, mu) - weight, 1e-9, 10.0)
u_stokes = (rho_p - rho) * g * d * d / (18 * mu)

s = harness.series(out, "settle")
t, v = s["time"] - s["time"][0], -s["particles.mean_velocity.z"]
late = t > 0.012
measured = v[late].mean()
checks.near("terminal velocity [m/s]", measured, u_t, 0.02)
checks.true("velocity steady at the end", np.ptp(v[late]) < 0.005 * u_t, f"(spread {np.ptp(v[late]):.2e} m/s)")
# Near Stokes' law, below it by the Di Felice law's Re^-1/2 term.
checks.true("slower than Stokes' law, within 20 % of it", 0.8 * u_stokes < measured < u_stokes,
            f"({measured:.5f} against {u_stokes:.5f} m/s)")
# The drag relaxation time is about 1.3 ms: at 1 ms the grain is on its way, not there.
early = v[np.searchsorted(t, 1e-3)]
checks.true("accelerates over about a millisecond", 0.3 * u_t < early < 0.9 * u_t, f"(v(1 ms) = {early:.5f} m/s)")
checks.reference(harness.reference_name(args, "fine_settling"), {"terminal_velocity": measured})
checks.finish()
