# Consolidation: a poured packing of 2 mm grains squeezed by all six walls, each held
# by the coupler's servo at the same compressive stress. Known answer: each wall's
# time-averaged stress over the last tenth of the stage equals the target within 1 %,
# whatever the specimen's stiffness (the controller measures it as it goes).
name: consolidation
dem:
  timestep: 1.0e-5
  domain: {min: [0, 0, 0], max: [0.016, 0.016, 0.03]}
  contact: {youngs_modulus: 1.0e7, poisson_ratio: 0.3, restitution: 0.3, friction: 0.3}
  particles:
    - name: grains
      diameter: 0.002
      density: 2720
      count: 700
      region: {min: [0, 0, 0], max: [0.016, 0.016, 0.03]}
      seed: 15485863
coupling:
  interval: 10
stages:
  - {name: pour, duration: 0.1}
  - name: consolidate
    duration: 0.4
    servo: {controller: adaptive, target_stress: 20000, max_wall_speed: 0.05, gain: 0.5}
