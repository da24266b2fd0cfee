#!/usr/bin/env bash
# Idempotent dependency bootstrap for LBFS on Debian 12.
#  1. installs the Debian packages LBFS needs that are missing;
#  2. fetches the LAMMPS headers from Debian's source package of exactly the installed
#     lammps version into an ignored cache (default: .cache/lammps-src, override with
#     LBFS_CACHE), because Debian's liblammps-dev ships only 34 of them.
# A second run changes nothing and says so.
set -euo pipefail

top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cache=${LBFS_CACHE:-$top/.cache}
src_dir=$cache/lammps-src

packages=(lammps liblammps-dev libeigen3-dev libopenmpi-dev openmpi-bin libgtest-dev
          cmake g++ make pkg-config python3-numpy python3-matplotlib python3-scipy python3-gudhi
          xz-utils dpkg-dev)

say() { printf 'bootstrap: %s\n' "$*"; }
die() { printf 'bootstrap: ERROR: %s\n' "$*" >&2; exit 1; }

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo_cmd=(sudo); fi
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

changed=0
if [ ${#missing[@]} -gt 0 ]; then
  command -v apt-get >/dev/null 2>&1 ||
    die "apt-get not found. Install by hand: ${missing[*]}"
  say "installing missing packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq ||
    die "apt-get update failed (no network?). Install by hand: ${missing[*]}"
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" ||
    die "apt-get install failed. Install by hand: ${missing[*]}"
  changed=1
fi

# The headers must come from the source of exactly the installed binary version.
version=$(dpkg-query -W -f='${Version}' lammps)
stamp=$src_dir/.lbfs-version
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$version" ] && [ -f "$src_dir/src/lammps.h" ]; then
  :
else
  say "fetching LAMMPS source headers for lammps $version"
  list=/etc/apt/sources.list.d/lbfs-deb-src.sources
  if ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && ! grep -qs '^deb-src' /etc/apt/sources.list; then
    [ -f /etc/apt/sources.list.d/debian.sources ] ||
      die "no deb-src entry and no /etc/apt/sources.list.d/debian.sources to copy. Add a deb-src line for bookworm by hand."
    sed 's/^Types:.*/Types: deb-src/' /etc/apt/sources.list.d/debian.sources |
      "${sudo_cmd[@]}" tee "$list" >/dev/null
    "${sudo_cmd[@]}" apt-get update -qq || die "apt-get update failed after adding $list"
  fi
  dl=$cache/download
  mkdir -p "$dl"
  (cd "$dl" && apt-get source --download-only "lammps=$version" >/dev/null) ||
    die "apt-get source --download-only lammps=$version failed (network? deb-src entry?)"
  orig=$(ls "$dl"/lammps_*.orig.tar.* | head -n 1)
  [ -n "$orig" ] || die "no .orig tarball downloaded into $dl"
  rm -rf "$src_dir.tmp" && mkdir -p "$src_dir.tmp"
  # Only the top-level src/ is needed (headers): the whole tarball unpacks to ~500 MB.
  # The tarball stays in $dl for tools/build_stock_lammps.sh (a PLUGIN-enabled LAMMPS).
  top_dir=$(tar -tf "$orig" 2>/dev/null | sed -n "1{s,/.*,,;p;q}" || true)
  [ -n "$top_dir" ] || die "cannot list $orig"
  tar -xf "$orig" -C "$src_dir.tmp" "$top_dir/src" ||
    die "could not unpack src/ from $orig"
  mv "$src_dir.tmp/$top_dir/src" "$src_dir.tmp/src" && rmdir "$src_dir.tmp/$top_dir"
  rm -rf "$src_dir" && mv "$src_dir.tmp" "$src_dir"
  echo "$version" >"$stamp"
  changed=1
fi

if [ $changed -eq 0 ]; then
  say "nothing to do: all packages present, LAMMPS headers for $version in $src_dir"
else
  say "done: LAMMPS headers for $version in $src_dir"
fi
