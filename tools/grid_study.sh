#!/usr/bin/env bash
# Speed against accuracy of the continuum model on the paper's scene: scenes/paper-fig2.yaml on
# grids of 40 x 25 to 320 x 200 cells (the same 1.0 x 0.5 m tray), with the seed's delay 0.03 s and
# with 0.02 s, then tools/plot_grid_study.py draws the transported mass against the wall time.
# Usage: tools/grid_study.sh [OUT] [THREADS]   (default out/grid-study, 2 threads from 160 x 100)
# Writes OUT/summary.csv: nx, ny, delay_s, t_s, transported_kg_per_m, steps, wall_s.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/grid-study}
threads=${2:-2}
mkdir -p "$out"
summary="$out/summary.csv"
echo "nx,ny,delay_s,t_s,transported_kg_per_m,steps,wall_s" > "$summary.part"
for n in 40 80 160 320; do
  ny=$((n * 5 / 8))
  nt=1
  if [ "$n" -ge 160 ]; then nt=$threads; fi
  for delay in 0.03 0.02; do
    # The transported mass 0.07 s after the second firing, as the delay test reads it, and at 0.15 s.
    end=$(python3 -c "print(0.15 if '$delay' == '0.03' else 0.09)")
    dir="$out/${n}x${ny}-delay-$delay"
    rm -rf "$dir"
    start=$(date +%s.%N)
    ./build/interfaces/pinblast run scenes/paper-fig2.yaml --set grid.nx=$n --set grid.ny=$ny \
      --set sources.delay_s=$delay --set time.end_s=$end --set output.fields=false \
      --set numerics.threads=$nt --out "$dir" > /dev/null
    wall=$(python3 -c "import time; print(f'{time.time() - $start:.2f}')")
    python3 - "$dir/series.csv" "$n" "$ny" "$delay" "$wall" >> "$summary.part" <<'PY'
import csv, sys
path, nx, ny, delay, wall = sys.argv[1:]
rows = list(csv.DictReader(open(path)))
want = [float(delay) + 0.07, 0.15]
for t in want:
    best = min(rows, key=lambda r: abs(float(r["t_s"]) - t))
    if abs(float(best["t_s"]) - t) < 1e-9:
        print(f"{nx},{ny},{delay},{t:g},{best['transported_mass_kg_per_m']},{rows[-1]['step']},{wall}")
PY
  done
done
mv "$summary.part" "$summary"
cat "$summary"
