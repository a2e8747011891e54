#!/usr/bin/env python3
"""Runs the continuum and the particle model on the paper scenes and prints the README's table of
the two side by side: transported mass, ejection height, cavity width at 5 ms, solid lost through
the boundaries, wall time.

usage: /usr/bin/python3 tools/compare_models.py [--pinblast build/interfaces/pinblast] [--out out/compare]

Definitions (the same for both models, from the cell fields each writes):
  transported    series.csv transported_mass_kg_per_m at the end (0.15 s)
  ejection       the highest cell centre holding solid fraction > 0.01 over all snapshots, less the
                 layer's height (capped by the domain: 0.5 m less the layer and half a cell)
  cavity width   at 5 ms: in the rows below the layer's surface, the longest run of cells loosened
                 by more than 10 % (solid fraction below 0.9 of the poured one) that contains the
                 first source's column (the camouflet cavity forming, the seed's Fig. 2c)
  lost           series.csv mass_solid_out_kg at the end, per cent of the initial mass_solid_kg
  wall           the run's wall time (one process after another on one core)
"""
import argparse
import csv
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_fields import read_pvd, read_vtr  # noqa: E402

SCENES = [("paper-fig2", "scenes/paper-fig2.yaml", 0.17, 0.425),
          ("paper-fig5", "scenes/paper-fig5.yaml", 0.20, 0.425)]


def metrics(out, layer_h, x_source, porosity=0.3):
    rows = list(csv.DictReader(open(os.path.join(out, "series.csv"))))
    last = rows[-1]
    snaps = read_pvd(os.path.join(out, "fields", "run.pvd"))
    top = 0.0
    cavity = 0.0
    for t, path in snaps:
        x, y, f = read_vtr(path)
        a = f["alpha_solid"]
        yc = 0.5 * (y[1:] + y[:-1])
        xc = 0.5 * (x[1:] + x[:-1])
        for j in range(a.shape[0]):
            if (a[j] > 0.01).any():
                top = max(top, yc[j])
        if abs(t - 0.005) < 1e-9:
            i0 = int(abs(xc - x_source).argmin())
            half = 0.9 * (1.0 - porosity)
            dx = x[1] - x[0]
            for j in range(a.shape[0]):
                if yc[j] >= layer_h or a[j, i0] >= half:
                    continue
                lo = hi = i0
                while lo - 1 >= 0 and a[j, lo - 1] < half:
                    lo -= 1
                while hi + 1 < a.shape[1] and a[j, hi + 1] < half:
                    hi += 1
                cavity = max(cavity, (hi - lo + 1) * dx)
    m0 = float(rows[0]["mass_solid_kg"])
    return {
        "transported": float(last["transported_mass_kg_per_m"]),
        "ejection": top - layer_h,
        "cavity": cavity,
        "lost": 100.0 * float(last["mass_solid_out_kg"]) / m0,
        "x_cm": float(last["x_cm_solid_m"]) - float(rows[0]["x_cm_solid_m"]),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--pinblast", default="build/interfaces/pinblast")
    ap.add_argument("--out", default="out/compare")
    ap.add_argument("--reuse", action="store_true", help="only read the runs already in --out")
    a = ap.parse_args()
    print("| scene | model | transported at 0.15 s, kg/m | x_cm shift, mm | ejection above the layer, m "
          "| cavity width at 5 ms, m | solid lost, % | wall time, s |")
    print("|---|---|---|---|---|---|---|---|")
    for name, path, layer_h, xs in SCENES:
        for model in ("continuum", "particles"):
            out = os.path.join(a.out, f"{name}-{model}")
            t0 = time.monotonic()
            if a.reuse:
                m = metrics(out, layer_h, xs)
                print(f"| `{name}` | {model} | {m['transported']:.2f} | {1e3 * m['x_cm']:+.2f} | "
                      f"{m['ejection']:.3f} | {m['cavity']:.3f} | {m['lost']:.2f} | - |")
                continue
            subprocess.run([a.pinblast, "run", path, "--set", f"model={model}", "--set",
                            "output.probes=[]", "--out", out], check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            wall = time.monotonic() - t0
            m = metrics(out, layer_h, xs)
            print(f"| `{name}` | {model} | {m['transported']:.2f} | {1e3 * m['x_cm']:+.2f} | "
                  f"{m['ejection']:.3f} | {m['cavity']:.3f} | {m['lost']:.2f} | {wall:.1f} |",
                  flush=True)


if __name__ == "__main__":
    main()
