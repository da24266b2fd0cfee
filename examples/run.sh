#!/usr/bin/env bash
# The main job: runs examples/impact when it exists, else the most complete example so far.
# usage: examples/run.sh [build-dir]
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "${1:-$top/build}" && pwd)
for ex in impact; do
  if [ -x "$top/examples/$ex/run.sh" ]; then
    exec bash "$top/examples/$ex/run.sh" "$build"
  fi
done
echo "examples/run.sh: no runnable example yet" >&2
exit 1
