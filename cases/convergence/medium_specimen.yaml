# The quick specimen's grains and settings in a specimen of 5 x 5 x 7.5 coarse diameters
# (60 x 60 x 90 mm, about five times the quick specimen's 36 coarse grains), for the
# convergence and size studies of docs/convergence.md: the quick specimen's strength
# scatters by 1-2 degrees between runs that should agree, a larger one by less.
# About 5,000 grains at FC 10 %; intact (no seepage) by default, since the stiffness,
# rate and step studies test consolidation and shear: `--set stages[seepage].skip=false` erodes.
# Shear to 8 % axial strain only: at a stiffness number (E/p)^(2/3) of 1,000 and more
# the peak comes at 1-3 % (docs/convergence.md, section a).
# Generated as the quick specimen, grown without gravity in a box of 104 mm.
name: medium_specimen
dem:
  timestep: 4.0e-6
  domain: {min: [0, 0, 0], max: [0.06, 0.06, 0.104]}   # the box the grains are grown in
  contact: {youngs_modulus: 2.0e8, poisson_ratio: 0.3, restitution: 0.3, friction: 0.5, rolling_friction: 0.05}
  particles:
    - name: coarse
      diameter: 0.012
      density: 2720
      fills: {specimen_size: [0.06, 0.06, 0.09], void_ratio: 0.75}
      region: {min: [0, 0, 0], max: [0.06, 0.06, 0.104]}
      seed: 15485863
    - name: fine
      diameter: 0.002
      density: 2720
      fines_content: {of: coarse, mass_fraction: 0.1}
      region: {min: [0, 0, 0], max: [0.06, 0.06, 0.104]}
      seed: 32452843
  screen: {face: z_min, holds: [coarse], removal_distance: 0.006}
  measurement_inset: 0.006   # half a coarse diameter, as the quick specimen
fluid:
  solver: native
  domain: {min: [0, 0, -0.03], max: [0.06, 0.06, 0.12]}   # longer than the specimen along the flow
  # 12 x 12 x 11.5 mm: a cell holds 1.8 coarse grains, as the quick specimen's (the segregated
  # specimens' seepage in docs/convergence.md ran on 6 mm cells, 0.24 of a coarse grain).
  cells: [5, 5, 13]
  timestep: 4.0e-4
  walls: slip
coupling:
  interval: 100
confining_pressures: [100000, 400000]
stages:
  - {name: generate, duration: 0.1, fluid: false, friction: 0, gravity: false,
     grain_growth: {initial_scale: 0.75, duration: 0.06}}
  - name: prepare
    duration: 0.8
    fluid: false
    gravity: false
    servo: {controller: adaptive, walls: [z_max], target_stress: 10000, max_wall_speed: 0.4, gain: 0.5}
    until: {stress_tolerance: 0.01, kinetic_energy_ratio: 1.0e-4}
    dem: {youngs_modulus: 3.2e9, rayleigh_fraction: 0.2}
  - name: seepage
    skip: true
    duration: 0.5
    screen: true
    seepage: {hydraulic_gradient: 3.2, flow_direction: down}
    until_erosion_stops: {rate: 0.01, window: 0.02}
    dem: {youngs_modulus: 3.2e9, rayleigh_fraction: 0.2}
  - name: consolidate
    duration: 0.3
    fluid: false
    servo: {controller: adaptive, target_stress: confining, max_wall_speed: 0.1, gain: 0.5}
    until: {stress_tolerance: 0.005, kinetic_energy_ratio: 1.0e-6}
    dem: {youngs_modulus: 1.28e10, rayleigh_fraction: 0.2}
  - name: shear
    duration: 0.2            # 8 % axial strain at 0.4 /s
    fluid: false
    servo: {controller: adaptive, target_stress: confining, max_wall_speed: 0.3, gain: 0.5,
            walls: [x_min, x_max, y_min, y_max]}
    loading: {axis: z, strain_rate: 0.4}
    dem: {youngs_modulus: 1.28e10, rayleigh_fraction: 0.2}
