#!/usr/bin/python3
"""Plot and summarise an impact run (examples/impact/in.impact output `<out>.dat`).

    /usr/bin/python3 tools/plot_impact.py impact.dat [--aI 2.25] [-o impact.png]

All quantities are in the paper's units (t/tau, z/a_min, u/u*, F/F0), as written by
in.impact. t = 0 is shifted to the moment of impact (the impactor's lowest point reaches the
initial free surface, z_I = a_I). u_z is positive upwards, so a rebound is u_z > 0 after the
maximum penetration. Prints a summary and writes it next to the figure (<out>_summary.txt).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lbfs_analysis import impact_index  # noqa: E402
from lbfs_timeseries import read_ave_time  # noqa: E402


def summarise(d, aI):
    t, z, uz = d["v_t"], d["v_zI"], d["v_uz"]
    t0 = t[impact_index(d, aI)]
    after = t >= t0
    k_min = np.argmin(np.where(after, z, np.inf))
    later = np.arange(len(t)) > k_min
    rebound = bool(np.any(uz[later] > 0)) if np.any(later) else False
    k_f = np.argmax(np.where(after, d["v_Ftot"], -np.inf))
    k_b = np.argmin(np.where(after, d["v_Fbot"], np.inf))
    return {
        "t_impact": t0,
        "max_penetration": aI - z[k_min],
        "t_max_penetration": t[k_min] - t0,
        "rebound": rebound,
        "max_uz_after_penetration": float(np.max(uz[later])) if np.any(later) else float("nan"),
        "peak_force_impactor": d["v_Ftot"][k_f],
        "t_peak_force": t[k_f] - t0,
        "peak_contact_force": float(np.max(np.where(after, d["v_Fc"], -np.inf))),
        "peak_bottom_force": -d["v_Fbot"][k_b],
        "peak_bottom_force_grains": -float(np.min(np.where(after, d["v_Fbotp"], np.inf))),
        "fluid_mass_drift": float((d["f_lb[25]"].max() - d["f_lb[25]"].min()) / d["f_lb[25]"][0]),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("file")
    ap.add_argument("--aI", type=float, default=2.25, help="impactor radius (a_min)")
    ap.add_argument("-o", "--out", default=None, help="figure (default: <file stem>.png)")
    ap.add_argument("--label", default="", help="title of the figure")
    a = ap.parse_args(argv)
    d = read_ave_time(a.file)
    s = summarise(d, a.aI)
    out = a.out or os.path.splitext(a.file)[0] + ".png"

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = d["v_t"] - s["t_impact"]
    fig, ax = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    ax[0, 0].plot(t, d["v_uz"])
    ax[0, 0].axhline(0, color="k", lw=0.5)
    ax[0, 0].set_ylabel(r"$u^I_z/u^*$ (up > 0)")
    ax[0, 1].plot(t, d["v_zI"])
    ax[0, 1].axhline(a.aI, color="k", lw=0.5, ls=":")
    ax[0, 1].set_ylabel(r"$z_I/a_{min}$ (surface at 0)")
    ax[1, 0].plot(t, d["v_Ftot"], label="total")
    ax[1, 0].plot(t, d["v_Fc"], "--", label="contact + lubrication")
    ax[1, 0].plot(t, d["v_Fh"], "-.", label="hydrodynamic")
    ax[1, 0].legend(fontsize=8)
    ax[1, 0].set_ylabel(r"$F^I_z/F_0$")
    ax[1, 1].plot(t, -d["v_Fbot"], label="total")
    ax[1, 1].plot(t, -d["v_Fbotp"], "--", label="grain contacts")
    ax[1, 1].legend(fontsize=8)
    ax[1, 1].set_ylabel(r"bottom-wall force $/F_0$ (down > 0)")
    for x in ax[1]:
        x.set_xlabel(r"$t/\tau$ (0 at impact)")
    for x in ax.flat:
        x.axvline(0, color="k", lw=0.5, ls=":")
    fig.suptitle(a.label or os.path.basename(a.file))
    fig.tight_layout()
    fig.savefig(out, dpi=110)

    lines = [f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}" for k, v in s.items()]
    text = "\n".join(lines) + "\n"
    with open(os.path.splitext(out)[0] + "_summary.txt", "w") as fh:
        fh.write(text)
    print(text + f"plot_impact: wrote {out}")


if __name__ == "__main__":
    main()
