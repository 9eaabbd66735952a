"""Packed bed: steady momentum balance (dp A = fluid force on the particles less their
buoyancy) within 1 %, and the bed's pressure gradient within 3 % of the fixed-bed
gradient of the case's drag law (Di Felice), computed here from the bed's porosity
profile, at every velocity over particle Reynolds numbers 2 to 200. The gradient sits
0.7-1.0 % below that law (the lateral porosity variation a layer mean does not see) and
5-12 % below Ergun, which Di Felice undershoots at these porosities."""
import numpy as np
import harness

args = harness.arguments()
checks, out = harness.run_scene(args, "cases/validation/packed_bed.yaml")

rho, mu, d, g = 1000.0, 1.0e-3, 0.002, 9.81
area = 0.02 * 0.02
z_faces = np.linspace(-0.02, 0.06, 41)
z = 0.5 * (z_faces[1:] + z_faces[:-1])
stages = ["flow_re2", "flow_re6", "flow_re20", "flow_re60", "flow_re200"]
reynolds, measured, drops, speeds = [], {}, [], []
for stage in stages:
    s = harness.series(out, stage)
    p = harness.profiles(out, stage)
    u = s["fluid.inflow.z_min"][-1] / area
    reynolds.append(rho * d * u / mu)
    dp = s["fluid.pressure.z_min"][-1] - s["fluid.pressure.z_max"][-1]
    drag = s["particles.fluid_force.z"][-1] - rho * g * s["particles.volume"][-1]
    checks.near(f"{stage}: fluid force on bed / (dp A)", drag / (dp * area), 1.0, 0.01)
    drops.append(dp)
    speeds.append(u)
    gradient, di_felice, eps = harness.fixed_bed_gradient(p, z, d, u, rho, mu)
    checks.near(f"{stage}: bed pressure gradient against Di Felice's fixed bed (Re {reynolds[-1]:.0f}, n {eps:.3f})",
                gradient, di_felice, 0.03)
    ergun = 150 * mu * (1 - eps) ** 2 * u / (eps ** 3 * d * d) + 1.75 * rho * (1 - eps) * u * u / (eps ** 3 * d)
    checks.true(f"{stage}: gradient 0 to 15 % below Ergun's", 0.85 < gradient / ergun < 1.0,
                f"({gradient / ergun:.3f} of {ergun:.5g} Pa/m)")
    measured[f"{stage}.pressure_gradient"] = gradient
    if stage == stages[0]:
        checks.true("bed porosity in 0.35 to 0.45", 0.35 <= eps <= 0.45, f"({eps:.3f})")
        measured["porosity"] = eps
    # Steady: the last rows of the stage agree.
    tail = s["fluid.pressure.z_min"][-5:]
    checks.true(f"{stage}: steady", np.ptp(tail) < 0.002 * abs(tail.mean()), f"(spread {np.ptp(tail):.3g} Pa)")
checks.true("five velocities spanning Re 2 to 200", len(reynolds) >= 5 and min(reynolds) <= 2.01 and max(reynolds) >= 199,
            f"({', '.join(f'{r:.0f}' for r in reynolds)})")
# Pressure-driven: the imposed drop, on the curve dp = a U + b U^2 of the stages above,
# gives back the flow that the solver found.
s = harness.series(out, "pressure_driven")
dp = s["fluid.pressure.z_min"][-1] - s["fluid.pressure.z_max"][-1]
weights = 1 / np.array(drops)  # relative residuals: the curve spans two decades
a, b = np.linalg.lstsq(np.column_stack([speeds, np.square(speeds)]) * weights[:, None], np.ones(len(drops)),
                       rcond=None)[0]
expected = (-a + np.sqrt(a * a + 4 * b * dp)) / (2 * b)
inflow, outflow = s["fluid.inflow.z_min"][-1] / area, -s["fluid.inflow.z_max"][-1] / area
checks.near("pressure-driven flow against the velocity-driven curve", inflow, expected, 0.02)
checks.near("pressure-driven: what enters leaves", outflow, inflow, 1e-6)
measured["pressure_driven.superficial_velocity"] = inflow
checks.reference(harness.reference_name(args, "packed_bed"), measured)
checks.finish()
