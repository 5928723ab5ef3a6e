#!/usr/bin/env python3
"""Writes the units of the scene keys, read from the tables of docs/scenes.md,
as a Python module: {"loading.delta_sigma": "P0", ...} ("1" for the keys
whose unit column says "–"). Run by python/CMakeLists.txt at build time.
usage: scene_units.py docs/scenes.md OUT.py"""
import re
import sys

src, out = sys.argv[1], sys.argv[2]
units = {}
section = None
for line in open(src, encoding="utf-8"):
    h = re.match(r"^## (?:`(\w+)`|Top level)", line)
    if h:
        section = h.group(1) or ""
        continue
    if line.startswith("## "):
        section = None
        continue
    m = re.match(r"^\| `(\w+)` \| ([^|]*) \|", line)
    if section is not None and m:
        key = f"{section}.{m.group(1)}" if section else m.group(1)
        unit = m.group(2).strip()
        units[key] = "1" if unit in ("–", "-", "") else unit
if len(units) < 40:
    sys.exit(f"{src}: found only {len(units)} keys with units; has the table format changed?")
with open(out, "w", encoding="utf-8") as f:
    f.write("# Generated from docs/scenes.md by python/scene_units.py: the unit of every scene key.\n")
    f.write("SCENE_UNITS = {\n")
    for k, v in units.items():
        f.write(f"    {k!r}: {v!r},\n")
    f.write("}\n")
