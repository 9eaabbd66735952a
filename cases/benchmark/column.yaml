# Fluid-solver timing scene: a 90 x 90 x 225 mm column (the paper's specimen width) of
# 20,000 grains of 3.6 mm, placed at random through its height (a solid fraction of 0.27)
# and settling through still water in 5 mm fluid cells (18 x 18 x 45 = 14,580 cells). Only the time per coupling
# interval is of interest here (scripts/bench_solvers.py); the physics is checked in
# cases/validation.
name: column
dem:
  timestep: 2.0e-5
  domain: {min: [0, 0, 0], max: [0.09, 0.09, 0.225]}
  contact: {youngs_modulus: 1.0e7, poisson_ratio: 0.3, restitution: 0.3, friction: 0.3}
  particles:
    - name: grains
      diameter: 0.0036
      density: 2650
      count: 20000
      region: {min: [0, 0, 0], max: [0.09, 0.09, 0.225]}
      seed: 20261214
fluid:
  solver: native
  cells: [18, 18, 45]
  timestep: 2.0e-4
  walls: slip
  boundaries:
    z_max: {type: pressure, value: 0}
coupling:
  interval: 10
stages:
  - {name: settle, duration: 0.04, output_interval: 0.01}
