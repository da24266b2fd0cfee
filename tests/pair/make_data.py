#!/usr/bin/python3
"""Writes data.suspension: 64 spheres (a = 1 and 1.2) on a perturbed 4x4x4 lattice of
spacing 2.3 in a periodic 9.2^3 box (types at random). Sites at 0, 2.3, 4.6, 6.9 put spheres across the
periodic faces and across the sub-domain borders of 2 and 4 MPI ranks; nearest neighbours sit
at gaps -0.3..0.5, i.e. in contact, in the repulsion range and in the lubrication range."""
import random

random.seed(4)
rows, vels = [], []
k = 0
for ix in range(4):
    for iy in range(4):
        for iz in range(4):
            k += 1
            t = random.choice((1, 2))
            d = 2.0 if t == 1 else 2.4
            p = [2.3 * c + random.uniform(-0.06, 0.06) for c in (ix, iy, iz)]
            rows.append(f"{k} {t} {d} 1.0 {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}")
            v = [random.uniform(-0.5, 0.5) for _ in range(3)]
            w = [random.uniform(-1.0, 1.0) for _ in range(3)]
            vels.append(f"{k} " + " ".join(f"{c:.6f}" for c in v + w))
with open("data.suspension", "w") as f:
    f.write("LBFS test configuration (tests/pair/make_data.py)\n\n64 atoms\n2 atom types\n\n")
    f.write("-0.1 9.1 xlo xhi\n-0.1 9.1 ylo yhi\n-0.1 9.1 zlo zhi\n\nAtoms # sphere\n\n")
    f.write("\n".join(rows) + "\n\nVelocities\n\n" + "\n".join(vels) + "\n")
