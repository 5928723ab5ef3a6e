#!/usr/bin/env python3
"""Tiles a packing file (box line, then x y r) K x K times: a dense packing of
K^2 N disks for timing, made in no time from one prepared at rest (the seams
between tiles are two walls' worth of flat boundary, so the big packing is
near rest but not prepared). Disks are numbered tile by tile.
usage: bench/tile_packing.py IN.xyr K OUT.xyr"""
import sys

src, k, dst = sys.argv[1], int(sys.argv[2]), sys.argv[3]
lines = [l for l in open(src).read().split("\n") if l.strip() and not l.startswith("#")]
_, w, h = lines[0].split()
w, h = float(w), float(h)
rows = [tuple(map(float, l.split()[:3])) for l in lines[1:]]
with open(dst, "w") as f:
    f.write(f"box {k * w:.17g} {k * h:.17g}\n")
    for a in range(k):
        for b in range(k):
            for x, y, r in rows:
                f.write(f"{x + a * w:.17g} {y + b * h:.17g} {r:.17g}\n")
