#!/usr/bin/env python3
"""Writes a packing file (box line, then x y r) with its disks in a random
order (seeded): the same disks numbered as a generator that places them at
random numbers them (LAMMPS's create_atoms random, bench/lammps), for
timing integration.disk_order = spatial against input on a worst-case order.
usage: bench/shuffle_packing.py IN.xyr OUT.xyr [SEED=1]"""
import random
import sys

src, dst = sys.argv[1], sys.argv[2]
seed = int(sys.argv[3]) if len(sys.argv) > 3 else 1
lines = [l for l in open(src).read().split("\n") if l.strip() and not l.startswith("#")]
head, rows = lines[0], lines[1:]
assert head.split()[0] == "box", f"{src}: first line is not 'box Lx Ly'"
random.Random(seed).shuffle(rows)
with open(dst, "w") as f:
    f.write(head + "\n" + "\n".join(rows) + "\n")
