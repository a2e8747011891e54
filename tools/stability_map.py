#!/usr/bin/env python3
"""Stability maps of the full methods: where the gas solver, the continuum model and the particle
model stop giving an answer, and how they stop.

usage: python3 tools/stability_map.py [--pinblast PATH] [--out DIR] [--methods gas,continuum,...]
                                      [--only courant|source] [--timeout-factor F] [--nice N]
                                      [--keep] [--dry-run] [--report] [--plot]

Runs `pinblast run` (default build/interfaces/pinblast) one run at a time under `nice -n 10`
(--nice), one thread each, over two slices per method:
  courant: the Courant number (0.1 to 1.0 by 0.1, then 1.2, 1.5, 2, 3, 5, 10: time.courant allows
           (0, 10]) x the grid (40 x 25, 80 x 50, 160 x 100, 320 x 200: the tray's aspect);
  source:  the charge pressure (0.2 to 5 MPa; the energy stays the scene's 40 J) x the layer's
           porosity (0.26 to 0.48) at Courant 0.4 on 80 x 50 (the gas model: the pressure of
           blast2d's pocket alone, initial.regions[0].gas.p_pa), with reference
           runs on 160 x 100 at the paper's point and two opposite corners for the transported
           mass.
The scenes: gas scenes/blast2d.yaml to 2.5e-3 s (the blast has crossed the open top and sides);
continuum and particles scenes/paper-fig2.yaml to 0.04 s (0.01 s after the second firing at
0.03 s: before it the transported mass is the first blast's push alone).

Costly corners are skipped (every skip is a rule of the data, not a guess):
  40 x 25, 80 x 50 (and every gas grid): every Courant value;
  160 x 100: ascending from 0.2 until two values have failed (0.1 costs as much as 0.2, 0.3 and
             0.4 together; it is run where it failed on 80 x 50);
  320 x 200: 0.4 (the reference of the transported mass) and ascending from the largest stable
             value of 160 x 100 until two values have failed.

Every finished run is appended to DIR/results.csv at once; a rerun skips the points found there,
so the map can be stopped and resumed at any time. Each run's folder is scanned for nan or inf in
every file and then removed (kept with --keep, and always kept for a run that crashed, hung or
wrote a non-finite value).

The outcome of a run: stable (exit 0); failed_cleanly (exit 3 and one diagnosis line
`pinblast: numerical failure at t = ... s, step N, cell (i, j): field = value; ...`); crashed (a
signal, another exit code, or exit 3 without that line); hung (killed at the timeout); nonfinite
(a written file holds nan or inf). The class of the map adds inaccurate to a stable run: the
solid's mass balance (mass + lost - initial, summary.yaml) off by more than 3 %, or the transported
mass (gas: the energy gone through the open boundaries, E(0) - E(end) of series.csv) more than
20 % from the slice's reference (courant: the finest grid's stable run nearest Courant 0.4; source:
the 160 x 100 run at the same point, where one is run).

--report prints the limits table (markdown); --plot draws docs/stability-<method>.png with
/usr/bin/python3 tools/plot_stability_map.py.
"""
import argparse
import csv
import math
import os
import re
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

GRIDS = [(40, 25), (80, 50), (160, 100), (320, 200)]
COURANTS = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0, 10.0]
PRESSURES_PA = [2e5, 5e5, 1e6, 2e6, 5e6]
GAS_PRESSURES_PA = [2e5, 5e5, 1e6, 2e6, 2.5e6, 3e6, 3.5e6, 5e6]  # cheap: finer near its limit
POROSITIES = [0.26, 0.30, 0.36, 0.42, 0.48]
SOURCE_GRID = (80, 50)
SOURCE_REF_GRID = (160, 100)
SOURCE_COURANT = 0.4
REF_COURANT = 0.4
MASS_BALANCE_LIMIT_PERCENT = 3.0
TRANSPORT_LIMIT = 0.20

