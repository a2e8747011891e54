#!/usr/bin/env python3
"""Runs both full models, with and without their friction, on the paper scenes until the layer has
settled (time.stop_when_settled) or until --end, and prints the table of docs/settled-transport.md
"Both models side by side": when each settles, its transported mass there (or at --end if it never
does), the solid lost through the boundaries and the wall time.

usage: /usr/bin/python3 tools/settled_side_by_side.py [--pinblast build/interfaces/pinblast]
           [--out out/settled] [--end 1.5] [--jobs 2]

Variants:
  continuum, no friction     the seed's skeleton (physics.friction: none)
  continuum, friction        physics.friction: mohr_coulomb, physics.wall_friction: true
  particles, smooth          frictionless spheres (layer.particle_friction: 0)
  particles, rough           layer.particle_friction: 0.5 (Walton)
"""
import argparse
import concurrent.futures
import csv
import os
import subprocess
import sys
import time

SCENES = [("paper-fig2", "scenes/paper-fig2.yaml"), ("paper-fig5", "scenes/paper-fig5.yaml")]
VARIANTS = [
    ("continuum, no friction", ["model=continuum"]),
    ("continuum, friction", ["model=continuum", "physics.friction=mohr_coulomb",
                             "physics.wall_friction=true"]),
    ("particles, smooth", ["model=particles"]),
    ("particles, rough", ["model=particles", "layer.particle_friction=0.5"]),
]


def run(pinblast, scene, sets, out, end):
    args = [pinblast, "run", scene, "--out", out, "--set", "output.fields=false",
            "--set", f"time.end_s={end}", "--set", "time.stop_when_settled=true"]
    for s in sets:
        args += ["--set", s]
    t0 = time.monotonic()
    proc = subprocess.run(args, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if proc.returncode != 0:
        return {"error": proc.stderr.strip().splitlines()[-1] if proc.stderr else str(proc.returncode)}
    with open(os.path.join(out, "series.csv")) as f:
        rows = list(csv.DictReader(f))
    last = rows[-1]
    settled_at = next((float(r["t_s"]) for r in rows if r.get("settled") == "1"), None)
    return {
        "t": float(last["t_s"]),
        "settled": settled_at,
        "mass": float(last["transported_mass_kg_per_m"]),
        "lost": 100.0 * float(last["mass_solid_out_kg"]) / float(rows[0]["mass_solid_kg"]),
        "wall": wall,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pinblast", default="build/interfaces/pinblast")
    ap.add_argument("--out", default="out/settled")
    ap.add_argument("--end", type=float, default=1.5)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    jobs = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for sname, spath in SCENES:
            for vname, sets in VARIANTS:
                out = os.path.join(a.out, sname, vname.replace(", ", "-").replace(" ", "_"))
                jobs[(sname, vname)] = pool.submit(run, a.pinblast, spath, sets, out, a.end)
    print(f"| scene | model | settled at | transported mass (kg/m) | solid lost | wall (s) |")
    print("|---|---|---|---|---|---|")
    for (sname, vname), fut in jobs.items():
        r = fut.result()
        if "error" in r:
            print(f"| {sname} | {vname} | failed: {r['error']} | | | |")
            continue
        when = f"{r['settled']:.3f} s" if r["settled"] is not None else f"not by {r['t']:.2f} s"
        print(f"| {sname} | {vname} | {when} | {r['mass']:.2f} | {r['lost']:.2f} % | "
              f"{r['wall']:.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
