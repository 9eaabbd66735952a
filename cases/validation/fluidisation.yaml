# Fluidisation: a bed of free 2 mm grains on a screen (the DEM floor, which water
# passes), with upward flow ramped past minimum fluidisation (about 0.04 m/s with this drag law).
# Known answer: once fluidised, the pressure drop across the bed carries the bed's
# buoyant weight, dp A = (rho_p - rho_f) g V_particles.
name: fluidisation
dem:
  timestep: 1.0e-5
  domain: {min: [0, 0, 0], max: [0.02, 0.02, 0.08]}
  contact: {youngs_modulus: 1.0e7, poisson_ratio: 0.3, restitution: 0.3, friction: 0.3}
  particles:
    - name: bed
      diameter: 0.002
      density: 2720
      count: 1000
      region: {min: [0, 0, 0], max: [0.02, 0.02, 0.04]}
      seed: 15485863
fluid:
  solver: native
  domain: {min: [0, 0, -0.01], max: [0.02, 0.02, 0.08]}   # the screen sits at z = 0
  cells: [5, 5, 45]
  timestep: 1.0e-4
  walls: slip
  boundaries:
    z_min: {type: velocity, value: 0.01}
    z_max: {type: pressure, value: 0}
coupling:
  interval: 10
stages:
  - {name: pour, duration: 0.2, fluid: false}
  - {name: flow_10mm_s, duration: 0.1, boundaries: {z_min: {type: velocity, value: 0.01}}}
  - {name: flow_20mm_s, duration: 0.1, boundaries: {z_min: {type: velocity, value: 0.02}}}
  - {name: flow_30mm_s, duration: 0.1, boundaries: {z_min: {type: velocity, value: 0.03}}}
  - {name: flow_45mm_s, duration: 0.15, boundaries: {z_min: {type: velocity, value: 0.045}}}
  - {name: flow_60mm_s, duration: 0.15, boundaries: {z_min: {type: velocity, value: 0.06}}}
  - {name: flow_80mm_s, duration: 0.25, boundaries: {z_min: {type: velocity, value: 0.08}}}
