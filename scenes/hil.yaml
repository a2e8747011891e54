# The closed-loop demo and the hil tests: the controller and the simulated valves over loopback DDS
# (pinblast hil scenes/hil.yaml --seconds 10 --out out/hil). Every key, unit, default and range:
# docs/hil.md.
#
# The plant behind the valves is the reduced model calibrated on the particle model, while the
# controller uses the continuum's: their rates differ 1.3-5x and their slopes against the pressure
# have opposite signs (docs/controller.md, "The mismatched plant"), so the loop reaches its target
# through the estimator's correction (a modifier: bias and slopes), not through a perfect model.
tray_scene: paper-fig2.yaml
tray: 0
dds:
  domain_id: 42
  partition: pinblast_hil
  loopback: true
controller:
  calibration: ../reduced/calibration/continuum.yaml
  control_period_s: 0.1
  fire_lead_s: 0.005
  open_duration_s: 0.005
  initial_delay_s: 0.03
  initial_pressure_pa: 3.0e5
  envelope:
    pressure_min_pa: 2.0e5
    pressure_max_pa: 8.0e5
    delay_min_s: 0.01
    delay_max_s: 0.06
    valid_sources: [0, 1]
  objective:
    mode: track_target
    target_rate_kg_per_s_per_m: 150
valves:
  dead_time_s: 0.002
  opening_lag_s: 0.001
  regulator_time_constant_s: 0.02
  jitter_s: 0.0002
  safe_timeout_s: 0.5
  seed: 3
  faults:
    stuck_closed: []
    stuck_open: []
    pressure_sag: []
    drop_fraction: 0
  plant:
    calibration: ../reduced/calibration/particles.yaml
    gain_factor: 1
    noise_fraction: 0.01
    seed: 7
