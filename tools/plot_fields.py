#!/usr/bin/env python3
"""Draws a pinblast run's snapshots: isolines over colour maps of gas pressure, gas speed and gas
density (and the solid fields when a run has them), one PNG per snapshot with its panels side by
side to be read on one screen. For a particle-model run (OUT_DIR/particles.csv) a last panel draws
the particles, coloured by speed, over the gas pressure.

usage: /usr/bin/python3 tools/plot_fields.py OUT_DIR [--times T1,T2,...] [--every N]

Colours run between the 1st and 99th percentile of each panel's cells (the colour bar says so and
its arrows mark the values beyond), so a single cell's extreme does not wash out the rest; the
isolines are at the levels the colour bar marks, each labelled with its value.
Reads OUT_DIR/fields/run.pvd and its ASCII .vtr snapshots with the standard library alone, and
OUT_DIR/particles.csv (t_s, id, x_m, y_m, u_m_s, v_m_s, mass_kg, radius_m) if there is one.
Writes OUT_DIR/plots/tT.png, named by the snapshot's time in seconds (t0.035s.png).
"""
import argparse
import csv
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter, MaxNLocator  # noqa: E402
import numpy as np  # noqa: E402


def read_pvd(path):
    root = ET.parse(path).getroot()
    out = []
    for ds in root.iter("DataSet"):
        out.append((float(ds.get("timestep")), os.path.join(os.path.dirname(path), ds.get("file"))))
    return out


def read_vtr(path):
    root = ET.parse(path).getroot()
    coords = [np.array(a.text.split(), dtype=float) for a in root.iter("Coordinates")
              for a in a.iter("DataArray")]
    cells = {}
    for cd in root.iter("CellData"):
        for a in cd.iter("DataArray"):
            cells[a.get("Name")] = np.array(a.text.split(), dtype=float)
    x, y = coords[0], coords[1]
    nx, ny = len(x) - 1, len(y) - 1
    return x, y, {k: v.reshape(ny, nx) for k, v in cells.items()}


PERCENTILES = (1.0, 99.0)  # colour limits: single-cell extremes do not set them


def panels(fields):
    """(title, unit, array, colour map) of what the snapshot has, in the seed's order."""
    need = ["p_gas_pa", "u_gas_m_s", "v_gas_m_s", "rho_gas_kg_m3"]
    if missing := [k for k in need if k not in fields]:
        raise KeyError(f"the snapshot has no {', '.join(missing)} (a run of an older pinblast? "
                       "rerun it)")
    out = [("gas pressure", "Pa", fields["p_gas_pa"], "viridis")]
    out.append(("gas speed", "m/s", np.hypot(fields["u_gas_m_s"], fields["v_gas_m_s"]), "magma"))
    if "alpha_solid" in fields:
        # Where there are no grains the solid velocity is a placeholder: masked.
        speed = np.hypot(fields["u_solid_m_s"], fields["v_solid_m_s"])
        out.append(("solid speed", "m/s",
                    np.ma.masked_where(fields["alpha_solid"] < 1e-3, speed), "magma"))
        if "sigma_yy_pa" in fields and np.ptp(fields["sigma_yy_pa"]) > 0:
            out.append(("effective stress -sigma_yy", "Pa", -fields["sigma_yy_pa"], "cividis"))
        out.append(("solid volume fraction alpha_solid", "", fields["alpha_solid"], "copper_r"))
    else:
        out.append(("gas density", "kg/m3", fields["rho_gas_kg_m3"], "cividis"))
    return out


