#!/usr/bin/python3
"""fix lb/freesurface: time and peak memory per rank of writing and reading the lattice
restart file (docs/fix_lb_freesurface.md, "Restart").

For each lattice L^3 and rank count P: three runs of in.restart_scaling, each rank under
/usr/bin/time -f %M (peak resident set): base (lattice built, no restart), write (base +
write_restart on P ranks), read (read_restart on P ranks + run 0). Prints the side file size,
the write and read times the fix logs (slowest rank), and per rank the peak RSS of base and
the extra of write and read over base.
usage: restart_scaling.py LMP PLUGIN [L,L,...] [P,P,...] [WORKDIR]
"""
import os, re, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
lmp, plugin = sys.argv[1:3]
sizes = [int(x) for x in (sys.argv[3] if len(sys.argv) > 3 else "64,128,160").split(",")]
ranks = [int(x) for x in (sys.argv[4] if len(sys.argv) > 4 else "1,2").split(",")]
work = sys.argv[5] if len(sys.argv) > 5 else "."
env = dict(os.environ, OMP_NUM_THREADS="1")


def run(np_, stage, L, name):
    tag = os.path.join(work, f"{name}_{stage}")
    inner = (f"/usr/bin/time -f %M -o {tag}.rss$OMPI_COMM_WORLD_RANK {lmp} -log none -nocite "
             f"-var lbfs_plugin {plugin} -var stage {stage} -var L {L} "
             f"-var name {os.path.join(work, name)} -in {here}/in.restart_scaling")
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_), "sh", "-c", inner]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    if p.returncode != 0:
        sys.exit(f"{inner} failed:\n{p.stdout}\n{p.stderr}")
    rss = [int(open(f"{tag}.rss{r}").read().split()[-1]) / 1024 for r in range(np_)]  # MB
    m = re.search(r"(wrote|read) the lattice \S+ \(([\d.]+) MB\) in ([\d.]+) s", p.stdout)
    return rss, (float(m.group(2)), float(m.group(3))) if m else (0.0, 0.0)


print(f"{'cells':>10} {'P':>2} {'file MB':>8} {'write s':>8} {'read s':>7} {'MB/s w/r':>11}"
      f"  per rank: peak RSS base MB, extra of write, extra of read")
for L in sizes:
    for P in ranks:
        name = f"rs_L{L}_P{P}"
        base, _ = run(P, "base", L, name)
        wr, (mb, tw) = run(P, "write", L, name)
        rd, (_, tr) = run(P, "read", L, name)
        per = ", ".join(f"{b:.0f} +{w - b:.0f} +{r - b:.0f}" for b, w, r in zip(base, wr, rd))
        rate = f"{mb / tw:>5.0f}/{mb / tr:<5.0f}"
        print(f"{L ** 3:>10} {P:>2} {mb:>8.1f} {tw:>8.3f} {tr:>7.3f} {rate}  {per}", flush=True)
        for ext in (".restart", ".restart.lbfs"):
            os.remove(os.path.join(work, name + ext))
