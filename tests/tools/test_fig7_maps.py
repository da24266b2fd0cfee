"""fig7_maps.py on a synthetic dump with a known answer.

A simple-cubic stack of unit grains (a_min = 1, spacing 2; 5 x 5 columns, 4 layers) in a walled
box 10 x 10 x 20 whose liquid surface is at 8, plus an impactor (type 3) above it. Contacts:
every vertical pair pushes apart with F(x) = 1 + 0.5 x (and a tangential part the LAMMPS
virial cannot see), every horizontal x-pair shears with G(z) = 0.1 z along z. The per-atom
virial is written as LAMMPS's `compute stress/atom NULL virial` defines it, half of each pair
term with the stress sign, W_i = -1/2 sum_j (x_i - x_j)_a F_ij,b (column xz: a = x, b = z). The
hydrodynamic stresslet columns hold a pressure-like p V_p I (p = 0.3) and xz = 0.05 z.
Expected, from the contact forces themselves (authors' per-particle stress, compressive
positive): S_zz = 2 F n_vertical + p V_p, S_xz = 2 G n_horizontal + 0.05 z; the tool plots
S_zz/(sigma0 a_min^3) (sigma0 = 4 pi/3), S_xz/S_zz, Delta z, and phi = (pi/6) for every
cell (cubes of 8, the top ones clipped at the surface 8 instead of the box top 20). With
--per-volume: S_zz/(8 sigma0). Only the y = 5 row lies in a slab of 0.5. Tolerance 1e-9
(printing with 10-12 digits).
"""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(here, "..", "..", "tools", "fig7_maps.py")
LMP = os.environ.get("LBFS_LMP", "/usr/bin/lmp")
SIGMA0 = 4 * math.pi / 3
VP, P = 4 * math.pi / 3, 0.3
fails = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        fails.append(what)


coords = [1.0, 3.0, 5.0, 7.0, 9.0]
pos = np.array([[x, y, z] for z in (1.0, 3.0, 5.0, 7.0) for y in coords for x in coords])
n = len(pos)
W = np.zeros((n, 6))        # xx yy zz xy xz yz, LAMMPS convention
key = {tuple(p): k for k, p in enumerate(pos)}
col = {"xx": 0, "yy": 1, "zz": 2, "xy": 3, "xz": 4, "yz": 5}
for k, p in enumerate(pos):
    for step, force in (((0, 0, 2), lambda q: np.array([0.2, 0.0, 1 + 0.5 * q[0]])),   # vertical
                        ((2, 0, 0), lambda q: np.array([1.0, 0.0, 0.1 * q[2]]))):     # horizontal
        j = key.get(tuple(p + np.array(step)))
        if j is None:
            continue
        Fj = force(p)                 # force on the upper/right grain j from k (pushing apart)
        for i, F, r in ((k, -Fj, p - pos[j]), (j, Fj, pos[j] - p)):
            for name, (a, b) in {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2), "xy": (0, 1),
                                 "xz": (0, 2), "yz": (1, 2)}.items():
                W[i, col[name]] += -0.5 * r[a] * F[b]
Sh = np.zeros((n, 6))
Sh[:, :3] = P * VP
Sh[:, 4] = 0.05 * pos[:, 2]
dz = -0.1 * (8.0 - pos[:, 2])

# Expected per grain from the contact forces (not from W).
nv = np.array([sum(key.get((p[0], p[1], p[2] + s)) is not None for s in (-2, 2)) for p in pos])
nh = np.array([sum(key.get((p[0] + s, p[1], p[2])) is not None for s in (-2, 2)) for p in pos])
Szz = 2 * (1 + 0.5 * pos[:, 0]) * nv + P * VP
# A horizontal pair has G = 0.1 z (both at the same z): each grain gets 2 G per such contact.
Sxz = 2 * 0.1 * pos[:, 2] * nh + 0.05 * pos[:, 2]

