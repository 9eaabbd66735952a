# Packed bed: a random packing of 2 mm spheres, poured and then held fixed, with water
# pushed up through it at five superficial velocities (particle Reynolds numbers
# rho d U / mu = 2 to 200). Known answers: at steady state the pressure drop times the
# cross-section equals the total fluid force on the particles less their buoyancy
# (slip walls, so no wall shear), and the pressure gradient in the bed follows Ergun.
# A last stage drives the flow by a pressure difference instead of an inflow.
name: packed_bed
dem:
  timestep: 1.0e-5
  domain: {min: [0, 0, 0], max: [0.02, 0.02, 0.06]}
  contact: {youngs_modulus: 1.0e7, poisson_ratio: 0.3, restitution: 0.3, friction: 0.1}   # low friction packs denser
  particles:
    - name: bed
      diameter: 0.002
      density: 2720
      count: 1150
      region: {min: [0, 0, 0], max: [0.02, 0.02, 0.045]}
      seed: 15485863
fluid:
  solver: native
  domain: {min: [0, 0, -0.02], max: [0.02, 0.02, 0.06]}   # clear fluid below the bed
  cells: [5, 5, 40]
  timestep: 1.0e-4
  walls: slip
  boundaries:
    z_min: {type: velocity, value: 0.001}
    z_max: {type: pressure, value: 0}
coupling:
  interval: 10
stages:
  - {name: pour, duration: 0.25, fluid: false}
  - {name: flow_re2, duration: 0.03, integrate: false, boundaries: {z_min: {type: velocity, value: 0.001}}}
  - {name: flow_re6, duration: 0.03, integrate: false, boundaries: {z_min: {type: velocity, value: 0.003}}}
  - {name: flow_re20, duration: 0.03, integrate: false, boundaries: {z_min: {type: velocity, value: 0.01}}}
  # Driven by a pressure difference instead (a hydraulic gradient of about 40 / (rho g L)),
  # next to the stage it resembles so the fluid column need not slow down much: the
  # flow must lie on the drop-velocity curve of the velocity-driven stages.
  - {name: pressure_driven, duration: 0.04, integrate: false, boundaries: {z_min: {type: pressure, value: 40}}}
  - {name: flow_re60, duration: 0.03, integrate: false, boundaries: {z_min: {type: velocity, value: 0.03}}}
  - {name: flow_re200, duration: 0.03, integrate: false, boundaries: {z_min: {type: velocity, value: 0.1}}}
