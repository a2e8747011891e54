#!/usr/bin/env python3
"""Compares two pinblast output folders value by value: series.csv, final.csv, probes.csv and
particles.csv, column by column under their names, so a folder written before the column names
carried their units (`mass_solid`) compares with one written after (`mass_solid_kg`); and the VTK
snapshots fields/*.vtr and run.pvd byte for byte once their cell arrays' names are mapped so.

usage: python3 tools/compare_runs.py OLD_DIR NEW_DIR [OLD_DIR NEW_DIR ...]

Numbers are written as the shortest text that reads back to the same double, so equal text is the
same value to the bit. One exception is expected and reported apart: transport_rate_kg_per_s_per_m
is empty until the second source has fired (it used to hold transported mass / delay there too);
the cells it left empty are counted with their time range, and every other one must be equal.
Columns added since (ADDED: the settled-transport and continuous-operation columns of series.csv)
may be in NEW only; they are named apart and every other column compared.
Prints one line per file and exits 1 if any value differs.
"""
import csv
import os
import sys

# Names before the units joined them -> names now. Unlisted names are unchanged.
RENAMED = {
    "t": "t_s", "dt": "dt_s", "mass_gas": "mass_gas_kg", "energy_gas": "energy_gas_j",
    "mass_gas_injected": "mass_gas_injected_kg", "mass_solid": "mass_solid_kg",
    "mass_solid_out": "mass_solid_out_kg", "x_cm_solid": "x_cm_solid_m",
    "x": "x_m", "y": "y_m", "rho_gas": "rho_gas_kg_m3", "u_gas": "u_gas_m_s", "v_gas": "v_gas_m_s",
    "p_gas": "p_gas_pa", "T_gas": "T_gas_k", "rho_solid": "rho_solid_kg_m3",
    "u_solid": "u_solid_m_s", "v_solid": "v_solid_m_s", "sigma_xx": "sigma_xx_pa",
    "sigma_yy": "sigma_yy_pa", "sigma_xy": "sigma_xy_pa", "T_solid": "T_solid_k",
}
# particles.csv's own columns
RENAMED_PARTICLES = dict(RENAMED, u="u_m_s", v="v_m_s", mass="mass_kg", radius="radius_m")
MAY_EMPTY = "transport_rate_kg_per_s_per_m"
ADDED = {"kinetic_energy_solid_j_per_m", "settled", "steady_rate_kg_per_s_per_m"}
FILES = ["series.csv", "final.csv", "probes.csv", "particles.csv"]


def compare(old_path, new_path, renamed):
    """(equal, text) for one file."""
    with open(old_path, newline="") as fo, open(new_path, newline="") as fn:
        ro, rn = csv.reader(fo), csv.reader(fn)
        ho, hn = next(ro), next(rn)
        mapped = [renamed.get(c, c) for c in ho]
        added = [c for c in hn if c in ADDED and c not in mapped]
        if sorted(mapped) != sorted(c for c in hn if c not in added):
            return False, f"columns differ: old {ho} -> {mapped}, new {hn}"
        where = [hn.index(c) for c in mapped]
        t_col = mapped.index("t_s") if "t_s" in mapped else None
        rows = values = emptied = 0
        t_emptied = []
        for k, (a, b) in enumerate(zip(ro, rn)):
            rows += 1
            for c, (name, w) in enumerate(zip(mapped, where)):
                values += 1
                if a[c] == b[w]:
                    continue
                if name == MAY_EMPTY and b[w] == "":
                    emptied += 1
                    if t_col is not None:
                        t_emptied.append(float(a[t_col]))
                    continue
                return False, f"row {k + 1} column {name}: old {a[c]!r}, new {b[w]!r}"
        if next(ro, None) is not None or next(rn, None) is not None:
            return False, "different numbers of rows"
    text = f"{rows} rows, {values} values identical"
    if renames := [f"{o}->{n}" for o, n in zip(ho, mapped) if o != n]:
        text += f" (renamed {len(renames)} of {len(ho)} columns)"
    if added:
        text += f"; added in new: {', '.join(added)}"
    if emptied:
        text += (f"; {MAY_EMPTY} left empty in {emptied} rows"
                 + (f" (t = {min(t_emptied):g} .. {max(t_emptied):g} s)" if t_emptied else ""))
    return True, text


def compare_fields(old, new):
    """(equal, text) for the fields/ folders: every file equal once the array names are mapped."""
    names_o, names_n = sorted(os.listdir(old)), sorted(os.listdir(new))
    if names_o != names_n:
        return False, f"different files: {sorted(set(names_o) ^ set(names_n))[:5]}"
    for f in names_o:
        with open(os.path.join(old, f)) as fo, open(os.path.join(new, f)) as fn:
            a, b = fo.read(), fn.read()
        for o, n in RENAMED.items():
            if o not in ("x", "y"):  # the coordinate arrays keep their names
                a = a.replace(f'Name="{o}"', f'Name="{n}"')
        if a != b:
            return False, f"{f} differs"
    return True, f"{len(names_o)} files identical (cell arrays renamed)"


def main():
    args = sys.argv[1:]
    if not args or len(args) % 2:
        sys.exit("usage: python3 tools/compare_runs.py OLD_DIR NEW_DIR [OLD_DIR NEW_DIR ...]")
    bad = False
    for old, new in zip(args[::2], args[1::2]):
        for f in FILES:
            po, pn = os.path.join(old, f), os.path.join(new, f)
            if not os.path.exists(po) and not os.path.exists(pn):
                continue
            if not (os.path.exists(po) and os.path.exists(pn)):
                print(f"DIFFERS {pn}: only in one folder")
                bad = True
                continue
            ok, text = compare(po, pn, RENAMED_PARTICLES if f == "particles.csv" else RENAMED)
            print(f"{'SAME   ' if ok else 'DIFFERS'} {pn}: {text}")
            bad = bad or not ok
        fo, fn = os.path.join(old, "fields"), os.path.join(new, "fields")
        if os.path.isdir(fo) or os.path.isdir(fn):
            ok, text = (compare_fields(fo, fn) if os.path.isdir(fo) and os.path.isdir(fn)
                        else (False, "only in one folder"))
            print(f"{'SAME   ' if ok else 'DIFFERS'} {fn}/: {text}")
            bad = bad or not ok
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