with tempfile.TemporaryDirectory() as tmp:
    dump = os.path.join(tmp, "fig7.dump")
    names = ["id", "type", "radius", "x", "y", "z"] + ["c_sa[%d]" % k for k in range(1, 7)] + \
            ["f_lb[%d]" % k for k in range(7, 13)] + ["c_dsp[3]"]
    with open(dump, "w") as f:
        f.write("ITEM: TIMESTEP\n2000\nITEM: NUMBER OF ATOMS\n%d\n" % (n + 1))
        f.write("ITEM: BOX BOUNDS ff ff ff\n0 10\n0 10\n0 20\nITEM: ATOMS " + " ".join(names) + "\n")
        for k in range(n):
            row = [k + 1, 1, 1.0, *pos[k], *W[k], *Sh[k], dz[k]]
            f.write(" ".join("%.17g" % v for v in row) + "\n")
        f.write(" ".join("%.17g" % v for v in [n + 1, 3, 1.5, 5, 5, 10.5] + [0] * 13) + "\n")
    sel = np.abs(pos[:, 1] - 5.0) < 0.5
    for per_volume in (False, True):
        prefix = os.path.join(tmp, "m%d" % per_volume)
        table = prefix + ".txt"
        cmd = [sys.executable, TOOL, dump, "--surface", "8", "--slab", "0.5", "--lmp", LMP,
               "-o", prefix, "--table", table] + (["--per-volume"] if per_volume else [])
        r = subprocess.run(cmd, capture_output=True, text=True)
        check(r.returncode == 0, "fig7_maps.py runs" + (" --per-volume" if per_volume else "") + ": " + r.stderr[-800:])
        got = np.loadtxt(table)
        ids = got[:, 0].astype(int) - 1
        check(sorted(ids) == sorted(np.nonzero(sel)[0]), f"slab: the {sel.sum()} grains of the y = 5 row, impactor not in the table")
        want_szz = Szz[ids] / (8.0 if per_volume else 1.0) / SIGMA0
        check(np.allclose(got[:, 3], want_szz, rtol=1e-9, atol=0),
              f"sigma_zz/sigma0 = (2 F n + p V_p)/sigma0{' /V' if per_volume else ''}: {got[:3, 3]} vs {want_szz[:3]}")
        check(np.allclose(got[:, 4], Sxz[ids] / Szz[ids], rtol=1e-9, atol=0), "sigma_xz/sigma_zz")
        check(np.allclose(got[:, 5], dz[ids], rtol=1e-9, atol=1e-12), "Delta z/a_min")
        check(np.allclose(got[:, 6], math.pi / 6, rtol=1e-9, atol=0),
              f"phi = pi/6 in every cell, top ones clipped at the surface: {got[:, 6].min():.9f} .. {got[:, 6].max():.9f}")
        import matplotlib.image as mpimg
        for k in ("szz", "sxz_szz", "dz", "phi"):
            png = f"{prefix}_{k}.png"
            ok = os.path.exists(png) and mpimg.imread(png).shape[0] > 100
            check(ok, f"{os.path.basename(png)} written")
    # Without --surface: no phi map, the others still drawn; a missing column is an error.
    r = subprocess.run([sys.executable, TOOL, dump, "--slab", "0.5", "-o", os.path.join(tmp, "ns")],
                       capture_output=True, text=True)
    check(r.returncode == 0 and not os.path.exists(os.path.join(tmp, "ns_phi.png"))
          and os.path.exists(os.path.join(tmp, "ns_szz.png")), "without --surface: no phi map")
    bad = os.path.join(tmp, "bad.dump")
    with open(dump) as f, open(bad, "w") as g:
        g.write(f.read().replace("f_lb[9]", "f_lb[99]"))
    r = subprocess.run([sys.executable, TOOL, bad, "-o", os.path.join(tmp, "bad")], capture_output=True, text=True)
    check(r.returncode != 0 and "f_lb[9]" in r.stderr, "a missing stresslet column is named: " + r.stderr.strip()[-200:])

sys.exit(1 if fails else 0)
