#!/usr/bin/env python3
"""Does the reduced model's slope against the delay have its full model's sign where that slope
stands clear of the full model's own noise?

The noise: from a campaign of delay triplets 0.5 ms apart (reduced/calibration/campaigns/*-noise.yaml),
a single value's noise sigma = RMS(M(d+h) - 2 M(d) + M(d-h)) / sqrt(6), the second difference of a
smooth response being about zero. A slope between neighbouring delays of the training grid is
clear when |dM| > 2 sqrt(2) sigma. The reduced model is asked at the same points.
Usage: tools/delay_slope_check.py CALIBRATION TRAIN.sqlite NOISE.sqlite
"""
import collections
import csv
import io
import json
import math
import sqlite3
import subprocess
import sys

cal, train, noise = sys.argv[1:4]


def runs(db):
    c = sqlite3.connect(db)
    out = []
    for par, value in c.execute(
            "SELECT r.parameters, m.value FROM runs r JOIN metrics m ON m.run_id = r.run_id "
            "AND m.name = 'transported_mass_kg_per_m' WHERE r.status = 'done'"):
        p = json.loads(par)
        out.append((float(p["sources.delay_s"]), float(p["sources.pressure_pa"]), value))
    return out


by_p = collections.defaultdict(dict)
for d, p, m in runs(noise):
    by_p[p][round(d, 6)] = m
s2 = []
for p, ms in by_p.items():
    ds = sorted(ms)
    for k in range(1, len(ds) - 1):
        if abs((ds[k + 1] - ds[k]) - (ds[k] - ds[k - 1])) < 1e-9 and ds[k + 1] - ds[k] < 0.001 + 1e-9:
            s2.append(ms[ds[k + 1]] - 2 * ms[ds[k]] + ms[ds[k - 1]])
sigma = math.sqrt(sum(x * x for x in s2) / len(s2)) / math.sqrt(6) if s2 else float("nan")
clear = 2 * math.sqrt(2) * sigma
print(f"full model's noise: sigma = {sigma:.3g} kg/m from {len(s2)} triplets; a slope is clear "
      f"of it above {clear:.3g} kg/m")

grid = collections.defaultdict(dict)
for d, p, m in runs(train):
    grid[p][d] = m
agree = clear_n = total = 0
print("| pressure, Pa | delays, s | full dM, kg/m | reduced dM, kg/m | clear | same sign |")
print("|---|---|---|---|---|---|")
for p in sorted(grid):
    ds = sorted(grid[p])
    if len(ds) < 2:
        continue
    text = subprocess.run(
        ["./build/interfaces/pinblast", "predict", "scenes/paper-fig2.yaml", "--calibration", cal,
         "--set", "sources.chamber_volume_m3=8.7e-5", "--format", "csv", "--sweep",
         f"delay_s={ds[0]}:{ds[-1]}:{len(ds)},pressure_pa={p}:{p}:1"],
        check=True, capture_output=True, text=True).stdout
    red = {round(float(r["delay_s"]), 9): float(r["transported_mass_kg_per_m"])
           for r in csv.DictReader(io.StringIO(text))}
    rd = sorted(red)
    for k in range(len(ds) - 1):
        full = grid[p][ds[k + 1]] - grid[p][ds[k]]
        reduced = red[rd[k + 1]] - red[rd[k]]
        is_clear = abs(full) > clear
        same = (full > 0) == (reduced > 0)
        total += 1
        clear_n += is_clear
        agree += is_clear and same
        print(f"| {p:.4g} | {ds[k]:.3g} -> {ds[k + 1]:.3g} | {full:+.3f} | {reduced:+.3f} | "
              f"{'yes' if is_clear else 'no'} | {'yes' if same else 'no'} |")
print(f"\nslopes: {total}, clear of the noise: {clear_n}, of those with the full model's sign: {agree}")
