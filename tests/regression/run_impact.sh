#!/usr/bin/env bash
# Regression: a short impact (examples/impact, N = 300, 150 steps: the impactor crosses the
# surface and meets the grains; substeps 1, a quarter of the default's fluid steps: the
# regression guards the code's results, not their convergence) against stored references.
#   run_impact.sh <build-dir> <work-dir> [--update]
# Checks (tolerances: README.md in this folder):
#  1. the time series (impactor height/speed/forces, wall force, fluid mass) and the final
#     positions and velocities of every atom agree with ref_impact_series.dat and
#     ref_impact_final.dump;
#  2. physics that needs no reference: the fluid mass is constant, the impactor is braked.
# --update rewrites the references (commit them only with a reason).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
top=$(cd "$here/../.." && pwd)
build=$(cd "$1" && pwd)
work=$2
mkdir -p "$work" && cd "$work"
py=/usr/bin/python3
lmp=$build/plugin/lmp_lbfs
"$lmp" -in "$top/examples/impact/in.pack" -log none -screen none -var N 300 -var phi 0.54 \
  -var aI 2.25 -var out pack.data
OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} "$lmp" -in "$top/examples/impact/in.impact" -log log.reg \
  -screen none -var lbfs_plugin "$build/plugin/lbfsplugin.so" -var potdir "$top/potentials" \
  -var pack pack.data -var steps 150 -var substeps 1 -var dumpevery 150 -var image 0 -var out reg
# The reference dump keeps the last snapshot's id, x, v (a few kB).
$py "$here/trim_dump.py" reg.dump reg_final.dump
if [ "${3:-}" = "--update" ]; then
  cp reg.dat "$here/ref_impact_series.dat"
  cp reg_final.dump "$here/ref_impact_final.dump"
  echo "run_impact: references updated"
  exit 0
fi
$py "$top/tools/lbfs_compare.py" "$here/ref_impact_series.dat" reg.dat --rtol 1e-9 --atol 1e-9
$py "$top/tools/lbfs_compare.py" "$here/ref_impact_final.dump" reg_final.dump --rtol 1e-9
$py "$here/check_impact_physics.py" reg.dat
