#!/usr/bin/env python3
"""Measures and draws the noise of the solid volume fraction of the runs tools/pic_noise.sh made:
classic particle-in-cell at several particles a cell against the cellular-continuous lumps, on the
same blast.

usage: /usr/bin/python3 tools/plot_pic_noise.py OUT_DIR [PNG] [--snapshot-t T] [--case blast|rest]

OUT_DIR holds one folder per run (named in OUT_DIR/runs.csv: name, representation, per_cell,
exit_code, wall_s) with its fields/run.pvd snapshots and series.csv. For every snapshot of every
run it measures, on alpha2 = alpha_solid:

  r(i, j) = alpha2(i, j) - (alpha2(i-1, j) + alpha2(i+1, j) + alpha2(i, j-1) + alpha2(i, j+1)) / 4

the cell-to-neighbour deviation (zero for any linear field; white noise of deviation sigma gives
rms r = 1.118 sigma), and its RMS over two sets of cells:
  undisturbed  the layer away from the charges: cell centres x in [X0, X1] (--undisturbed, default
               0.05 to 0.25 m) and rows 2 to NL - 2 of the NL layer rows (no wall row, no surface
               row or the one below it), whose true field stays uniform;
  layer        every interior cell whose alpha2 and its four neighbours' all exceed 0.05 (the
               granular mass without its free surface).
Writes OUT_DIR/noise.csv (run, t_s, rms_undisturbed, rms_layer, max_alpha2, cells_layer) and the
chart PNG (default OUT_DIR/pic-noise.png): the two RMS against time for each run, and a row of
the runs' alpha2 fields at --snapshot-t (default each run's last frame: a failed run's last good
state).
Prints a table of the numbers the record quotes.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_fields import read_pvd, read_vtr  # noqa: E402


def neighbour_deviation(a):
    """r on the cells with four interior neighbours (NaN on the border)."""
    r = np.full(a.shape, np.nan)
    r[1:-1, 1:-1] = a[1:-1, 1:-1] - 0.25 * (a[:-2, 1:-1] + a[2:, 1:-1] + a[1:-1, :-2] + a[1:-1, 2:])
    return r


def rms(v):
    v = v[np.isfinite(v)]
    return float(np.sqrt(np.mean(v * v))) if v.size else float("nan")


def measure(x, y, a, layer_rows, x0, x1):
    r = neighbour_deviation(a)
    xc = 0.5 * (x[:-1] + x[1:])
    # Rows 2 .. NL - 2 (1-based) of the layer: indices 1 .. NL - 3.
    rows = np.zeros(a.shape, bool)
    rows[1:layer_rows - 2, :] = True
    und = rows & (xc[None, :] >= x0) & (xc[None, :] <= x1)
    solid = a > 0.05
    mass = np.zeros(a.shape, bool)
    mass[1:-1, 1:-1] = (solid[1:-1, 1:-1] & solid[:-2, 1:-1] & solid[2:, 1:-1] &
                        solid[1:-1, :-2] & solid[1:-1, 2:])
    return rms(r[und]), rms(r[mass]), float(np.nanmax(a)), int(mass.sum())


def read_runs(out):
    with open(os.path.join(out, "runs.csv")) as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("png", nargs="?")
    ap.add_argument("--snapshot-t", type=float)
    ap.add_argument("--undisturbed", type=float, nargs=2, default=(0.05, 0.25))
    ap.add_argument("--layer-height", type=float, default=0.2)
    ap.add_argument("--case", default="blast", help="blast or rest, for the title")
    args = ap.parse_args()
    png = args.png or os.path.join(args.out, "pic-noise.png")
    runs = read_runs(args.out)

    series, fields = {}, {}
    for run in runs:
        name = run["name"]
        pvd = os.path.join(args.out, name, "fields", "run.pvd")
        rows = []
        fields[name] = {}
        for t, path in read_pvd(pvd) if os.path.exists(pvd) else []:
            x, y, f = read_vtr(path)
            a = f["alpha_solid"]
            dy = y[1] - y[0]
            layer_rows = int(round(args.layer_height / dy))
            rows.append((t,) + measure(x, y, a, layer_rows, *args.undisturbed))
            fields[name][t] = (x, y, a)
        series[name] = rows

    with open(os.path.join(args.out, "noise.csv"), "w") as f:
        f.write("run,t_s,rms_undisturbed,rms_layer,max_alpha2,cells_layer\n")
        for name, rows in series.items():
            for t, u, l, m, n in rows:
                f.write(f"{name},{t:.6g},{u:.6g},{l:.6g},{m:.6g},{n}\n")

    # The table: the runs' outcome and their noise at a few times and its time mean.
    print(f"{'run':10s} {'exit':>4s} {'wall_s':>7s} {'t_end':>6s} {'max speed':>9s} "
          f"{'und t=0':>8s} {'und mean':>8s} {'und max':>8s} {'lay mean':>8s} {'lay max':>8s} "
          f"{'max a2':>7s}")
    for run in runs:
        name = run["name"]
        rows = series[name]
        if not rows:
            print(f"{name:10s} {run['exit_code']:>4s} (no snapshots)")
            continue
        t = np.array([r[0] for r in rows])
        und = np.array([r[1] for r in rows])
        lay = np.array([r[2] for r in rows])
        later = t > 0
        vmax = max_particle_speed(args.out, name)
        print(f"{name:10s} {run['exit_code']:>4s} {float(run['wall_s']):7.1f} {t[-1]:6.4f} "
              f"{vmax:9.3g} {und[0]:8.4f} {np.mean(und[later]):8.4f} {np.max(und):8.4f} "
              f"{np.mean(lay[later]):8.4f} {np.max(lay):8.4f} {max(r[3] for r in rows):7.3f}")

    draw(runs, series, fields, png, args.snapshot_t, args.undisturbed, args.case)
    print("wrote", png)


def max_particle_speed(out, name):
    """The largest particle speed a run's summary reports, NaN when it has none."""
    path = os.path.join(out, name, "max_speed.txt")
    try:
        with open(path) as f:
            return float(f.read().strip())
    except (OSError, ValueError):
        return float("nan")


