#!/usr/bin/env bash
# Coupling-interval sensitivity (docs/coupling_interval.md): `cfddem sweep` over the
# exchange interval 1 ... 1000 DEM steps with explicit and implicit forces, on the
# settling scene (in water, and in a fluid of 0.1 Pa s where the grain's relaxation time,
# 5.2 ms, falls inside the range) and on the quick specimen's seepage (generate, prepare,
# 0.15 s of seepage; consolidation and shear left out), where only the seepage stage's
# own interval varies: every variant starts seepage from the same prepared specimen.
# Each against interval 1, implicit.
#   scripts/interval_sensitivity.sh [OUT]     (default runs/interval; about 20 min on 2 cores)
# A sweep exits 1 when a variant failed (explicit forces past their limit do): the
# others still count, so every sweep runs.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/runs/interval}
cfddem="$root/build/bin/cfddem"
intervals=1,10,50,100,200,500,1000
treatments=(--vary fluid.force_treatment=explicit,implicit)
vary=(--vary coupling.interval=$intervals "${treatments[@]}"
      --reference "coupling.interval=1,fluid.force_treatment=implicit" --jobs 2)
"$cfddem" sweep "$root/cases/validation/settling.yaml" "${vary[@]}" --out "$out/settling"
"$cfddem" sweep "$root/cases/validation/settling.yaml" "${vary[@]}" --out "$out/settling_viscous" \
  --set fluid.viscosity=0.1
"$cfddem" sweep "$root/cases/quick/specimen.yaml" --vary "stages[seepage].coupling_interval=$intervals" "${treatments[@]}" \
  --reference "stages[seepage].coupling_interval=1,fluid.force_treatment=implicit" --jobs 2 --out "$out/seepage" \
  --set 'stages[seepage].duration=0.15' --set 'confining_pressures=[]' \
  --set 'stages[consolidate].skip=true' --set 'stages[consolidate].servo.target_stress=100000' \
  --set 'stages[shear].skip=true' --set 'stages[shear].servo.target_stress=100000'
