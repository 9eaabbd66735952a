# Screen: coarse 8 mm and fine 2 mm grains poured together onto the floor, which then
# opens into a screen that holds the coarse grains and lets the fines through; fines
# that fall 4 mm past it are removed and counted. Known answers: no coarse grain is
# lost, every fine grain is either still there or counted as removed (by number and
# by mass), and nothing is removed while the screen is closed.
name: screen
dem:
  timestep: 1.0e-5
  domain: {min: [0, 0, 0], max: [0.03, 0.03, 0.05]}
  contact: {youngs_modulus: 1.0e7, poisson_ratio: 0.3, restitution: 0.3, friction: 0.3}
  particles:
    - {name: coarse, diameter: 0.008, density: 2720, count: 20, seed: 15485863,
       region: {min: [0, 0, 0], max: [0.03, 0.03, 0.05]}}
    - {name: fine, diameter: 0.002, density: 2720, count: 400, seed: 32452843,
       region: {min: [0, 0, 0.01], max: [0.03, 0.03, 0.05]}}
  screen: {face: z_min, holds: [coarse], removal_distance: 0.004}
coupling:
  interval: 20
stages:
  - {name: pour, duration: 0.2}
  - {name: sieve, duration: 0.2, screen: true}
  - {name: closed_again, duration: 0.05}
