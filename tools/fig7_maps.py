#!/usr/bin/python3
"""Paper Fig. 7: maps of the grains in a vertical mid-slab, sigma_zz/sigma0, sigma_xz/sigma_zz,
Delta z/a_min and phi_i, as PNGs, from the dump in.impact writes with -var fig7 N.

  fig7_maps.py impact_fig7.dump [--step N] [--surface Hl] [--slab 1.2] [--per-volume]
               [-o fig7] [--table fig7.txt]

Per-grain stress (reference file, "Per-particle stress"; compressive-positive, code units):
  S_i = -2 W_i + S^h_i
  W_i   = `compute stress/atom NULL virial` (columns c_sa[1..6], xx yy zz xy xz yz). LAMMPS gives
          each atom half of every pair term and the sign of a stress, -1/2 sum_j (x_i - x_j) (x)
          F_ij (negative when squeezed), so -2 W_i is the authors' full pair sum
          sum_j (x_i - x_j) (x) F_ij, positive when squeezed (a wall contact counts as the pair
          with the grain's mirror image). Contact, lubrication, repulsion, walls.
  S^h_i = fix lb/freesurface per-atom columns 7-12 (f_lb[7..12]): the hydrodynamic stresslet,
          the same sign and normalisation (force x length, not divided by a volume).
Plotted (paper): sigma_zz/sigma0 = S_zz / (sigma0 a_min^3) = S_zz / (F0 a_min), i.e. not
divided by a volume; --per-volume divides by the radical Voronoi cell V_i instead (a true
local stress, sigma_zz = S_zz / V_i, over sigma0). sigma_xz/sigma_zz = S_xz/S_zz (either way).
Delta z = c_dsp[3] (`compute displace/atom`, from the start of the run: the impactor is
released touching the surface) / a_min. phi_i from tools/lbfs_voronoi.py (cells clipped at the
liquid surface --surface; without it, no phi map). The slab: |y - y_mid| < --slab a_min.
The impactor (atom type 3 in in.impact, --impactor-type) is drawn grey, without a value.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lbfs_voronoi  # noqa: E402
from lbfs_analysis import pyplot  # noqa: E402

F0 = 4.0 / 3.0 * math.pi      # (4/3) pi rho_f a_min^3 g in code units (a_min = rho_f = g = 1)
SIGMA0 = F0                   # F0 / a_min^2
VIRIAL = ["c_sa[%d]" % k for k in range(1, 7)]
STRESSLET = ["f_lb[%d]" % k for k in range(7, 13)]
DZ = "c_dsp[3]"
XX, YY, ZZ, XY, XZ, YZ = range(6)


def grain_stress(cols, virial=VIRIAL, stresslet=STRESSLET):
    """S_i (n x 6, xx yy zz xy xz yz), compressive-positive, force x length."""
    for c in virial + stresslet:
        if c not in cols:
            raise ValueError(f"dump column {c} missing (in.impact -var fig7 N writes it)")
    W = np.column_stack([cols[c] for c in virial])
    Sh = np.column_stack([cols[c] for c in stresslet])
    return -2.0 * W + Sh


def slab_maps(frame, surface=None, slab=1.2, per_volume=False, amin=1.0, lmp=lbfs_voronoi.LMP,
              impactor_type=3):
    """Values of the grains in the mid-slab: dict of arrays (id, x, z, radius, szz, sxz_szz, dz,
    phi) in the paper's units; the impactor is flagged by `impactor`."""
    c = frame["cols"]
    S = grain_stress(c)
    V, phi = (lbfs_voronoi.voronoi_phi(frame, surface, lmp) if surface is not None
              else (np.full(len(c["id"]), np.nan),) * 2)
    if per_volume:
        if surface is None:
            raise ValueError("--per-volume needs the Voronoi cells: give --surface")
        szz = S[:, ZZ] / V / SIGMA0
    else:
        szz = S[:, ZZ] / (SIGMA0 * amin ** 3)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = S[:, XZ] / S[:, ZZ]
    dz = c[DZ] / amin if DZ in c else np.full(len(c["id"]), np.nan)
    box = frame["box"]
    ymid = 0.5 * (box[1, 0] + box[1, 1])
    sel = np.abs(c["y"] - ymid) < slab * amin
    imp = c["type"] == impactor_type
    out = {"id": c["id"], "x": c["x"] / amin, "z": c["z"] / amin, "radius": c["radius"] / amin,
           "szz": szz, "sxz_szz": ratio, "dz": dz, "phi": phi, "impactor": imp}
    return {k: v[sel] for k, v in out.items()}


