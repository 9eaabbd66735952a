"""Fluidisation, all six flow stages: the bed's buoyant weight is carried by the fluid
and the walls together within 1 % in every stage; below minimum fluidisation the bed's
core gradient follows Di Felice's fixed-bed law within 3 % and the bed does not move;
the onset, where the fixed-bed drop reaches the weight, lies between the last packed
stage (30 mm/s) and the first fluidised one (45 mm/s), as does the onset Di Felice's law
predicts at the bed's porosity; above it the drop carries the buoyant weight (within 4 %
just past the onset, where grains still land on the screen, and 2 % at 80 mm/s) and the
bed expands with every velocity step."""
import numpy as np
import harness

args = harness.arguments()
checks, out = harness.run_scene(args, "cases/validation/fluidisation.yaml")

rho, rho_p, mu, d, g, area = 1000.0, 2720.0, 1.0e-3, 0.002, 9.81, 0.02 * 0.02
z_faces = np.linspace(-0.01, 0.08, 46)
z = 0.5 * (z_faces[1:] + z_faces[:-1])
packed_stages = {"flow_10mm_s": 0.01, "flow_20mm_s": 0.02, "flow_30mm_s": 0.03}
fluidised_stages = {"flow_45mm_s": 0.045, "flow_60mm_s": 0.06, "flow_80mm_s": 0.08}
walls = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"]


def stage_means(stage):
    """Over the second half of a stage: dp A and the walls' share as fractions of the
    bed's buoyant weight, and the bed's mean height."""
    s = harness.series(out, stage)
    half = slice(len(s["time"]) // 2, None)
    weight = (rho_p - rho) * g * s["particles.volume"][-1]
    dp = (s["fluid.pressure.z_min"][half] - s["fluid.pressure.z_max"][half]).mean()
    # dem.wall_force is what the grains push on a wall; the walls push back as much.
    on_walls = sum(s[f"dem.wall_force.{w}.z"][half].mean() for w in walls)
    return dp * area / weight, -on_walls / weight, s["particles.mean_z"][half].mean()


measured, fractions, heights = {}, {}, {}
for stage in [*packed_stages, *fluidised_stages]:
    fluid_share, wall_share, heights[stage] = stage_means(stage)
    fractions[stage] = fluid_share
    checks.near(f"{stage}: fluid and walls carry the buoyant weight", fluid_share + wall_share, 1.0, 0.01)
    measured[f"{stage}.supported_fraction"] = fluid_share
    measured[f"{stage}.mean_height"] = heights[stage]

for stage, u in packed_stages.items():
    gradient, di_felice, n = harness.fixed_bed_gradient(harness.profiles(out, stage), z, d, u, rho, mu)
    checks.near(f"{stage}: packed bed's core gradient against Di Felice's fixed bed (n {n:.3f})", gradient, di_felice, 0.03)
packed_heights = np.array([heights[s] for s in packed_stages])
checks.true("packed stages: the bed does not move (heights within 0.5 %)",
            np.ptp(packed_heights) < 0.005 * packed_heights.mean(), f"({packed_heights * 1e3} mm)")

# The onset from the packed stages: the drop on dp = a U + b U^2 reaches the weight.
speeds = np.array(list(packed_stages.values()))
a, b = np.linalg.lstsq(np.column_stack([speeds, speeds ** 2]), [fractions[s] for s in packed_stages], rcond=None)[0]
onset = (-a + np.sqrt(a * a + 4 * b)) / (2 * b)
checks.true("onset of fluidisation between 30 and 45 mm/s", 0.03 < onset < 0.045, f"({onset * 1e3:.1f} mm/s)")
_, _, bed_porosity = harness.fixed_bed_gradient(harness.profiles(out, "flow_10mm_s"), z, d, 0.01, rho, mu)
buoyant_weight_per_volume = (1 - bed_porosity) * (rho_p - rho) * g
grain_volume = np.pi * d ** 3 / 6
predicted_onset = harness.bisect(lambda u: (1 - bed_porosity) / grain_volume * harness.di_felice_total_force(
    d, bed_porosity, u / bed_porosity, rho, mu) - buoyant_weight_per_volume, 1e-4, 1.0)
checks.true("Di Felice's onset at the bed's porosity also between 30 and 45 mm/s", 0.03 < predicted_onset < 0.045,
            f"({predicted_onset * 1e3:.1f} mm/s at n {bed_porosity:.3f}; the packed stages' {onset * 1e3:.1f})")
measured["onset_velocity"] = onset

for stage in fluidised_stages:
    tolerance = 0.02 if stage == "flow_80mm_s" else 0.04
    checks.near(f"{stage}: fluidised, dp A / buoyant weight", fractions[stage], 1.0, tolerance)
rising = [heights[s] for s in ["flow_30mm_s", *fluidised_stages]]
checks.true("the fluidised bed expands with every velocity step", all(np.diff(rising) > 0.02 * rising[0]),
            f"(mean height {', '.join(f'{h * 1e3:.2f}' for h in rising)} mm)")
checks.reference(harness.reference_name(args, "fluidisation"), measured)
checks.finish()
