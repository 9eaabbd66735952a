# A small drained triaxial test. Consolidation: a poured packing of 2 mm grains
# squeezed by all six walls, each held by the coupler's servo at the same compressive
# stress; known answer: each wall's time-averaged stress over the last tenth of the
# stage equals the target within 1 %, whatever the specimen's stiffness (the controller
# measures it as it goes). Shear: the axial walls close at a constant strain rate
# (inertial number 3.7e-4, quasi-static) while the lateral walls stay at the
# confining stress within 1 % after the first 0.5 % of axial strain.
name: triaxial
dem:
  timestep: 1.0e-5
  domain: {min: [0, 0, 0], max: [0.016, 0.016, 0.03]}
  contact: {youngs_modulus: 1.0e7, poisson_ratio: 0.3, restitution: 0.3, friction: 0.3}
  particles:
    - name: grains
      diameter: 0.002
      density: 2720
      count: 450
      region: {min: [0, 0, 0], max: [0.016, 0.016, 0.03]}
      seed: 15485863
coupling:
  interval: 10
stages:
  - {name: pour, duration: 0.1}
  - name: consolidate
    duration: 0.4           # the longest it may take
    servo: {controller: adaptive, target_stress: 20000, max_wall_speed: 0.05, gain: 0.5}
    until: {stress_tolerance: 0.001, kinetic_energy_ratio: 1.0e-7}
  - name: shear
    duration: 0.2           # 10 % axial strain
    servo: {controller: adaptive, target_stress: 20000, max_wall_speed: 0.05, gain: 0.5,
            walls: [x_min, x_max, y_min, y_max]}
    loading: {axis: z, strain_rate: 0.5}
