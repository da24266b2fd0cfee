#!/usr/bin/python3
"""Predicted parallel efficiency of the coupled free-surface step on P MPI ranks.

    /usr/bin/python3 tools/lbfs_scaling_model.py [--cells 1e7,1e8,1e9] [--ranks 8,64,512]
        [--rate 16] [--latency 1.5e-6] [--bandwidth 2e9] [--allreduce 3e-6] [--markdown]

Model (docs/performance.md, "Beyond one machine"), per LB step on one rank holding a cube of
n = cells / P lattice cells, L = n^(1/3) on a side, all six faces next to other ranks:
  compute      n / rate                                 (rate: lattice updates/s per rank)
  halo         9 * faces * latency + 234 B * face_cells / bandwidth
               face_cells = 2 L^2 + 2 (L + 2) L + 2 (L + 2)^2 (the three-phase scheme)
               234 B per face cell: flags 5 x 2 B, macro 32, excess 32, fill 8, PDFs 152 - the
               free-surface step's exchanges, counted by MpiHaloExchange (test
               MpiHalo.TrafficPerStepIsTheFaceSlabsOfTheScheduledExchanges); 9 messages per face
  collectives  2 allreduces per step (MpiHalo.FreeSurfaceStepIsTwoCollectives), each
               allreduce * log2(P)
efficiency = compute / (compute + halo + collectives) (the step does not overlap messages
with computation). The defaults are assumptions, stated in the docs: rate = 16 M updates/s per
core (a full node's memory bandwidth shared by its cores, 5 GB/s per core over 304 B per update);
latency 1.5 us and 2 GB/s per rank for messages that leave the node (the node's link shared by
its ranks); allreduce 3 us per tree level. Particle coupling traffic (LAMMPS's own ghost atoms
and reverse communication of forces, a few hundred bytes per grain near a face) is left out: it
is 1e-3 of the halo at the paper's packing.
"""
import argparse
import math

BYTES_PER_FACE_CELL = 5 * 2 + (4 + 4 + 1 + 19) * 8    # 234
MESSAGES_PER_FACE = 9
ALLREDUCES_PER_STEP = 2


def face_cells(side):
    return 2 * side * side + 2 * (side + 2) * side + 2 * (side + 2) ** 2


def step_times(cells, ranks, rate, latency, bandwidth, allreduce):
    n = cells / ranks
    side = n ** (1.0 / 3.0)
    compute = n / rate
    if ranks == 1:
        return compute, 0.0, 0.0, 0.0
    halo_bytes = BYTES_PER_FACE_CELL * face_cells(side)
    halo = MESSAGES_PER_FACE * 6 * latency + halo_bytes / bandwidth
    coll = ALLREDUCES_PER_STEP * allreduce * math.log2(ranks)
    return compute, halo, coll, halo_bytes


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    lst = lambda s: [float(x) for x in s.split(",")]
    ap.add_argument("--cells", type=lst, default=[1e7, 1e8, 1e9])
    ap.add_argument("--ranks", type=lambda s: [int(x) for x in s.split(",")], default=[8, 64, 512])
    ap.add_argument("--rate", type=float, default=16.0, help="M lattice updates/s per rank")
    ap.add_argument("--latency", type=float, default=1.5e-6, help="s per message")
    ap.add_argument("--bandwidth", type=float, default=2e9, help="B/s per rank")
    ap.add_argument("--allreduce", type=float, default=3e-6, help="s per allreduce tree level")
    ap.add_argument("--markdown", action="store_true", help="a Markdown table")
    a = ap.parse_args()
    for v, name in [(a.rate, "--rate"), (a.latency, "--latency"), (a.bandwidth, "--bandwidth"),
                    (a.allreduce, "--allreduce")]:
        if not v > 0:
            ap.error(f"{name} must be > 0 (got {v})")
    if any(c <= 0 for c in a.cells) or any(p < 1 for p in a.ranks):
        ap.error("--cells must be > 0 and --ranks >= 1")
    head = ["cells", "ranks", "cells/rank", "halo MB/step/rank", "compute ms", "halo ms",
            "allreduce ms", "efficiency"]
    rows = []
    for cells in a.cells:
        for p in a.ranks:
            comp, halo, coll, hb = step_times(cells, p, a.rate * 1e6, a.latency, a.bandwidth, a.allreduce)
            eff = comp / (comp + halo + coll)
            rows.append([f"{cells:.0e}", str(p), f"{cells / p:.3g}", f"{hb / 1e6:.3g}",
                         f"{comp * 1e3:.3g}", f"{halo * 1e3:.3g}", f"{coll * 1e3:.3g}", f"{eff * 100:.1f} %"])
    if a.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in rows:
            print("| " + " | ".join(r) + " |")
    else:
        w = [max(len(h), *(len(r[k]) for r in rows)) for k, h in enumerate(head)]
        print("  ".join(h.rjust(w[k]) for k, h in enumerate(head)))
        for r in rows:
            print("  ".join(x.rjust(w[k]) for k, x in enumerate(r)))


if __name__ == "__main__":
    main()
