#!/usr/bin/python3
"""fix lb/freesurface: serial vs mpirun -np 2 / -np 4 on several processor grids.

Runs tests/fix/in.mpi (a dense impactor falling through the free surface of a sloshing tank,
four direct-forced suspended particles, two across sub-domain borders) and compares with the
serial run:
  * the fluid state (PDFs of liquid and interface cells, flags, fill, mass, macro, excess of
    every cell, taken from the rank-count independent lattice restart file of the fix) -
    max |diff| <= FLUID_TOL;
  * the thermo outputs (fix forces, mass, interface count, positions) - relative <= OUT_TOL.
Differences come only from the summation order of MPI reductions (loads of bodies split over
ranks, reverse communication of ghost forces); the fluid kernels themselves are bitwise equal
(without coupled bodies the fields are bitwise identical).
usage: run_mpi_compare.py LMP PLUGIN INPUT [NSTEPS [FLUID_TOL [OUT_TOL]]]
"""
import os, struct, subprocess, sys

from lbfs_lattice import fluid_cells_only

FLUID_TOL = 1e-11
OUT_TOL = 1e-9
lmp, plugin, inp = sys.argv[1:4]
nsteps = sys.argv[4] if len(sys.argv) > 4 else "200"
if len(sys.argv) > 5:
    FLUID_TOL = float(sys.argv[5])
if len(sys.argv) > 6:
    OUT_TOL = float(sys.argv[6])
configs = [(1, (1, 1, 1)), (2, (2, 1, 1)), (2, (1, 1, 2)), (4, (2, 2, 1)), (4, (1, 2, 2))]
env = dict(os.environ, OMP_NUM_THREADS="1")


def fluid_record(path):
    b = open(path, "rb").read()
    i = b.find(struct.pack("<d", 20211205.0))
    if i < 0:
        sys.exit(f"no lb/freesurface record in {path}")
    h = struct.unpack_from("<10d", b, i)
    n = int(h[2] * h[3] * h[4] * h[5])
    # the cells only, from the side file the record names (after its 64-byte header); the
    # record's header also holds the last outputs (MPI reductions: round-off)
    side = b[i + 8 * int(h[9]):].split(b"\0", 1)[0].decode()
    return fluid_cells_only(struct.unpack_from(f"<{n}d", open(side, "rb").read(), 64), int(h[5]))


def run(np_, grid):
    # Unique per input: the tests of this folder run concurrently in one directory.
    tag = os.path.basename(inp).replace(".", "_")
    name = f"{tag}_np{np_}_{grid[0]}{grid[1]}{grid[2]}"
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_), lmp, "-log",
           "none", "-nocite", "-var", "lbfs_plugin", plugin, "-var", "px", str(grid[0]), "-var",
           "py", str(grid[1]), "-var", "pz", str(grid[2]), "-var", "nsteps", nsteps, "-var",
           "name", name, "-in", inp]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{p.stdout}\n{p.stderr}")
    rows, on = [], False
    for line in p.stdout.splitlines():
        w = line.split()
        if w and w[0] == "Step":
            on = True
            continue
        if on and w and w[0].isdigit():
            rows.append([float(x) for x in w])
        elif on and w and w[0] == "Loop":
            on = False
    return fluid_record(name + ".restart"), rows


ref_fluid, ref_rows = run(*configs[0])
ok = True
for np_, grid in configs[1:]:
    fl, rows = run(np_, grid)
    dmax = max(abs(a - b) for a, b in zip(ref_fluid, fl))
    omax = 0.0
    for ra, rb in zip(ref_rows, rows):
        for a, b in zip(ra, rb):
            omax = max(omax, abs(a - b) / max(1.0, abs(a)))
    bad = dmax > FLUID_TOL or omax > OUT_TOL or len(rows) != len(ref_rows)
    ok = ok and not bad
    print(f"np {np_} grid {grid}: fluid max|diff| {dmax:.3e} (tol {FLUID_TOL}), outputs max rel "
          f"diff {omax:.3e} (tol {OUT_TOL}) {'FAIL' if bad else 'ok'}")
sys.exit(0 if ok else 1)
