#!/usr/bin/python3
"""Cross-check of plugin/persistence_h0 against GUDHI on random weighted graphs.

    check_persistence_gudhi.py <persistence_h0_tool> [ngraphs] [seed]

GUDHI's simplex tree with vertex filtration = smallest incident link value and edge filtration
= link value is exactly the filtration of suspension-model.md ("Persistent homology"); its
dimension-0 pairs (zero-length ones left out, infinite death -> -1) must equal the tool's.
Births and deaths are copies of the input values (printed with 17 digits, so they round-trip):
they are compared exactly. TP0 is a sum taken in another order: relative 1e-12.
Half of the graphs draw values from a few integers (many ties, where tie-breaking must not
matter), half from a continuous distribution; some links are repeated (the smallest value
counts) or are self-links (ignored).
"""
import random
import subprocess
import sys

import gudhi


def random_graph(rng):
    nv = rng.randint(2, 160)
    nl = rng.randint(1, 500)
    ties = rng.random() < 0.5
    links = []
    for _ in range(nl):
        a, b = rng.randrange(nv), rng.randrange(nv)
        v = float(rng.randint(0, 12)) if ties else rng.lognormvariate(0.0, 1.5)
        links.append((a, b, v))
    return links


def gudhi_diagram(links):
    best = {}
    for a, b, v in links:
        if a == b:
            continue
        key = (min(a, b), max(a, b))
        best[key] = min(v, best.get(key, v))
    vert = {}
    for (a, b), v in best.items():
        vert[a] = min(v, vert.get(a, v))
        vert[b] = min(v, vert.get(b, v))
    st = gudhi.SimplexTree()
    for a, v in vert.items():
        st.insert([a], filtration=v)
    for (a, b), v in best.items():
        st.insert([a, b], filtration=v)
    pairs = []
    for dim, (b, d) in st.persistence():
        if dim == 0:
            pairs.append((b, -1.0 if d == float("inf") else d))
    return sorted(pairs)


def parse_tool(text):
    out, cur = {}, None
    for line in text.splitlines():
        w = line.split()
        if w[0] == "graph":
            cur = out.setdefault(w[1], {"pairs": []})
        elif w[0] == "pair":
            cur["pairs"].append((float(w[1]), float(w[2])))
        elif w[0] == "summary":
            cur["summary"] = (float(w[1]), int(w[2]), int(w[3]), float(w[4]))
    return out


def main():
    tool = sys.argv[1]
    ngraphs = int(sys.argv[2]) if len(sys.argv) > 2 else 240
    rng = random.Random(int(sys.argv[3]) if len(sys.argv) > 3 else 20261217)
    graphs = [random_graph(rng) for _ in range(ngraphs)]
    text = []
    for k, links in enumerate(graphs):
        text.append(f"graph g{k}")
        text += [f"{a} {b} {v:.17g}" for a, b, v in links]
        text.append("end")
    res = subprocess.run([tool], input="\n".join(text) + "\n", capture_output=True, text=True,
                         check=True)
    got = parse_tool(res.stdout)
    bad = 0
    nfinite = ninf = nlinks = 0
    for k, links in enumerate(graphs):
        want = gudhi_diagram(links)
        g = got.get(f"g{k}")
        if g is None:
            print(f"graph {k}: no output from the tool")
            bad += 1
            continue
        fin = [p for p in want if p[1] >= 0]
        tp0 = sum(d - b for b, d in fin)
        largest = max((d - b for b, d in fin), default=0.0)
        tp_tool, nf, ni, lg = g["summary"]
        ok = (sorted(g["pairs"]) == want and nf == len(fin) and ni == len(want) - len(fin)
              and abs(tp_tool - tp0) <= 1e-12 * max(1.0, abs(tp0)) and lg == largest)
        if not ok:
            bad += 1
            if bad <= 5:
                print(f"graph {k} ({len(links)} links) differs:\n  gudhi {want}\n  tool  "
                      f"{sorted(g['pairs'])}\n  TP0 {tp0} vs {tp_tool}, {len(fin)} vs {nf} finite")
        nfinite += len(fin)
        ninf += len(want) - len(fin)
        nlinks += len(links)
    print(f"{ngraphs} graphs, {nlinks} links, {nfinite} finite and {ninf} infinite pairs: "
          f"{ngraphs - bad} agree with GUDHI {gudhi.__version__}")
    return 1 if bad or ngraphs < 200 else 0


if __name__ == "__main__":
    sys.exit(main())
