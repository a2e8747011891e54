# The particle model's own noise in the settled transported mass: triplets of delays 0.5 ms apart
# about 0.015, 0.03 and 0.045 s at 4, 6 and 8 bar (nine triplets), run like particles-train.yaml.
# A smooth response has a second difference over 0.5 ms of about zero; what it has is noise
# (tools/delay_slope_check.py).
#   pinblast campaign reduced/calibration/campaigns/particles-noise.yaml --db particles-noise.sqlite
base_scene: ../../../scenes/paper-fig2.yaml
model: particles
set:
  output.probes: []
  sources.chamber_volume_m3: 8.7e-5
  layer.particle_friction: 0.5
  time.stop_when_settled: true
  time.end_s: 1.5
vary:
  - {key: sources.delay_s, values: [0.0145, 0.015, 0.0155, 0.0295, 0.03, 0.0305, 0.0445, 0.045, 0.0455]}
  - {key: sources.pressure_pa, values: [4.0e5, 6.0e5, 8.0e5]}
sampling: grid
