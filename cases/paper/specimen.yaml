# One specimen of the reference paper's programme at the paper's scale (see
# ../../../shared/seed: 90 x 90 x 135 mm specimen in a 90 x 90 x 225 mm fluid domain,
# coarse 12 mm and fine 2 mm spheres of 2720 kg/m3, dt_DEM 5e-7 s, dt_CFD 5e-5 s, data
# exchange every 100 DEM steps, 30 s of seepage, 20 s of shear). The paper took about
# 140 h per specimen on 22 cores; this case is the full programme for a machine and a
# week that can afford it. cases/quick is the same sequence at a size that runs in
# minutes. Parameters the paper does not give, chosen here and kept in this file:
# - contacts: Poisson 0.25; restitution 0.3 (in water); friction 0.5; rolling
#   resistance 0.1 (epsd2, the paper's elasto-plastic model). Young's modulus per stage,
#   each at 0.2 of the fine grains' Rayleigh step, as docs/convergence.md measured each
#   stage needs: generation 2e8 Pa (4e-6 s), preparation, confinement and seepage 3.2e9 Pa
#   (1e-6 s; one modulus for the three, so that no stiffer contacts meet the prepared
#   specimen), consolidation and shear at the stiffness number
#   (E/p)^(2/3) = 1,000 of each branch's pressure p: 3.16e9 Pa at 100 kPa (1e-6 s),
#   6.3e9 at 200, 1.26e10 at 400 (5e-7 s, the paper's step). On a specimen of 5 x 5 x 7.5
#   coarse diameters the mean peak friction angle at 1,000 was within 0.3 deg of 2,540
#   and the peak goes with the number, not E or p alone (docs/convergence.md).
# - coarse count: the grains that alone fill the 90 x 90 x 135 mm specimen at a void
#   ratio of 0.75, the same for every fines content (the paper fixes the coarse count).
# - generation and preparation without gravity, so that the fines cannot fall through the
#   coarse skeleton (dropped under gravity they gathered in the bottom third): the grains
#   are placed at random without overlaps at 0.75 of their diameters in the box and
#   grown to full size in 0.06 s without friction (the radius-expansion method of DEM
#   specimens), then the top wall takes
#   them to 10 kPa with the grains' friction on; frictionless, loose fines rattle through
#   the skeleton to the looser packing against the walls. Gravity acts from seepage on.
#   The box (160 mm) is a little taller than the grown specimen at FC 10 %; from `confine`
#   on the side walls move in from the fluid domain's sides, and the fluid sees them.
# - seepage upwards, through the top wall opened into a screen that holds the coarse
#   grains (fines 2 mm past it are removed and counted), in a cell held at the paper's
#   validation confinement of 100 kPa all round (section 2.2): every wall but the screen
#   is taken there in `confine`, without water or gravity, and held through the seepage.
#   docs/erosion.md's map is the evidence, as in cases/quick: downward this skeleton's
#   erosion is gravity's, upward it is the gradient's and lasts at low gradients, as the
#   paper's; confined, the skeleton cannot loosen near the critical gradient. (Until
#   this case took that set-up it flowed down between fixed walls: docs/paper.md keeps
#   that run's table, marked.)
# - seepage: the paper's 30 s at most; it ends once less than 1 % of the initial fines
#   leave per second over 0.5 s (`until_erosion_stops`; upward a shorter window takes the
#   pause after the first fines under the screen for the end).
# - DEM steps (docs/convergence.md, "The DEM step"): seepage and consolidation at 0.4 of
#   the Rayleigh step (the erosion ratio within 3 % of 0.2's on two sizes; a specimen
#   consolidated at 0.4 shears as one consolidated at 0.2); shear at 0.2, since at 0.3-0.4
#   the friction angle rose by 2 deg; nothing past 0.5, where a shear blew up.
# - shear: 0.4 /s for 0.5 s, i.e. 20 % axial strain (inertial number 7.9e-4 at 100 kPa,
#   below the quasi-static 1e-3; the paper sheared at 0.01 /s for 20 s; on the quick
#   specimen 1.6 /s moved the peak by 0.2 degree from 0.4 /s, docs/convergence.md).
name: paper_specimen
dem:
  timestep: 4.0e-6
  domain: {min: [0, 0, 0], max: [0.09, 0.09, 0.16]}   # the box the grains are grown in
  contact: {youngs_modulus: 2.0e8, poisson_ratio: 0.25, restitution: 0.3, friction: 0.5, rolling_friction: 0.1}
  particles:
    - name: coarse
      diameter: 0.012
      density: 2720
      fills: {specimen_size: [0.09, 0.09, 0.135], void_ratio: 0.75}
      region: {min: [0, 0, 0], max: [0.09, 0.09, 0.16]}
      seed: 15485863
    - name: fine
      diameter: 0.002
      density: 2720
      fines_content: {of: coarse, mass_fraction: 0.3}
      region: {min: [0, 0, 0], max: [0.09, 0.09, 0.16]}
      seed: 32452843
  # Removed one fine diameter past the screen: upward, a fine that passed it can hover
  # in the fluid cell that straddles the screen (that cell's porosity is the specimen
  # top's), and would only be counted when the next stage closes the screen.
  screen: {face: z_max, holds: [coarse], removal_distance: 0.002}
  measurement_inset: 0.012   # one coarse diameter
