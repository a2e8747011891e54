# pinblast reduced-model calibration (docs/reduced-model.md)
model_version: 1
code_version: 0.1.0+272dd11
source_model: particles
campaign_hash: c94c217b8bbec038
target: settled
tray:
  length_m: 1
  thickness_m: 0.02
  porosity: 0.29999999999999999
  grain_density_kg_m3: 2650
  gravity_m_s2: 9.8100000000000005
  ambient_pa: 100000
  gamma: 1.3999999999999999
  repose_angle_deg: 30
  left_wall: false
  right_wall: false
settings:
  cells: 40
  read_after_last_firing_s: 0
  max_settle_s: 10
  max_steps: 200000
coefficients:
  kinetic_fraction: 0.39597050897198804
  crater_width: 0.07883164996385747
  breakout: 96.237470363130853
  asymmetry: 1.8778764464860018
  range: 0.077028908561058138
  launch_angle_deg: 14.294872848626953
  slump: 0.041495940913008095
  opening: 0.013040079612247417
  cavity_reach: 25.480468802161589
  closing: 0.43224173076701528
  capture: 1.0183107805530547
box:
  delay_s: [0.01, 0.059999999999999998]
  pressure_pa: [200000, 800000]
  energy_j: [7.8154120136677498, 77.944212310378333]
  layer_height_m: [0.17000000000000001, 0.17000000000000001]
  spacing_m: [0.14999999999999997, 0.14999999999999997]
folds: 5
plausibility_weight: 30
objective: relative
errors:
  training: {points: 24, median_relative: 0.04170514566005766, max_relative: 0.11860017245767045, rmse_kg_per_m: 1.2560293085429195, max_abs_kg_per_m: 3.2019783969946864}
  cross_validation: {points: 24, median_relative: 0.07496068395181528, max_relative: 0.26629564057358052, rmse_kg_per_m: 1.9264902008326383, max_abs_kg_per_m: 5.4073155974253098}
  holdout: {points: 8, median_relative: 0.041533366484055451, max_relative: 0.14861777498618853, rmse_kg_per_m: 0.8103836611022478, max_abs_kg_per_m: 2.0105718693082419}
