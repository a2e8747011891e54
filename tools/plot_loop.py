#!/usr/bin/env python3
"""Draws a closed loop of `pinblast hil`: target, predicted and measured transport rate, and the
chosen delay and pressure against time, the controller's kill and the valves' safe state marked.
Prints the loop converging (a row every half second) and the final plan.
Usage: tools/plot_loop.py DIR [KILL_S]   (reads DIR/loop.csv, writes DIR/loop.png)
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1]
kill = float(sys.argv[2]) if len(sys.argv) > 2 else None
rows = list(csv.DictReader(open(f"{out}/loop.csv")))


def col(name):
    return [float(r[name]) if r[name] not in ("", "nan") else math.nan for r in rows]


t, target, pred, meas = col("t"), col("target_rate"), col("predicted_rate"), col("measured_rate")
delay, pressure, safe = col("delay_s"), col("pressure_pa"), col("valves_safe")

print("    t, s  target  predicted  measured  delay, s  pressure, Pa  valves")
next_t = 0.0
for k, r in enumerate(rows):
    if t[k] >= next_t or k == len(rows) - 1:
        print(f"{t[k]:8.2f} {target[k]:7.1f} {pred[k]:10.1f} {meas[k]:9.1f} {delay[k]:9.4f} "
              f"{pressure[k]:13.0f}  {'safe' if safe[k] else 'firing'}")
        next_t = t[k] + 0.5
last = max(k for k in range(len(rows)) if not math.isnan(delay[k]))
print(f"final plan: delay {delay[last]:.4f} s, pressure {pressure[last]:.0f} Pa; measured "
      f"{meas[last]:.1f} against a target of {target[last]:.1f} kg/(s m)")

fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
a.plot(t, target, "k--", label="target")
a.plot(t, pred, "C0-", label="predicted (reduced model, corrected)")
a.plot(t, meas, "C1o-", ms=3, label="measured (simulated valves and plant)")
a.set_ylabel("transport rate, kg/(s m)")
b.plot(t, delay, "C2-", label="delay")
b.set_ylabel("pulse delay, s", color="C2")
b2 = b.twinx()
b2.plot(t, [p / 1e5 for p in pressure], "C3-", label="pressure")
b2.set_ylabel("charge pressure, bar", color="C3")
b.set_xlabel("time, s")
for ax in (a, b):
    start = None
    for k in range(len(rows)):
        if safe[k] and start is None:
            start = t[k]
        if (not safe[k] or k == len(rows) - 1) and start is not None:
            ax.axvspan(start, t[k], color="0.85", zorder=0)
            start = None
    if kill is not None:
        ax.axvline(kill, color="r", lw=1)
a.plot([], [], color="0.85", lw=8, label="valves safe")
if kill is not None:
    a.plot([], [], "r-", lw=1, label="controller killed")
a.legend(fontsize=8, loc="lower right")
a.set_title("Closed loop over DDS: controller and simulated valves as two processes")
fig.tight_layout()
fig.savefig(f"{out}/loop.png", dpi=110)
print(f"written: {out}/loop.png")
