#!/usr/bin/python3
"""fix lb/freesurface: MPI_Allreduce calls per MD step, counted by a PMPI wrapper (LD_PRELOAD).

Runs INPUT (a tests/fix/in.mpi* script) on 2 ranks for 100 and 200 steps; the difference of
rank 0's counts / 100 is the cost of one MD step (setup, thermo headers and restart cancel).
Expected with batched reductions: 2 per LB step from lbm_core (step statistics; free-surface
pool), 1 from the fix (fastest body), 1 from LAMMPS (neighbour-list decision), 0.02 from thermo
every 50 steps; with bounce-back bodies 2 more (voxelisation count, body loads). Before the
batching the fluid alone cost 30 per MD step.
usage: run_count_allreduce.py LMP PLUGIN PRELOAD INPUT MAX_PER_STEP
"""
import os, re, subprocess, sys

lmp, plugin, preload, inp, limit = sys.argv[1:6]
env = dict(os.environ, OMP_NUM_THREADS="1")


def count(nsteps):
    tag = os.path.basename(inp).replace(".", "_")
    name = f"count_{tag}_{nsteps}"
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", "-x",
           f"LD_PRELOAD={preload}", lmp, "-log", "none", "-nocite", "-var", "lbfs_plugin",
           plugin, "-var", "px", "2", "-var", "py", "1", "-var", "pz", "1", "-var", "nsteps",
           str(nsteps), "-var", "name", name, "-in", inp]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    m = re.search(r"PMPI_COUNT rank 0 MPI_Allreduce (\d+)", p.stdout + p.stderr)
    if p.returncode != 0 or not m:
        sys.exit(f"{' '.join(cmd)} failed or printed no count:\n{p.stdout}\n{p.stderr}")
    return int(m.group(1))


per_step = (count(200) - count(100)) / 100.0
ok = per_step <= float(limit)
print(f"{os.path.basename(inp)}: {per_step:.2f} MPI_Allreduce per MD step (limit {limit}) "
      f"{'ok' if ok else 'FAIL'}")
sys.exit(0 if ok else 1)
