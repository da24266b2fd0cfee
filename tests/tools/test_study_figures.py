"""tools/study_figures.py (`make figures`) on a synthetic results folder with known answers.

Folder: two N = 2000 runs of the authors' convention at phi 0.50 and 0.54 (mu = 1, u0 = 4.26;
a_I = 4.5 is the paper's for N = 2000, and no dump is written, so the tool must pass it), the
0.54 run also under a second spelling (phi0.540, mu1.0) that must be used once only; a physical
run at phi 0.54 alone; a _persistence.dat next to the authors' phi 0.54 run with a TP0/N peak
planted 0.15 tau after the impact and a contact-force peak 0.10 tau after it, while the series
starts 0.2 tau before the impact (the printed peak times must be measured from the impact, to
one sample of 0.00707 tau), and a .persistence diagram file with snapshots every 100 steps, of
which the one nearest the force peak (step 210) must be drawn; no sweep CSV. Expected: fig2/fig3/fig4 of the authors drawn, fig2
and fig3 of the physical convention skipped (one phi), every fig5/6 skipped (no CSV), fig8
drawn with the planted times, exit status 0; then a sweep CSV without rows: its figures fail
and are reported, the rest drawn, exit status 1; an unknown --only name is refused with the list.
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

TOOL = os.path.join(here, "..", "..", "tools", "study_figures.py")
AI, DT = 4.5, 0.00707


def series(path, rebound):
    t = DT * np.arange(-28, 200)                  # impact at sample 28, t = 0
    ta = np.maximum(t, 0)
    uz = np.where(t < 0, -4.26, -4.26 * (np.cos(np.pi * ta / 0.8) if rebound else np.exp(-ta / 0.1)))
    h = np.concatenate(([0.0], np.cumsum(0.5 * (uz[1:] + uz[:-1]) * DT)))
    zI = AI + h - h[28]
    bump = np.exp(-((ta - 0.2) / 0.05) ** 2) * (t >= 0)
    write_series(path, t + 1.0, zI, uz, v_Ftot=700 * bump, v_Fc=500 * bump, v_Fh=250 * bump,
                 v_Fbot=-2000 * bump, v_Fbotp=-300 * bump)   # the clock starts 1 tau before
    return t + 1.0


def main():
    with tempfile.TemporaryDirectory() as d:
        res, out = os.path.join(d, "results"), os.path.join(d, "figs")
        os.makedirs(res)
        a = "_authors_authors"
        series(os.path.join(res, f"impact_N2000_phi0.50_mu1_u4.26{a}.dat"), False)
        t = series(os.path.join(res, f"impact_N2000_phi0.54_mu1_u4.26{a}.dat"), True)
        series(os.path.join(res, f"impact_N2000_phi0.540_mu1.0_u4.26{a}.dat"), True)
        series(os.path.join(res, "impact_N2000_phi0.54_mu1_u4.26.dat"), True)
        ti = t - 1.0                                           # from the impact
        tp = np.exp(-((ti - 0.15) / 0.03) ** 2)
        fc = 300 * np.exp(-((ti - 0.10) / 0.03) ** 2)
        with open(os.path.join(res, f"impact_N2000_phi0.54_mu1_u4.26{a}_persistence.dat"), "w") as fh:
            fh.write("# TimeStep v_t c_pers[1] c_pers[2] c_pers[3] c_pers[4] c_pers[5] v_Fcs\n")
            for k in range(len(t)):
                fh.write(f"{5 * k} {t[k]:.12g} 0 {tp[k]:.12g} 0 0 0 {fc[k]:.12g}\n")
        # diagram snapshots every 100 steps: the force peak is at sample 28 + 14 (step 210),
        # so the snapshot of step 200 must be drawn
        with open(os.path.join(res, f"impact_N2000_phi0.54_mu1_u4.26{a}.persistence"), "w") as fh:
            for step in range(0, 1000, 100):
                fh.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS ff ff ff\n"
                         f"0 30\n0 30\n0 24\nITEM: ENTRIES c_pers[1] c_pers[2]\n{step + 1} {step + 0.5}\n5 -1\n")
        r = subprocess.run([sys.executable, TOOL, "--results", res, "-o", out], capture_output=True, text=True)
        print(r.stdout, r.stderr)
        assert r.returncode == 0, r.returncode
        for f in ("fig2_authors", "fig3_authors", "fig4_authors", "fig8_authors"):
            assert os.path.isfile(os.path.join(out, f + ".png")), f
            assert f"{f}: drawn" in r.stdout, f
        for f in ("fig2_physical", "fig3_physical", "fig5_authors", "fig6a_authors", "fig6b_physical",
                  "fig6c_authors"):
            assert f"{f}: skipped" in r.stdout, f
            assert not os.path.exists(os.path.join(out, f + ".png")), f
        # one file per (N, phi, mu, u0, convention): the second spelling is not drawn again
        cmd = open(os.path.join(out, "fig2_authors.txt")).readline()
        assert cmd.count(".dat") == 2 and "phi0.540" not in cmd, cmd
        assert "--aI 4.5,4.5" in cmd, cmd
        # rebound as planted: yes for phi 0.54, no for 0.50 (fig2's own printout)
        txt = open(os.path.join(out, "fig2_authors.txt")).read()
        assert re.search(r"phi0\.50_\S+: a_I = 4\.5, rebound = no", txt), txt
        assert re.search(r"phi0\.54_\S+: a_I = 4\.5, rebound = yes", txt), txt
        pers = dict(line.split(" ", 1) for line in open(os.path.join(out, "fig8_authors.txt")).read().split("\n")
                    if line and not line.startswith("#") and " " in line)
        assert abs(float(pers["t_peak_TP0N"]) - 0.15) <= DT, pers
        assert abs(float(pers["t_peak_force"]) - 0.10) <= DT, pers
        assert pers["step"] == "200" and pers["TP0"] != "0.0", pers
        assert "study_figures: 5 drawn" in r.stdout, r.stdout    # fig2/3/4/8 authors, figB none
        # a figure command that fails (a sweep CSV without rows) is reported, the others still
        # drawn, and the exit status is 1
        with open(os.path.join(res, "sweep_N1200_authors.csv"), "w") as fh:
            fh.write("phi,mu,u0,N,conv,rebound\n")
        r = subprocess.run([sys.executable, TOOL, "--results", res, "-o", out], capture_output=True, text=True)
        print(r.stdout, r.stderr)
        assert r.returncode == 1, r.returncode
        assert "fig5_authors: FAILED" in r.stdout and "fig2_authors: drawn" in r.stdout, r.stdout
        assert "FAILED" in open(os.path.join(out, "fig5_authors.txt")).read()
        bad = subprocess.run([sys.executable, TOOL, "--results", res, "-o", out, "--only", "fig9"],
                             capture_output=True, text=True)
        assert bad.returncode != 0 and "unknown figure(s) fig9" in bad.stderr and "fig2_authors" in bad.stderr, bad
    print("test_study_figures: OK")


if __name__ == "__main__":
    main()
