#!/usr/bin/env python3
"""Draws the stability maps of tools/stability_map.py: per method, the class of every run on the
Courant number x grid plane (left) and on the charge pressure x porosity plane (right; the gas
model: its pocket's pressure alone).

usage: /usr/bin/python3 tools/plot_stability_map.py [RESULTS_CSV] [DOCS_DIR] [METHOD...]
       (default out/stability/results.csv, docs/, every method found)

Writes DOCS_DIR/stability-<method>.png. A cell's colour is its class (stable, inaccurate, failed
cleanly with exit 3, crashed/hung/non-finite); a failed run carries the step it failed at, an
inaccurate one what was off (t: transport, m: mass balance), a stable one of the pressure slice
without a 160 x 100 run to judge its transport "no ref"; a white cell was not run (the driver's
skipping rules).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stability_map as sm  # noqa: E402

CLASSES = ["not run", "stable", "inaccurate", "failed_cleanly", "crashed/hung/nonfinite"]
COLOURS = ["#ffffff", "#4caf50", "#ffb300", "#e57373", "#000000"]
INDEX = {"stable": 1, "inaccurate": 2, "failed_cleanly": 3, "crashed": 4, "hung": 4,
         "nonfinite": 4}


def label(r):
    if r["class"] == "failed_cleanly":
        return f"s{r['fail_step']}"
    if r["class"] == "inaccurate":
        return "m" if "mass balance" in r["why"] else "t"
    if r["class"] in ("crashed", "hung", "nonfinite"):
        return r["class"][:5]
    return "" if r.get("judged", True) else "no ref"


def plane(ax, rows, xs, ys, xkey, ykey, xfmt, yfmt):
    grid = [[0] * len(xs) for _ in ys]
    text = [[""] * len(xs) for _ in ys]
    for r in rows:
        x, y = xkey(r), ykey(r)
        if x in xs and y in ys:
            i, j = xs.index(x), ys.index(y)
            grid[j][i] = INDEX[r["class"]]
            text[j][i] = label(r)
    ax.imshow(grid, cmap=ListedColormap(COLOURS), vmin=0, vmax=len(COLOURS) - 1, origin="lower",
              aspect="auto", interpolation="nearest")
    for j in range(len(ys)):
        for i in range(len(xs)):
            if text[j][i]:
                ax.text(i, j, text[j][i], ha="center", va="center", fontsize=7,
                        color="white" if grid[j][i] == 4 else "black")
    ax.set_xticks(range(len(xs)), [xfmt(x) for x in xs], fontsize=8)
    ax.set_yticks(range(len(ys)), [yfmt(y) for y in ys], fontsize=8)
    ax.set_xticks([i - 0.5 for i in range(len(xs) + 1)], minor=True)
    ax.set_yticks([j - 0.5 for j in range(len(ys) + 1)], minor=True)
    ax.grid(which="minor", color="#999999", linewidth=0.5)
    ax.tick_params(which="minor", length=0)


def draw(method, rows, png):
    rows = [r for r in rows if r["method"] == method]
    layer = sm.METHODS[method]["porosity_key"] is not None
    fig, (a, b) = plt.subplots(1, 2, figsize=(13, 4.2), gridspec_kw={"width_ratios": [1.6, 1]})
    courant = [r for r in rows if r["slice"] == "courant"]
    plane(a, courant, [f"{k:g}" for k in sm.COURANTS], [f"{nx}x{ny}" for nx, ny in sm.GRIDS],
          lambda r: r["courant"], lambda r: f"{r['nx']}x{r['ny']}", str, str)
    a.set_xlabel("time.courant")
    a.set_ylabel("grid (nx x ny)")
    end = "2.5e-3 s" if method == "gas" else "0.04 s"
    a.set_title(f"{method}: Courant number x grid (end {end}); sN: failed at step N", fontsize=9)
    source = [r for r in rows if r["slice"] == "source"]
    pressures = [f"{p:g}" for p in sm.METHODS[method]["pressures"]]
    if layer:
        plane(b, source, pressures, [f"{phi:g}" for phi in sm.POROSITIES],
              lambda r: r["pressure_pa"], lambda r: r["porosity"],
              lambda p: f"{float(p) / 1e6:g}", str)
        b.set_ylabel("layer.porosity")
        b.set_xlabel("sources.pressure_pa (MPa)")
    else:
        plane(b, source, pressures, [""], lambda r: r["pressure_pa"], lambda r: "",
              lambda p: f"{float(p) / 1e6:g}", str)
        b.set_xlabel("initial.regions[0].gas.p_pa (MPa): the pocket")
    gx, gy = sm.SOURCE_GRID
    b.set_title(f"{'pressure x porosity' if layer else 'pocket pressure'}: {gx}x{gy}, Courant "
                f"{sm.SOURCE_COURANT:g}; t, m: transport, mass balance off", fontsize=9)
    fig.legend(handles=[Patch(facecolor=c, edgecolor="#999999", label=n)
                        for c, n in zip(COLOURS, CLASSES)], loc="lower center", ncol=5,
               fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print(f"wrote {png}")


def main():
    results = sys.argv[1] if len(sys.argv) > 1 else "out/stability/results.csv"
    docs = sys.argv[2] if len(sys.argv) > 2 else "docs"
    rows = [r for r in sm.classify(sm.read_results(results)) if sm.in_plan(r)]
    methods = sys.argv[3:] or [m for m in sm.METHODS if any(r["method"] == m for r in rows)]
    for m in methods:
        draw(m, rows, os.path.join(docs, f"stability-{m}.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