# Per method: the scene, the --set keys common to every run, the key the pressure axis sets, the
# porosity key (None: no layer), whether every Courant x grid point is run (cheap), and the wall
# time of one run on 80 x 50 at Courant 0.4 (s, measured on the shared machine; for the timeout and
# --dry-run's estimate only).
METHODS = {
    "gas": dict(scene="scenes/blast2d.yaml",
                sets=["time.end_s=2.5e-3", "time.output_every_s=5e-4"],
                pressure_key="initial.regions[0].gas.p_pa", pressures=GAS_PRESSURES_PA,
                porosity_key=None, every_point=True, base_s=0.2),
    "continuum": dict(scene="scenes/paper-fig2.yaml",
                      sets=["model=continuum", "time.end_s=0.04", "time.output_every_s=0.01"],
                      pressure_key="sources.pressure_pa", pressures=PRESSURES_PA,
                      porosity_key="layer.porosity", every_point=False, base_s=5.0),
    "particles": dict(scene="scenes/paper-fig2.yaml",
                      sets=["model=particles", "time.end_s=0.04", "time.output_every_s=0.01"],
                      pressure_key="sources.pressure_pa", pressures=PRESSURES_PA,
                      porosity_key="layer.porosity", every_point=False, base_s=6.0),
}

FIELDS = ["method", "slice", "nx", "ny", "courant", "pressure_pa", "porosity", "outcome",
          "exit_code", "wall_s", "t_s", "steps", "fail_t_s", "fail_step", "fail_i", "fail_j",
          "fail_field", "fail_value", "mass_balance_percent", "transported", "nonfinite_files",
          "message", "command"]

DIAGNOSIS = re.compile(
    r"^pinblast: numerical failure at t = (?P<t>\S+) s, step (?P<step>\d+), "
    r"cell \((?P<i>-?\d+), (?P<j>-?\d+)\): (?P<field>\w+) = (?P<value>\S+); "
    r"last good state \(t = \S+ s\) written to .+$")
NONFINITE = re.compile(rb"(?<![A-Za-z_])[-+]?(?:nan|inf(?:inity)?)(?![A-Za-z_])", re.IGNORECASE)


def key_of(method, slice_, nx, ny, courant, pressure, porosity):
    return (method, slice_, int(nx), int(ny), f"{float(courant):g}",
            "" if pressure in (None, "") else f"{float(pressure):g}",
            "" if porosity in (None, "") else f"{float(porosity):g}")


def row_key(r):
    return key_of(r["method"], r["slice"], r["nx"], r["ny"], r["courant"], r["pressure_pa"],
                  r["porosity"])


