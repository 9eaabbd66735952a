# The quick programme: five specimens of cases/quick/specimen.yaml, each consolidated
# and sheared at 100, 200 and 400 kPa. Two fines contents, two hydraulic gradients, and
# for each fines content the specimen before erosion (seepage skipped, its confinement
# kept). 2,875 s for the five on 2 cores, upward in the confined cell (docs/programme.md):
#   cfddem campaign cases/quick/programme.yaml --jobs 2
case: specimen.yaml
specimens:
  - name: FC10_before
    set: {"stages[seepage].skip": true}
  - name: FC10_i0.8
    set: {"stages[seepage].seepage.hydraulic_gradient": 0.8}
  - name: FC10_i3.2
    set: {"stages[seepage].seepage.hydraulic_gradient": 3.2}
  - name: FC20_before
    set: {"dem.particles[1].fines_content.mass_fraction": 0.2, "stages[seepage].skip": true}
  - name: FC20_i3.2
    set: {"dem.particles[1].fines_content.mass_fraction": 0.2, "stages[seepage].seepage.hydraulic_gradient": 3.2}
