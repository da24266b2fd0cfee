#!/usr/bin/python3
"""compute contact/persistence and contact/network through LAMMPS (in.persistence, 64 spheres):

1. against a direct computation: the touching pairs and their normal contact forces from stock
   `compute pair/local p1 p2` (+ `property/local patom1 patom2`), |p1|/F0 with
   F0 = 4/3 pi rho_f a_min^3 g (default a_min = 0.5, and given by keywords) or a `norm`
   number, filtered by GUDHI. The compute reads the same Pair::single()
   in the same state, so the values are the same doubles when the pair's orientation does not
   matter: all spheres have one radius (with unequal radii h = r - a_i - a_j can round
   differently for (i, j) and (j, i)), so births and deaths must agree exactly.
   Wall links (compute pw) are recomputed here from the atom dump with the wall model of the
   potentials file (hooke + gamma dashpot: F_n = k_n overlap - gamma v.n); compared to 1e-12
   relative, since a compiler may fuse that multiply-add where Python rounds twice.
2. compute contact/network at steps 0 and 10 (friction springs loaded): the same pairs as
   pair/local within the model's reach, and F_n, gap, |F_t|, lubrication along n equal to
   pair/local's p1, p2, p3, p10 (the same single() calls: exact); branch vectors and contact
   points from the dumped positions to 1e-12 (a normalised n times a length, rounded otherwise);
   repulsion and flags from the potentials file's model; wall rows as in 1.
3. serial vs mpirun -np 2 (newton off) and -np 4 (newton on), on this packing, on a
   bidisperse one and on this one periodic in x and y: contact/persistence's global vectors (17 digits) and dumped diagrams are
   identical text; contact/network has the same rows and flags, values to 1e-12 relative (a pair
   may be evaluated from its other atom).
usage: run_persistence_check.py <lmp_lbfs> <lbfsplugin.so> <tests/analysis dir> <potentials dir>
"""
import math
import os
import random
import re
import subprocess
import sys

import gudhi

lmp, plugin, here, potdir = sys.argv[1:5]
NAMES = ("pg", "pi", "pw", "pn", "pf")


