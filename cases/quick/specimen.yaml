# One gap-graded specimen through the paper's whole programme, reduced to run in
# about ten minutes on one core: generate, prepare, confine, seepage (erosion up through the top screen),
# then at 100, 200 and 400 kPa isotropic consolidation and drained triaxial shear.
# The grains are the paper's (coarse 12 mm, fine 2 mm, 2720 kg/m3); the specimen is
# 3 x 3 x 4 coarse diameters instead of 7.5 x 7.5 x 11, and every stage is shorter.
# Parameters the paper does not give, chosen here:
# - contacts: Poisson 0.3, restitution 0.3 (grains in water), friction 0.5, rolling
#   resistance 0.05 (epsd2); Young's modulus per stage, each at 0.2 of the fine grains'
#   Rayleigh step (docs/convergence.md measured what each stage needs on this specimen):
#   generation 2e8 Pa (4e-6 s; grains growing apart), preparation, confinement and
#   seepage 3.2e9 Pa (1e-6 s; one modulus for the three, so that no stiffer contacts meet
#   the prepared specimen; downward between fixed walls the erosion ratio was 13 % lower at
#   2e8 Pa and not shown converged), consolidation and shear 1.28e10 Pa (5e-7 s, as the
#   paper's step; below a stiffness number (E/p)^(2/3) of 1,000 every factor 4 moved the
#   peak friction angle by 2.3-4 degrees). One modulus for every branch, as docs/programme.md's
#   table was measured; `dem: {stiffness_number: 1000, rayleigh_fraction: 0.2}` (as
#   cases/paper) would run the 100 and 200 kPa branches at 2 and 1.4 times the step.
# - its strength is of a specimen three grains wide: 6 degrees above that of 5 x 5 x 7.5
#   coarse diameters at the same settings (docs/convergence.md).
# - generation and preparation without gravity, so that the fines cannot fall through the
#   coarse skeleton (dropped under gravity, as this case did before, they gathered in the
#   bottom third): the grains are placed at random without overlaps at 0.75 of their
#   diameters in the 36 x 36 x 56 mm box and grown to full size in 0.06 s without
#   friction (the radius-expansion method of DEM specimens of gap-graded soils), then the
#   top wall takes them to 10 kPa with the grains' friction on (frictionless, loose fines
#   rattle through the skeleton to where it leaves them room). The box is about the
#   grown specimen's height at FC 10 and 20 %. Gravity acts from seepage on.
# - seepage upwards (the paper does not say), with the top wall as the screen, in a cell
#   held at 100 kPa all round (the paper's validation confinement, section 2.2): every wall
#   but the screen is taken there by its servo in `confine`, without water or gravity, and
#   held there through the seepage; the fluid sees the walls. The map of docs/erosion.md
#   is the evidence: flowing down, the erosion of this open skeleton is gravity's (it is
#   the same with the water standing as at i = 3.2, at every contact level); flowing up,
#   the fines must be lifted, and the erosion rises with the gradient and lasts at low
#   gradients, as the paper's does; confined, a skeleton near the critical gradient
#   (about 0.9) cannot loosen and let the fines go (up at i = 0.8: 0.025 confined, 0.115
#   between fixed walls).
# - the fines' contacts are the coarse grains' (the same mineral: nothing says they
#   differ); the map shows they set the erosion's level (up at i = 3.2, 0.99 without
#   friction and rolling resistance, 0.54 at half, 0.40 at these), so they are a result's
#   parameter, shown, not tuned to the paper.
name: quick_specimen
dem:
  timestep: 4.0e-6
  domain: {min: [0, 0, 0], max: [0.036, 0.036, 0.056]}   # the box the grains are grown in
  contact: {youngs_modulus: 2.0e8, poisson_ratio: 0.3, restitution: 0.3, friction: 0.5, rolling_friction: 0.05}
  particles:
    - name: coarse
      diameter: 0.012
      density: 2720
      # The same coarse count whatever the fines content: the number that fills the
      # 36 x 36 x 48 mm specimen alone at a void ratio of 0.75.
      fills: {specimen_size: [0.036, 0.036, 0.048], void_ratio: 0.75}
      region: {min: [0, 0, 0], max: [0.036, 0.036, 0.056]}
      seed: 15485863
    - name: fine
      diameter: 0.002
      density: 2720
      fines_content: {of: coarse, mass_fraction: 0.1}
      region: {min: [0, 0, 0], max: [0.036, 0.036, 0.056]}
      seed: 32452843
  # Removed one fine diameter past the screen: upward, a fine that passed it can hover
  # in the fluid cell that straddles the screen (that cell's porosity is the specimen
  # top's), and would only be counted when the next stage closes the screen.
  screen: {face: z_max, holds: [coarse], removal_distance: 0.002}
  measurement_inset: 0.006   # half a coarse diameter: the specimen is only 3 wide
