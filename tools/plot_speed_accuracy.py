#!/usr/bin/env python3
"""Error of the transported mass against wall time, log-log, from tools/speed_accuracy.sh.

Each full model is scored against its own finest run at the same operating point (the continuum
against 320 x 200, the particles against 160 x 100); the reduced model against the full model it
was calibrated on, at that model's finest grid. Prints the table as Markdown.
Usage: tools/plot_speed_accuracy.py [OUT]   (reads OUT/runs.csv, writes OUT/speed-accuracy.png)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "out/speed-accuracy"
rows = [r for r in csv.DictReader(open(f"{out}/runs.csv")) if r["transported_kg_per_m"] and r["wall_s"]]
finest = {"continuum": "320", "particles": "160"}
ref = {}
for r in rows:
    if r["model"] in finest and r["nx"] == finest[r["model"]]:
        ref[(r["model"], r["delay_s"], r["pressure_pa"])] = float(r["transported_kg_per_m"])

points = sorted({(r["delay_s"], r["pressure_pa"]) for r in rows})
markers = {"continuum": "o", "particles": "s", "reduced-continuum": "*", "reduced-particles": "P"}
colours = ["C0", "C1", "C2", "C3"]
fig, ax = plt.subplots(figsize=(7.5, 5))
print("| model | grid | delay, s | pressure, Pa | transported, kg/m | reference, kg/m | error | wall time, s |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    source = r["model"].replace("reduced-", "")
    key = (source, r["delay_s"], r["pressure_pa"])
    if key not in ref:
        continue
    m, t = float(r["transported_kg_per_m"]), float(r["wall_s"])
    err = abs(m - ref[key]) / max(abs(ref[key]), 1e-12)
    is_ref = r["model"] == source and r["nx"] == finest[source]
    grid = f"{r['nx']} x {r['ny']}" if not r["model"].startswith("reduced") else f"{r['nx']} cells"
    print(f"| {r['model']} | {grid} | {r['delay_s']} | {r['pressure_pa']} | {m:.3f} | {ref[key]:.3f} | "
          f"{'(reference)' if is_ref else f'{100 * err:.1f} %'} | {t:.3g} |")
    if is_ref:
        continue
    c = colours[points.index((r["delay_s"], r["pressure_pa"])) % len(colours)]
    ax.loglog(t, max(err, 1e-4), markers.get(r["model"], "x"), color=c, ms=9 if "reduced" in r["model"] else 7)
for model, mk in markers.items():
    ax.plot([], [], mk, color="gray", label=model)
for k, (d, p) in enumerate(points):
    ax.plot([], [], "-", color=colours[k % len(colours)], label=f"delay {d} s, {float(p) / 1e5:g} bar")
ax.set_xlabel("wall time per answer, s (one core)")
ax.set_ylabel("relative error of the transported mass")
ax.set_title("Speed against accuracy on the paper's tray")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(f"{out}/speed-accuracy.png", dpi=110)
print(f"\nwritten: {out}/speed-accuracy.png", file=sys.stderr)
