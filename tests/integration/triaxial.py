"""A small drained triaxial test. Consolidation: the coupler's servo holds all six walls
at the target stress; each wall's mean stress over the last tenth of the stage is within
1 % of it. Shear at a constant axial strain rate: the lateral walls stay within 1 % of
the confining stress after the first 0.5 % of axial strain, the deviatoric stress
builds up, and the mobilised friction angle is one of frictional spheres."""
import numpy as np
import harness

args = harness.arguments()
checks, out = harness.run_scene(args, "cases/validation/triaxial.yaml")

target = 20000.0
walls = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"]
pour = harness.series(out, "pour")
s = harness.series(out, "consolidate")
tail = slice(len(s["time"]) - len(s["time"]) // 10, None)
for w in walls:
    checks.near(f"{w}: mean stress over the last tenth [Pa]", s[f"servo.{w}.stress"][tail].mean(), target, 0.01)
    checks.true(f"{w}: steady at the end", s[f"servo.{w}.stress"][tail].std() < 0.01 * target,
                f"(spread {s[f'servo.{w}.stress'][tail].std():.3g} Pa)")
# Before the servo the walls carried almost nothing (the floor: the grains' weight).
largest_force = max(abs(pour[f"dem.wall_force.{w}.{w[0]}"][-1]) for w in walls)
checks.true("before the servo the walls carried almost nothing", largest_force < 0.05 * target * 0.016 * 0.016,
            f"(largest wall force {largest_force:.3g} N)")
# The specimen got denser: the walls closed in.
size = [s[f"dem.wall_position.{a}_max"][-1] - s[f"dem.wall_position.{a}_min"][-1] for a in "xyz"]
volume = np.prod(size)
void_ratio = volume / s["particles.volume"][-1] - 1
initial_void_ratio = 0.016 * 0.016 * 0.03 / s["particles.volume"][-1] - 1
checks.true("walls closed in", void_ratio < initial_void_ratio - 0.05,
            f"(void ratio of the wall box {initial_void_ratio:.3f} -> {void_ratio:.3f})")
ke_ratio = s["dem.kinetic_energy"][-1] / (target * s["dem.solid_volume"][-1])
checks.true("at rest at the end: kinetic energy ratio below the stage's 1e-7", ke_ratio <= 1e-7, f"({ke_ratio:.2e})")
checks.true("summary lists the stages in the order they ran",
            list(harness.summary(out)["stages"]) == ["pour", "consolidate", "shear"], f"({list(harness.summary(out)['stages'])})")
stage = harness.summary(out)["stages"]["consolidate"]
checks.true("consolidation ended by its rule, before its 0.4 s", stage["ended_by"] == "until" and stage["steps"] < 40000,
            f"({stage['ended_by']} after {stage['steps']} steps)")
checks.true("every wall within 0.1 % when it ended", max(abs(s[f"servo.{w}.stress_error"][-1]) for w in walls) <= 1e-3)
# The specimen measure counts only the parts of grains inside the walls (the grains
# press into them by their contact overlap), so it is a little above the plain ratio.
checks.near("void ratio from the specimen measures", s["specimen.void_ratio"][-1], void_ratio, 0.01)
checks.true("looser against the walls: the whole box's void ratio exceeds the inner region's",
            s["specimen.void_ratio"][-1] > s["specimen.void_ratio_measured"][-1],
            f"({s['specimen.void_ratio'][-1]:.3f} vs {s['specimen.void_ratio_measured'][-1]:.3f})")
z = s["dem.contacts.coordination_number"][-1]
checks.true("coordination number of a jammed packing of frictional spheres (4 to 6.5)", 4 < z < 6.5, f"({z:.2f})")
strong = s["dem.contacts.grains-grains.strong"][-1]
checks.true("strong contacts (above the mean normal force) are a minority, 25 to 45 %",
            0.25 < strong / s["dem.contacts.count"][-1] < 0.45, f"({strong / s['dem.contacts.count'][-1]:.1%})")

shear = harness.series(out, "shear")
strain = shear["triaxial.axial_strain"]
checks.near("axial strain reached (10 % at 0.5 /s for 0.2 s, true strain rate)", strain[-1], 1 - np.exp(-0.1), 0.02)
loaded = strain > 0.005
for w in walls[:4]:
    error = np.abs(shear[f"servo.{w}.stress_error"][loaded]).max()
    checks.true(f"{w}: within 1 % of the confining stress after 0.5 % strain", error < 0.01, f"(largest error {error:.2%})")
q = shear["triaxial.deviatoric_stress"]
phi = shear["triaxial.friction_angle"]
peak = int(np.argmax(q))
# This loose packing (void ratio 0.7) hardens: the largest q comes at the end.
checks.true("deviatoric stress builds up", q[peak] > 0.5 * target and q[len(q) // 4] > 0.2 * target,
            f"(largest q {q[peak]:.0f} Pa at {strain[peak]:.2%})")
checks.true("friction angle at the largest q of frictional spheres (15 to 40 degrees)", 15 < phi[peak] < 40,
            f"({phi[peak]:.1f} deg)")
inertial = 0.5 * 0.002 / np.sqrt(shear["triaxial.mean_stress"][loaded].min() / 2720)
checks.true("quasi-static: inertial number below 1e-3", inertial < 1e-3, f"({inertial:.2e})")
summary = harness.summary(out)["stages"]["shear"]["triaxial"]
checks.near("summary's peak deviatoric stress is the series' largest", summary["peak_deviatoric_stress"], q[peak], 1e-9)
checks.reference("triaxial", {"void_ratio": void_ratio, "friction_angle_at_largest_q": phi[peak],
                              "volumetric_strain_end": shear["triaxial.volumetric_strain"][-1], "coordination_number": z})
checks.finish()
