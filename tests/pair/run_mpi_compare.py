#!/usr/bin/python3
"""Serial (newton on) vs `mpirun -np 2` and `-np 4`, newton on and off: runs tests/pair/in.mpi under lmp_lbfs and asserts
that positions, velocities, forces and torques agree to round-off (relative 1e-9 of their
largest value), that the decomposition really split the box, and that neighbour lists were
rebuilt during the run (so history migrated with atoms across ranks).
usage: run_mpi_compare.py <lmp_lbfs> <lbfsplugin.so> <tests/pair dir> <potentials dir>"""
import os
import re
import subprocess
import sys

lmp, plugin, here, potdir = sys.argv[1:5]
workdir = os.getcwd()


def run(np_, newton="on"):
    dump = os.path.join(workdir, f"mpi_np{np_}_{newton}.dump")
    log = os.path.join(workdir, f"mpi_np{np_}_{newton}.log")
    script = os.path.join(workdir, "in.mpi_driver")
    with open(script, "w") as f:
        f.write(f"plugin load {plugin}\ninclude {here}/in.mpi\n")
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_), lmp,
           "-log", log, "-nocite", "-screen", "none", "-var", "datadir", here,
           "-var", "potdir", potdir, "-var", "dumpfile", dump, "-var", "newton", newton, "-in", script]
    subprocess.run(cmd, check=True, timeout=300)
    text = open(log).read()
    grid = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid", text)
    builds = int(re.search(r"Neighbor list builds = (\d+)", text).group(1))
    rows = {}
    for line in open(dump).read().split("ITEM: ATOMS")[1].strip().splitlines()[1:]:
        v = line.split()
        rows[int(v[0])] = [float(x) for x in v[1:]]
    return rows, grid.groups(), builds


ref, grid1, builds1 = run(1)
assert len(ref) == 64, len(ref)
assert builds1 >= 2, f"only {builds1} neighbour list builds: no reneighbouring tested"
cols = ["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "tqx", "tqy", "tqz"]
scale = [max(abs(r[k]) for r in ref.values()) for k in range(len(cols))]
ok = True
for np_, newton in ((2, "on"), (4, "on"), (2, "off"), (4, "off")):
    rows, grid, builds = run(np_, newton)
    nprocs = 1
    for g in grid:
        nprocs *= int(g)
    assert nprocs == np_, grid
    worst = 0.0
    for k, c in enumerate(cols):
        d = max(abs(rows[i][k] - ref[i][k]) for i in ref) / scale[k]
        worst = max(worst, d)
        if d > 1e-9:
            ok = False
            print(f"np {np_} newton {newton}: {c} differs by {d:.3e} (relative to its max {scale[k]:.3e})")
    print(f"np {np_} newton {newton} (grid {'x'.join(grid)}, {builds} neighbour builds): worst relative "
          f"difference {worst:.3e}")
print("serial neighbour builds:", builds1)
sys.exit(0 if ok else 1)
