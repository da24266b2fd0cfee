"""lbfs_voronoi.py (radical Voronoi phi_i through LAMMPS's compute voronoi/atom) on packings
with known cells.

1. FCC, lattice constant 1, spheres touching (a = sqrt(2)/4), periodic in x, y, a wall at z = 0,
   the dump's box top at 8 but the liquid surface at 4: every interior cell is the rhombic
   dodecahedron, phi = pi/(3 sqrt 2) = 0.74048; the cells fill the liquid exactly (sum V =
   4 x 4 x 4), and without the surface the 16 top cells would take the gas up to 8 as well.
2. A layered bidisperse simple-cubic stack (spacing 1; a = 0.5 and 0.3 on alternate z layers):
   the power plane between layers lies t1 = (1 + a1^2 - a2^2)/2 = 0.58 above a big sphere's
   centre (plain Voronoi: 0.5), in x, y the cells are unit squares, so V = 2 t1 = 1.16 and
   2 (1 - t1) = 0.84; the bottom cell ends at the wall (0.5 + t1), the top one at the liquid
   surface (6.2 - 5.5 + (1 - t1)). Exact geometry: tolerance 1e-9 (Voro++ round-off).
"""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(here, "..", "..", "tools")
sys.path.insert(0, TOOLS)
import lbfs_voronoi  # noqa: E402

LMP = os.environ.get("LBFS_LMP", "/usr/bin/lmp")
fails = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        fails.append(what)


def write_dump(path, box, bounds, pos, rad):
    with open(path, "w") as f:
        f.write("ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n%d\n" % len(pos))
        f.write("ITEM: BOX BOUNDS %s\n" % " ".join(bounds))
        for lo, hi in box:
            f.write("%.17g %.17g\n" % (lo, hi))
        f.write("ITEM: ATOMS id type radius x y z\n")
        for k, (p, r) in enumerate(zip(pos, rad)):
            f.write("%d %d %.17g %.17g %.17g %.17g\n" % (k + 1, 1 if r == rad.max() else 2, r, *p))


def fcc():
    base = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    cells = np.array([[i, j, k] for i in range(4) for j in range(4) for k in range(4)], float)
    pos = (cells[:, None, :] + base[None, :, :]).reshape(-1, 3) + 0.25
    return pos, np.full(len(pos), math.sqrt(2) / 4)


with tempfile.TemporaryDirectory() as tmp:
    # 1. FCC
    pos, rad = fcc()
    dump = os.path.join(tmp, "fcc.dump")
    write_dump(dump, [(0, 4), (0, 4), (0, 8)], ["pp", "pp", "ff"], pos, rad)
    fr = lbfs_voronoi.read_dump(dump)[0]
    V, phi = lbfs_voronoi.voronoi_phi(fr, surface=4.0, lmp=LMP)
    inner = (pos[:, 2] > 1.0) & (pos[:, 2] < 3.0)
    ref = math.pi / (3 * math.sqrt(2))
    check(inner.sum() == 128 and np.allclose(phi[inner], ref, rtol=1e-9, atol=0),
          f"FCC interior phi = {ref:.5f}: {phi[inner].min():.9f} .. {phi[inner].max():.9f}")
    check(abs(V.sum() - 64.0) < 1e-9 * 64, f"FCC cells fill the liquid below the surface: sum V = {V.sum():.12g} (64)")
    V0, _ = lbfs_voronoi.voronoi_phi(fr, surface=None, lmp=LMP)
    check(abs(V0.sum() - 128.0) < 1e-9 * 128, f"without the surface the cells reach the box top: sum V = {V0.sum():.12g} (128)")
    # Above z = 4 the nearest centre is always a top-layer one (at a hole over a z = 3.25
    # centre the top ones are closer by z - 3.75 in squared distance), so the gas up to 8
    # (volume 64) is all in the 16 top cells and the layers below do not change.
    top = pos[:, 2] > 3.5
    check(np.allclose(V0[~top], V[~top], rtol=1e-9, atol=0) and abs((V0[top] - V[top]).sum() - 64.0) < 1e-9 * 64,
          f"the surface clips only the top layer, by the gas volume: {(V0[top] - V[top]).sum():.12g} (64)")

    # 2. Layered bidisperse stack, through the command line
    a1, a2, H = 0.5, 0.3, 6.2
    pos = np.array([[i + 0.5, j + 0.5, k + 0.5] for k in range(6) for j in range(4) for i in range(4)])
    rad = np.where(np.round(pos[:, 2] - 0.5).astype(int) % 2 == 0, a1, a2)
    dump = os.path.join(tmp, "layers.dump")
    write_dump(dump, [(0, 4), (0, 4), (0, 10)], ["pp", "pp", "fm"], pos, rad)
    out = os.path.join(tmp, "phi.txt")
    r = subprocess.run([sys.executable, os.path.join(TOOLS, "lbfs_voronoi.py"), dump, "--surface", str(H),
                        "--lmp", LMP, "-o", out], capture_output=True, text=True)
    check(r.returncode == 0, "lbfs_voronoi.py runs: " + r.stderr[-500:])
    got = np.loadtxt(out)
    t1 = (1 + a1 ** 2 - a2 ** 2) / 2
    layer = np.round(pos[:, 2] - 0.5).astype(int)
    want = np.where(layer % 2 == 0, 2 * t1, 2 * (1 - t1))
    want[layer == 0] = 0.5 + t1
    want[layer == 5] = H - 5.5 + (1 - t1)
    check(np.allclose(got[:, 1], want, rtol=1e-9, atol=0),
          f"layered stack: radical cells {sorted(set(np.round(got[:, 1], 9)))} = {sorted(set(np.round(want, 9)))}")
    phi_want = 4 / 3 * math.pi * rad ** 3 / want
    check(np.allclose(got[:, 2], phi_want, rtol=1e-9, atol=0), "layered stack: phi_i = (4/3) pi a^3 / V_i")

sys.exit(1 if fails else 0)
