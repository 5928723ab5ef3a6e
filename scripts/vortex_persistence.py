#!/usr/bin/python3
"""How long the per-cycle displacement pattern persists, without detecting cells.

An independent check of the cell lifetimes of `ratchet vortex` (which depend
on a threshold and a tracking rule): if vortex cells lived for hundreds of
cycles, as the paper reports, the coarse-grained vorticity field of cycle n
and that of cycle n+k would be strongly correlated for k up to hundreds.
Per run directory (made with output.fields on) and for each lag k, this
prints the mean over n of the Pearson correlation between
  - the residual displacements of the disks (affine part removed, per disk: no
    smoothing), and
  - the vorticity of the residual field coarse-grained with a Gaussian of
    width KERNEL mean disk spacings on a grid (its analytic derivative;
    nodes closer than KERNEL to the packing's edge left out).
Written in numpy from the displacement files alone, sharing no code with
engine/src/observe/vortex_cells.cpp.

Rattlers (the files' `rattler` column, docs/model.md#rattlers) are left out
of the affine fit, the coarse-graining and the per-disk correlation (a disk
counts at lag k when it is no rattler in either cycle); --keep-rattlers keeps
them, for comparison with a rattler-blind analysis.

--from N drops the cycles before N (the post-compaction transient).
--motion prints instead, per run, the median per-cycle non-affine
displacement of the rattlers and of the other disks, and their ratio (the
range over the cycles).
--control RUN_B adds, per run, the same correlation between the run and
RUN_B at the same cycle (lag 0): for another run of the same packing (the
other tangential law, a different step) that is the level two fields share
through the packing's geometry alone, the baseline to read the lags against.

usage: scripts/vortex_persistence.py [--kernel 3] [--lags 1 2 3 5 10] [--from N] [--control RUN_B] [--keep-rattlers]
                                     [--motion]
                                     RUN_DIR [RUN_DIR ...]
"""
import argparse
import glob
import os
import sys

import numpy as np


def fail(message):
    """Bad input: the message on stderr and exit code 2, as `ratchet` does."""
    print(message, file=sys.stderr)
    sys.exit(2)


def load(path, keep_rattlers):
    with open(path) as f:
        names = f.readline().strip().split(",")
    d = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    col = {n: d[:, k] for k, n in enumerate(names)}
    rattler = col["rattler"] != 0 if ("rattler" in col and not keep_rattlers) else np.zeros(len(d), bool)
    return col["x"], col["y"], col["r"], col["dx"], col["dy"], rattler


def residual(x, y, dx, dy, rattler):
    """The displacement minus its least-squares affine part, fitted to the non-rattlers."""
    A = np.column_stack([np.ones_like(x), x, y])
    keep = ~rattler
    cx, *_ = np.linalg.lstsq(A[keep], dx[keep], rcond=None)
    cy, *_ = np.linalg.lstsq(A[keep], dy[keep], rcond=None)
    return dx - A @ cx, dy - A @ cy


def vorticity(x, y, ux, uy, gx, gy, s):
    """omega = d<uy>/dx - d<ux>/dy of the Gaussian-weighted mean field at the nodes."""
    ddx = gx[:, None] - x[None, :]
    ddy = gy[:, None] - y[None, :]
    w = np.exp(-(ddx**2 + ddy**2) / (2 * s * s))
    W = w.sum(1)
    # d/dX of sum(w u)/sum(w), with dw/dX = -w (X - x)/s^2
    wx, wy = -w * ddx / s**2, -w * ddy / s**2
    Wx, Wy = wx.sum(1), wy.sum(1)
    Uy, Ux = (w * uy).sum(1), (w * ux).sum(1)
    duy_dx = ((wx * uy).sum(1) * W - Uy * Wx) / W**2
    dux_dy = ((wy * ux).sum(1) * W - Ux * Wy) / W**2
    return duy_dx - dux_dy


def corr(a, b):
    a = a - a.mean()
    b = b - b.mean()
    return float((a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum()))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kernel", type=float, default=3.0)
    ap.add_argument("--lags", type=int, nargs="+", default=[1, 2, 3, 5, 10])
    ap.add_argument("--from", dest="first", type=int, default=1)
    ap.add_argument("--control")
    ap.add_argument("--keep-rattlers", action="store_true")
    ap.add_argument("--motion", action="store_true")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    def read_run(run):
        files = sorted(glob.glob(os.path.join(run, "fields", "displacement_*.csv")))
        files = [f for f in files if int(f[-10:-4]) >= a.first]
        if len(files) < 2:
            fail(f"error: {run} has fewer than two fields/displacement_NNNNNN.csv from cycle {a.first} "
                 "(run with output.fields=true)")
        fields = []
        for f in files:
            x, y, r, dx, dy, rat = load(f, a.keep_rattlers)
            ux, uy = residual(x, y, dx, dy, rat)
            fields.append((x, y, r, ux, uy, rat))
        return fields

    def disk_corr(f, g):
        keep = ~(f[5] | g[5])
        return corr(np.concatenate([f[3][keep], f[4][keep]]), np.concatenate([g[3][keep], g[4][keep]]))

    def vort(f, gx, gy, s):
        keep = ~f[5]
        return vorticity(f[0][keep], f[1][keep], f[3][keep], f[4][keep], gx, gy, s)

    if a.motion:
        print("run,cycles,rattler_median_m,backbone_median_m,ratio_min,ratio_max")
        for run in a.runs:
            rat, back = [], []
            for x, y, r, ux, uy, rt in read_run(run):
                if rt.any():
                    u = np.hypot(ux, uy)
                    rat.append(np.median(u[rt]))
                    back.append(np.median(u[~rt]))
            q = np.array(rat) / np.array(back)
            print(f"{run},{len(rat)},{np.median(rat):.3g},{np.median(back):.3g},{q.min():.0f},{q.max():.0f}")
        return
    print("run,lag,pairs,disk_displacement_corr,vorticity_corr")
    control = read_run(a.control) if a.control else None
    for run in a.runs:
        fields = read_run(run)
        x0, y0, r0 = fields[0][0], fields[0][1], fields[0][2]
        a_sp = np.sqrt((x0.max() - x0.min()) * (y0.max() - y0.min()) / len(x0))
        s = a.kernel * a_sp
        # A fixed grid inside the packing, a kernel width from its edges.
        lo_x, hi_x = x0.min() + s, x0.max() - s
        lo_y, hi_y = y0.min() + s, y0.max() - s
        gx1 = np.arange(lo_x, hi_x, a_sp)
        gy1 = np.arange(lo_y, hi_y, a_sp)
        GX, GY = np.meshgrid(gx1, gy1)
        gx, gy = GX.ravel(), GY.ravel()
        om = [vort(f, gx, gy, s) for f in fields]
        if control:
            m = min(len(fields), len(control))
            cd = [disk_corr(fields[n], control[n]) for n in range(m)]
            cv = [corr(om[n], vort(control[n], gx, gy, s)) for n in range(m)]
            print(f"{run} vs {a.control},0,{m},{np.mean(cd):.3f},{np.mean(cv):.3f}")
        for lag in a.lags:
            if lag >= len(fields):
                continue
            cd = [disk_corr(fields[n], fields[n + lag]) for n in range(len(fields) - lag)]
            cv = [corr(om[n], om[n + lag]) for n in range(len(fields) - lag)]
            print(f"{run},{lag},{len(cd)},{np.mean(cd):.3f},{np.mean(cv):.3f}")


if __name__ == "__main__":
    main()
