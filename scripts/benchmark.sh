#!/usr/bin/env bash
# Reproduces the performance numbers of docs/performance.md (run after scripts/setup.sh).
# With --dense also the paper-size dense specimen against LIGGGHTS alone (about an hour:
# its generation and preparation run once into runs/bench_paper_dense and are kept).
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
echo "== DEM rates for cfddem check's cost estimate: the quick specimen's programme, written to the rate file =="
"$root/build/bin/cfddem" run "$root/cases/quick/specimen.yaml" --out "$root/runs/bench_rates" > /dev/null
/usr/bin/python3 "$root/scripts/measure_rates.py" "$root/runs/bench_rates"

echo
echo "== LIGGGHTS's neighbour bins: dem_proc's choice against LIGGGHTS's own =="
/usr/bin/python3 "$root/scripts/bench_bins.py"

echo
echo "== dem_proc and the OpenFOAM solver on one and two MPI ranks (the 20,000-grain column) =="
/usr/bin/python3 "$root/scripts/bench_parallel.py"

if [ "${1:-}" = "--dense" ]; then
  echo
  echo "== the dense 90 x 90 x 135 mm specimen (FC 20 %): seepage and a held stage against LIGGGHTS alone =="
  /usr/bin/python3 "$root/scripts/bench_coupling_overhead.py" --case "$root/cases/benchmark/paper_dense.yaml" \
    --run "$root/runs/bench_paper_dense" --from-stage seepage --repeats 2
  echo "== DEM rates of the dense specimen (its seepage and held stage) into the rate file =="
  /usr/bin/python3 "$root/scripts/measure_rates.py" "$root/runs/bench_paper_dense"
fi
