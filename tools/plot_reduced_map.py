#!/usr/bin/env python3
"""Draws the reduced model's plausibility map (docs/reduced-model.md, "Outside the box").

Usage: /usr/bin/python3 tools/plot_reduced_map.py OUT.png NAME=MAP.csv [NAME=MAP.csv ...]
each MAP.csv written by build/tests/bench/reduced_plausibility_map: a row of panels per
calibration (delay x pressure, delay x layer height), the transported mass per pulse pair in
colour, the calibration's box (solid) and the margin within which `pinblast predict` still
answers with a warning (dashed), implausible predictions crossed.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ZONES = {"inside": 0, "margin": 1, "refused": 2}
PLANES = [("delay_pressure", "pressure_pa", 1e-5, "charge pressure, bar"),
          ("delay_height", "layer_height_m", 1.0, "layer height, m")]


def grid(rows, plane, ykey):
    rows = [r for r in rows if r["plane"] == plane]
    xs = sorted({float(r["delay_s"]) for r in rows})
    ys = sorted({float(r[ykey]) for r in rows})
    m = np.full((len(ys), len(xs)), np.nan)
    zone = np.zeros_like(m)
    bad = []
    for r in rows:
        i, j = ys.index(float(r[ykey])), xs.index(float(r["delay_s"]))
        m[i, j] = float(r["transported_mass_kg_per_m"])
        zone[i, j] = ZONES[r["zone"]]
        if r["plausible"] == "0":
            bad.append((xs[j], ys[i]))
    return np.array(xs), np.array(ys), m, zone, bad


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    out, maps = argv[1], [a.split("=", 1) for a in argv[2:]]
    fig, axes = plt.subplots(len(maps), 2, figsize=(11, 4.2 * len(maps)), squeeze=False)
    for row, (name, path) in enumerate(maps):
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        for col, (plane, ykey, scale, label) in enumerate(PLANES):
            ax = axes[row][col]
            xs, ys, m, zone, bad = grid(rows, plane, ykey)
            lim = np.nanpercentile(np.abs(m), 99) or 1.0
            mesh = ax.pcolormesh(xs, ys * scale, m, cmap="RdBu_r", vmin=-lim, vmax=lim,
                                 shading="nearest")
            fig.colorbar(mesh, ax=ax, label="transported mass, kg/m")
            ax.contour(xs, ys * scale, zone, levels=[0.5], colors="k", linewidths=1.5)
            ax.contour(xs, ys * scale, zone, levels=[1.5], colors="k", linewidths=1.0,
                       linestyles="dashed")
            if bad:
                bx, by = zip(*bad)
                ax.plot(bx, np.array(by) * scale, "kx", ms=3, label="implausible")
                ax.legend(loc="lower left", fontsize=8)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("pulse delay, s")
            ax.set_ylabel(label)
            ax.set_title(f"{name}: box (solid), answered with a warning (dashed)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("written:", out)


if __name__ == "__main__":
    main(sys.argv)
