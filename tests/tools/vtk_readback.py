#!/usr/bin/python3
"""A run's VTK output read back by VTK itself (python3-vtk9), end to end.

`ratchet run two_disks --vtk-every 1`, once with binary (the default) and once
with ASCII arrays: the .pvd lists every cycle's disks, contacts and walls at
the cycle's time (cycles.csv); each file carries that time and cycle; the
walls' measured stresses are series.csv's at that time; the disks sit inside
the walls with the scene's radius; binary and ASCII files hold the same values;
summary.json lists the files and gives a unit for every CSV column.

usage: vtk_readback.py RATCHET WORK
"""
import csv
import json
import math
import pathlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError:
    sys.exit("python3-vtk9 is missing: scripts/setup.sh installs it (apt-get install python3-vtk9)")

ratchet, work = sys.argv[1], pathlib.Path(sys.argv[2])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
failures = []
CYCLES = 3


def fail(message):
    failures.append(message)
    print("FAIL:", message)


def run(name, *extra):
    out = work / name
    subprocess.run([ratchet, "run", "two_disks", "--cycles", str(CYCLES), "--vtk-every", "1", "--out", str(out),
                    "--quiet", *extra], check=True)
    return out


def read_vtp(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    if reader.GetErrorCode() != 0:
        fail(f"{path}: VTK reader error {reader.GetErrorCode()}")
    data = reader.GetOutput()

    def arrays(attributes):
        return {attributes.GetArrayName(k): vtk_to_numpy(attributes.GetAbstractArray(k))
                for k in range(attributes.GetNumberOfArrays())}

    lines = []
    for c in range(data.GetNumberOfCells()):
        ids = data.GetCell(c).GetPointIds()
        lines.append(tuple(ids.GetId(k) for k in range(ids.GetNumberOfIds())))
    return {"points": vtk_to_numpy(data.GetPoints().GetData()) if data.GetNumberOfPoints() else [],
            "point": arrays(data.GetPointData()), "cell": arrays(data.GetCellData()),
            "field": arrays(data.GetFieldData()), "cells": lines, "lines": data.GetNumberOfLines()}


def table(path):
    with open(path) as f:
        return list(csv.DictReader(f))


binary_dir = run("binary")
ascii_dir = run("ascii", "--set", "output.vtk_ascii=true")

for d, encoding in ((binary_dir, "appended"), (ascii_dir, "ascii")):
    first = (d / "vtk" / "disks_000001.vtp").read_bytes()
    if f'format="{encoding}"'.encode() not in first:
        fail(f"{d.name}: disks_000001.vtp has no {encoding} arrays")

summary = json.loads((binary_dir / "summary.json").read_text())
cycles = table(binary_dir / "cycles.csv")
series = table(binary_dir / "series.csv")
scene = summary["scene"]
radius = scene["particles"]["radius_mean"]

# The collection: three parts per cycle, at the cycle's end time.
pvd = ET.parse(binary_dir / "vtk" / "run.pvd").getroot()
datasets = pvd.findall("./Collection/DataSet")
if len(datasets) != 3 * CYCLES:
    fail(f"run.pvd lists {len(datasets)} datasets, expected {3 * CYCLES}")
listed = ["vtk/run.pvd"] + ["vtk/" + ds.get("file") for ds in datasets]
missing = [f for f in listed if f not in summary["files"]]
if missing:
    fail(f"summary.json files lacks {missing}")

checked = 0
for ds in datasets:
    cycle = int(ds.get("cycle"))
    t = float(ds.get("timestep"))
    name = ds.get("name")
    row = cycles[cycle - 1]
    if int(row["cycle"]) != cycle or not math.isclose(float(row["t"]), t, rel_tol=1e-12):
        fail(f"{ds.get('file')}: timestep {t} at cycle {cycle}, cycles.csv says {row['t']} at {row['cycle']}")
    b = read_vtp(binary_dir / "vtk" / ds.get("file"))
    a = read_vtp(ascii_dir / "vtk" / ds.get("file"))
    if float(b["field"]["TimeValue"][0]) != t or int(b["field"]["cycle"][0]) != cycle:
        fail(f"{ds.get('file')}: FieldData time {b['field'].get('TimeValue')} cycle {b['field'].get('cycle')}, "
             f"the collection says {t}, {cycle}")
    # Binary and ASCII: the same values to the last bit.
    for kind in ("point", "cell", "field"):
        if sorted(a[kind]) != sorted(b[kind]):
            fail(f"{ds.get('file')}: {kind} arrays differ: ascii {sorted(a[kind])}, binary {sorted(b[kind])}")
        for key in b[kind]:
            if key in a[kind] and not (a[kind][key] == b[kind][key]).all():
                fail(f"{ds.get('file')}: {kind} array {key} differs between ascii and binary")
    if not (a["points"] == b["points"]).all() or a["cells"] != b["cells"]:
        fail(f"{ds.get('file')}: points or cells differ between ascii and binary")

    if name == "walls":
        walls = b
        sample = [r for r in series if math.isclose(float(r["t"]), t, rel_tol=1e-12)]
        if len(sample) != 1:
            fail(f"series.csv has {len(sample)} rows at t = {t}")
        else:
            s = sample[0]
            expect = [float(s["sigma1_wall"]), float(s["sigma2_wall"])] * 2
            got = list(walls["cell"]["sigma_wall"])
            applied = list(walls["cell"]["sigma"])
            if any(not math.isclose(g, e, rel_tol=1e-12) for g, e in zip(got, expect)):
                fail(f"walls at t = {t}: sigma_wall {got}, series.csv {expect}")
            if any(not math.isclose(g, e, rel_tol=1e-12)
                   for g, e in zip(applied, [float(s["sigma1"]), float(s["sigma2"])] * 2)):
                fail(f"walls at t = {t}: sigma {applied}, series.csv {s['sigma1']}, {s['sigma2']}")
        if list(walls["cell"]["wall"]) != [-1, -2, -3, -4]:
            fail(f"wall ids {list(walls['cell']['wall'])}")
        box = walls["points"]
        width, height = box[:, 0].max(), box[:, 1].max()
        disks = read_vtp(binary_dir / "vtk" / ds.get("file").replace("walls", "disks"))
        xy, r = disks["points"], disks["point"]["radius"]
        if list(disks["point"]["id"]) != list(range(scene["particles"]["count"])):
            fail(f"disk ids {list(disks['point']['id'])}")
        if not all(abs(v - radius) <= 1e-15 for v in r):
            fail(f"radii {list(r)}, the scene's radius {radius} (radius_sd = 0)")
        # Inside the box up to the small overlap that carries the wall force
        # (1.2e-3 R at P0 = 6e-4 k_n; 1e-2 R would be a large one).
        slack = 1e-2 * radius
        for (x, y, _), rr in zip(xy, r):
            if not (x - rr > -slack and x + rr < width + slack and y - rr > -slack and y + rr < height + slack):
                fail(f"disk at ({x}, {y}) r {rr} is outside the walls' box {width} x {height}")
    if name == "contacts":
        # The contact force vector is fn n + ft t along the line between the centres.
        pts = b["points"]
        for (i, j), fn, ft, f in zip(b["cells"], b["cell"]["fn"], b["cell"]["ft"], b["cell"]["force"]):
            nx, ny = pts[i][0] - pts[j][0], pts[i][1] - pts[j][1]
            norm = math.hypot(nx, ny)
            nx, ny = nx / norm, ny / norm
            if not (math.isclose(f[0], fn * nx - ft * ny, rel_tol=1e-9, abs_tol=1e-12 * abs(fn))
                    and math.isclose(f[1], fn * ny + ft * nx, rel_tol=1e-9, abs_tol=1e-12 * abs(fn))):
                fail(f"{ds.get('file')}: force {f} is not fn n + ft t = ({fn}, {ft}) on n = ({nx}, {ny})")
            if not fn > 0:
                fail(f"{ds.get('file')}: contact {i}-{j} has fn = {fn}")
        checked += len(b["cells"])
    checked += 1

# Units: every column of both tables has one, and nothing else does.
units = summary.get("units", {})
for name in ("series.csv", "cycles.csv"):
    with open(binary_dir / name) as f:
        header = f.readline().strip().split(",")
    if sorted(header) != sorted(units.get(name, {})):
        fail(f"units of {name}: {sorted(units.get(name, {}))}, columns {sorted(header)}")
arrays = set()
for ds in datasets:
    f = read_vtp(binary_dir / "vtk" / ds.get("file"))
    arrays |= set(f["point"]) | set(f["cell"]) | set(f["field"]) | {"Points"}
if sorted(arrays) != sorted(units.get("vtk", {})):
    fail(f"units of vtk: {sorted(units.get('vtk', {}))}, arrays {sorted(arrays)}")

print(f"{len(datasets)} datasets, {checked} checks")
sys.exit(1 if failures else 0)
