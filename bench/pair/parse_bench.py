#!/usr/bin/python3
"""Reads the log of bench/pair/in.bench and prints pair time per step, neighbour pairs and
the pair-evaluation rate (neighbour-list pairs visited per second) for each model."""
import re
import sys

text = open(sys.argv[1]).read()
load = sys.argv[2] if len(sys.argv) > 2 else "?"
rows = []
for block in text.split("\nBENCH-MODEL ")[1:]:
    model = block.split()[0]
    steps = int(re.search(r"Loop time of [\d.e+-]+ on \d+ procs for (\d+) steps", block).group(1))
    pair = float(re.search(r"^Pair\s*\|\s*([\d.e+-]+)", block, re.M).group(1))
    neigh = float(re.search(r"^Neigh\s*\|\s*([\d.e+-]+)", block, re.M).group(1))
    pairs = int(re.search(r"Total # of neighbors = (\d+)", block).group(1))
    rows.append((model, steps, pair, neigh, pairs))
base = rows[0][2] / rows[0][1]
print(f"load average at the end: {load}")
# "vs stock": pair time per step; "per pair vs stock": pair time per listed neighbour pair
# (the inverse ratio of the pair evaluation rates; a model acting beyond contact lists more)
base_per_pair = rows[0][2] / rows[0][1] / rows[0][4]
print("| model | neighbour pairs | pair time/step (ms) | vs stock | neigh time/step (ms) | pairs/s (M) "
      "| per pair vs stock |")
print("|---|---|---|---|---|---|---|")
for model, steps, pair, neigh, pairs in rows:
    per = pair / steps
    print(f"| {model} | {pairs} | {1e3 * per:.3f} | {per / base:.2f}x | {1e3 * neigh / steps:.3f} "
          f"| {pairs / per / 1e6:.1f} | {per / pairs / base_per_pair:.2f}x |")
