#!/usr/bin/python3
"""compute force/split through a coupled run (tests/analysis/in.force_split): for the grains,
the impactor and all atoms, on every thermo step,
  * the five parts (contact normal, contact tangential, lubrication, repulsion, hydrodynamic)
    sum to the group's total force minus its weight (compute reduce sum fx fy fz - m g):
    relative 1e-12 of the largest part (the parts are recomputed by single() and the wall
    evaluation in the step's state: round-off only);
  * the per-wall parts of group all sum to fix wall/suspension's own wall force (f_walls);
  * grains + impactor = all, part by part (forces between the two groups cancel);
  * and the run is not trivial: every part of the grains' force is nonzero somewhere.
Serial newton on, then mpirun -np 2 newton off and -np 4 newton on against serial (1e-9 of the
largest part: the trajectories differ by round-off).
usage: check_force_split.py <lmp_lbfs> <lbfsplugin.so> <tests/analysis dir> <potentials dir>
"""
import os
import subprocess
import sys

lmp, plugin, here, potdir = sys.argv[1:5]
G = 20.0          # fix gravity 20 vector 0 0 -1
NWALL = 2
NV = 18 + 12 * NWALL


def run(np_, newton):
    log = f"split_np{np_}_{newton}.log"
    subprocess.run(["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_), lmp,
                    "-log", log, "-nocite", "-screen", "none", "-var", "plugin", plugin, "-var",
                    "potdir", potdir, "-var", "newton", newton, "-in",
                    os.path.join(here, "in.force_split")], check=True, timeout=240)
    lines = open(log).read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("Step "))
    names = lines[k].split()
    rows = []
    for l in lines[k + 1:]:
        w = l.split()
        if not w or not w[0].isdigit():
            if w and w[0] == "Loop":
                break
            continue
        rows.append(dict(zip(names, map(float, w))))
    return rows


def vec(row, c, n):
    return [row[f"c_{c}[{k}]"] for k in range(1, n + 1)]


ok = True
ref = run(1, "on")
worst, nonzero = 0.0, [0.0] * 15
for row in ref:
    for g, m in (("s", "v_ms"), ("i", "v_mi"), ("a", "v_ma")):
        parts = vec(row, "f" + g, NV)
        total = vec(row, "t" + g, 3)
        scale = max(abs(v) for v in parts[:15]) or 1.0
        for k in range(3):
            want = total[k] - (-G * row[m] if k == 2 else 0.0)
            got = sum(parts[3 * p + k] for p in range(5))
            worst = max(worst, abs(got - want) / scale, abs(parts[15 + k] - got) / scale)
        if g == "s":
            nonzero = [max(a, abs(b)) for a, b in zip(nonzero, parts[:15])]
        if g == "a":
            for w in range(NWALL):
                for k in range(3):
                    got = sum(parts[18 + 12 * w + 3 * p + k] for p in range(4))
                    worst = max(worst, abs(got - row[f"f_walls[{3 * w + k + 1}]"]) / scale)
    fs, fi, fa = vec(row, "fs", NV), vec(row, "fi", NV), vec(row, "fa", NV)
    scale = max(abs(v) for v in fa[:15])
    worst = max(worst, max(abs(a + b - c) for a, b, c in zip(fs[:15], fi[:15], fa[:15])) / scale)
print(f"serial: {len(ref)} thermo steps, worst relative mismatch {worst:.2e} (limit 1e-12); "
      f"largest |part| components {[f'{v:.3g}' for v in nonzero]}")
if worst > 1e-12 or len(ref) < 5:
    ok = False
# contact n, t, lubrication, repulsion, hydrodynamic on the grains: each seen in the run
for p, name in enumerate(("contact normal", "contact tangential", "lubrication", "repulsion",
                          "hydrodynamic")):
    if max(nonzero[3 * p:3 * p + 3]) == 0.0:
        ok = False
        print(f"the {name} part is zero throughout: the test does not see it")

for np_, newton in ((2, "off"), (4, "on")):
    rows = run(np_, newton)
    d = 0.0
    for r, s in zip(rows, ref):
        for g in ("s", "i", "a"):
            a, b = vec(r, "f" + g, NV), vec(s, "f" + g, NV)
            scale = max(abs(v) for v in b[:15]) or 1.0
            d = max(d, max(abs(x - y) for x, y in zip(a, b)) / scale)
    good = len(rows) == len(ref) and d <= 1e-9
    print(f"np {np_} newton {newton}: parts differ from serial by {d:.2e} (limit 1e-9)")
    ok = ok and good
sys.exit(0 if ok else 1)
