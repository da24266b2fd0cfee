#!/usr/bin/python3
"""Every paper figure of the study from one results folder: `make figures`.

    /usr/bin/python3 tools/study_figures.py [--results examples/impact/results] [-o out/figures]
        [--only fig2_authors,fig5_authors,...] [--list]

The results folder holds what run.sh and tools/lbfs_sweep.py write, copied there: time series
named impact_N<N>_phi<phi>_mu<mu>_u<u0>[_<conv>_<model>].dat (no suffix: the physical
defaults), with their _split.dat, _persistence.dat and .persistence files when written, and
sweep CSVs sweep_N<N>_<conv>.csv. Each figure below is drawn by its own figure command (the
commands of docs/tools.md, called with the files it selects), its printout kept in
<out>/<figure>.txt; a figure whose inputs are missing is skipped with the reason. The same
(N, phi, mu, u0, convention) found under two spellings (phi0.5 and phi0.50) is used once: the
one with more side files, then the shorter name.
Exit status 1 if a figure command fails (0 when figures are only skipped).
"""
import argparse
import contextlib
import glob
import io
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lbfs_analysis as la  # noqa: E402
from plot_persistence import read_dump_local  # noqa: E402

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NAME = re.compile(r"^impact_N(\d+)_phi([0-9.]+)_mu([0-9.]+)_u([0-9.]+)(?:_(authors|physical)_(authors|consistent))?\.dat$")
CONV = {"authors": "authors_authors", "physical": ""}    # the convention -> run-name suffix


SIDE = ("_split.dat", "_persistence.dat", ".persistence", ".dump")


def sides(path):
    """How many of a run's side files (split, persistence, diagram, dump) are next to it."""
    stem = os.path.splitext(path)[0]
    return sum(os.path.isfile(stem + s) for s in SIDE)


def runs(results):
    """{(N, phi, mu, u0, suffix): path} of the time series in the folder. Of two spellings of
    one run the one with more side files is used, then the shorter name."""
    found = {}
    for p in sorted(glob.glob(os.path.join(results, "impact_*.dat"))):
        m = NAME.match(os.path.basename(p))
        if not m:
            continue
        suffix = f"{m.group(5)}_{m.group(6)}" if m.group(5) else ""
        key = (int(m.group(1)), round(float(m.group(2)), 6), round(float(m.group(3)), 6),
               round(float(m.group(4)), 6), suffix)
        if key not in found or (sides(p), -len(p)) > (sides(found[key]), -len(found[key])):
            found[key] = p
    return found


def select(found, conv, **fix):
    """Series of one convention with the given inputs fixed (floats to 1e-6), sorted by key."""
    out = []
    for key, p in sorted(found.items()):
        N, phi, mu, u0, suffix = key
        vals = {"N": N, "phi": phi, "mu": mu, "u0": u0}
        if suffix != CONV[conv]:
            continue
        ok = True
        for k, v in fix.items():
            allowed = v if isinstance(v, (list, tuple)) else [v]
            ok = ok and any(abs(vals[k] - float(a)) < 1e-6 for a in allowed)
        if ok:
            out.append((vals, p))
    return out


def radii(sel):
    """--aI for the selected runs: the paper's a_I of each run's N."""
    return ",".join(f"{la.PAPER_AI[v['N']]:g}" for v, _ in sel)


def series_args(sel, label):
    return [p for _, p in sel] + ["--aI", radii(sel), "--labels", ",".join(label(v) for v, _ in sel)]


def figures(results, found):
    """(name, module, argv or None, reason) for every figure of the study."""
    out = []

    def add(name, module, argv, need, reason):
        out.append((name, module, argv if need else None, reason))

    for conv in ("authors", "physical"):
        phis = select(found, conv, N=2000, mu=1, u0=4.26)
        add(f"fig2_{conv}", "fig2_trajectories", series_args(phis, lambda v: f"phi {v['phi']:.2f}"),
            len(phis) >= 2, f"N = 2000, mu = 1, u0 = 4.26, {conv}: two phi or more")
        pair = select(found, conv, N=2000, mu=1, u0=4.26, phi=[0.50, 0.54])
        add(f"fig3_{conv}", "fig3_forces", series_args(pair, lambda v: f"phi {v['phi']:.2f}"),
            len(pair) == 2, f"N = 2000, mu = 1, u0 = 4.26, {conv}: phi 0.50 and 0.54")
        one = select(found, conv, N=2000, mu=1, u0=4.26, phi=0.54)
        add(f"fig4_{conv}", "fig4_hertz_fit", series_args(one, lambda v: f"a_I {la.PAPER_AI[v['N']]:g}"),
            len(one) == 1, f"N = 2000, phi 0.54, mu = 1, u0 = 4.26, {conv}")
        csv = os.path.join(results, f"sweep_N1200_{conv}.csv")
        have = os.path.isfile(csv)
        add(f"fig5_{conv}", "fig5_phase", [csv, "--y", "u0", "--where", "mu=1"], have, f"{os.path.basename(csv)}")
        add(f"fig6a_{conv}", "fig5_phase", [csv, "--y", "mu", "--where", "u0=4.26"], have, f"{os.path.basename(csv)}")
        add(f"fig6b_{conv}", "fig6b_impulse", [csv, "--where", "u0=4.26"], have, f"{os.path.basename(csv)}")
        mus = select(found, conv, N=2000, phi=0.54, u0=4.26, mu=[0, 1])
        add(f"fig6c_{conv}", "fig3_forces", series_args(mus, lambda v: f"mu {v['mu']:g}"),
            len(mus) == 2, f"N = 2000, phi 0.54, u0 = 4.26, {conv}: mu 0 and 1")
        sizes = select(found, conv, phi=0.54, mu=1, u0=4.26)
        add(f"figB_{conv}", "figB_size_collapse", [p for _, p in sizes] + ["--aI", radii(sizes)],
            len(sizes) >= 2, f"phi 0.54, mu = 1, u0 = 4.26, {conv}: two N or more")
        if len(one) == 1:
            out.append(persistence(f"fig8_{conv}", one[0][1]))
        else:
            out.append((f"fig8_{conv}", "plot_persistence", None, f"N = 2000, phi 0.54, mu = 1, {conv}"))
    return out


