"""fig6b_impulse.py: J = int_0^{0.1 tau} F dt of a time series against the integral by hand,
and the J(mu) plot from a CSV.

Series sampled every 0.00707 tau from -0.03 tau (so neither the impact sample nor the end of
the window falls on a round time); the impact is the first sample with z_I <= a_I, at t0.
F = 300 + 1000 t (t in tau): J = 300 * 0.1 + 500 ((t0 + 0.1)^2 - t0^2) exactly, and the
trapezoid rule with linearly interpolated ends is exact for a linear F, so the tolerance is
round-off (1e-9 relative); integrating only between samples, or from t = 0 instead of the
impact, would be off by > 1e-3. A second series, F = 0 before t0 + 0.05 and 50 F0 after,
stepping between two samples, is checked against its integral, 2.5 F0 tau, to half a sample
step times the jump (0.00707/2 * 50 = 0.18): the trapezoid smears the step over one interval.
"""
import csv
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from synth import write_series  # noqa: E402

TOOL = os.path.join(here, "..", "..", "tools", "fig6b_impulse.py")
AI = 2.25


def run(*args):
    out = subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True)
    print(out.stdout, out.stderr)
    return out


def main():
    t = -0.03 + 0.00707 * np.arange(60)
    t0 = t[t >= 0][0]
    zI = AI - t
    with tempfile.TemporaryDirectory() as d:
        f1, f2 = os.path.join(d, "lin.dat"), os.path.join(d, "step.dat")
        write_series(f1, t, zI, -4.26 + 0 * t, v_Ftot=300 + 1000 * t)
        write_series(f2, t, zI, -4.26 + 0 * t, v_Ftot=np.where(t < t0 + 0.05, 0.0, 50.0))
        out = run("--dat", f1, f2, "--aI", str(AI))
        assert out.returncode == 0
        J = [float(v) for v in re.findall(r"J = (\S+) F0 tau", out.stdout)]
        want = 300 * 0.1 + 500 * ((t0 + 0.1) ** 2 - t0 ** 2)
        print(f"linear: J = {J[0]:.10g}, by hand {want:.10g}; step: J = {J[1]:.6g}, exact 2.5")
        assert abs(J[0] / want - 1) < 1e-9
        assert abs(J[1] - 2.5) <= 0.5 * 0.00707 * 50
        # a series shorter than the window is refused
        short = os.path.join(d, "short.dat")
        write_series(short, t[:15], zI[:15], -4.26 + 0 * t[:15])
        out = run("--dat", short, "--aI", str(AI))
        assert out.returncode != 0 and "does not cover" in out.stderr
        # J(mu) from a CSV: the plot is written and the printed values are the CSV's
        csvf = os.path.join(d, "sweep.csv")
        with open(csvf, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["phi", "mu", "u0", "impulse_F0tau"])
            for phi in (0.50, 0.54):
                for mu in (0.0, 0.5, 1.0):
                    w.writerow([phi, mu, 4.26, 10 * phi + mu])
        png = os.path.join(d, "fig6b.png")
        out = run(csvf, "-o", png)
        assert out.returncode == 0 and os.path.getsize(png) > 1000
        assert "phi=0.54: mu=0:J=5.4 mu=0.5:J=5.9 mu=1:J=6.4" in out.stdout
        empty = os.path.join(d, "empty.csv")
        open(empty, "w").close()
        out = run(empty)
        assert out.returncode != 0 and "no data rows" in out.stderr
    print("test_fig6b_impulse: OK")


if __name__ == "__main__":
    main()