def colour_limits(a):
    """(low, high, extend) of a panel: its percentiles, or its extremes if those are equal; extend
    is the colour bar's arrows for the sides where values lie beyond (None: no clipping)."""
    v = np.ma.compressed(np.ma.masked_invalid(a))
    if v.size == 0:
        return 0.0, 1.0, None
    lo, hi = (float(q) for q in np.percentile(v, PERCENTILES))
    if not hi > lo:
        lo, hi = float(v.min()), float(v.max())
        return lo, hi if hi > lo else lo + 1.0, None
    below, above = v.min() < lo, v.max() > hi
    return lo, hi, {(True, True): "both", (True, False): "min", (False, True): "max"}.get(
        (below, above), "neither")


def level_text(levels):
    """Isoline values as plain numbers with just the decimals their spacing needs (no offset)."""
    step = float(np.min(np.diff(levels))) if len(levels) > 1 else abs(float(levels[0])) or 1.0
    decimals = max(0, int(np.ceil(-np.log10(step))))
    while decimals < 12 and abs(round(step, decimals) - step) > 1e-9 * step:
        decimals += 1
    return lambda v: f"{v:.{decimals}f}"


def label_axes(ax, x, y):
    """Both axes in metres; equal scales unless the tray is too thin or too tall to read so."""
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(y[0], y[-1])
    ax.set_xlabel("x, m", fontsize=8)
    ax.set_ylabel("y, m", fontsize=8)
    ax.tick_params(labelsize=7)
    aspect = (y[-1] - y[0]) / (x[-1] - x[0])
    ax.set_aspect("equal" if 0.1 <= aspect <= 10 else "auto")


def read_particles(path):
    """{t: (x, y, speed, radius) arrays} of a particles.csv."""
    by_t = {}
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            by_t.setdefault(float(r["t_s"]), []).append(
                (float(r["x_m"]), float(r["y_m"]), float(r["u_m_s"]), float(r["v_m_s"]),
                 float(r["radius_m"])))
    out = {}
    for t, rows in by_t.items():
        a = np.array(rows)
        out[t] = (a[:, 0], a[:, 1], np.hypot(a[:, 2], a[:, 3]), a[:, 4])
    return out


def draw_particles(fig, ax, x, y, f, t, parts):
    """The particles at the frame nearest t, coloured by speed, over the gas pressure (Fig. 5c)."""
    from matplotlib.collections import EllipseCollection

    ax.pcolormesh(x, y, f["p_gas_pa"], cmap="Greys", shading="flat", alpha=0.6)
    tp = min(parts, key=lambda q: abs(q - t))
    px, py, speed, r = parts[tp]
    lo, hi, extend = colour_limits(speed)
    col = EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy", offsets=np.column_stack([px, py]),
                            offset_transform=ax.transData, cmap="turbo", edgecolors="none")
    col.set_array(speed)
    col.set_clim(lo, hi)
    ax.add_collection(col)
    label_axes(ax, x, y)
    ax.set_title(f"particles by speed over gas pressure (grey), t = {tp * 1e3:.3f} ms", fontsize=9)
    bar = fig.colorbar(col, ax=ax, fraction=0.03, extend=extend or "neither")
    bar.set_label("m/s" + (", colours 1st-99th percentile" if extend else ""), fontsize=7)
    bar.ax.tick_params(labelsize=7)


def draw_field(fig, ax, x, y, title, unit, a, cmap):
    """A colour map with isolines at its colour bar's levels, each labelled with its value."""
    lo, hi, extend = colour_limits(a)
    m = ax.pcolormesh(x, y, a, cmap=cmap, shading="flat", vmin=lo, vmax=hi)
    label_axes(ax, x, y)
    ax.set_title(title, fontsize=9)
    bar = fig.colorbar(m, ax=ax, fraction=0.03, extend=extend or "neither")
    bar.set_label(", ".join(s for s in (unit, "colours 1st-99th percentile" if extend else "") if s),
                  fontsize=7)
    bar.ax.tick_params(labelsize=7)
    if np.ma.ptp(a) > 0 and min(a.shape) > 1:
        xc, yc = 0.5 * (x[1:] + x[:-1]), 0.5 * (y[1:] + y[:-1])
        levels = [v for v in MaxNLocator(6).tick_values(lo, hi) if lo < v < hi]
        if not levels:
            return
        cs = ax.contour(xc, yc, a, levels=levels, colors="k", linewidths=0.5)
        text = level_text(levels)
        ax.clabel(cs, fmt=text, fontsize=6, inline=True)
        bar.add_lines(cs)
        bar.set_ticks(levels)
        bar.ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: text(v)))


