#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (unit and integration tests).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh" "$root/scripts/packages-test.txt"
cd "$root/build"
ctest --output-on-failure -j2 "$@"
