# Points held out of the particle model's calibration, chosen before it: a Latin hypercube over the
# delay and the pressure on the training tray, run to the settled state like particles-train.yaml.
#   pinblast campaign reduced/calibration/campaigns/particles-holdout.yaml --db particles-holdout.sqlite
base_scene: ../../../scenes/paper-fig2.yaml
model: particles
set:
  output.probes: []
  sources.chamber_volume_m3: 8.7e-5
  layer.particle_friction: 0.5
  time.stop_when_settled: true
  time.end_s: 1.5
vary:
  - {key: sources.delay_s, range: [0.01, 0.06]}
  - {key: sources.pressure_pa, range: [2.0e5, 8.0e5]}
sampling: latin_hypercube
samples: 8
seed: 7
