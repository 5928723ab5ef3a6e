#!/usr/bin/env python3
"""Writes LAMMPS's periodic packing (box line, then x y r) as one our walls
can hold: the same disks, shifted by the largest radius and the box widened
by twice it, so that no disk overlaps a wall. The periodic box's edges cut
disks in two: read as it is, our walls start up to half a radius inside
those disks and fling them out (the run stops on its kinetic-energy check).
The gaps left at the walls are closed by the warm-up (bench/engine_vs_lammps.sh).
usage: bench/walled_packing.py IN.xyr OUT.xyr"""
import sys

src, dst = sys.argv[1], sys.argv[2]
lines = [l for l in open(src).read().split("\n") if l.strip()]
box = lines[0].split()
assert box[0] == "box", f"{src}: first line is not 'box Lx Ly'"
rows = [[float(v) for v in l.split()] for l in lines[1:]]
m = max(r for _, _, r in rows)
with open(dst, "w") as f:
    f.write(f"box {float(box[1]) + 2 * m:.12g} {float(box[2]) + 2 * m:.12g}\n")
    for x, y, r in rows:
        f.write(f"{x + m:.12g} {y + m:.12g} {r:.12g}\n")
