#!/usr/bin/env bash
# Sets up, builds and runs the default case; the run folder is runs/<case name>.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
case_file=${1:-$root/cases/validation/settling.yaml}
"$root/build/bin/cfddem" run "$case_file" --out "$root/runs/$(basename "$case_file" .yaml)"
