"""fig4_hertz_fit.py recovers planted A and B (to 1 %) from a synthetic motion of Eq. (eom).

The motion is integrated here by RK4 with dt = 1e-4 tau (its error, ~dt^4, is far below the
1 % tolerance), sampled every 0.0071 tau like in.impact (5 steps of 1e-3), with a pre-impact
stretch so the impact detection is exercised. Two impactor sizes are fitted jointly, as in the
paper. A small noise (1e-4 u*, seeded) keeps the uncertainty estimate finite; the planted value
must lie within 1 % and within 5 standard errors. 1 %: the acceptance of the issue; the fit
itself is exact up to the sampling, so a wrong unit (e.g. a factor sqrt(a_I) or 2) fails it.
"""
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from synth import rk4, write_series  # noqa: E402

TOOL = os.path.join(here, "..", "..", "tools", "fig4_hertz_fit.py")
# A stiffness and damping that stop an a_I = 2.25 impactor from 4.26 u* in ~0.7 tau, as in the
# N = 300 example (max penetration 1.9 a_min at 0.86 tau).
A, B, RHO_I, U0 = 100.0, 30.0, 4.0, 4.26


def motion(aI, path, rng):
    mI = RHO_I * aI ** 3
    s = np.sqrt(aI) / mI
    f = lambda y: np.array([y[1], -s * (A * max(y[0], 0) ** 1.5 + B * np.sqrt(max(y[0], 0)) * y[1])])
    dt, every = 1e-4, 71
    y = rk4(f, [0.0, U0], dt, 400 * every)[::every]     # 400 samples, 2.8 tau
    t = np.arange(len(y)) * dt * every
    pre = np.arange(-5, 0) * dt * every                  # falling freely before impact
    t = np.concatenate((pre, t))
    h = np.concatenate((pre * U0, y[:, 0]))
    uz = -np.concatenate((np.full(5, U0), y[:, 1])) + rng.normal(0, 1e-4, len(t))
    write_series(path, t, aI - h, uz)


def main():
    rng = np.random.default_rng(12)
    with tempfile.TemporaryDirectory() as d:
        files = [os.path.join(d, f"r{k}.dat") for k in range(2)]
        for f, aI in zip(files, (2.25, 4.5)):
            motion(aI, f, rng)
        out = subprocess.run([sys.executable, TOOL, *files, "--aI", "2.25,4.5",
                              "-o", os.path.join(d, "fig4.png")],
                             capture_output=True, text=True)
        print(out.stdout, out.stderr)
        assert out.returncode == 0, "fit failed"
        assert os.path.getsize(os.path.join(d, "fig4.png")) > 1000
        got = {}
        for name in "AB":
            m = re.search(rf"^{name} = (\S+) \+- (\S+)", out.stdout, re.M)
            got[name] = (float(m.group(1)), float(m.group(2)))
        for name, want in (("A", A), ("B", B)):
            v, s = got[name]
            err = abs(v / want - 1)
            print(f"{name}: fitted {v:.6g} +- {s:.2g}, planted {want:.6g}, rel. error {err:.2e}")
            assert err < 0.01, f"{name} off by {err:.2%}"
            assert 0 < s and abs(v - want) < 5 * s, f"{name}: error bar {s} inconsistent"
        # a file without the needed columns is refused with a clear message
        bad = os.path.join(d, "bad.dat")
        with open(bad, "w") as fh:
            fh.write("# TimeStep v_t v_zI\n0 0 3\n")
        out = subprocess.run([sys.executable, TOOL, bad, "--aI", "2.25"], capture_output=True, text=True)
        assert out.returncode != 0 and "missing column" in out.stderr, out.stderr
    print("test_fig4_fit: OK")


if __name__ == "__main__":
    main()
