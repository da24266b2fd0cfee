#!/usr/bin/python3
"""fix lb/freesurface: a restart written on P ranks continues on Q ranks like the serial run.

Reference: the uninterrupted serial run of 200 steps. Each chain writes a restart at step 100
on P ranks (the lattice goes to the side file <restart>.lbfs, MPI-IO, each rank its sub-box)
and continues it on Q ranks to step 200. The lattice at the end must match the reference
within TOL: the restart itself is exact (global cell order), the runs on several ranks differ
from the serial one by the round-off of the MPI reductions of the impactor's load (the same
tolerance as the serial-vs-MPI test); one chain uses LAMMPS's multi-file restart files. Then
a side file that is missing, belongs to another record or is truncated must stop the reading
run with a message naming the file, and a record of the earlier format (version 2) is refused.
Serial to serial must match bitwise. A version 3 record (no held bounce-back load) reads with
held = 0 and must then differ by more than TOL (the held load of bounceback_release matters).
usage: run_restart_ranks.py LMP PLUGIN INPUT [TOL]
"""
import os, re, shutil, struct, subprocess, sys

from lbfs_lattice import fluid_cells_only

lmp, plugin, inp = sys.argv[1:4]
TOL = float(sys.argv[4]) if len(sys.argv) > 4 else 1e-11
env = dict(os.environ, OMP_NUM_THREADS="1")


def run(np_, stage, name, nsteps=100, fail=False):
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_), lmp, "-log",
           "none", "-nocite", "-var", "lbfs_plugin", plugin, "-var", "stage", stage, "-var",
           "name", name, "-var", "nsteps", str(nsteps), "-in", inp]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    if (p.returncode != 0) != fail:
        sys.exit(f"{' '.join(cmd)} {'did not fail' if fail else 'failed'}:\n{p.stdout}\n{p.stderr}")
    return p.stdout + p.stderr


def lattice(path):
    """The cells of the side file of restart file `path` (its name is in the fix's record)."""
    b = open(path, "rb").read()
    i = b.find(struct.pack("<d", 20211205.0))
    h = struct.unpack_from("<12d", b, i)
    assert h[1] == 5.0, f"{path}: record version {h[1]}"
    name = b[i + 8 * int(h[9]):].split(b"\0", 1)[0].decode()
    side = open(name, "rb").read()
    magic, version, nx, ny, nz, nval, _, hbytes = struct.unpack_from("<8sqqqqqQq", side, 0)
    assert magic == b"LBFSLAT\0" and (nx, ny, nz, nval) == tuple(int(x) for x in h[2:6])
    assert len(side) == hbytes + 8 * nx * ny * nz * nval, f"{name}: length"
    return name, fluid_cells_only(struct.unpack_from(f"<{nx * ny * nz * nval}d", side, hbytes), nval)


def chain(np_write, np_read, prefix="rr"):
    name = f"{prefix}_w{np_write}_r{np_read}"
    run(np_write, "write", name)
    run(np_read, "read", name)
    return name.replace("%", "base")  # LAMMPS's header file of multi-file restarts


run(1, "full", "rr_full", nsteps=200)
_, ref = lattice("rr_full_end.restart")
ok = True
# The last one as LAMMPS multi-file restart files (a '%' in the name; FILE.base.lbfs).
# Serial to serial must be bitwise (the held load of one rank goes back unchanged).
for w, r, prefix in [(1, 1, "rr"), (1, 2, "rr"), (2, 1, "rr"), (2, 4, "rr"), (4, 1, "rr"),
                     (4, 2, "rr"), (2, 4, "rr_multi%")]:
    name = chain(w, r, prefix)
    _, rec = lattice(name + "_end.restart")
    d = max(abs(a - b) for a, b in zip(ref, rec))
    bad = d > (0.0 if w == r == 1 else TOL) or len(rec) != len(ref)
    ok = ok and not bad
    print(f"{name}: written on {w} ranks, continued on {r}: lattice max|diff| vs uninterrupted "
          f"serial {d:.3e} (tol {TOL}, {len(rec)} values) {'FAIL' if bad else 'ok'}")

# A broken side file stops the run at the fix command, naming the file.
side, _ = lattice("rr_w1_r2_half.restart")
end, _ = lattice("rr_w1_r2_end.restart")
cases = [("truncated", lambda: os.truncate(side, os.path.getsize(side) // 2),
          r"'%s' has \d+ bytes, expected \d+" % re.escape(side)),
         ("another record's", lambda: shutil.copyfile(end, side),
          r"'%s' belongs to another restart record" % re.escape(side)),
         ("missing", lambda: os.remove(side),
          r"opening of the lattice restart file '%s' failed" % re.escape(side))]
# A record of the earlier format (version 2: the lattice inside it) is refused.
b = bytearray(open("rr_w2_r1_half.restart", "rb").read())
i = b.find(struct.pack("<d", 20211205.0))
struct.pack_into("<d", b, i + 8, 2.0)
open("rr_v2_half.restart", "wb").write(b)
out = run(1, "read", "rr_v2", fail=True)
if not re.search(r"written by an earlier LBFS \(record version 2", out):
    ok = False
    print(f"version 2 record: FAIL, not refused with a message:\n{out}")
else:
    print("version 2 record: refused with a message")

# A record of version 3 (before bounceback_release: no held load after the name) still reads,
# with held = 0. The impactor's held load (bounceback_release 5) is then lost, so that run
# must differ from the uninterrupted one by more than TOL: the version 4 chains above match
# only because the held load travels in the record.
b = bytearray(open("rr_w2_r1_half.restart", "rb").read())
struct.pack_into("<d", b, i + 8, 3.0)
open("rr_v3_half.restart", "wb").write(b)
run(1, "read", "rr_v3")
_, rec = lattice("rr_v3_end.restart")
d = max(abs(a - b) for a, b in zip(ref, rec))
bad = not d > TOL
ok = ok and not bad
print(f"version 3 record: read with held = 0, lattice max|diff| vs uninterrupted {d:.3e} "
      f"({'FAIL, not above' if bad else 'above'} tol {TOL}: the held load matters)")

for what, spoil, regex in cases:
    spoil()
    out = run(2, "read", "rr_w1_r2", fail=True)
    bad = not re.search(regex, out)
    ok = ok and not bad
    print(f"{what} side file: {'FAIL, no message ' + regex if bad else 'refused with its name'}")
sys.exit(0 if ok else 1)
