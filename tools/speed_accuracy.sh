#!/usr/bin/env bash
# Speed against accuracy of every model on the paper's tray: the continuum on 40 x 25 to 320 x 200
# cells, the particles on 80 x 50 and 160 x 100, and the reduced model with both calibrations, at
# three operating points (delay s, pressure Pa; the 8.7e-5 m3 chamber: 40 J at 5 bar). The
# continuum is read 0.12 s after its last firing, the particles when settled (rough grains), like
# the calibrations. Then tools/plot_speed_accuracy.py draws the error against the wall time.
# Usage: tools/speed_accuracy.sh [OUT]   (default out/speed-accuracy; about 40 minutes a point,
# one core). POINTS="delay:pressure ..." and MODELS="continuum particles reduced" run a part; a
# part's rows are added to an OUT/runs.csv already there (a run already in it is run again).
# Writes OUT/runs.csv: model, nx, ny, delay_s, pressure_pa, transported_kg_per_m, wall_s.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/speed-accuracy}
P=./build/interfaces/pinblast
mkdir -p "$out"
csv="$out/runs.csv"
echo "model,nx,ny,delay_s,pressure_pa,transported_kg_per_m,wall_s" > "$csv.part"
points=${POINTS:-"0.03:5e5 0.02:3.5e5 0.05:6.5e5"}
models=${MODELS:-"continuum particles reduced"}
common="--set sources.chamber_volume_m3=8.7e-5 --set output.fields=false --set output.probes=[]"
for pt in $points; do
  delay=${pt%%:*}; pressure=${pt##*:}
  for model in $models; do
    [ "$model" = reduced ] && continue
    if [ "$model" = continuum ]; then grids="40 80 160 320"; else grids="80 160"; fi
    for n in $grids; do
      ny=$((n * 5 / 8))
      dir="$out/$model-${n}x${ny}-$delay-$pressure"
      rm -rf "$dir"
      if [ "$model" = continuum ]; then
        extra="--set time.end_after_last_firing_s=0.12"
      else
        extra="--set layer.particle_friction=0.5 --set time.stop_when_settled=true --set time.end_s=1.5"
      fi
      $P run scenes/paper-fig2.yaml --set model=$model --set grid.nx=$n --set grid.ny=$ny \
        --set sources.delay_s=$delay --set sources.pressure_pa=$pressure $common $extra \
        --out "$dir" > /dev/null 2>&1 || echo "speed_accuracy: $dir failed (kept in the table as empty)" >&2
      python3 - "$dir/summary.yaml" "$model" "$n" "$ny" "$delay" "$pressure" >> "$csv.part" <<'PY'
import re, sys
path, model, nx, ny, delay, pressure = sys.argv[1:]
try:
    text = open(path).read()
    mass = re.search(r"^\s*transported_mass_kg_per_m:\s*(\S+)", text, re.M).group(1)
    wall = re.search(r"^wall_s:\s*(\S+)", text, re.M).group(1)
except (OSError, AttributeError):
    mass, wall = "", ""
print(f"{model},{nx},{ny},{delay},{pressure},{mass},{wall}")
PY
    done
  done
  # The reduced model: its answer, and its time per prediction (the benchmark's median).
  case " $models " in *" reduced "*) cals="continuum particles" ;; *) cals="" ;; esac
  for cal in $cals; do
    m=$($P predict scenes/paper-fig2.yaml --calibration reduced/calibration/$cal.yaml \
          --set sources.chamber_volume_m3=8.7e-5 --set sources.delay_s=$delay \
          --set sources.pressure_pa=$pressure --format csv 2>/dev/null | tail -n 1 | cut -d, -f6)
    t=$(./build/tests/bench/bench_reduced reduced/calibration/$cal.yaml \
          --benchmark_filter=random --benchmark_format=csv 2>/dev/null |
        python3 -c "import sys,csv; r=[x for x in csv.reader(sys.stdin) if x and x[0].startswith('BM_')]; print(float(r[0][3])*1e-9)")
    echo "reduced-$cal,40,1,$delay,$pressure,$m,$t" >> "$csv.part"
  done
done
# Rows of earlier parts that this part did not run again.
if [ -f "$csv" ]; then
  python3 - "$csv" "$csv.part" <<'PY'
import csv, sys
old, new = sys.argv[1:]
key = lambda r: (r["model"], r["nx"], r["delay_s"], r["pressure_pa"])
fresh = list(csv.DictReader(open(new)))
done = {key(r) for r in fresh}
kept = [r for r in csv.DictReader(open(old)) if key(r) not in done]
with open(new, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=["model", "nx", "ny", "delay_s", "pressure_pa", "transported_kg_per_m", "wall_s"])
    w.writeheader()
    w.writerows(kept + fresh)
PY
fi
mv "$csv.part" "$csv"
echo "speed_accuracy: $csv"
