# The continuum's own noise in the transported mass: triplets of delays 0.5 ms apart about 0.02,
# 0.03 and 0.04 s at 3.5 and 6.5 bar, read like continuum-train.yaml. A smooth response has a
# second difference over 0.5 ms of about zero; what it has is noise (tools/delay_slope_check.py).
#   pinblast campaign reduced/calibration/campaigns/continuum-noise.yaml --db continuum-noise.sqlite
base_scene: ../../../scenes/paper-fig2.yaml
model: continuum
set:
  output.probes: []
  sources.chamber_volume_m3: 8.7e-5
  time.end_after_last_firing_s: 0.12
vary:
  - {key: sources.delay_s, values: [0.0195, 0.02, 0.0205, 0.0295, 0.03, 0.0305, 0.0395, 0.04, 0.0405]}
  - {key: sources.pressure_pa, values: [3.5e5, 6.5e5]}
sampling: grid