def read_results(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def append_result(path, row):
    new = not os.path.exists(path)
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        if new:
            w.writeheader()
        w.writerow(row)
        f.flush()
        os.fsync(f.fileno())


def nonfinite_files(folder):
    """The files under folder holding a nan or inf token."""
    bad = []
    for base, _, files in os.walk(folder):
        for name in files:
            path = os.path.join(base, name)
            with open(path, "rb") as f:
                if NONFINITE.search(f.read()):
                    bad.append(os.path.relpath(path, folder))
    return sorted(bad)


def summary_numbers(path):
    """The `key: number` lines of summary.yaml (nested keys flattened with their parent's name)."""
    out = {}
    if not os.path.exists(path):
        return out
    parent = ""
    for line in open(path):
        if line.startswith("#") or ":" not in line:
            continue
        indent = len(line) - len(line.lstrip())
        k, _, v = line.strip().partition(":")
        v = v.strip()
        if indent == 0:
            parent = k if v == "" else ""
        name = f"{parent}.{k}" if indent > 0 and parent else k
        try:
            out[name] = float(v)
        except ValueError:
            pass
    return out


def gas_energy_out(series_path):
    """E(0) - E(end) of series.csv, or None where the file does not hold it."""
    try:
        with open(series_path, newline="") as f:
            rows = list(csv.DictReader(f))
        return float(rows[0]["energy_gas_j"]) - float(rows[-1]["energy_gas_j"])
    except (OSError, KeyError, IndexError, TypeError, ValueError):
        return None


def estimated_s(method, nx, ny, courant):
    cells = nx * ny / 4000.0
    return METHODS[method]["base_s"] * cells * math.sqrt(cells) * REF_COURANT / courant


def run_point(args, method, slice_, nx, ny, courant, pressure, porosity):
    m = METHODS[method]
    folder = os.path.join(args.out, "runs", "_".join(
        s for s in (method, slice_, f"{nx}x{ny}", f"ku{courant:g}",
                    f"p{pressure:g}" if pressure else "", f"phi{porosity:g}" if porosity else "")
        if s))
    sets = list(m["sets"]) + [f"grid.nx={nx}", f"grid.ny={ny}", f"time.courant={courant:g}"]
    if pressure:
        sets.append(f"{m['pressure_key']}={pressure:g}")
    if porosity:
        sets.append(f"{m['porosity_key']}={porosity:g}")
    cmd = ["nice", "-n", str(args.nice), args.pinblast, "run", os.path.join(ROOT, m["scene"])]
    for s in sets:
        cmd += ["--set", s]
    cmd += ["--out", folder]
    timeout = max(120.0, args.timeout_factor * estimated_s(method, nx, ny, courant))
    if os.path.isdir(folder):
        shutil.rmtree(folder)
    start = time.monotonic()
    row = dict.fromkeys(FIELDS, "")
    row.update(method=method, slice=slice_, nx=nx, ny=ny, courant=f"{courant:g}",
               pressure_pa="" if pressure is None else f"{pressure:g}",
               porosity="" if porosity is None else f"{porosity:g}",
               command=" ".join(cmd[3:]).replace(ROOT + "/", ""))
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
                           env=dict(os.environ, OMP_WAIT_POLICY="PASSIVE"))
        code, err = p.returncode, p.stderr.decode(errors="replace")
    except subprocess.TimeoutExpired as e:
        code, err = None, (e.stderr or b"").decode(errors="replace")
    row["wall_s"] = f"{time.monotonic() - start:.2f}"
    lines = [ln for ln in err.splitlines() if "numerical failure" in ln]
    diagnosis = DIAGNOSIS.match(lines[0]) if len(lines) == 1 else None
    if code is None:
        row["outcome"], row["exit_code"] = "hung", "timeout"
        row["message"] = f"killed after {timeout:.0f} s"
    else:
        row["exit_code"] = code
        if code == 0:
            row["outcome"] = "stable"
        elif code == 3 and diagnosis:
            row["outcome"] = "failed_cleanly"
        else:
            row["outcome"] = "crashed"
        row["message"] = (lines[0] if lines else (err.strip().splitlines() or [""])[-1])[:300]
    if diagnosis:
        row.update(fail_t_s=diagnosis["t"], fail_step=diagnosis["step"], fail_i=diagnosis["i"],
                   fail_j=diagnosis["j"], fail_field=diagnosis["field"],
                   fail_value=diagnosis["value"])
    if os.path.isdir(folder):
        bad = nonfinite_files(folder)
        row["nonfinite_files"] = " ".join(bad)
        if bad and row["outcome"] in ("stable", "failed_cleanly"):
            row["outcome"] = "nonfinite"
        s = summary_numbers(os.path.join(folder, "summary.yaml"))
        row["t_s"] = s.get("t_s", "")
        row["steps"] = int(s["steps"]) if "steps" in s else ""
        if "layer.mass_initial_kg" in s:
            balance = (s["layer.mass_kg"] + s["layer.lost_kg"] - s["layer.mass_initial_kg"]) / \
                s["layer.mass_initial_kg"]
            row["mass_balance_percent"] = f"{100.0 * balance:.6g}"
            if "layer.transported_mass_kg_per_m" in s:
                row["transported"] = f"{s['layer.transported_mass_kg_per_m']:.6g}"
        elif method == "gas":
            e = gas_energy_out(os.path.join(folder, "series.csv"))
            row["transported"] = "" if e is None else f"{e:.6g}"
        if not args.keep and row["outcome"] in ("stable", "failed_cleanly"):
            shutil.rmtree(folder)
    return row


