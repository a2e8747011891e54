# The reduced model's training runs on the continuum: the seed's Fig. 2 tray with a fixed charge
# chamber (8.7e-5 m3: 40 J at 5 bar, the energy following the pressure), over the delay and the
# pressure, each read 0.12 s after its second firing (the continuum's layer does not come to rest:
# docs/reduced-model.md "What it is calibrated on").
#   pinblast campaign reduced/calibration/campaigns/continuum-train.yaml --db continuum-train.sqlite
base_scene: ../../../scenes/paper-fig2.yaml
model: continuum
set:
  output.probes: []
  sources.chamber_volume_m3: 8.7e-5
  time.end_after_last_firing_s: 0.12
vary:
  - {key: sources.delay_s, range: [0.01, 0.06], levels: 6}
  - {key: sources.pressure_pa, range: [2.0e5, 8.0e5], levels: 5}
sampling: grid
