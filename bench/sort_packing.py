#!/usr/bin/env python3
"""Writes a packing file (box line, then x y r) with its disks in Morton
(Z-curve) order of a grid of cells of CELL metres: the same disks, numbered so
that neighbours in space are near in memory. Used by bench/engine_vs_lammps.sh
(SORT=1) to measure what spatial ordering is worth to the force loop.
usage: bench/sort_packing.py IN.xyr OUT.xyr [CELL=0.032]"""
import sys

src, dst = sys.argv[1], sys.argv[2]
cell = float(sys.argv[3]) if len(sys.argv) > 3 else 0.032
lines = [l for l in open(src).read().split("\n") if l.strip()]
head, rows = lines[0], [l.split() for l in lines[1:]]


def morton(r):
    ix, iy = int(float(r[0]) / cell), int(float(r[1]) / cell)
    k = 0
    for b in range(20):
        k |= ((ix >> b) & 1) << (2 * b) | ((iy >> b) & 1) << (2 * b + 1)
    return k


rows.sort(key=morton)
with open(dst, "w") as f:
    f.write(head + "\n" + "\n".join(" ".join(r) for r in rows) + "\n")