# ---- which points: the plan, given what has run ---------------------------------------------

def outcome_at(done, method, slice_, nx, ny, courant, pressure=None, porosity=None):
    r = done.get(key_of(method, slice_, nx, ny, courant, pressure, porosity))
    return r["outcome"] if r else None


def ascending_until_two_failed(done, method, grid, start):
    """The Courant values from start upwards until two of them have not been stable."""
    values, failed = [], 0
    for k in COURANTS:
        if k < start - 1e-12:
            continue
        if failed >= 2:
            break
        values.append(k)
        o = outcome_at(done, method, "courant", *grid, k)
        if o is None:
            break  # the rest waits for this one
        failed += o != "stable"
    return values


def courant_plan(done, method, gi):
    grid = GRIDS[gi]
    if METHODS[method]["every_point"] or gi <= 1:
        return list(COURANTS)
    if gi == 2:
        start = 0.2
        if outcome_at(done, method, "courant", *GRIDS[1], 0.1) not in (None, "stable"):
            start = 0.1
        return ascending_until_two_failed(done, method, grid, start)
    coarser = [k for k in COURANTS
               if outcome_at(done, method, "courant", *GRIDS[2], k) == "stable"]
    values = ascending_until_two_failed(done, method, grid, max(coarser)) if coarser else []
    return sorted(set(values) | {REF_COURANT})


def source_points(method):
    m = METHODS[method]
    porosities = POROSITIES if m["porosity_key"] else [None]
    pressures = m["pressures"]
    pts = [("source", *SOURCE_GRID, SOURCE_COURANT, p, phi)
           for p in pressures for phi in porosities]
    # The paper's point and two opposite corners (a 160 x 100 run costs eight 80 x 50 ones).
    refs = [("source_ref", *SOURCE_REF_GRID, SOURCE_COURANT, p, phi) for p, phi in [
        (pressures[0], porosities[-1]), (5e5, 0.30 if m["porosity_key"] else None),
        (pressures[-1], porosities[0])]]
    return pts, refs


def next_point(done, methods, only):
    """The first point of the plan that has not run, in order of cost: grid by grid."""
    for gi in range(len(GRIDS)):
        for method in methods:
            if only in (None, "courant"):
                for k in courant_plan(done, method, gi):
                    if outcome_at(done, method, "courant", *GRIDS[gi], k) is None:
                        return (method, "courant", *GRIDS[gi], k, None, None)
            if only in (None, "source"):
                pts, refs = source_points(method)
                for pt in pts if GRIDS[gi] == SOURCE_GRID else refs if GRIDS[gi] == \
                        SOURCE_REF_GRID else []:
                    if outcome_at(done, method, *pt) is None:
                        return (method, *pt)
    return None


# ---- classes ------------------------------------------------------------------------------

def num(r, k):
    try:
        return float(r[k])
    except (KeyError, TypeError, ValueError):
        return None


def references(rows):
    """Per (method, slice, pressure, porosity): the reference run of the transported mass."""
    refs = {}
    for method in METHODS:
        stable = [r for r in rows if r["method"] == method and r["slice"] == "courant" and
                  r["outcome"] == "stable" and num(r, "transported") is not None]
        if stable:
            finest = max(int(r["nx"]) for r in stable)
            best = min((r for r in stable if int(r["nx"]) == finest),
                       key=lambda r: abs(float(r["courant"]) - REF_COURANT))
            refs[(method, "courant", "", "")] = best
        for r in rows:
            if r["method"] == method and r["slice"] == "source_ref" and r["outcome"] == "stable":
                refs[(method, "source", r["pressure_pa"], r["porosity"])] = r
    return refs


