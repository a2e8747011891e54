# The reduced model's training runs on the particle model: the seed's Fig. 2 tray with a fixed
# charge chamber (8.7e-5 m3: 40 J at 5 bar) and rough grains (friction 0.5, sand), over the delay
# and the pressure, each run to the settled state (at most 1.5 s).
#   pinblast campaign reduced/calibration/campaigns/particles-train.yaml --db particles-train.sqlite
base_scene: ../../../scenes/paper-fig2.yaml
model: particles
set:
  output.probes: []
  sources.chamber_volume_m3: 8.7e-5
  layer.particle_friction: 0.5
  time.stop_when_settled: true
  time.end_s: 1.5
vary:
  - {key: sources.delay_s, range: [0.01, 0.06], levels: 6}
  - {key: sources.pressure_pa, range: [2.0e5, 8.0e5], levels: 4}
sampling: grid
