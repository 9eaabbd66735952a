# Fine settling: one 100 um grain (fine sand) released from rest in still water in a
# 1 x 1 x 6 cm column. Known answer: the terminal velocity of the drag law at porosity 1,
# (rho_p - rho_f) g V = K(U_t) U_t, about 7.7 mm/s (Re_p about 0.8: near Stokes' law,
# 9.4 mm/s, which the Di Felice law departs from by its Re^-1/2 term). LIGGGHTS's own
# neighbour bins for this box would be 2e8 (880 MB); dem_proc's are 126.
name: fine_settling
dem:
  timestep: 5.0e-7          # 0.11 of the grain's Rayleigh step at E = 1e7 Pa
  domain: {min: [0, 0, 0], max: [0.01, 0.01, 0.06]}
  gravity: [0, 0, -9.81]
  contact: {youngs_modulus: 1.0e7, poisson_ratio: 0.3, restitution: 0.5, friction: 0.5}
  particles:
    - {name: grain, diameter: 1.0e-4, density: 2720, positions: [[0.005, 0.005, 0.055]]}
fluid:
  solver: native
  density: 1000
  viscosity: 1.0e-3
  cells: [2, 2, 12]         # 5 mm cells
  timestep: 1.0e-4
  drag: di_felice
  force_treatment: implicit
  boundaries:
    z_max: {type: pressure, value: 0}
coupling:
  interval: 100             # DEM steps per exchange (5e-5 s)
stages:
  - {name: settle, duration: 0.02, output_interval: 2.5e-4}   # about 15 relaxation times
