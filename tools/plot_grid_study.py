#!/usr/bin/env python3
"""Draws the grid study of tools/grid_study.sh: the continuum model's transported mass on the
paper's scene against the grid and against the wall time (speed against accuracy).

usage: /usr/bin/python3 tools/plot_grid_study.py [SUMMARY_CSV] [PNG]
       (default out/grid-study/summary.csv and docs/grid-study.png)

Left: transported_mass_kg_per_m against the number of cells, for the seed's delay 0.03 s at 0.10 s
(0.07 s after the second firing) and at 0.15 s, and for delay 0.02 s at 0.09 s (0.07 s after its
second firing; the seed's finding (f) wants it below the 0.03 s value at 0.10 s). Right: the
0.15 s value against the run's wall time, each point labelled with its grid. A table of the
numbers is printed as well.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    summary = sys.argv[1] if len(sys.argv) > 1 else "out/grid-study/summary.csv"
    png = sys.argv[2] if len(sys.argv) > 2 else "docs/grid-study.png"
    rows = list(csv.DictReader(open(summary)))
    for r in rows:
        r["cells"] = int(r["nx"]) * int(r["ny"])
        for k in ("delay_s", "t_s", "transported_kg_per_m", "wall_s"):
            r[k] = float(r[k])

    def series(delay, t):
        pts = sorted((r["cells"], r["transported_kg_per_m"], r["wall_s"], r["nx"], r["ny"])
                     for r in rows if abs(r["delay_s"] - delay) < 1e-9 and abs(r["t_s"] - t) < 1e-9)
        return pts

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for delay, t, style, label in [(0.03, 0.10, "o-", "delay 0.03 s, at 0.10 s"),
                                   (0.02, 0.09, "s--", "delay 0.02 s, at 0.09 s"),
                                   (0.03, 0.15, "^-", "delay 0.03 s, at 0.15 s")]:
        pts = series(delay, t)
        if pts:
            a.plot([p[0] for p in pts], [p[1] for p in pts], style, label=label)
    a.set_xscale("log")
    a.set_xlabel("cells")
    a.set_ylabel("transported mass, kg/m")
    a.set_title("paper-fig2: transported mass against the grid")
    a.grid(True, which="both", alpha=0.3)
    a.legend()

    pts = series(0.03, 0.15)
    b.plot([p[2] for p in pts], [p[1] for p in pts], "^-")
    for p in pts:
        b.annotate(f"{p[3]}x{p[4]}", (p[2], p[1]), textcoords="offset points", xytext=(5, 5))
    b.set_xscale("log")
    b.set_xlabel("wall time of the 0.15 s run, s")
    b.set_ylabel("transported mass at 0.15 s, kg/m")
    b.set_title("speed against accuracy")
    b.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=110)

    print("| grid | delay 0.03 s at 0.10 s | delay 0.02 s at 0.09 s | ratio | delay 0.03 s at 0.15 s | "
          "wall time (0.15 s run) |")
    print("|---|---|---|---|---|---|")
    for cells, m15, wall, nx, ny in pts:
        m10 = [p[1] for p in series(0.03, 0.10) if p[0] == cells]
        m09 = [p[1] for p in series(0.02, 0.09) if p[0] == cells]
        ratio = m09[0] / m10[0] if m10 and m09 and m10[0] != 0 else float("nan")
        print(f"| {nx} x {ny} | {m10[0] if m10 else float('nan'):.2f} | "
              f"{m09[0] if m09 else float('nan'):.2f} | {ratio:.2f} | {m15:.2f} | {wall:.1f} s |")
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
