#!/usr/bin/env python3
"""Heat map of the reduced model's predicted transport rate over delay x pressure, optimum marked.

Runs `pinblast predict SCENE --sweep delay_s=0.01:0.06:51,pressure_pa=2e5:8e5:31 --format csv`
(the energy following the pressure in the scene's chamber) for a calibration.
Usage: tools/plot_heat_map.py [CALIBRATION] [OUT.png]
  (default reduced/calibration/continuum.yaml, out/heat-map-<calibration>.png)
"""
import csv
import io
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

cal = sys.argv[1] if len(sys.argv) > 1 else "reduced/calibration/continuum.yaml"
name = os.path.splitext(os.path.basename(cal))[0]
png = sys.argv[2] if len(sys.argv) > 2 else f"out/heat-map-{name}.png"
text = subprocess.run(
    ["./build/interfaces/pinblast", "predict", "scenes/paper-fig2.yaml", "--calibration", cal,
     "--set", "sources.chamber_volume_m3=8.7e-5", "--format", "csv",
     "--sweep", "delay_s=0.01:0.06:51,pressure_pa=2e5:8e5:31"],
    check=True, capture_output=True, text=True).stdout
rows = list(csv.DictReader(io.StringIO(text)))
delays = sorted({float(r["delay_s"]) for r in rows})
pressures = sorted({float(r["pressure_pa"]) for r in rows})
rate = np.full((len(pressures), len(delays)), np.nan)
for r in rows:
    rate[pressures.index(float(r["pressure_pa"])), delays.index(float(r["delay_s"]))] = float(
        r["transport_rate_kg_per_s_per_m"])
j, i = np.unravel_index(np.nanargmax(rate), rate.shape)
fig, ax = plt.subplots(figsize=(7, 5))
im = ax.pcolormesh(np.array(delays) * 1e3, np.array(pressures) / 1e5, rate, shading="nearest", cmap="viridis")
fig.colorbar(im, ax=ax, label="predicted transport rate, kg/(s m)")
ax.plot(delays[i] * 1e3, pressures[j] / 1e5, "r*", ms=14,
        label=f"optimum: {delays[i] * 1e3:.1f} ms, {pressures[j] / 1e5:.2f} bar, {rate[j, i]:.0f} kg/(s m)")
ax.set_xlabel("pulse delay, ms")
ax.set_ylabel("charge pressure, bar (8.7e-5 m3 chamber)")
ax.set_title(f"Reduced model ({name} calibration) on the paper's tray")
ax.legend(loc="upper right", fontsize=8)
fig.tight_layout()
os.makedirs(os.path.dirname(png) or ".", exist_ok=True)
fig.savefig(png, dpi=110)
print(f"optimum: delay {delays[i]:.4g} s, pressure {pressures[j]:.4g} Pa, rate {rate[j, i]:.4g} kg/(s m); {png}")