MAPS = [("szz", r"$\sigma_{zz}/\sigma_0$", "viridis"),
        ("sxz_szz", r"$\sigma_{xz}/\sigma_{zz}$", "coolwarm"),
        ("dz", r"$\Delta z/a_{\min}$", "plasma"),
        ("phi", r"$\phi_i$", "cividis")]


def draw(m, key, label, cmap, path, title):
    plt = pyplot()
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    g = ~m["impactor"] & np.isfinite(m[key])
    fig, ax = plt.subplots(figsize=(6, 5))
    pc = PatchCollection([Circle((x, z), r) for x, z, r in zip(m["x"][g], m["z"][g], m["radius"][g])],
                         cmap=cmap, edgecolor="k", linewidth=0.2)
    pc.set_array(m[key][g])
    if key == "sxz_szz":
        pc.set_clim(-1, 1)
    ax.add_collection(pc)
    rest = ~g
    ax.add_collection(PatchCollection([Circle((x, z), r) for x, z, r in
                                       zip(m["x"][rest], m["z"][rest], m["radius"][rest])],
                                      facecolor="lightgrey", edgecolor="k", linewidth=0.2))
    fig.colorbar(pc, ax=ax, label=label)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel(r"$x/a_{\min}$")
    ax.set_ylabel(r"$z/a_{\min}$")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("dump")
    ap.add_argument("--step", type=int, default=None, help="frame (default: the last)")
    ap.add_argument("--surface", type=float, default=None,
                    help="liquid surface height Hl (code units): phi_i with cells clipped there")
    ap.add_argument("--slab", type=float, default=1.2, help="half thickness of the slab, a_min (default a_max = 1.2)")
    ap.add_argument("--per-volume", action="store_true", help="sigma_zz = S_zz/V_i (Voronoi) instead of S_zz/a_min^3")
    ap.add_argument("--amin", type=float, default=1.0, help="a_min in code units (default 1)")
    ap.add_argument("--impactor-type", type=int, default=3, help="drawn grey (default %(default)s)")
    ap.add_argument("--lmp", default=lbfs_voronoi.LMP, help="LAMMPS with VORONOI (default %(default)s)")
    ap.add_argument("-o", "--prefix", default="fig7", help="PNGs <prefix>_szz.png, _sxz_szz, _dz, _phi")
    ap.add_argument("--table", default=None, help="write the slab grains' values (id x z szz sxz_szz dz phi)")
    a = ap.parse_args(argv)
    try:
        fr = lbfs_voronoi.pick(lbfs_voronoi.read_dump(a.dump), a.step)
        m = slab_maps(fr, a.surface, a.slab, a.per_volume, a.amin, a.lmp, a.impactor_type)
    except (OSError, ValueError, RuntimeError) as e:
        print(f"fig7_maps.py: {a.dump}: {e}", file=sys.stderr)
        return 1
    if len(m["id"]) == 0:
        print(f"fig7_maps.py: no grain within {a.slab} a_min of the mid-plane", file=sys.stderr)
        return 1
    for key, label, cmap in MAPS:
        if not np.any(np.isfinite(m[key]) & ~m["impactor"]):
            print(f"{key}: no values (phi needs --surface, dz the c_dsp[3] column), not drawn")
            continue
        path = f"{a.prefix}_{key}.png"
        draw(m, key, label, cmap, path, f"step {fr['step']}")
        print(f"{path}: {label}, {np.sum(~m['impactor'])} grains in the slab")
    if a.table:
        with open(a.table, "w") as f:
            f.write("# id x z szz sxz_szz dz phi (a_min, sigma0%s)\n" % (", per Voronoi volume" if a.per_volume else ""))
            g = ~m["impactor"]
            for row in zip(*(m[k][g] for k in ("id", "x", "z", "szz", "sxz_szz", "dz", "phi"))):
                f.write("%d " % int(row[0]) + " ".join("%.12g" % v for v in row[1:]) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
