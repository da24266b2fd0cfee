#!/usr/bin/python3
"""Local volume fraction phi_i = (4/3) pi a_i^3 / V_i from the radical Voronoi (power) cells of
a LAMMPS dump frame, with the free surface handled (paper Fig. 7b; reference file, "Local
volume fraction").

The cells come from LAMMPS's own `compute voronoi/atom radius v_r` (VORONOI package, Voro++;
Debian's /usr/bin/lmp and lmp_lbfs have it). Voro++ clips every cell at the non-periodic box
faces, so the liquid surface is handled by running it in a copy of the box whose top is the
liquid surface height (--surface, in.impact's Hl): the top grains' cells end at the surface
instead of reaching into the gas up to the box top. Atoms whose centre lies above the surface
(the impactor before it sinks, splashed grains) are left out and get V = phi = nan; the
impactor below the surface takes part with its radius like any grain.

  lbfs_voronoi.py DUMP --surface H [--step N] [--lmp /usr/bin/lmp] [-o phi.txt]

DUMP needs the columns id type radius x y z; the output has id V phi, one atom a line.
As a module: read_dump(path) -> frames, voronoi_phi(frame, surface, lmp) -> (V, phi).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

LMP = "/usr/bin/lmp"


def read_dump(path):
    """All frames of a `dump custom` text file: dicts with step, box (3x2), bounds (the
    'pp ff ...' flags) and cols (name -> float array, rows as in the file)."""
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines):
        if not lines[k].startswith("ITEM: TIMESTEP"):
            k += 1
            continue
        step = int(lines[k + 1])
        n = int(lines[k + 3])
        head = lines[k + 4].split()
        bounds = head[3:6] if len(head) >= 6 else ["pp", "pp", "pp"]
        box = np.array([[float(v) for v in lines[k + 5 + d].split()[:2]] for d in range(3)])
        names = lines[k + 8].split()[2:]
        rows = lines[k + 9:k + 9 + n]
        if len(rows) != n:
            raise ValueError(f"{path}: frame at step {step} is truncated ({len(rows)} of {n} atoms)")
        data = np.array([r.split() for r in rows], dtype=float).reshape(n, len(names))
        frames.append({"step": step, "box": box, "bounds": bounds,
                       "cols": {c: data[:, j] for j, c in enumerate(names)}})
        k += 9 + n
    if not frames:
        raise ValueError(f"{path}: no dump frame")
    return frames


def pick(frames, step=None):
    if step is None:
        return frames[-1]
    for fr in frames:
        if fr["step"] == step:
            return fr
    raise ValueError(f"no frame at step {step} (have {[f['step'] for f in frames]})")


def voronoi_phi(frame, surface=None, lmp=LMP):
    """Radical Voronoi volumes V_i and phi_i of one frame (rows as in the frame), the box top
    replaced by the liquid surface height `surface` (None: the box as it is)."""
    c = frame["cols"]
    for need in ("id", "type", "radius", "x", "y", "z"):
        if need not in c:
            raise ValueError(f"dump column {need} missing (need id type radius x y z)")
    box = frame["box"].copy()
    if surface is not None:
        if not box[2, 0] < surface:
            raise ValueError(f"surface {surface} is not above the box bottom {box[2, 0]}")
        box[2, 1] = surface
    inside = c["z"] < box[2, 1]
    n = int(inside.sum())
    per = ["p" if b.startswith("p") else "f" for b in frame["bounds"]]
    if surface is not None:
        per[2] = "f"
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "cells.data")
        with open(data, "w") as f:
            f.write("lbfs_voronoi.py\n\n%d atoms\n%d atom types\n\n" % (n, int(c["type"].max())))
            for d, ax in enumerate("xyz"):
                f.write("%.17g %.17g %slo %shi\n" % (box[d, 0], box[d, 1], ax, ax))
            f.write("\nAtoms # sphere\n\n")
            for j in np.nonzero(inside)[0]:
                # id type diameter density x y z
                f.write("%d %d %.17g 1 %.17g %.17g %.17g\n" % (c["id"][j], c["type"][j], 2 * c["radius"][j],
                                                             c["x"][j], c["y"][j], c["z"][j]))
        # Ghost cutoff: the cells' neighbours lie within a few diameters (periodic images only,
        # one process).
        cut = 4.0 * 2.0 * float(c["radius"].max())
        script = "\n".join([
            "units lj", "atom_style sphere", "atom_modify map array",
            "boundary %s %s %s" % tuple(per),
            "comm_modify cutoff %.17g" % cut,
            "read_data %s" % data,
            "compute pr all property/atom radius",
            "variable r atom c_pr",
            "compute v all voronoi/atom radius v_r",
            "dump d all custom 1 %s id c_v[1]" % os.path.join(tmp, "cells.dump"),
            "dump_modify d sort id format float %.17g",
            "run 0", ""])
        with open(os.path.join(tmp, "in.cells"), "w") as f:
            f.write(script)
        r = subprocess.run([lmp, "-in", "in.cells", "-log", "none", "-screen", "none", "-nocite"],
                           cwd=tmp, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"{lmp} failed: {r.stdout[-2000:]}{r.stderr[-2000:]}")
        out = read_dump(os.path.join(tmp, "cells.dump"))[0]["cols"]
    vol = dict(zip(out["id"].astype(int), out["c_v[1]"]))
    V = np.array([vol.get(int(i), np.nan) if ok else np.nan for i, ok in zip(c["id"], inside)])
    phi = 4.0 / 3.0 * math.pi * c["radius"] ** 3 / V
    return V, phi


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dump")
    ap.add_argument("--surface", type=float, default=None,
                    help="liquid surface height (box units); the cells are clipped there")
    ap.add_argument("--step", type=int, default=None, help="frame (default: the last)")
    ap.add_argument("--lmp", default=LMP, help="LAMMPS with the VORONOI package (default %(default)s)")
    ap.add_argument("-o", "--output", default=None, help="id V phi per line (default: stdout)")
    a = ap.parse_args(argv)
    fr = pick(read_dump(a.dump), a.step)
    V, phi = voronoi_phi(fr, a.surface, a.lmp)
    out = open(a.output, "w") if a.output else sys.stdout
    out.write("# id V phi (step %d, surface %s)\n" % (fr["step"], a.surface))
    for i, v, p in zip(fr["cols"]["id"].astype(int), V, phi):
        out.write("%d %.12g %.12g\n" % (i, v, p))
    if a.output:
        out.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
