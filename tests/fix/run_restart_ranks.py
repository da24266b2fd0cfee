#!/usr/bin/python3
"""fix lb/freesurface: restart files are independent of the rank count.

Reference: 200 steps on 1 rank (written at 100, continued on 1 rank). Then: written by 2 ranks,
continued on 1 and on 4; written by 4 ranks, continued on 2. The fluid record at the end must
match the reference within TOL (round-off of the MPI reductions of the impactor's load; the
restart itself is exact: the record is in global cell order).
usage: run_restart_ranks.py LMP PLUGIN INPUT [TOL]
"""
import os, struct, subprocess, sys

lmp, plugin, inp = sys.argv[1:4]
TOL = float(sys.argv[4]) if len(sys.argv) > 4 else 1e-11
env = dict(os.environ, OMP_NUM_THREADS="1")


def run(np_, stage, name):
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_), lmp, "-log",
           "none", "-nocite", "-screen", "none", "-var", "lbfs_plugin", plugin, "-var", "stage",
           stage, "-var", "name", name, "-var", "nsteps", "100", "-in", inp]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{p.stdout}\n{p.stderr}")


def record(path):
    b = open(path, "rb").read()
    i = b.find(struct.pack("<d", 20211205.0))
    h = struct.unpack_from("<10d", b, i)
    return struct.unpack_from(f"<{int(h[2] * h[3] * h[4] * h[5])}d", b, i + 8 * int(h[9]))


def chain(np_write, np_read):
    name = f"rr_w{np_write}_r{np_read}"
    run(np_write, "write", name)
    run(np_read, "read", name)
    return record(name + "_end.restart")


ref = chain(1, 1)
ok = True
for w, r in [(2, 1), (2, 4), (4, 2)]:
    rec = chain(w, r)
    d = max(abs(a - b) for a, b in zip(ref, rec))
    bad = d > TOL or len(rec) != len(ref)
    ok = ok and not bad
    print(f"written on {w} ranks, continued on {r}: fluid max|diff| vs serial {d:.3e} "
          f"(tol {TOL}) {'FAIL' if bad else 'ok'}")
sys.exit(0 if ok else 1)