fluid:
  solver: native
  # Longer than the specimen along the flow, as in the paper (225 mm around 135 mm).
  domain: {min: [0, 0, -0.016], max: [0.036, 0.036, 0.064]}
  cells: [3, 3, 7]           # 12 x 12 x 11.4 mm: a cell holds 1.8 coarse grains' volume, as the paper case's 15 mm cells
  timestep: 4.0e-4
  walls: slip
coupling:
  interval: 100
confining_pressures: [100000, 200000, 400000]   # the paper's
stages:
  - name: generate
    duration: 0.1
    fluid: false
    friction: 0
    gravity: false
    grain_growth: {initial_scale: 0.75, duration: 0.06}
  - name: prepare
    duration: 0.4
    fluid: false
    gravity: false
    servo: {controller: adaptive, walls: [z_max], target_stress: 10000, max_wall_speed: 0.4, gain: 0.5}
    until: {stress_tolerance: 0.01, kinetic_energy_ratio: 1.0e-4}
    dem: {youngs_modulus: 3.2e9, rayleigh_fraction: 0.2}
  - name: confine
    duration: 0.3
    fluid: false
    gravity: false            # as the preparation: dry under gravity, the fines would fall
    servo: {controller: adaptive, walls: [x_min, x_max, y_min, y_max, z_min], target_stress: 100000, max_wall_speed: 0.1}
    until: {stress_tolerance: 0.01, kinetic_energy_ratio: 1.0e-5}
    dem: {youngs_modulus: 3.2e9, rayleigh_fraction: 0.2}
  - name: seepage
    # Upward the erosion is still rising after 1 s at i = 0.8 and ends within about 0.3 s
    # at 3.2; no end rule (it takes the pause after the first fines under the screen).
    duration: 0.6
    snapshot_interval: 0.05   # ParaView snapshots (results.xmf) every 0.05 s of seepage
    screen: true
    seepage: {hydraulic_gradient: 3.2, flow_direction: up}
    servo: {controller: adaptive, walls: [x_min, x_max, y_min, y_max, z_min], target_stress: 100000, max_wall_speed: 0.1}
    dem: {youngs_modulus: 3.2e9, rayleigh_fraction: 0.2}
  - name: consolidate
    duration: 0.3
    fluid: false
    servo: {controller: adaptive, target_stress: confining, max_wall_speed: 0.1, gain: 0.5}
    until: {stress_tolerance: 0.005, kinetic_energy_ratio: 1.0e-6}
    dem: {youngs_modulus: 1.28e10, rayleigh_fraction: 0.2}
  - name: shear
    duration: 0.375         # 15 % axial strain at 0.4 /s (inertial number 7.9e-4 at 100 kPa)
    fluid: false
    # Fast side walls: after the peak, slips in the specimen unload them within an interval.
    servo: {controller: adaptive, target_stress: confining, max_wall_speed: 0.3, gain: 0.5,
            walls: [x_min, x_max, y_min, y_max]}
    loading: {axis: z, strain_rate: 0.4}
    dem: {youngs_modulus: 1.28e10, rayleigh_fraction: 0.2}
