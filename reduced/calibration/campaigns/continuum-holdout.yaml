# Points held out of the continuum's calibration, chosen before it: a Latin hypercube over the
# delay and the pressure on the training tray (none of them on the training grid), read alike.
#   pinblast campaign reduced/calibration/campaigns/continuum-holdout.yaml --db continuum-holdout.sqlite
base_scene: ../../../scenes/paper-fig2.yaml
model: continuum
set:
  output.probes: []
  sources.chamber_volume_m3: 8.7e-5
  time.end_after_last_firing_s: 0.12
vary:
  - {key: sources.delay_s, range: [0.01, 0.06]}
  - {key: sources.pressure_pa, range: [2.0e5, 8.0e5]}
sampling: latin_hypercube
samples: 16
seed: 7
