#!/usr/bin/env bash
# Sets up, builds and runs the default case, one quick gap-graded specimen through the
# paper's whole programme (generate, prepare, seepage, then consolidation and shear at
# 100, 200 and 400 kPa), plots its results, draws pictures of it (runs/<case>/pictures)
# and writes its report (runs/<case>/report/index.html);
# the run folder is runs/<case file name>.
# Another case: scripts/quickstart.sh cases/validation/settling.yaml
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
case_file=${1:-$root/cases/quick/specimen.yaml}
out="$root/runs/$(basename "$case_file" .yaml)"
"$root/build/bin/cfddem" run "$case_file" --out "$out"
if [ -f "$out/results.h5" ] && grep -q '"triaxial"\|"erosion' "$out/summary.json"; then
  "$root/build/bin/cfddem" analyse "$out"
fi
"$root/build/bin/cfddem" render "$out"
"$root/build/bin/cfddem" report "$out"   # runs/<case>/report/index.html: open it in a browser
