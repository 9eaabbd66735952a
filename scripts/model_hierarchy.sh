#!/usr/bin/env bash
# Model no more than the scene needs (docs/model_hierarchy.md): `cfddem sweep`s of the
# quick specimen (generate, prepare, 0.15 s of seepage at i = 3.2; the last one also
# consolidates and shears at 100 kPa), each choice a case key:
#   fluid model:  3-D native (6 x 6 x 13 cells), 1-D native (1 x 1 x 13: one cell per layer
#                 along the flow), 3-D OpenFOAM, 1-D OpenFOAM;
#   particles:    moving, or held fixed through the seepage (stages[seepage].integrate: false);
#   stiffness:    Young's modulus 8e8, 2e8, 5e7, 1.25e7 Pa with the DEM step it allows
#                 (2e-6, 4e-6, 8e-6, 1.6e-5 s: the same fraction of the Rayleigh step).
#   scripts/model_hierarchy.sh [OUT]     (default runs/model_hierarchy; about 10 min on 2 cores)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/runs/model_hierarchy}
cfddem="$root/build/bin/cfddem"
case_file="$root/cases/quick/specimen.yaml"
seepage_only=(--set 'stages[seepage].duration=0.15' --set 'confining_pressures=[]'
              --set 'stages[consolidate].skip=true' --set 'stages[consolidate].servo.target_stress=100000'
              --set 'stages[shear].skip=true' --set 'stages[shear].servo.target_stress=100000')
"$cfddem" sweep "$case_file" --vary 'fluid.cells=[6,6,13],[1,1,13]' --vary fluid.solver=native,openfoam \
  --reference 'fluid.cells=[6,6,13],fluid.solver=native' --jobs 2 --out "$out/fluid_model" "${seepage_only[@]}"
"$cfddem" sweep "$case_file" --vary 'stages[seepage].integrate=true,false' --reference 'stages[seepage].integrate=true' \
  --jobs 2 --out "$out/fixed_particles" "${seepage_only[@]}"
"$cfddem" sweep "$case_file" --together --vary dem.contact.youngs_modulus=2e8,5e7,1.25e7 \
  --vary dem.timestep=4e-6,8e-6,1.6e-5 --reference 'dem.contact.youngs_modulus=2e8,dem.timestep=4e-6' \
  --jobs 2 --out "$out/stiffness" --set 'stages[seepage].duration=0.15' --set 'confining_pressures=[100000]'
"$cfddem" sweep "$case_file" --together --vary dem.contact.youngs_modulus=8e8 --vary dem.timestep=2e-6 \
  --jobs 2 --out "$out/stiffer" --set 'stages[seepage].duration=0.15' --set 'confining_pressures=[100000]'
