#!/usr/bin/env bash
# The transported mass against the pulse delay on the paper's scene (scenes/paper-fig2.yaml), for
# the continuum and the particle model: each delay runs to 0.07 s after its second firing, as the
# delay test (f) reads it. tools/plot_delay_scan.py draws docs/delay-scan.png from the summary.
# Usage: tools/delay_scan.sh [OUT] [DELAYS...]   (default out/delay-scan, 0.005 ... 0.06 s)
# Writes OUT/summary.csv: model, delay_s, t_s, at_second_firing_kg_per_m (the first blast's
# transport until the second fires), transported_kg_per_m (at t_s), after_second_kg_per_m (their
# difference: what the second firing adds), wall_s.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/delay-scan}
shift || true
delays=("$@")
if [ ${#delays[@]} -eq 0 ]; then delays=(0.005 0.01 0.015 0.02 0.025 0.03 0.04 0.05 0.06); fi
mkdir -p "$out"
summary="$out/summary.csv"
echo "model,delay_s,t_s,at_second_firing_kg_per_m,transported_kg_per_m,after_second_kg_per_m,wall_s" \
  > "$summary.part"
for model in continuum particles; do
  for delay in "${delays[@]}"; do
    end=$(python3 -c "print(round($delay + 0.07, 6))")
    dir="$out/$model-delay-$delay"
    rm -rf "$dir"
    start=$(date +%s.%N)
    # Frames every 2.5 ms: the second firing's time (a multiple of it) is one of them.
    ./build/interfaces/pinblast run scenes/paper-fig2.yaml --set model=$model \
      --set sources.delay_s=$delay --set time.end_s=$end --set time.output_every_s=0.0025 \
      --set output.fields=false --out "$dir" > /dev/null
    wall=$(python3 -c "import time; print(f'{time.time() - $start:.2f}')")
    python3 - "$dir" "$model" "$delay" "$end" "$wall" >> "$summary.part" <<'PY'
import csv, sys
d, model, delay, end, wall = sys.argv[1:]
rows = list(csv.DictReader(open(f"{d}/series.csv")))
at = {round(float(r["t_s"]), 9): r for r in rows}
a, b = at.get(round(float(delay), 9)), rows[-1]
if a is None or abs(float(b["t_s"]) - float(end)) > 1e-9:
    sys.exit(f"{d}: no frame at the second firing {delay} s or at {end} s (delays are multiples of 2.5 ms)")
m0, m1 = float(a["transported_mass_kg_per_m"]), float(b["transported_mass_kg_per_m"])
print(f"{model},{delay},{end},{m0:.4f},{m1:.4f},{m1 - m0:.4f},{wall}")
PY
  done
done
mv "$summary.part" "$summary"
cat "$summary"