def classify(rows):
    """Each row with `class` (stable, inaccurate, failed_cleanly, crashed, hung, nonfinite) and
    `why` (what made it inaccurate, or the failure); a stable row also with `judged` (whether a
    reference run judged its transported mass)."""
    refs = references(rows)
    out = []
    for r in rows:
        r = dict(r)
        cls, why = r["outcome"], ""
        if cls == "stable":
            reasons = []
            mb = num(r, "mass_balance_percent")
            if mb is not None and abs(mb) > MASS_BALANCE_LIMIT_PERCENT:
                reasons.append(f"mass balance {mb:+.2f} %")
            slice_ = "source" if r["slice"] in ("source", "source_ref") else "courant"
            ref = refs.get((r["method"], slice_, r["pressure_pa"] if slice_ == "source" else "",
                            r["porosity"] if slice_ == "source" else ""))
            r["judged"] = ref is not None
            if ref is not None and ref is not r and num(r, "transported") is not None:
                t, t0 = num(r, "transported"), num(ref, "transported")
                if t0 and abs(t - t0) > TRANSPORT_LIMIT * abs(t0):
                    off = 100 * (t - t0) / abs(t0)
                    reasons.append(f"transported {t:.4g} vs {t0:.4g} ({off:+.0f} %"
                                   f" of {ref['nx']}x{ref['ny']} Ku {ref['courant']})")
            if reasons:
                cls, why = "inaccurate", "; ".join(reasons)
        elif cls == "failed_cleanly":
            why = f"{r['fail_field']} = {r['fail_value']} at step {r['fail_step']}"
        else:
            why = r["message"]
        r["class"], r["why"] = cls, why
        out.append(r)
    return out


def in_plan(r):
    """Whether a row is a point of the present plan's axes (an earlier plan's rows are kept)."""
    m = METHODS.get(r["method"])
    if m is None or r["slice"] == "courant":
        return m is not None
    porosities = [f"{x:g}" for x in POROSITIES] if m["porosity_key"] else [""]
    return r["pressure_pa"] in [f"{x:g}" for x in m["pressures"]] and r["porosity"] in porosities