def persistence(name, dat):
    """Fig. 8: TP0/N with the contact force on the impactor against t/tau from impact, and the
    diagram of the .persistence snapshot nearest the peak of that force (the paper's "0.1 tau
    after impact" is its force peak; the impacts here peak later: examples/impact/README.md)."""
    stem = os.path.splitext(dat)[0]
    series, diagram = stem + "_persistence.dat", stem + ".persistence"
    if not os.path.isfile(series):
        return (name, "plot_persistence", None, f"{os.path.basename(series)}")
    d = la.read_series(dat, ("v_t", "v_zI"))
    k = la.impact_index(d, la.PAPER_AI[la.n_from_name(dat)])
    t0 = float(d["v_t"][k])
    argv = ["--series", series, "--tp", "c_pers[2]", "--force", "v_Fcs", "--t0", f"{t0:.12g}"]
    ps = la.read_series(series, ("TimeStep", "v_t", "v_Fcs"))
    if os.path.isfile(diagram):
        steps = [step for step, _ in read_dump_local(diagram)]
        peak = ps["TimeStep"][int(np.argmax(ps["v_Fcs"]))]
        argv += ["--diagram", diagram, "--step", str(min(steps, key=lambda s: abs(s - peak)))]
    return (name, "plot_persistence", argv, "")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--results", default=os.path.join(TOP, "examples", "impact", "results"),
                    help="folder of runs and sweep CSVs (examples/impact/results)")
    ap.add_argument("-o", "--out", default=os.path.join(TOP, "out", "figures"), help="output folder")
    ap.add_argument("--only", default="", help="comma-separated figure names (see --list)")
    ap.add_argument("--list", action="store_true", help="print the figures and their inputs, draw none")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.results):
        sys.exit(f"study_figures: --results {a.results}: no such folder")
    found = runs(a.results)
    todo = figures(a.results, found)
    names = [t[0] for t in todo]
    only = [s for s in a.only.split(",") if s]
    bad = [s for s in only if s not in names]
    if bad:
        sys.exit(f"study_figures: --only: unknown figure(s) {', '.join(bad)} (known: {', '.join(names)})")
    os.makedirs(a.out, exist_ok=True)
    drawn, skipped, failed = [], [], []
    for name, module, args, reason in todo:
        if only and name not in only:
            continue
        if args is None:
            print(f"{name}: skipped, missing {reason}")
            skipped.append(name)
            continue
        if a.list:
            print(f"{name}: {module}.py {' '.join(os.path.relpath(x) if os.path.exists(x) else x for x in args)}")
            continue
        target = os.path.join(a.out, name + ".png")
        buf = io.StringIO()
        error = None
        try:
            with contextlib.redirect_stdout(buf):
                __import__(module).main(args + ["-o", target])
        except SystemExit as e:    # a figure command's sys.exit: an error unless code 0
            error = e if e.code not in (0, None) else None
        except Exception as e:     # a figure command's error: report it, go on
            error = e
        if error is None:
            status = "drawn"
            drawn.append(name)
        else:
            buf.write(f"\nFAILED: {error}\n")
            failed.append(name)
            status = f"FAILED ({error})"
        with open(os.path.join(a.out, name + ".txt"), "w") as fh:
            fh.write(f"# {module}.py {' '.join(args)}\n" + buf.getvalue())
        print(f"{name}: {status} -> {target}")
    if not a.list:
        print(f"study_figures: {len(drawn)} drawn, {len(skipped)} skipped, {len(failed)} failed; in {a.out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
