# The seed's Fig. 2 tray over the delay between the two pulses and their charge pressure: a full
# grid of 6 x 4 = 24 continuum runs on the scene's 80 x 50 cells, to the first 0.1 s.
#   pinblast campaign scenes/campaigns/paper-fig2-delay-pressure.yaml --db fig2.sqlite
# About 2.5 minutes on 2 cores; rerun the same command to resume after a stop.
base_scene: ../paper-fig2.yaml
model: continuum
set:
  time.end_s: 0.1
  output.probes: []
vary:
  - {key: sources.delay_s, range: [0.01, 0.06], levels: 6}
  - {key: sources.pressure_pa, values: [2.0e5, 4.0e5, 6.0e5, 8.0e5]}
sampling: grid
