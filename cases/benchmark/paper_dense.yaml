# DEM throughput scene (scripts/benchmark.sh --dense): the paper's dense 90 x 90 x
# 135 mm specimen at 20 % fines (690 coarse grains of 12 mm, 37,260 fines of 2 mm; see
# cases/paper/specimen.yaml), with the quick specimen's contact stiffness and DEM step
# (E = 2e8 Pa, 4e-6 s) so that it is generated and prepared in under two hours on one
# core; the paper's E = 1e10 Pa at 5e-7 s would take 8 times as many steps for the same
# packing. The top wall, starting 0.4 m up at 0.4 m/s, does not reach the grains within
# the 0.4 s of preparation: they settle under their own weight into a dense packing
# (coordination number 4.4, mean height 50 mm), which is what a throughput needs; the
# paper's 10 kPa preparation is cases/paper/specimen.yaml's. Then 0.05 s of seepage at
# the paper's gradient and interval, and 0.05 s held without fluid: the stages whose
# cost per particle-step is measured, coupled and with LIGGGHTS alone from the same
# checkpoints (scripts/bench_coupling_overhead.py --from-stage, docs/cost.md).
name: paper_dense
dem:
  timestep: 4.0e-6
  domain: {min: [0, 0, 0], max: [0.09, 0.09, 0.4]}   # tall: room to place the grains loose
  contact: {youngs_modulus: 2.0e8, poisson_ratio: 0.3, restitution: 0.3, friction: 0.5, rolling_friction: 0.05}
  particles:
    - name: coarse
      diameter: 0.012
      density: 2720
      fills: {specimen_size: [0.09, 0.09, 0.135], void_ratio: 0.75}
      region: {min: [0, 0, 0], max: [0.09, 0.09, 0.4]}
      seed: 15485863
    - name: fine
      diameter: 0.002
      density: 2720
      fines_content: {of: coarse, mass_fraction: 0.2}
      region: {min: [0, 0, 0], max: [0.09, 0.09, 0.4]}
      seed: 32452843
  screen: {face: z_min, holds: [coarse], removal_distance: 0.006}
  measurement_inset: 0.012
fluid:
  solver: native
  domain: {min: [0, 0, -0.045], max: [0.09, 0.09, 0.18]}
  cells: [6, 6, 15]
  timestep: 4.0e-4
  walls: slip
coupling:
  interval: 100
stages:
  - {name: generate, duration: 0.35, fluid: false, friction: 0}
  - name: prepare
    duration: 0.4
    fluid: false
    friction: 0
    servo: {controller: adaptive, walls: [z_max], target_stress: 10000, max_wall_speed: 0.4, gain: 0.5}
    until: {stress_tolerance: 0.01, kinetic_energy_ratio: 1.0e-4}
  - name: seepage
    duration: 0.05
    screen: true
    seepage: {hydraulic_gradient: 3.2, flow_direction: down}
  - {name: hold, duration: 0.05, fluid: false}
