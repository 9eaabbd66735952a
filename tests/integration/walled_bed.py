"""The fluid sees the DEM's walls: the packed bed with its side walls a quarter of a fluid
cell in from the fluid domain's sides (where a servo's walls stand once they moved in),
so that every side cell is a quarter beyond them. Known answers: the space beyond the
walls is solid to the fluid, so everything that enters passes through the bed between
the walls: at a prescribed inflow the bed's pressure gradient is Di Felice's fixed-bed
gradient at the superficial velocity Q / A_walls (within 3 %; water passing beside the
bed would lower it), and the fluid's push on the grains balances the pressure drop over
the walls' section, dp A_walls (within 1 %; over the fluid's whole section it would be
1.23 times that)."""
import numpy as np

import harness

args = harness.arguments()
INSET = 0.001  # a quarter of the 4 mm cells
overrides = (f"dem.domain={{min: [{INSET}, {INSET}, 0], max: [{0.02 - INSET}, {0.02 - INSET}, 0.06]}}",
             f"dem.particles[0].region={{min: [{INSET}, {INSET}, 0], max: [{0.02 - INSET}, {0.02 - INSET}, 0.045]}}",
             "dem.particles[0].count=930",
             "stages=[{name: pour, duration: 0.25, fluid: false},"
             " {name: flow, duration: 0.03, integrate: false, boundaries: {z_min: {type: velocity, value: 0.01}}}]")
checks, out = harness.run_scene(args, "cases/validation/packed_bed.yaml", *overrides)

rho, mu, d, g = 1000.0, 1.0e-3, 0.002, 9.81
fluid_area, walls_area = 0.02 ** 2, (0.02 - 2 * INSET) ** 2
z_faces = np.linspace(-0.02, 0.06, 41)
z = 0.5 * (z_faces[1:] + z_faces[:-1])
s = harness.series(out, "flow")
dp = s["fluid.pressure.z_min"][-1] - s["fluid.pressure.z_max"][-1]
drag = s["particles.fluid_force.z"][-1] - rho * g * s["particles.volume"][-1]
checks.near("flow: fluid force on the bed / (dp A_walls)", drag / (dp * walls_area), 1.0, 0.01)
velocity = s["fluid.inflow.z_min"][-1] / walls_area
profile = harness.profiles(out, "flow")
# The layers' porosity over the fluid's section counts the solid beyond the walls; the
# bed's own is of the walls' section.
bed = dict(profile, **{"z.porosity": profile["z.porosity"] * fluid_area / walls_area})
gradient, di_felice, n = harness.fixed_bed_gradient(bed, z, d, velocity, rho, mu)
checks.near(f"flow: the bed's pressure gradient against Di Felice's fixed bed at Q / A_walls (n {n:.3f})",
            gradient, di_felice, 0.03)
checks.finish()
