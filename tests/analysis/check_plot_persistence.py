#!/usr/bin/python3
"""tools/plot_persistence.py on synthetic data with a known answer.

Diagram: a `dump local` file with two snapshots; step 500 holds App. C's diagram
((5, 30), (15, 25), (3, -1), (12, -1): TP0 = 35, largest 30 - 5 = 25), step 0 a single
infinite pair, step 250 none (an empty network; picking the wrong snapshot would show). Series: TP0/N = 2 exp(-((t - 0.30)/0.05)^2) and a force
40 exp(-((t - 0.32)/0.06)^2) + 5, written in LAMMPS time (t tau, tau = sqrt(1/2)) shifted by
t0 = 0.1: the tool must give the peaks at t/tau = 0.30 and 0.32 (grid points, so to 1e-12),
their heights, and the same correlation coefficient as numpy on the planted arrays.
usage: check_plot_persistence.py <tools dir>
"""
import math
import os
import subprocess
import sys

import numpy as np

tools = sys.argv[1]
ok = True


def check(name, got, want, tol=1e-12):
    global ok
    good = abs(got - want) <= tol * max(1.0, abs(want))
    print(f"{name}: {got} (expected {want}) {'ok' if good else 'WRONG'}")
    ok = ok and good


with open("synthetic.diagram", "w") as fh:
    for step, rows in ((0, [(7.0, -1.0)]), (250, []), (500, [(5, 30), (15, 25), (3, -1), (12, -1)])):
        fh.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{len(rows)}\n"
                 "ITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\nITEM: ENTRIES c_p[1] c_p[2]\n")
        fh.writelines(f"{b} {d}\n" for b, d in rows)

tau, t0 = math.sqrt(0.5), 0.1
t = np.round(np.arange(0, 201) * 0.005, 12)    # t/tau on a grid holding 0.30 and 0.32
tp = 2.0 * np.exp(-((t - 0.30) / 0.05) ** 2)
force = 40.0 * np.exp(-((t - 0.32) / 0.06) ** 2) + 5.0
with open("synthetic.dat", "w") as fh:
    fh.write("# synthetic\n# TimeStep v_time c_p[2] v_Fc\n")
    for k in range(len(t)):
        fh.write(f"{k} {t[k] * tau + t0:.17g} {tp[k]:.17g} {force[k]:.17g}\n")

res = subprocess.run([sys.executable, os.path.join(tools, "plot_persistence.py"), "--diagram",
                      "synthetic.diagram", "--step", "500", "--series", "synthetic.dat", "--t",
                      "v_time", "--tp", "c_p[2]", "--force", "v_Fc", "--tau", repr(tau), "--t0",
                      repr(t0), "-o", "synthetic.png"], capture_output=True, text=True)
print(res.stdout, res.stderr)
if res.returncode != 0:
    sys.exit(1)
s = dict(line.split(None, 1) for line in open("synthetic_summary.txt").read().splitlines())
check("step", int(s["step"]), 500, 0)
check("finite pairs", int(s["finite"]), 2, 0)
check("infinite pairs", int(s["infinite"]), 2, 0)
check("TP0", float(s["TP0"]), 35.0)
check("largest persistence", float(s["largest"]), 25.0)
check("t_peak TP0/N", float(s["t_peak_TP0N"]), 0.30)
check("peak TP0/N", float(s["peak_TP0N"]), 2.0)
check("t_peak force", float(s["t_peak_force"]), 0.32)
check("peak force", float(s["peak_force"]), 45.0)
check("correlation", float(s["correlation"]), float(np.corrcoef(tp, force)[0, 1]), 1e-9)
png = open("synthetic.png", "rb").read(8)
if png != b"\x89PNG\r\n\x1a\n":
    print("synthetic.png is not a PNG")
    ok = False
sys.exit(0 if ok else 1)
