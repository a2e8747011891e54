#!/usr/bin/env python3
"""Draws a pinblast run's snapshots: isolines over colour maps of gas pressure, gas speed and gas
density (and the solid fields when a run has them), one PNG per snapshot. For a particle-model run
(OUT_DIR/particles.csv) a last panel draws the particles, coloured by speed, over the gas pressure.

usage: /usr/bin/python3 tools/plot_fields.py OUT_DIR [--times T1,T2,...] [--every N]

Reads OUT_DIR/fields/run.pvd and its ASCII .vtr snapshots with the standard library alone, and
OUT_DIR/particles.csv (t_s, id, x_m, y_m, u_m_s, v_m_s, mass_kg, radius_m) if there is one.
Writes OUT_DIR/plots/NNNNNN.png.
"""
import argparse
import csv
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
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


def panels(fields):
    """(title, array, colour map) of what the snapshot has, in the seed's order."""
    out = [("gas pressure, Pa", fields["p_gas_pa"], "viridis")]
    out.append(("gas speed, m/s", np.hypot(fields["u_gas_m_s"], fields["v_gas_m_s"]), "magma"))
    if "alpha_solid" in fields:
        # Where there are no grains the solid velocity is a placeholder: masked.
        speed = np.hypot(fields["u_solid_m_s"], fields["v_solid_m_s"])
        out.append(("solid speed, m/s", np.ma.masked_where(fields["alpha_solid"] < 1e-3, speed),
                    "magma"))
        if "sigma_yy_pa" in fields and np.ptp(fields["sigma_yy_pa"]) > 0:
            out.append(("effective stress -sigma_yy, Pa", -fields["sigma_yy_pa"], "cividis"))
        out.append(("solid bulk density fraction alpha_solid", fields["alpha_solid"], "copper_r"))
    else:
        out.append(("gas density, kg/m3", fields["rho_gas_kg_m3"], "cividis"))
    return out


def read_particles(path):
    """{t: (x, y, speed, radius) arrays} of a particles.csv."""
    by_t = {}
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            by_t.setdefault(float(r["t_s"]), []).append(
                (float(r["x_m"]), float(r["y_m"]), float(r["u_m_s"]), float(r["v_m_s"]), float(r["radius_m"])))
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
    col = EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy", offsets=np.column_stack([px, py]),
                            offset_transform=ax.transData, cmap="turbo", edgecolors="none")
    col.set_array(speed)
    ax.add_collection(col)
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(y[0], y[-1])
    ax.set_aspect("equal")
    ax.set_title(f"particles coloured by speed (m/s) over gas pressure   t = {tp * 1e3:.3f} ms",
                 fontsize=9)
    fig.colorbar(col, ax=ax, fraction=0.025)


def draw(t, path, png, parts=None):
    x, y, f = read_vtr(path)
    xc, yc = 0.5 * (x[1:] + x[:-1]), 0.5 * (y[1:] + y[:-1])
    ps = panels(f)
    rows = len(ps) + (1 if parts else 0)
    aspect = (y[-1] - y[0]) / (x[-1] - x[0])
    fig, axes = plt.subplots(rows, 1, figsize=(7, 0.6 + rows * (7 * aspect + 0.5)), squeeze=False)
    if parts:
        draw_particles(fig, axes[-1, 0], x, y, f, t, parts)
    for ax, (title, a, cmap) in zip(axes[:, 0], ps):
        m = ax.pcolormesh(x, y, a, cmap=cmap, shading="flat")
        if np.ma.ptp(a) > 0 and min(a.shape) > 1:
            ax.contour(xc, yc, a, levels=10, colors="k", linewidths=0.4)
        ax.set_aspect("equal")
        ax.set_title(f"{title}   t = {t * 1e3:.3f} ms", fontsize=9)
        fig.colorbar(m, ax=ax, fraction=0.025)
    axes[-1, 0].set_xlabel("x, m")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--times", help="comma-separated times in s: the nearest snapshots are drawn")
    ap.add_argument("--every", type=int, default=0, help="draw every N-th snapshot (default: 4 spread)")
    a = ap.parse_args()
    pvd = os.path.join(a.out_dir, "fields", "run.pvd")
    if not os.path.exists(pvd):
        sys.exit(f"{pvd}: no snapshots (run with output.fields: true)")
    snaps = read_pvd(pvd)
    if a.times:
        want = [float(s) for s in a.times.split(",")]
        pick = sorted({min(range(len(snaps)), key=lambda k: abs(snaps[k][0] - w)) for w in want})
    elif a.every > 0:
        pick = list(range(0, len(snaps), a.every))
    else:
        pick = sorted(set(np.linspace(0, len(snaps) - 1, min(4, len(snaps))).round().astype(int)))
    os.makedirs(os.path.join(a.out_dir, "plots"), exist_ok=True)
    pcsv = os.path.join(a.out_dir, "particles.csv")
    parts = read_particles(pcsv) if os.path.exists(pcsv) else None
    for k in pick:
        t, path = snaps[k]
        png = os.path.join(a.out_dir, "plots", os.path.basename(path).replace(".vtr", ".png"))
        draw(t, path, png, parts)
        print(png)


if __name__ == "__main__":
    main()
