# The chaos campaign's long form (scripts/chaos_campaign.py; results in docs/running.md,
# "the chaos campaign"): the campaign test's three quick specimens, each generated and
# prepared by itself, at the soft contacts the tests use in every stage, with short
# seepage and shear and a checkpoint every 2 s of wall time:
#   python3 scripts/chaos_campaign.py cases/quick/chaos.yaml --out runs/chaos --faults 50 --seed S
case: specimen.yaml
specimens:
  - name: strong
    set: &short
      "stages[prepare].dem": {youngs_modulus: 2.0e+8, timestep: 4.0e-6}
      "stages[confine].dem": {youngs_modulus: 2.0e+8, timestep: 4.0e-6}
      "stages[seepage].dem": {youngs_modulus: 2.0e+8, timestep: 4.0e-6}
      "stages[consolidate].dem": {youngs_modulus: 2.0e+8, timestep: 4.0e-6}
      "stages[shear].dem": {youngs_modulus: 2.0e+8, timestep: 4.0e-6}
      "stages[seepage].duration": 0.15
      "stages[shear].duration": 0.1
      "confining_pressures": [100000]
      "supervision.checkpoint_interval": 2
      "stages[seepage].seepage.hydraulic_gradient": 3.2
  - name: gentle
    set:
      <<: *short
      "stages[seepage].seepage.hydraulic_gradient": 0.8
  - name: intact
    set:
      <<: *short
      "stages[seepage].skip": true
