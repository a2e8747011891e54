# The held-out points of particles-holdout.yaml (the same Latin hypercube: seed 7, 8 points), each
# the mean of four runs with the delay shifted by -0.75, -0.25, +0.25 and +0.75 ms: one settled
# particle run scatters by about 1 kg/m (particles-noise.yaml), the mean of four by half that.
#   pinblast campaign reduced/calibration/campaigns/particles-holdout-mean.yaml --db particles-holdout-mean.sqlite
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
replicates: {count: 4, key: sources.delay_s, step: 5.0e-4}
