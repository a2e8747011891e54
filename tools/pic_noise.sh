#!/usr/bin/env bash
# The seed's claim about particles in cells (its section 2): classic particle-in-cell needs many
# particles a cell to be stable, the cellular-continuous lumps do not. One paper-like blast
# (scenes/paper-fig5-particles.yaml, shortened) run with the cellular lumps and with classic
# particle-in-cell (nearest grid point) at 1, 4, 16 and 64 particles a cell; then
# tools/plot_pic_noise.py measures the noise of the solid volume fraction and draws it.
# Usage: tools/pic_noise.sh [OUT] [END_S] [PNG] [blast|rest]
#   defaults out/pic-noise, 0.06 s, OUT/pic-noise.png, blast; rest: the same layer without its
#   sources (nothing but gravity acts: the control).
# Writes OUT/runs.csv (name, representation, per_cell, exit_code, wall_s, steps), OUT/NAME/ (the
# run without particles.csv, whose largest particle speed is OUT/NAME/max_speed.txt), OUT/NAME.log
# (what pinblast printed: a blow-up's one-line diagnosis), OUT/noise.csv and the chart.
# Runs under nice, one at a time (the machine is shared); wall times are only indicative.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/pic-noise}
end=${2:-0.06}
png=${3:-$out/pic-noise.png}
case=${4:-blast}
extra=()
if [ "$case" = rest ]; then extra=(--set 'sources.x_m=[]' --set 'output.probes=[]'); fi
bin=./build/interfaces/pinblast
mkdir -p "$out"
runs="$out/runs.csv"
echo "name,representation,per_cell,exit_code,wall_s,steps" > "$runs.part"
for run in cellular:1 pic:1 pic:4 pic:16 pic:64; do
  rep=${run%%:*}
  n=${run##*:}
  name=$rep
  if [ "$rep" = pic ]; then name=pic$n; fi
  dir="$out/$name"
  rm -rf "$dir"
  start=$(date +%s.%N)
  code=0
  nice "$bin" run scenes/paper-fig5-particles.yaml --set time.end_s="$end" \
    --set time.output_every_s=0.0005 --set particles.representation="$rep" \
    --set particles.per_cell="$n" "${extra[@]}" --out "$dir" > "$out/$name.log" 2>&1 || code=$?
  wall=$(python3 -c "import time; print(f'{time.time() - $start:.1f}')")
  steps=$(tail -n 1 "$dir/series.csv" 2>/dev/null | cut -d, -f2 || true)
  echo "$name,$rep,$n,$code,$wall,$steps" >> "$runs.part"
  echo "$name: exit $code, $steps steps, $wall s"
  # The largest particle speed over the frames, then particles.csv goes (100 MB at 64 a cell).
  if [ -f "$dir/particles.csv" ]; then
    /usr/bin/python3 - "$dir/particles.csv" > "$dir/max_speed.txt" <<'PY'
import csv, math, sys
vmax = 0.0
with open(sys.argv[1]) as f:
    for row in csv.DictReader(f):
        v = math.hypot(float(row["u_m_s"]), float(row["v_m_s"]))
        vmax = v if not v <= vmax else vmax  # a NaN stays
print(vmax)
PY
    rm -f "$dir/particles.csv"
  fi
done
mv "$runs.part" "$runs"
/usr/bin/python3 tools/plot_pic_noise.py "$out" "$png" --case "$case"
