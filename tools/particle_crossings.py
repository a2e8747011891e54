#!/usr/bin/env python3
"""Where the sand that crosses the measuring plane in a particle run comes from and where it lies
at the end: reads a run's particles.csv (every lump at each output time, by id) and prints, per
bin along the tray, the mass per metre of width at the start and the end, the origin of the lumps
whose first and last positions lie on opposite sides of the plane (each way), and where those that
crossed against the firing's direction ended. A lump that left the tray has no last position: its
mass is printed as lost (it may have crossed before it left, which the run's own transported mass
counts). docs/reduced-model.md, "Where the particles' transport comes from".

usage: /usr/bin/python3 tools/particle_crossings.py RUN_DIR [--plane 0.5] [--bin 0.05]
"""
import argparse
import csv
import os
import sys

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="a particle run's output folder (pinblast run ... --out RUN)")
    ap.add_argument("--plane", type=float, default=0.5, help="the measuring plane's x, m")
    ap.add_argument("--bin", type=float, default=0.05, help="the bins' width along x, m")
    a = ap.parse_args()
    path = os.path.join(a.run, "particles.csv")
    scene = os.path.join(a.run, "scene.yaml")
    if not os.path.isfile(path) or not os.path.isfile(scene):
        sys.exit(f"{a.run}: no particles.csv and scene.yaml (is it a particle run's folder?)")
    width = length = None
    for line in open(scene):
        key = line.strip().split(":")[0]
        if key == "thickness_m":
            width = float(line.split(":")[1])
        elif key == "length_m" and length is None:
            length = float(line.split(":")[1])
    if width is None or length is None:
        sys.exit(f"{scene}: no domain.length_m or domain.thickness_m")

    with open(path) as f:
        rows = list(csv.DictReader(f))
    times = sorted({float(r["t_s"]) for r in rows})
    first = {r["id"]: r for r in rows if float(r["t_s"]) == times[0]}
    last = {r["id"]: r for r in rows if float(r["t_s"]) == times[-1]}
    bins = np.arange(0.0, length + 0.5 * a.bin, a.bin)

    def histogram(xs, ms):
        h, _ = np.histogram(np.array(xs), bins, weights=np.array(ms))
        return h / width

    x0 = [float(r["x_m"]) for r in first.values()]
    m0 = [float(r["mass_kg"]) for r in first.values()]
    x1 = [float(r["x_m"]) for r in last.values()]
    m1 = [float(r["mass_kg"]) for r in last.values()]
    against_from, against_to, with_from, lost = [], [], [], 0.0
    for i, r in first.items():
        xa, m = float(r["x_m"]), float(r["mass_kg"])
        if i not in last:
            lost += m
            continue
        xb = float(last[i]["x_m"])
        if xa >= a.plane > xb:
            against_from.append((xa, m))
            against_to.append((xb, m))
        elif xa < a.plane <= xb:
            with_from.append((xa, m))

    def split(pairs):
        return [p[0] for p in pairs], [p[1] for p in pairs]

    h0, h1 = histogram(x0, m0), histogram(x1, m1)
    hf, ht, hw = (histogram(*split(p)) for p in (against_from, against_to, with_from))
    print(f"{a.run}: {times[0]:.3f} to {times[-1]:.3f} s, plane at {a.plane} m; kg/m per bin")
    print("x_from_m,x_to_m,start,end,crossed_-x_from,crossed_-x_to,crossed_+x_from")
    for k in range(len(bins) - 1):
        print(f"{bins[k]:.3f},{bins[k + 1]:.3f},{h0[k]:.2f},{h1[k]:.2f},{hf[k]:.2f},{ht[k]:.2f},"
              f"{hw[k]:.2f}")
    print(f"crossed to -x {sum(p[1] for p in against_from) / width:.2f} kg/m, to +x "
          f"{sum(p[1] for p in with_from) / width:.2f} kg/m, left the tray {lost / width:.2f} kg/m")


if __name__ == "__main__":
    main()
