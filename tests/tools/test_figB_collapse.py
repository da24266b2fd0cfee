"""figB_size_collapse.py recovers a planted exponent (to 1 %).

Curves u_z(t) = f(t / N^beta) with beta = 0.35 (the paper's) for N = 300, 600, 1200, 2000, f a
damped oscillation from -4.26 u* that crosses zero (a rebound), sampled every 0.00707 tau (as
in.impact) up to 3 tau, after a few pre-impact samples. The only error of the fit is the linear
interpolation onto the common grid (curvature x spacing^2, ~1e-4 relative): 1 % is the issue's
acceptance and far above it; a second planted value (0.6) rules out a fit stuck at 0.35.
"""
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from synth import write_series  # noqa: E402

TOOL = os.path.join(here, "..", "..", "tools", "figB_size_collapse.py")
AI = {300: 2.25, 600: 3.0, 1200: 3.75, 2000: 4.5}


def f(s):
    return -4.26 * np.exp(-s / 0.08) * np.cos(s / 0.03)


def run(beta, d):
    files = []
    for N, aI in AI.items():
        t = np.arange(-4, 425) * 0.00707
        uz = np.where(t < 0, -4.26, f(np.maximum(t, 0) / N ** beta))
        zI = np.where(t < 0, aI + 1.0, aI - 0.1)   # z only marks the impact sample (t = 0)
        path = os.path.join(d, f"impact_N{N}_phi0.54_mu1_u4.26.dat")
        write_series(path, t, zI, uz)
        files.append(path)
    out = subprocess.run([sys.executable, TOOL, *files, "--aI", ",".join(str(v) for v in AI.values()),
                          "-o", os.path.join(d, "figB.png")], capture_output=True, text=True)
    print(out.stdout, out.stderr)
    assert out.returncode == 0
    return float(re.search(r"^beta = (\S+)", out.stdout, re.M).group(1))


def main():
    with tempfile.TemporaryDirectory() as d:
        for planted in (0.35, 0.6):
            got = run(planted, d)
            err = abs(got / planted - 1)
            print(f"planted beta {planted}, fitted {got:.5f}, rel. error {err:.2e}")
            assert err < 0.01, f"beta off by {err:.2%}"
        # one size only is refused
        out = subprocess.run([sys.executable, TOOL, os.path.join(d, "impact_N300_phi0.54_mu1_u4.26.dat"),
                              "--aI", "2.25"], capture_output=True, text=True)
        assert out.returncode != 0 and "two sizes" in out.stderr, out.stderr
    print("test_figB_collapse: OK")


if __name__ == "__main__":
    main()
