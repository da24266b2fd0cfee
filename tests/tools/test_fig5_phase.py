"""fig5_phase.py finds a planted rebound boundary, for (phi, u0) (Fig. 5) and (phi, mu) (Fig. 6a).

Planted: rebound when u0 > u_c(phi) = 2 + 40 (phi - 0.50) for 0.50 <= phi <= 0.56, never at
phi = 0.58 (the paper's region is bounded in phi too); grid u0 = 1, 1.5, ..., 6. The tool
must bracket u_c between adjacent grid values: the printed boundary is the midpoint, within
half a grid step (0.25) of u_c, and "none" at phi = 0.58. For mu: rebound when mu >= 0.4 at
phi = 0.54 and mu >= 0.8 at phi = 0.50. Rows of another mu / u0 are mixed in and must be
filtered out by --where (without it, repeated points are an error). A non-monotone column is
reported "mixed".
"""
import csv
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(here, "..", "..", "tools", "fig5_phase.py")
COLS = ["phi", "mu", "u0", "N", "conv", "rebound", "rebound_threshold_ustar"]


def uc(phi):
    return 2 + 40 * (phi - 0.50)


def write(path, rows):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, COLS)
        w.writeheader()
        for r in rows:
            w.writerow(dict(zip(COLS, r)))


def run(*args):
    out = subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True)
    print(out.stdout, out.stderr)
    return out


def parse(stdout):
    return {float(m.group(1)): (m.group(2), float(m.group(3)))
            for m in re.finditer(r"^\w+=(\S+): (\w+)\s.*boundary=(\S+)$", stdout, re.M)}


def main():
    u0s = np.arange(1.0, 6.01, 0.5)
    phis = [0.50, 0.52, 0.54, 0.56, 0.58]
    rows = []
    for phi in phis:
        for u0 in u0s:
            yes = phi <= 0.56 + 1e-12 and u0 > uc(phi)
            rows.append((phi, 1.0, u0, 1200, "physical", "yes" if yes else "no", 0.05))
            rows.append((phi, 0.0, u0, 1200, "physical", "no", 0.05))   # other mu: filtered
    for phi, mc in ((0.50, 0.8), (0.54, 0.4)):
        for mu in (0.0, 0.2, 0.4, 0.6, 0.8, 1.0):
            rows.append((phi, mu, 4.26, 1200, "physical", "yes" if mu >= mc - 1e-12 else "no", 0.05))
    rows.append((0.60, 0.5, 4.26, 1200, "physical", "yes", 0.05))       # mixed column in mu
    rows.append((0.60, 0.7, 4.26, 1200, "physical", "no", 0.05))
    rows.append((0.60, 0.9, 4.26, 1200, "physical", "yes", 0.05))
    with tempfile.TemporaryDirectory() as d:
        f = os.path.join(d, "sweep.csv")
        write(f, rows)
        out = run(f, "--y", "u0", "--where", "mu=1", "-o", os.path.join(d, "fig5.png"))
        assert out.returncode == 0 and os.path.getsize(os.path.join(d, "fig5.png")) > 1000
        b = parse(out.stdout)
        assert sorted(b) == phis, b
        for phi in phis[:-1]:
            kind, mid = b[phi]
            assert kind == "boundary" and abs(mid - uc(phi)) <= 0.25 + 1e-9, (phi, kind, mid, uc(phi))
        assert b[0.58][0] == "none"
        out = run(f, "--y", "mu", "--where", "u0=4.26", "-o", os.path.join(d, "fig6a.png"))
        assert out.returncode == 0
        b = parse(out.stdout)
        assert b[0.50][0] == "boundary" and abs(b[0.50][1] - 0.7) < 1e-9, b   # between 0.6 and 0.8
        assert b[0.54][0] == "boundary" and abs(b[0.54][1] - 0.3) < 1e-9, b
        assert b[0.60][0] == "mixed", b
        out = run(f, "--y", "u0")                                          # no filter: repeats
        assert out.returncode != 0 and "repeated point" in out.stderr
        out = run(f, "--y", "speed")
        assert out.returncode != 0 and "missing column" in out.stderr
    print("test_fig5_phase: OK")


if __name__ == "__main__":
    main()
