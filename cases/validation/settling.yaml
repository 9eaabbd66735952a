# Settling: one 2 mm grain released from rest in still water in a wide column.
# Known answer: the terminal velocity from the same drag law at porosity 1,
# (rho_p - rho_f) g V = K(U_t) U_t, about 0.25 m/s (Re_p about 500).
name: settling
dem:
  timestep: 1.0e-5          # 0.11 of the Rayleigh step of the grain at E = 1e7 Pa
  domain: {min: [0, 0, 0], max: [0.03, 0.03, 0.15]}
  gravity: [0, 0, -9.81]
  contact:
    youngs_modulus: 1.0e7   # soft: only the grain's flight matters here
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
  particles:
    - {name: grain, diameter: 0.002, density: 2720, positions: [[0.015, 0.015, 0.14]]}
fluid:
  solver: native
  density: 1000
  viscosity: 1.0e-3
  cells: [6, 6, 30]         # 5 mm cells: 30 grain volumes per cell
  timestep: 1.0e-4
  drag: di_felice
  force_treatment: implicit
  boundaries:
    z_max: {type: pressure, value: 0}
coupling:
  interval: 10              # DEM steps per exchange (1e-4 s)
stages:
  - {name: settle, duration: 0.35, output_interval: 0.005}
