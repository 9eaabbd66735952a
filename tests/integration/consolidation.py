"""Consolidation: the coupler's servo holds all six walls at the target stress; each
wall's mean stress over the last tenth of the stage is within 1 % of it."""
import numpy as np
import harness

args = harness.arguments()
checks, out = harness.run_scene(args, "cases/validation/consolidation.yaml")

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
checks.true("at rest at the end", s["dem.kinetic_energy"][-1] < 1e-9, f"({s['dem.kinetic_energy'][-1]:.2e} J)")
checks.reference("consolidation", {"void_ratio": void_ratio}, 0.01)
checks.finish()
