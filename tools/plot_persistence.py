#!/usr/bin/python3
"""Paper Fig. 8 from `compute contact/persistence` output: (a) the persistence diagram of one
snapshot, (b) TP0/N against time with a force on a second axis.

    /usr/bin/python3 tools/plot_persistence.py --diagram persistence.diagram [--step S] \\
        --series persistence.dat --tp c_pers[2] --force v_Fc [--t v_t] [--tau 1] [--t0 0] \\
        [-o fig8.png]

--diagram: a `dump local` file of the compute's (birth, death) columns (several snapshots;
           --step picks one, default the last). Values are in units of the compute's norm
           (F0 by default), as in the paper; death -1 = never dies, drawn on the line
           death = -1 as the paper does.
--series:  a `fix ave/time` file with a time column (--t), TP0/N (--tp) and a force (--force,
           e.g. F_z^{I,c}/F0). Time is shown as (t - t0)/tau: with in.impact's v_t (already
           t/tau) leave --tau 1; with LAMMPS time in code units pass --tau 0.70710678 (a_min = g = 1).
Either input may be given alone. Prints a summary (and writes it to <out>_summary.txt):
the snapshot's pair counts, TP0 and largest persistence; the peak times of TP0/N and of the
force, and their correlation coefficient.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lbfs_timeseries import read_ave_time  # noqa: E402


def read_dump_local(path):
    """Snapshots of a `dump local` file: list of (step, array of rows)."""
    snaps = []
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            k += 4
            while not lines[k].startswith("ITEM: ENTRIES"):
                k += 1
            ncol = len(lines[k].split()) - 2    # "ITEM: ENTRIES c1 c2 ..."
            rows = [[float(v) for v in lines[k + 1 + r].split()] for r in range(n)]
            snaps.append((step, np.array(rows, dtype=float).reshape(n, ncol)))
            k += 1 + n
        else:
            k += 1
    if not snaps:
        raise ValueError(f"{path}: no dump local snapshot")
    return snaps


def diagram_summary(pairs):
    fin = pairs[pairs[:, 1] >= 0.0] if len(pairs) else pairs
    life = fin[:, 1] - fin[:, 0] if len(fin) else np.zeros(0)
    return {"finite": int(len(fin)), "infinite": int(len(pairs) - len(fin)),
            "TP0": float(life.sum()), "largest": float(life.max()) if len(life) else 0.0}


def series_summary(t, tp, force):
    kt, kf = int(np.argmax(tp)), int(np.argmax(force))
    corr = float(np.corrcoef(tp, force)[0, 1]) if np.std(tp) > 0 and np.std(force) > 0 else float("nan")
    return {"t_peak_TP0N": float(t[kt]), "peak_TP0N": float(tp[kt]), "t_peak_force": float(t[kf]),
            "peak_force": float(force[kf]), "correlation": corr}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--diagram")
    ap.add_argument("--step", type=int, help="snapshot of --diagram (default: the last)")
    ap.add_argument("--series")
    ap.add_argument("--t", default="v_t", help="time column of --series")
    ap.add_argument("--tp", default="c_pers[2]", help="TP0/N column of --series")
    ap.add_argument("--force", default="v_Fc", help="force column of --series (in F0)")
    ap.add_argument("--tau", type=float, default=1.0, help="time unit tau in the file's units")
    ap.add_argument("--t0", type=float, default=0.0, help="time origin (impact), in the file's units")
    ap.add_argument("-o", "--out", default="persistence.png")
    a = ap.parse_args(argv)
    if not a.diagram and not a.series:
        ap.error("give --diagram, --series or both")

    summary = {}
    pairs = None
    if a.diagram:
        snaps = read_dump_local(a.diagram)
        if a.step is None:
            step, pairs = snaps[-1]
        else:
            match = [s for s in snaps if s[0] == a.step]
            if not match:
                sys.exit(f"plot_persistence: no step {a.step} in {a.diagram} "
                         f"(have {', '.join(str(s[0]) for s in snaps)})")
            step, pairs = match[0]
        if pairs.shape[1] != 2:
            sys.exit(f"plot_persistence: {a.diagram} has {pairs.shape[1]} columns, not (birth, death)")
        summary["step"] = step
        summary.update(diagram_summary(pairs))
    if a.series:
        d = read_ave_time(a.series)
        for c in (a.t, a.tp, a.force):
            if c not in d:
                sys.exit(f"plot_persistence: no column '{c}' in {a.series} (have: {', '.join(d)})")
        t = (d[a.t] - a.t0) / a.tau
        summary.update(series_summary(t, d[a.tp], d[a.force]))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [p for p in ("diagram", "series") if getattr(a, p)]
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4.2), squeeze=False)
    for ax, p in zip(axes[0], panels):
        if p == "diagram":
            fin = pairs[pairs[:, 1] >= 0.0]
            inf = pairs[pairs[:, 1] < 0.0]
            top = max(1.0, float(pairs.max()) if len(pairs) else 1.0) * 1.05
            ax.plot([0, top], [0, top], color="0.6", lw=0.8)
            ax.scatter(fin[:, 0], fin[:, 1], s=14, color="tab:red", label="finite")
            ax.scatter(inf[:, 0], inf[:, 1], s=14, marker="x", color="k", label="death = -1")
            ax.set_xlabel(r"$\theta_{f,b}$ (birth, $F/F_0$)")
            ax.set_ylabel(r"$\theta_{f,d}$ (death, $F/F_0$)")
            ax.set_title(f"(a) persistence diagram, step {summary['step']}")
            ax.legend(loc="lower right", fontsize=8)
        else:
            ax.plot(t, d[a.tp], color="tab:red", label=r"$TP_0/N$")
            ax.set_xlabel(r"$t/\tau$")
            ax.set_ylabel(r"$TP_0/N$", color="tab:red")
            ax2 = ax.twinx()
            ax2.plot(t, d[a.force], "--", color="tab:blue")
            ax2.set_ylabel(f"{a.force} ($F/F_0$)", color="tab:blue")
            ax.set_title(r"(b) $TP_0/N$ and the force")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)

    text = "\n".join(f"{k} {v}" for k, v in summary.items())
    print(text)
    with open(os.path.splitext(a.out)[0] + "_summary.txt", "w") as fh:
        fh.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