fluid:
  solver: native
  domain: {min: [0, 0, -0.045], max: [0.09, 0.09, 0.18]}   # 225 mm along the flow
  cells: [6, 6, 15]          # 15 mm cells: 1.25 coarse diameters
  timestep: 5.0e-5
  walls: slip
coupling:
  interval: 100
confining_pressures: [100000, 200000, 400000]
stages:
  - {name: generate, duration: 0.1, fluid: false, friction: 0, gravity: false,
     grain_growth: {initial_scale: 0.75, duration: 0.06}}
  - name: prepare
    duration: 1.0
    fluid: false
    gravity: false
    servo: {controller: adaptive, walls: [z_max], target_stress: 10000, max_wall_speed: 0.4, gain: 0.5}
    until: {stress_tolerance: 0.01, kinetic_energy_ratio: 1.0e-4}
    dem: {youngs_modulus: 3.2e9, rayleigh_fraction: 0.2}
  - name: confine
    duration: 1.0
    fluid: false
    gravity: false            # as the preparation: dry under gravity, the fines would fall
    servo: {controller: adaptive, walls: [x_min, x_max, y_min, y_max, z_min], target_stress: 100000, max_wall_speed: 0.1}
    until: {stress_tolerance: 0.01, kinetic_energy_ratio: 1.0e-5}
    dem: {youngs_modulus: 3.2e9, rayleigh_fraction: 0.2}
  - name: seepage
    duration: 30
    output_interval: 0.01
    snapshot_interval: 2.5    # ParaView snapshots (results.xmf)
    screen: true
    seepage: {hydraulic_gradient: 3.2, flow_direction: up}
    servo: {controller: adaptive, walls: [x_min, x_max, y_min, y_max, z_min], target_stress: 100000, max_wall_speed: 0.1}
    until_erosion_stops: {rate: 0.01, window: 0.5}
    dem: {youngs_modulus: 3.2e9, rayleigh_fraction: 0.4}
  - name: consolidate
    duration: 2.0
    fluid: false
    servo: {controller: adaptive, target_stress: confining, max_wall_speed: 0.05, gain: 0.5}
    until: {stress_tolerance: 0.005, kinetic_energy_ratio: 1.0e-6}
    dem: {stiffness_number: 1000, rayleigh_fraction: 0.4}
  - name: shear
    duration: 0.5
    output_interval: 0.0025
    fluid: false
    servo: {controller: adaptive, target_stress: confining, max_wall_speed: 0.05, gain: 0.5,
            walls: [x_min, x_max, y_min, y_max]}
    loading: {axis: z, strain_rate: 0.4}
    dem: {stiffness_number: 1000, rayleigh_fraction: 0.2}
