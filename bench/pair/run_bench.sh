#!/usr/bin/env bash
# Pair benchmark: builds the phi = 0.55 packing once, then times stock gran/hooke/history and
# granular/suspension (contact only, authors' model, consistent model) on it in one run.
# usage: bench/pair/run_bench.sh <build-dir> [steps]   (prints a Markdown table)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
top=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: run_bench.sh <build-dir> [steps]}" && pwd)
steps=${2:-1000}
lmp=$build/plugin/lmp_lbfs
plugin=$build/plugin/lbfsplugin.so
work=$build/bench-pair
mkdir -p "$work"
cd "$work"
if [ ! -f packing.data ]; then
  "$lmp" -log pack.log -nocite -screen none -var out packing.data -in "$here/in.pack"
fi
"$lmp" -log bench.log -nocite -screen none -var plugin "$plugin" -var data packing.data \
  -var potdir "$top/potentials" -var steps "$steps" -in "$here/in.bench"
/usr/bin/python3 "$here/parse_bench.py" bench.log "$(cat /proc/loadavg)"
