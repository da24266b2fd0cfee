#!/usr/bin/env bash
# Builds a PLUGIN-enabled stock LAMMPS 29Sep2021 from Debian's source package (the tarball
# tools/bootstrap.sh keeps in .cache/download) into .cache/lammps-stock/build (about 4 min
# on 2 cores). Used by the opt-in test `stock_lammps_loads_plugin` (ctest -L stock).
# Its liblammps.so.0 has Debian's soname: never put its folder on LD_LIBRARY_PATH for
# /usr/bin/lmp; its own lmp finds it by RPATH.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cache=${LBFS_CACHE:-$top/.cache}
dest=$cache/lammps-stock
jobs=${JOBS:-2}

if [ -x "$dest/build/lmp" ] && "$dest/build/lmp" -h 2>/dev/null | grep PLUGIN >/dev/null; then
  echo "build_stock_lammps: nothing to do: $dest/build/lmp exists and has PLUGIN"
  exit 0
fi
bash "$top/tools/bootstrap.sh"
orig=$(ls "$cache"/download/lammps_*.orig.tar.* 2>/dev/null | head -n 1 || true)
[ -n "$orig" ] || { echo "build_stock_lammps: no source tarball in $cache/download; delete $cache/lammps-src and rerun tools/bootstrap.sh" >&2; exit 1; }
top_dir=$(tar -tf "$orig" 2>/dev/null | sed -n "1{s,/.*,,;p;q}" || true)
rm -rf "$dest" && mkdir -p "$dest"
tar -xf "$orig" -C "$dest" --strip-components=1 "$top_dir/src" "$top_dir/cmake" "$top_dir/lib" "$top_dir/potentials"
mkdir -p "$dest/build" && cd "$dest/build"
cmake ../cmake -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=on -DPKG_PLUGIN=on \
  -DPKG_GRANULAR=on -DLAMMPS_EXCEPTIONS=off -DBUILD_OMP=on -DLAMMPS_SIZES=smallbig >cmake.log
make -j"$jobs" >make.log 2>&1 || { tail -30 make.log; exit 1; }
"$dest/build/lmp" -h | grep PLUGIN >/dev/null
echo "build_stock_lammps: built $dest/build/lmp"
