"""fig2_trajectories.py and fig3_forces.py on a synthetic run with known numbers.

Series: falling at -4.26 u* until impact (z_I = a_I at t0), then u_z = -4.26 cos(pi t/0.8)
(t from impact): deepest point at t = 0.4 tau, where the penetration is the integral
4.26 * 0.8/pi = 1.08479 a_min (evaluated here in closed form; the tool's value is the
sampled h, so the tolerance is the change of h over one sample near the extremum, ~1e-4),
an upward speed of +4.26 u* later (rebound). A second run moves at u_z = -4.26 exp(-t/0.1),
never upwards: no rebound. Forces: peaks planted at known values (total 700, contact 500,
hydrodynamic 250, bottom wall -2000 with -300 from the grains; in the side file <stem>_split.dat
of compute force/split contact 400, lubrication 60, repulsion 40) must be printed as such. a_I is
read from a dump next to the series (type-3 radius 2.25). Bad inputs: an empty file and a series
without the force columns must be refused with their names in the message.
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

TOOLS = os.path.join(here, "..", "..", "tools")
AI, DT = 2.25, 0.00707


def run(tool, *args):
    out = subprocess.run([sys.executable, os.path.join(TOOLS, tool), *args], capture_output=True, text=True)
    print(out.stdout, out.stderr)
    return out


def series(path, u_after):
    t = DT * np.arange(-10, 170)                  # to 1.13 tau: one extremum of the cosine
    ta = np.maximum(t, 0)
    uz = np.where(t < 0, -4.26, u_after(ta))
    h = np.concatenate(([0.0], np.cumsum(0.5 * (uz[1:] + uz[:-1]) * DT)))   # z from u (trapezoid)
    zI = AI + h - h[10]                                                      # z_I = a_I at t = 0
    bump = np.exp(-((ta - 0.2) / 0.05) ** 2) * (t >= 0)
    write_series(path, t, zI, uz, v_Ftot=700 * bump, v_Fc=500 * bump, v_Fh=250 * bump,
                 v_Fbot=-2000 * bump, v_Fbotp=-300 * bump)
    with open(os.path.splitext(path)[0] + "_split.dat", "w") as fh:   # compute force/split
        fh.write("# TimeStep v_t v_Fcs v_Flub v_Frep v_Fhs v_Fbc v_Fbl v_Fbr\n")
        for k in range(len(t)):
            b = bump[k]
            fh.write(f"{5 * k} {t[k]} {400 * b} {60 * b} {40 * b} {250 * b} {-280 * b} {-15 * b} {-5 * b}\n")
    with open(os.path.splitext(path)[0] + ".dump", "w") as fh:
        fh.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n"
                 "0 18\n0 18\n0 20\nITEM: ATOMS id type radius x y z\n"
                 "1 1 1.0 1 1 1\n2 3 2.25 9 9 12\n")


def main():
    with tempfile.TemporaryDirectory() as d:
        f1, f2 = os.path.join(d, "reb.dat"), os.path.join(d, "sink.dat")
        series(f1, lambda t: -4.26 * np.cos(np.pi * t / 0.8))
        series(f2, lambda t: -4.26 * np.exp(-t / 0.1))
        out = run("fig2_trajectories.py", f1, f2, "-o", os.path.join(d, "fig2.png"))
        assert out.returncode == 0 and os.path.getsize(os.path.join(d, "fig2.png")) > 1000
        r = re.findall(r"a_I = (\S+), rebound = (\w+) .* max penetration (\S+) a_min at t = (\S+) tau",
                       out.stdout)
        assert [x[0] for x in r] == ["2.25", "2.25"] and [x[1] for x in r] == ["yes", "no"], r
        hmax = 4.26 * 0.8 / np.pi
        assert abs(float(r[0][2]) - hmax) < 2e-3 and abs(float(r[0][3]) - 0.4) <= DT, r
        assert abs(float(r[1][2]) - 0.426) < 2e-3, r       # 4.26 * 0.1 (1 - e^-11)
        out = run("fig3_forces.py", f1, "-o", os.path.join(d, "fig3.png"))
        assert out.returncode == 0 and os.path.getsize(os.path.join(d, "fig3.png")) > 1000
        m = re.search(r"peak F_tot (\S+), F_c (\S+), F_h (\S+), bottom wall (\S+) \(grains (\S+)\)", out.stdout)
        got = [float(v) for v in m.groups()]
        # the bump's peak at t = 0.2 falls between samples: 1 - exp(-(DT/2/0.05)^2) < 5e-3
        for g, want in zip(got, (700, 500, 250, 2000, 300)):
            assert abs(g / want - 1) < 5e-3, (got, want)
        m = re.search(r"split: contact (\S+), lubrication (\S+), repulsion (\S+) F0", out.stdout)
        for g, want in zip(m.groups(), (400, 60, 40)):
            assert abs(float(g) / want - 1) < 5e-3, (m.groups(), want)
        out = run("fig3_forces.py", f1, "--no-split", "-o", os.path.join(d, "fig3n.png"))
        assert out.returncode == 0 and "split: contact nan" in out.stdout, out.stdout
        empty = os.path.join(d, "empty.dat")
        open(empty, "w").close()
        out = run("fig2_trajectories.py", empty, "--aI", "2.25")
        assert out.returncode != 0 and "empty file" in out.stderr
        partial = os.path.join(d, "partial.dat")
        with open(partial, "w") as fh:
            fh.write("# TimeStep v_t v_zI v_uz\n0 0 3 -4\n5 0.01 2 -4\n")
        out = run("fig3_forces.py", partial, "--aI", "2.25")
        assert out.returncode != 0 and "v_Ftot" in out.stderr and "missing column" in out.stderr
    print("test_fig2_fig3: OK")


if __name__ == "__main__":
    main()
