#!/usr/bin/python3
"""Keep the last snapshot of a LAMMPS dump with columns id x y z vx vy vz (for references)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../tools"))
from lbfs_compare import read_dump_last  # noqa: E402

src, dst = sys.argv[1], sys.argv[2]
d = read_dump_last(src)
cols = ["id", "x", "y", "z", "vx", "vy", "vz"]
n = len(d["id"])
with open(dst, "w") as fh:
    fh.write(f"ITEM: TIMESTEP\n{int(d['_step'][0])}\nITEM: NUMBER OF ATOMS\n{n}\n")
    fh.write("ITEM: ATOMS " + " ".join(cols) + "\n")
    for k in range(n):
        fh.write(f"{int(d['id'][k])} " + " ".join(f"{d[c][k]:.12g}" for c in cols[1:]) + "\n")