def report(rows):
    """The limits table and the facts of the failures, as markdown."""
    rows = [r for r in classify(rows) if in_plan(r)]
    lines = ["| method | grid | Courant values run | largest stable | inaccurate at | "
             "smallest failed | first failure there (field, step, t) |",
             "|---|---|---|---|---|---|---|"]
    for method in METHODS:
        for nx, ny in GRIDS:
            rs = sorted((r for r in rows if r["method"] == method and r["slice"] == "courant" and
                         int(r["nx"]) == nx), key=lambda r: float(r["courant"]))
            if not rs:
                continue
            ok = [r for r in rs if r["class"] in ("stable", "inaccurate")]
            bad = [r for r in rs if r["class"] not in ("stable", "inaccurate")]
            largest = max((float(r["courant"]) for r in ok), default=None)
            first_bad = min(bad, key=lambda r: float(r["courant"])) if bad else None
            # The largest stable value below the first failure (what a user can rely on).
            below = [float(r["courant"]) for r in ok
                     if first_bad is None or float(r["courant"]) < float(first_bad["courant"])]
            lim = max(below, default=None)
            fact = (f"{first_bad['fail_field']} = {first_bad['fail_value']}, step "
                    f"{first_bad['fail_step']}, t = {float(first_bad['fail_t_s']):.3g} s"
                    if first_bad and first_bad["class"] == "failed_cleanly" else
                    (first_bad["class"] + ": " + first_bad["why"] if first_bad else ""))
            extra = "" if largest is None or lim is None or largest == lim else \
                f" (stable again at {largest:g})"
            inaccurate = ", ".join(r["courant"] for r in rs if r["class"] == "inaccurate")
            lines.append(f"| {method} | {nx}x{ny} | {', '.join(r['courant'] for r in rs)} | "
                         f"{'none' if lim is None else f'{lim:g}'}{extra} | {inaccurate or '-'} | "
                         f"{first_bad['courant'] if first_bad else '-'} | {fact} |")
    lines += ["", "| method | grid, Courant | pressure_pa | porosity | class | transported | "
              "mass balance % | why |", "|---|---|---|---|---|---|---|---|"]
    order = list(METHODS)
    for r in sorted(rows, key=lambda r: (order.index(r["method"]), r["slice"],
                                         num(r, "pressure_pa") or 0, num(r, "porosity") or 0)):
        if r["slice"] in ("source", "source_ref"):
            lines.append(f"| {r['method']} | {r['nx']}x{r['ny']}, {r['courant']} | "
                         f"{r['pressure_pa']} | {r['porosity'] or '-'} | {r['class']} | "
                         f"{r['transported']} | {r['mass_balance_percent']} | {r['why']} |")
    loud = [r for r in rows if r["class"] in ("crashed", "hung", "nonfinite")]
    wall = sum(num(r, "wall_s") or 0.0 for r in rows)
    lines += ["", f"{len(rows)} runs, {wall / 60:.1f} min of wall time in all; crashed, hung or "
              f"non-finite runs: {len(loud)}"]
    lines += [f"  {r['method']} {r['slice']} {r['nx']}x{r['ny']} Ku {r['courant']} "
              f"p {r['pressure_pa']} phi {r['porosity']}: {r['class']}: {r['why']}" for r in loud]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pinblast", default=os.path.join(ROOT, "build/interfaces/pinblast"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out/stability"))
    ap.add_argument("--methods", default="gas,continuum,particles")
    ap.add_argument("--only", choices=["courant", "source"])
    ap.add_argument("--timeout-factor", type=float, default=30.0,
                    help="a run is killed (hung) after this many times its estimated wall time "
                         "(at least 120 s)")
    ap.add_argument("--nice", type=int, default=10, help="the runs' niceness (default 10)")
    ap.add_argument("--keep", action="store_true", help="keep every run's folder")
    ap.add_argument("--dry-run", action="store_true",
                    help="print the next points and their estimated cost, run nothing")
    ap.add_argument("--report", action="store_true", help="print the limits table, run nothing")
    ap.add_argument("--plot", action="store_true", help="draw the maps, run nothing")
    args = ap.parse_args()
    methods = [m for m in args.methods.split(",") if m]
    for m in methods:
        if m not in METHODS:
            ap.error(f"unknown method '{m}' (one of {', '.join(METHODS)})")
    results = os.path.join(args.out, "results.csv")
    if args.report:
        print(report(read_results(results)))
        return 0
    if args.plot:
        plot = os.path.join(ROOT, "tools/plot_stability_map.py")
        return subprocess.call(["/usr/bin/python3", plot, results, os.path.join(ROOT, "docs")] +
                               methods)
    if not os.access(args.pinblast, os.X_OK):
        ap.error(f"no pinblast at {args.pinblast} (build it, or give --pinblast)")
    os.makedirs(args.out, exist_ok=True)
    done = {row_key(r): r for r in read_results(results)}
    if args.dry_run:
        pt = next_point(done, methods, args.only)
        print("next:", pt, f"~{estimated_s(pt[0], pt[2], pt[3], pt[4]):.0f} s" if pt else "")
        print(f"{len(done)} points done")
        return 0
    loud = 0
    while True:
        pt = next_point(done, methods, args.only)
        if pt is None:
            break
        row = run_point(args, *pt)
        append_result(results, row)
        done[row_key(row)] = row
        flag = "" if row["outcome"] in ("stable", "failed_cleanly") else "   <<<<<<<<<< " + \
            row["outcome"].upper()
        loud += bool(flag)
        print(f"{pt[0]:9s} {pt[1]:10s} {pt[2]}x{pt[3]} Ku {pt[4]:<4g} p {pt[5] or '-'} "
              f"phi {pt[6] or '-'}: {row['outcome']} ({row['wall_s']} s) "
              f"{row['message'][:90]}{flag}",
              flush=True)
    if loud:
        print(f"stability_map: {loud} runs crashed, hung or wrote nan/inf", file=sys.stderr)
        return 1
    print(report(read_results(results)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
