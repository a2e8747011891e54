# The reduced model's training runs on the continuum beyond the delay and the pressure: a Latin
# hypercube over the chamber (so the energy apart from the pressure), the layer height and the
# spacing of the two sources (the second source's position), read like continuum-train.yaml.
#   pinblast campaign reduced/calibration/campaigns/continuum-spread.yaml --db continuum-spread.sqlite
base_scene: ../../../scenes/paper-fig2.yaml
model: continuum
set:
  output.probes: []
  time.end_after_last_firing_s: 0.12
vary:
  - {key: sources.delay_s, range: [0.01, 0.06]}
  - {key: sources.pressure_pa, range: [2.0e5, 8.0e5]}
  - {key: sources.chamber_volume_m3, range: [5.0e-5, 1.3e-4]}
  - {key: layer.height_m, range: [0.12, 0.22]}
  - {key: "sources.x_m[1]", range: [0.535, 0.625]}
sampling: latin_hypercube
samples: 24
seed: 11