def write_packing(path, small=1.0, big=1.0):
    rng = random.Random(9183)
    lines = ["LAMMPS data file: 64 spheres for compute contact/persistence", "", "64 atoms",
             "2 atom types", "0 3.92 xlo xhi", "0 3.92 ylo yhi", "0 3.92 zlo zhi", "", "Atoms # sphere", ""]
    vel = ["", "Velocities", ""]
    for k in range(64):
        i, j, l = k % 4, (k // 4) % 4, k // 16
        x = [0.49 + 0.98 * c + rng.uniform(-0.012, 0.012) for c in (i, j, l)]
        t, rho = (2, 4.0) if k == 63 else (1, 1.0)
        diam = big if (i + j + l) % 2 else small
        lines.append(f"{k + 1} {t} {diam} {rho} {x[0]:.17g} {x[1]:.17g} {x[2]:.17g}")
        v = [rng.uniform(-0.3, 0.3) for _ in range(6)]
        vel.append(f"{k + 1} " + " ".join(f"{c:.17g}" for c in v))
    open(path, "w").write("\n".join(lines + vel) + "\n")


def run(np_, newton, data="pers.data", pxy="f"):
    out = f"pers_np{np_}_{newton}_{data[:-5]}_{pxy}"
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_), lmp, "-log",
           out + ".log", "-nocite", "-screen", "none", "-var", "newton", newton, "-var",
           "plugin", plugin, "-var", "potdir", potdir, "-var", "out", out, "-var", "data", data, "-var", "pxy", pxy, "-in",
           os.path.join(here, "in.persistence")]
    subprocess.run(cmd, check=True, timeout=120)
    log = open(out + ".log").read()
    grid = [int(g) for g in re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid", log).groups()]
    assert grid[0] * grid[1] * grid[2] == np_, grid
    lines = log.splitlines()
    k = next(i for i, l in enumerate(lines) if l.split()[:2] == ["Step", "c_pg[1]"])
    vec_text = lines[k + 1].split()[1:]
    res = {"grid": grid, "vec_text": vec_text, "diagram_text": {}, "diagram": {}}
    for n in NAMES:
        rows = entries(out + "." + n)
        res["diagram_text"][n] = rows
        res["diagram"][n] = sorted((float(r[0]), float(r[1])) for r in rows)
        res[n] = [float(v) for v in vec_text[5 * NAMES.index(n):5 * NAMES.index(n) + 5]]
    res["pairs"] = [(int(float(r[0])), int(float(r[1])), float(r[2]), float(r[3]))
                    for r in entries(out + ".pairs")]
    res["atoms"] = {int(r[0]): [float(v) for v in r[1:]] for r in entries(out + ".atoms", "ATOMS")}
    for k in (0, -1):    # compute contact/network at steps 0 and 10, and what it is checked with
        res[f"net{k}"] = [[float(v) for v in r] for r in entries(out + ".net", snapshot=k)]
        res[f"pairsr{k}"] = [[float(v) for v in r] for r in entries(out + ".pairsr", snapshot=k)]
        res[f"atoms{k}"] = {int(r[0]): [float(v) for v in r[1:]]
                            for r in entries(out + ".atoms", "ATOMS", k)}
    return res


def entries(path, item="ENTRIES", snapshot=0):
    """rows of one snapshot (0: the first, -1: the last) of a dump file"""
    text = open(path).read().split("ITEM: TIMESTEP")[1:][snapshot]
    return [l.split() for l in text.split("ITEM: " + item)[1].strip().splitlines()[1:]]


def gudhi_diagram(links):
    best, vert = {}, {}
    for a, b, v in links:
        key = (min(a, b), max(a, b))
        best[key] = min(v, best.get(key, v))
    for (a, b), v in best.items():
        vert[a] = min(v, vert.get(a, v))
        vert[b] = min(v, vert.get(b, v))
    index = {a: k for k, a in enumerate(sorted(vert))}    # GUDHI wants vertices >= 0 (walls < 0)
    st = gudhi.SimplexTree()
    for a, v in vert.items():
        st.insert([index[a]], filtration=v)
    for (a, b), v in best.items():
        st.insert([index[a], index[b]], filtration=v)
    return sorted((b, -1.0 if d == math.inf else d) for dim, (b, d) in st.persistence() if dim == 0)


def model(entry):
    """the coefficients of the potentials file that these checks need"""
    m = {}
    for line in open(os.path.join(potdir, "lbfs_authors.suspension")):
        w = line.split()
        if w[:1] != [entry]:
            continue
        if w[1:3] == ["normal", "hooke"]:
            m["kn"] = float(w[3])
        elif w[1:3] == ["damping", "gamma"]:
            m["gamma"] = float(w[3])
        elif w[1:3] == ["lubrication", "jeffrey_onishi"]:
            m["lub_reach"] = max(float(c) for c in w[4:7])
        elif w[1:3] == ["lubrication/contact", "on"]:
            m["lub_in_contact"] = True
        elif w[1:3] == ["repulsion", "screened"]:
            m["rep"] = [float(c) for c in w[3:6]]    # F_R, lambda, cutoff
    return m


def wall_model():
    m = model("wall")
    assert "kn" in m and "gamma" in m, "wall model not found in the potentials file"
    return m["kn"], m["gamma"]


def direct(res):
    atoms = res["atoms"]    # id -> type radius x y z vx vy vz
    grains = {i for i, a in atoms.items() if a[0] == 1}
    member = set(atoms)
    a_min = min(atoms[i][1] for i in grains)
    f0 = 4.0 / 3.0 * math.pi * 1.0 * a_min * a_min * a_min * 1.0
    f_pf = 4.0 / 3.0 * math.pi * 2.0 * 0.7 * 0.7 * 0.7 * 3.0    # density 2 gravity 3 amin 0.7
    pg, pi, pn, pf = [], [], [], []
    for a, b, fn, gap in res["pairs"]:
        if gap >= 0.0:
            continue
        link = (a, b, abs(fn) / f0)
        if a in grains and b in grains:
            pg.append(link)
            pn.append((a, b, abs(fn) / 2.5))
            pf.append((a, b, abs(fn) / f_pf))
        if (a in grains or b in grains) and a in member and b in member:
            pi.append(link)
    kn, gamma = wall_model()
    lo, hi = 0.0, 3.92    # in.persistence's box
    pw = list(pi)
    for i in sorted(grains):
        r, x, v = atoms[i][1], atoms[i][2:5], atoms[i][5:8]
        for w, (d, side) in enumerate([(0, -1), (0, 1), (1, -1), (1, 1), (2, -1), (2, 1)]):
            dist = x[d] - lo if side < 0 else hi - x[d]
            h = dist - r
            if h < 0.0:
                vn = -side * v[d]    # v . n with n = -side e_d
                pw.append((i, -(w + 1), abs(kn * -h - gamma * vn) / f0))
    return {"pg": pg, "pi": pi, "pw": pw, "pn": pn, "pf": pf}, len(grains)


def summary(diagram):
    fin = [d - b for b, d in diagram if d >= 0.0]
    return sum(fin), len(fin), len(diagram) - len(fin), max(fin, default=0.0)


def close(x, y, rtol):
    return abs(x - y) <= rtol * max(abs(x), abs(y), 1e-300)


WALLS = [(0, -1), (0, 1), (1, -1), (1, 1), (2, -1), (2, 1)]    # xlo xhi ylo yhi zlo zhi


def check_network(res, k):
    """compute contact/network rows of snapshot k against pair/local and the atom dump"""
    atoms, rows, good = res[f"atoms{k}"], res[f"net{k}"], True
    pm, wm = model("pair"), model("wall")
    net = {}
    for r in rows:
        net[(int(r[0]), int(r[1]))] = r
    want = {}
    for r in res[f"pairsr{k}"]:
        if any(r[2:]):    # single() returns zeros beyond the reach
            want[(int(r[0]), int(r[1]))] = r
    pairs = {key: r for key, r in net.items() if key[1] > 0}
    canon = lambda d: {(min(a, b), max(a, b)): v for (a, b), v in d.items()}
    if sorted(canon(pairs)) != sorted(canon(want)):
        print(f"network step {k}: pairs differ from pair/local: "
              f"{sorted(set(canon(pairs)) ^ set(canon(want)))[:10]}")
        return False
    worst = 0.0
    for (a, b), r in pairs.items():
        p = want.get((a, b)) or want[(b, a)]
        # F_n, gap, |F_t|, lubrication along n: the same single() values
        same = (r[2], r[10], r[3], r[11]) == (p[2], p[3], p[4], p[5])
        xa, xb = atoms[a][2:5], atoms[b][2:5]
        ra = atoms[a][1]
        h = r[10]
        rr = math.sqrt(sum((xa[c] - xb[c]) ** 2 for c in range(3)))
        n = [(xa[c] - xb[c]) / rr for c in range(3)]
        geo = [xb[c] - xa[c] for c in range(3)] + [xa[c] - (ra + 0.5 * h) * n[c] for c in range(3)]
        worst = max(worst, max(abs(g - v) for g, v in zip(geo, r[4:10])))
        fr, lam, cut = pm["rep"]
        rep = 0.0 if h >= cut else (fr if h <= 0.0 else fr * math.exp(-h / lam))
        flags = [float(h < 0.0), float(h < pm["lub_reach"]), float(h < cut)]
        if not same or not close(r[12], rep, 1e-13) or r[13:16] != flags:
            good = False
            print(f"network step {k}: pair {a}-{b}: {r} vs pair/local {p}, repulsion {rep}, flags {flags}")
    kn, gamma = wall_model()
    nwall = 0
    for i, at in atoms.items():
        r_i, x, v = at[1], at[2:5], at[5:8]
        for w, (d, side) in enumerate(WALLS):
            h = (x[d] - 0.0 if side < 0 else 3.92 - x[d]) - r_i
            row = net.get((i, -(w + 1)))
            if h >= wm["lub_reach"]:
                if row is not None:
                    good = False
                    print(f"network step {k}: atom {i} wall {w + 1}: a row beyond the reach")
                continue
            nwall += 1
            fn = kn * -h - gamma * (-side * v[d]) if h < 0.0 else 0.0
            if row is None or row[10] != h or not close(row[2], fn, 1e-12) or \
                    row[13:16] != [float(h < 0.0), 1.0, 0.0]:
                good = False
                print(f"network step {k}: atom {i} wall {w + 1}: {row} vs gap {h}, F_n {fn}")
    if len(net) != len(pairs) + nwall:
        good = False
        print(f"network step {k}: {len(net)} rows, expected {len(pairs)} pairs + {nwall} walls")
    ntouch = sum(1 for r in pairs.values() if r[13] == 1.0)
    nft = sum(1 for r in pairs.values() if r[3] > 0.0)
    good = good and worst < 1e-12 and ntouch > 100 and nwall > 50 and (k == 0 or nft > 100)
    print(f"network step {10 if k else 0}: {len(pairs)} pairs ({ntouch} touching, {nft} with |F_t| > 0), "
          f"{nwall} wall rows, geometry within {worst:.1e}: {'ok' if good else 'WRONG'}")
    return good


def same_rows(r1, r2, rtol):
    """network rows of two runs: same pairs and flags, values to rtol (orientation may differ)"""
    def canon(rows):
        out = {}
        for r in rows:
            a, b = int(r[0]), int(r[1])
            out[(a, b) if b < 0 or a < b else (b, a)] = r
        return out
    c1, c2 = canon(r1), canon(r2)
    if sorted(c1) != sorted(c2):
        return False
    for key, r in c1.items():
        q = c2[key]
        if r[13:] != q[13:] or any(abs(x - y) > rtol * max(1.0, abs(x)) for x, y in
                                   zip([r[2], r[3], r[10], r[11], r[12]], [q[2], q[3], q[10], q[11], q[12]])):
            return False
    return True


ok = True
write_packing("pers.data")
ref = run(1, "on")
links, ngrains = direct(ref)
assert ngrains == 63 and len(ref["pairs"]) > 100, (ngrains, len(ref["pairs"]))
for n in NAMES:
    want = gudhi_diagram(links[n])
    got = ref["diagram"][n]
    tp0, nf, ni, largest = summary(want)
    vec = ref[n]
    if n == "pw":
        same = len(got) == len(want) and all(
            close(g[0], w[0], 1e-12) and (g[1] == w[1] == -1.0 or close(g[1], w[1], 1e-12))
            for g, w in zip(got, want))
        rtol = 1e-12
    else:
        same = got == want
        rtol = 1e-14    # TP0 from the same terms, maybe summed in another order
    same = same and vec[2] == nf and vec[3] == ni and close(vec[0], tp0, rtol) and \
        close(vec[1], tp0 / ngrains, rtol) and close(vec[4], largest, rtol) and nf > 0
    print(f"{n}: {len(links[n])} links, {nf} finite + {ni} infinite pairs, TP0 {tp0:.12g}: "
          f"{'matches' if same else 'DIFFERS from'} the direct computation")
    if not same:
        ok = False
        print("  compute:", got, vec, "\n  direct: ", want)
assert len(links["pi"]) > len(links["pg"]) and len(links["pw"]) > len(links["pi"]), \
    "the impactor or the walls add no link: the test would not see them"
ok = check_network(ref, 0) and ok
ok = check_network(ref, -1) and ok

# MPI on this packing and on a bidisperse one (diameters 0.97 and 1.13 alternating), where the
# orientation in which a pair is evaluated could change the last bit
write_packing("pers_bi.data", 0.97, 1.13)
# and on the first packing periodic in x and y, contacts across the periodic faces included
for data, pxy, serial in (("pers.data", "f", ref), ("pers_bi.data", "f", run(1, "on", "pers_bi.data")),
                          ("pers.data", "p", run(1, "on", "pers.data", "p"))):
    for np_, newton in ((2, "off"), (4, "on")):
        res = run(np_, newton, data, pxy)
        same = res["vec_text"] == serial["vec_text"] and \
            res["diagram_text"] == serial["diagram_text"]
        print(f"{data}{' periodic x y' if pxy == 'p' else ''}: np {np_} newton {newton} (grid {res['grid']}): "
              f"{'identical to' if same else 'DIFFERS from'} serial (TP0 {res['vec_text'][0]})")
        net_same = same_rows(res["net0"], serial["net0"], 1e-12)
        print(f"  contact/network rows at step 0: {'same' if net_same else 'DIFFERENT'}")
        same = same and net_same
        if not same:
            ok = False
            print("  serial:", serial["vec_text"], "\n  mpi:   ", res["vec_text"])
sys.exit(0 if ok else 1)