def draw(t, path, png, title, parts=None):
    x, y, f = read_vtr(path)
    ps = panels(f)
    n = len(ps) + (1 if parts else 0)
    cols = 1 if n == 1 else 2
    rows = (n + cols - 1) // cols
    aspect = (y[-1] - y[0]) / (x[-1] - x[0])
    panel_h = min(max(6.0 * aspect, 1.6), 4.5) + 0.9  # axes plus their titles and labels
    fig, axes = plt.subplots(rows, cols, figsize=(6.8 * cols, 0.5 + rows * panel_h), squeeze=False)
    cells = list(axes.flat)
    for ax, (name, unit, a, cmap) in zip(cells, ps):
        draw_field(fig, ax, x, y, name, unit, a, cmap)
    if parts:
        draw_particles(fig, cells[len(ps)], x, y, f, t, parts)
    for ax in cells[n:]:
        ax.set_visible(False)
    fig.suptitle(f"{title}   t = {t * 1e3:.3f} ms", fontsize=11)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def time_list(text):
    """--times: comma-separated times in seconds."""
    try:
        out = [float(s) for s in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a comma-separated list of times in s")
    if not out or any(not np.isfinite(v) or v < 0 for v in out):
        raise argparse.ArgumentTypeError(f"'{text}': times are finite and >= 0")
    return out


def positive_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number")
    if v < 1:
        raise argparse.ArgumentTypeError(f"'{text}': at least 1")
    return v


def png_name(t):
    """A snapshot's picture, named by its time in seconds: t0.035s.png."""
    return f"t{t:.6g}s.png"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("out_dir", help="a pinblast output folder (pinblast run ... --out OUT_DIR)")
    ap.add_argument("--times", type=time_list,
                    help="comma-separated times in s: the nearest snapshots are drawn")
    ap.add_argument("--every", type=positive_int, default=0,
                    help="draw every N-th snapshot (default: 4 spread over the run)")
    a = ap.parse_args()
    if not os.path.isdir(a.out_dir):
        ap.error(f"{a.out_dir}: no such folder")
    pvd = os.path.join(a.out_dir, "fields", "run.pvd")
    if not os.path.exists(pvd):
        ap.error(f"{pvd}: no snapshots (run with output.fields: true)")
    try:
        snaps = read_pvd(pvd)
    except ET.ParseError as e:
        ap.error(f"{pvd}: {e}")
    if not snaps:
        ap.error(f"{pvd}: lists no snapshots")
    if a.times:
        pick = sorted({min(range(len(snaps)), key=lambda k: abs(snaps[k][0] - w)) for w in a.times})
    elif a.every > 0:
        pick = list(range(0, len(snaps), a.every))
    else:
        pick = sorted(set(np.linspace(0, len(snaps) - 1, min(4, len(snaps))).round().astype(int)))
    os.makedirs(os.path.join(a.out_dir, "plots"), exist_ok=True)
    pcsv = os.path.join(a.out_dir, "particles.csv")
    parts = read_particles(pcsv) if os.path.exists(pcsv) else None
    title = os.path.basename(os.path.normpath(a.out_dir))
    for k in pick:
        t, path = snaps[k]
        png = os.path.join(a.out_dir, "plots", png_name(t))
        try:
            draw(t, path, png, title, parts)
        except (OSError, KeyError, ET.ParseError) as e:
            sys.exit(f"plot_fields.py: {path}: {e}")
        print(png)


if __name__ == "__main__":
    main()