def label(run):
    if run["representation"] == "cellular":
        return "cellular-continuous (1 lump a cell)"
    return f"PIC, NGP, {run['per_cell']} a cell"


def draw(runs, series, fields, png, snapshot_t, undisturbed, case):
    n = len(runs)
    fig = plt.figure(figsize=(3.4 * n, 8.6))
    grid = fig.add_gridspec(3, n, height_ratios=[1.0, 1.0, 0.9], hspace=0.45, wspace=0.25)
    ax_u = fig.add_subplot(grid[0, :])
    ax_l = fig.add_subplot(grid[1, :], sharex=ax_u)
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, n - 1)).tolist() + [[0.8, 0.1, 0.1, 1.0]]
    order = sorted(range(n), key=lambda k: runs[k]["representation"] == "cellular")
    for k, c in zip(order, colours):
        run = runs[k]
        rows = series[run["name"]]
        if not rows:
            continue
        t = [r[0] for r in rows]
        lw = 2.2 if run["representation"] == "cellular" else 1.4
        tag = label(run) + ("" if run["exit_code"] == "0" else f" (exit {run['exit_code']})")
        ax_u.plot(t, [r[1] for r in rows], color=c, lw=lw, label=tag)
        ax_l.plot(t, [r[2] for r in rows], color=c, lw=lw, label=tag)
        if run["exit_code"] != "0":
            for ax, j in ((ax_u, 1), (ax_l, 2)):
                ax.plot(t[-1], rows[-1][j], "x", color=c, ms=9, mew=2)
    x0, x1 = undisturbed
    ax_u.set_title(f"undisturbed layer (x in [{x0:g}, {x1:g}] m, interior rows): "
                   "RMS of alpha2 - mean of its 4 neighbours", fontsize=10)
    ax_l.set_title("whole granular mass (cells with alpha2 > 0.05 and their 4 neighbours too)",
                   fontsize=10)
    for ax in (ax_u, ax_l):
        ax.set_ylabel("RMS deviation")
        ax.grid(alpha=0.3)
    ax_l.set_xlabel("t, s")
    ax_u.legend(fontsize=8, ncol=2, loc="upper left")

    for k, run in enumerate(runs):
        ax = fig.add_subplot(grid[2, k])
        f = fields[run["name"]]
        if not f:
            ax.set_axis_off()
            continue
        # Each run at --snapshot-t, or at its last frame (a failed run's last good state).
        t_snap = snapshot_t if snapshot_t is not None else max(f)
        t = min(f, key=lambda q: abs(q - t_snap))
        x, y, a = f[t]
        im = ax.pcolormesh(x, y, a, cmap="copper_r", vmin=0.0, vmax=1.0, shading="flat")
        ax.set_aspect("equal")
        ax.set_ylim(0.0, 0.35)
        end = "" if run["exit_code"] == "0" else f", exit {run['exit_code']}"
        ax.set_title(f"{label(run)}\nalpha2 at t = {t:.4g} s{end}", fontsize=8)
        ax.tick_params(labelsize=7)
    fig.colorbar(im, ax=fig.axes[-n:], shrink=0.8, label="alpha2", pad=0.01)
    what = ("the same blast (scenes/paper-fig5-particles.yaml)" if case == "blast"
            else "the same layer at rest (no sources)")
    fig.suptitle("Solid volume fraction noise: classic particle-in-cell (NGP) against the "
                 f"cellular-continuous lumps, {what}, 80 x 50", fontsize=11)
    fig.savefig(png, dpi=90, bbox_inches="tight")


if __name__ == "__main__":
    main()
