#!/usr/bin/python3
"""Read LAMMPS `fix ave/time` (or `fix print`) time series and plot them.

Library use:  from lbfs_timeseries import read_ave_time
CLI:          /usr/bin/python3 tools/lbfs_timeseries.py FILE --x COL --y COL[,COL...] -o out.png

A `fix ave/time` file starts with comment lines; the last one names the columns
("# TimeStep v_z v_vz ..."). Returns a dict column -> numpy array.
"""
import argparse
import sys

import numpy as np


def read_ave_time(path):
    names = None
    rows = []
    with open(path) as fh:
        for line in fh:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                names = s[1:].split()
                continue
            rows.append([float(v) for v in s.split()])
    if names is None:
        raise ValueError(f"{path}: no '# column names' header line")
    if not rows:
        raise ValueError(f"{path}: no data rows")
    data = np.array(rows)
    if data.shape[1] != len(names):
        raise ValueError(f"{path}: {data.shape[1]} columns but header names {len(names)}")
    return {n: data[:, k] for k, n in enumerate(names)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("file")
    ap.add_argument("--x", default="TimeStep", help="column for the abscissa")
    ap.add_argument("--y", required=True, help="comma-separated columns to plot")
    ap.add_argument("-o", "--out", required=True, help="output image (png, pdf, svg)")
    a = ap.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = read_ave_time(a.file)
    cols = a.y.split(",")
    for c in [a.x] + cols:
        if c not in d:
            sys.exit(f"lbfs_timeseries: no column '{c}' in {a.file} (have: {', '.join(d)})")
    fig, axes = plt.subplots(len(cols), 1, sharex=True, figsize=(6, 2.2 * len(cols)), squeeze=False)
    for ax, c in zip(axes[:, 0], cols):
        ax.plot(d[a.x], d[c])
        ax.set_ylabel(c)
    axes[-1, 0].set_xlabel(a.x)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"lbfs_timeseries: wrote {a.out}")


if __name__ == "__main__":
    main()
