#!/usr/bin/env python3
"""Draws the delay scan of tools/delay_scan.sh: the transported mass on the paper's scene against
the pulse delay, for the continuum and the particle model.

usage: /usr/bin/python3 tools/plot_delay_scan.py [SUMMARY_CSV] [PNG]
       (default out/delay-scan/summary.csv and docs/delay-scan.png)

Each delay is read 0.07 s after its second firing, as the delay test (f) reads it. Solid lines:
transported_mass_kg_per_m then. Dashed: its two parts, the first blast's transport across the
plane until the second source fires (negative: the first blast pushes the mass between the sources
towards the second) and what is transported after the second firing. A table is printed as well.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    summary = sys.argv[1] if len(sys.argv) > 1 else "out/delay-scan/summary.csv"
    png = sys.argv[2] if len(sys.argv) > 2 else "docs/delay-scan.png"
    rows = list(csv.DictReader(open(summary)))
    models = []
    for r in rows:
        for k in ("delay_s", "at_second_firing_kg_per_m", "transported_kg_per_m",
                  "after_second_kg_per_m", "wall_s"):
            r[k] = float(r[k])
        if r["model"] not in models:
            models.append(r["model"])

    fig, axes = plt.subplots(1, len(models), figsize=(5.5 * len(models), 4.2), squeeze=False)
    for ax, model in zip(axes[0], models):
        pts = sorted((r for r in rows if r["model"] == model), key=lambda r: r["delay_s"])
        d = [1000.0 * r["delay_s"] for r in pts]
        ax.plot(d, [r["transported_kg_per_m"] for r in pts], "o-", label="transported")
        ax.plot(d, [r["after_second_kg_per_m"] for r in pts], "s--",
                label="after the second firing")
        ax.plot(d, [r["at_second_firing_kg_per_m"] for r in pts], "^--",
                label="until the second firing")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.axvline(30.0, color="grey", lw=0.5, ls=":")
        ax.set_xlabel("delay, ms (read 70 ms after the second firing)")
        ax.set_ylabel("transported mass, kg/m")
        ax.set_title(f"paper-fig2, {model} model")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)

    print("| delay, s | model | until the second firing, kg/m | after it, kg/m | transported, kg/m |"
          " wall time |")
    print("|---|---|---|---|---|---|")
    for r in sorted(rows, key=lambda r: (r["delay_s"], models.index(r["model"]))):
        print(f"| {r['delay_s']:g} | {r['model']} | {r['at_second_firing_kg_per_m']:.2f} | "
              f"{r['after_second_kg_per_m']:.2f} | {r['transported_kg_per_m']:.2f} | "
              f"{r['wall_s']:.1f} s |")
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
