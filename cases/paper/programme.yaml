# The paper's nine eroded specimens (fines content 10, 20, 30 % x hydraulic gradient
# 0.8, 1.6, 3.2) and the three before erosion, each consolidated and sheared at 100,
# 200 and 400 kPa:  cfddem campaign cases/paper/ --jobs N
case: specimen.yaml
specimens:
  - {name: FC10_before, set: {"dem.particles[1].fines_content.mass_fraction": 0.1, "stages[seepage].skip": true}}
  - {name: FC10_i0.8, set: {"dem.particles[1].fines_content.mass_fraction": 0.1, "stages[seepage].seepage.hydraulic_gradient": 0.8}}
  - {name: FC10_i1.6, set: {"dem.particles[1].fines_content.mass_fraction": 0.1, "stages[seepage].seepage.hydraulic_gradient": 1.6}}
  - {name: FC10_i3.2, set: {"dem.particles[1].fines_content.mass_fraction": 0.1, "stages[seepage].seepage.hydraulic_gradient": 3.2}}
  - {name: FC20_before, set: {"dem.particles[1].fines_content.mass_fraction": 0.2, "stages[seepage].skip": true}}
  - {name: FC20_i0.8, set: {"dem.particles[1].fines_content.mass_fraction": 0.2, "stages[seepage].seepage.hydraulic_gradient": 0.8}}
  - {name: FC20_i1.6, set: {"dem.particles[1].fines_content.mass_fraction": 0.2, "stages[seepage].seepage.hydraulic_gradient": 1.6}}
  - {name: FC20_i3.2, set: {"dem.particles[1].fines_content.mass_fraction": 0.2, "stages[seepage].seepage.hydraulic_gradient": 3.2}}
  - {name: FC30_before, set: {"dem.particles[1].fines_content.mass_fraction": 0.3, "stages[seepage].skip": true}}
  - {name: FC30_i0.8, set: {"dem.particles[1].fines_content.mass_fraction": 0.3, "stages[seepage].seepage.hydraulic_gradient": 0.8}}
  - {name: FC30_i1.6, set: {"dem.particles[1].fines_content.mass_fraction": 0.3, "stages[seepage].seepage.hydraulic_gradient": 1.6}}
  - {name: FC30_i3.2, set: {"dem.particles[1].fines_content.mass_fraction": 0.3, "stages[seepage].seepage.hydraulic_gradient": 3.2}}
