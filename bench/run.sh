#!/usr/bin/env bash
# All benchmarks (`make bench`): lbm_core MLUPS against this machine's STREAM bound (cases a, b
# and the coupled tank c), then the pair style against stock gran/hooke/history. Never part of
# the tests. Quiet machine wanted: the load average is printed with each result. Results belong
# in docs/performance.md.
#   bash bench/run.sh [build-dir]     environment: OMP_NUM_THREADS (default: all cores)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=$(cd "${1:-$here/../build}" && pwd)
echo "== load: $(cat /proc/loadavg)"
echo "== lbm_core (bench/lbm): $build/bench/lbm/lbm_bench"
"$build/bench/lbm/lbm_bench"
echo "== lbm_core coupled tank (c): $build/bench/lbm/particles_bench (192^3, 2000 spheres, impactor; ~2.5 GB)"
"$build/bench/lbm/particles_bench" --steps 10
echo "== the same with float PDF storage (bound: bandwidth / 152 B)"
"$build/bench/lbm/lbm_bench" --precision float
"$build/bench/lbm/particles_bench" --steps 10 --precision float
echo "== pair style (bench/pair)"
bash "$here/pair/run_bench.sh" "$build" 3000
