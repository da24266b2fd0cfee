#!/usr/bin/python3
"""Compare a LAMMPS output against a stored reference (regression tests).

    /usr/bin/python3 tools/lbfs_compare.py REF NEW [--rtol 1e-6] [--atol 0] [--cols a,b]

Both files are either `fix ave/time` series ('# TimeStep ...' header) or LAMMPS text dumps
(`dump custom`; the last snapshot is compared, atoms matched by id). For every compared
column: max |new - ref| <= rtol * max |ref| + atol. Exit status 0 when all columns agree,
1 otherwise (each column's worst difference is printed either way).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lbfs_timeseries import read_ave_time  # noqa: E402


def read_dump_last(path):
    """Last snapshot of a LAMMPS text dump as dict column -> array, sorted by id."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    starts = [k for k, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise ValueError(f"{path}: not a LAMMPS dump")
    s = starts[-1]
    n = int(lines[s + 3])
    k = next(k for k in range(s, len(lines)) if lines[k].startswith("ITEM: ATOMS"))
    names = lines[k].split()[2:]
    data = np.array([[float(v) for v in l.split()] for l in lines[k + 1 : k + 1 + n]])
    d = {c: data[:, j] for j, c in enumerate(names)}
    if "id" in d:
        order = np.argsort(d["id"])
        d = {c: v[order] for c, v in d.items()}
    d["_step"] = np.array([float(lines[s + 1])])
    return d


def read_any(path):
    with open(path) as fh:
        first = fh.readline()
    return read_dump_last(path) if first.startswith("ITEM:") else read_ave_time(path)


def compare(ref, new, rtol, atol, cols=None):
    ok = True
    report = []
    names = cols or [c for c in ref if c in new]
    for c in names:
        if c not in ref or c not in new:
            report.append(f"  {c}: missing ({'ref' if c not in ref else 'new'})")
            ok = False
            continue
        a, b = ref[c], new[c]
        if a.shape != b.shape:
            report.append(f"  {c}: shape {b.shape} vs reference {a.shape}")
            ok = False
            continue
        diff = float(np.max(np.abs(b - a))) if a.size else 0.0
        scale = float(np.max(np.abs(a))) if a.size else 0.0
        limit = rtol * scale + atol
        good = bool(np.all(np.isfinite(b))) and diff <= limit
        ok &= good
        report.append(f"  {c}: max diff {diff:.3e} (limit {limit:.3e}) {'ok' if good else 'FAIL'}")
    return ok, report


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("ref")
    ap.add_argument("new")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, default=0.0)
    ap.add_argument("--cols", default=None, help="comma-separated columns (default: all shared)")
    a = ap.parse_args(argv)
    ok, report = compare(read_any(a.ref), read_any(a.new), a.rtol, a.atol,
                         a.cols.split(",") if a.cols else None)
    print(f"lbfs_compare: {a.new} against {a.ref} (rtol {a.rtol}, atol {a.atol})")
    print("\n".join(report))
    print("lbfs_compare: " + ("agree" if ok else "DIFFER"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
