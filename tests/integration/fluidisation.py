"""Fluidisation: above minimum fluidisation the pressure drop across the bed carries
its buoyant weight within 3 %; below it, it carries clearly less."""
import numpy as np
import harness

args = harness.arguments()
checks, out = harness.run_scene(args, "cases/validation/fluidisation.yaml")

rho, rho_p, g, area = 1000.0, 2720.0, 9.81, 0.02 * 0.02


def supported_fraction(stage):
    """Mean dp A / buoyant weight over the second half of a stage, and the bed height."""
    s = harness.series(out, stage)
    half = slice(len(s["time"]) // 2, None)
    dp = s["fluid.pressure.z_min"][half] - s["fluid.pressure.z_max"][half]
    weight = (rho_p - rho) * g * s["particles.volume"][-1]
    return (dp * area).mean() / weight, s["particles.mean_z"][half].mean()


packed, packed_height = supported_fraction("flow_10mm_s")
fluidised, fluid_height = supported_fraction("flow_80mm_s")
checks.near("fluidised: dp A / buoyant weight", fluidised, 1.0, 0.03)
checks.true("packed (10 mm/s): the bed carries part of its weight", packed < 0.5, f"({packed:.3f})")
checks.true("fluidised bed has expanded", fluid_height > 1.2 * packed_height,
            f"(mean height {packed_height * 1e3:.1f} -> {fluid_height * 1e3:.1f} mm)")
checks.reference(harness.reference_name(args, "fluidisation"), {"supported_fraction_80mm_s": fluidised, "mean_height_80mm_s": fluid_height}, 0.03)
checks.finish()
