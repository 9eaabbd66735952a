#!/usr/bin/env bash
# Reproduces the performance numbers of the README (run after scripts/setup.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
echo "== one exchange against memcpy =="
"$root/build/bin/bench_exchange"
echo
echo "== coupled packed bed against LIGGGHTS alone, exchange every 10 DEM steps =="
/usr/bin/python3 "$root/scripts/bench_coupling_overhead.py"
echo
echo "== the same, exchange every 100 DEM steps (the paper's interval) =="
/usr/bin/python3 "$root/scripts/bench_coupling_overhead.py" --set coupling.interval=100 --set fluid.timestep=1e-3

echo
echo "== dem_proc on one and two MPI ranks (the 20,000-grain column) =="
/usr/bin/python3 "$root/scripts/bench_parallel.py"
