# pinblast reduced-model calibration (docs/reduced-model.md)
model_version: 1
code_version: 0.1.0+42713b6-dirty
source_model: continuum
campaign_hash: dd25938122744a93+19331bf4f3847196
target: read 0.120000 s after the last firing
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
  read_after_last_firing_s: 0.12000000000000001
  max_settle_s: 2
  max_steps: 200000
coefficients:
  kinetic_fraction: 0.44536429996928145
  crater_width: 0.0052298410173002262
  breakout: 31.796560705178223
  asymmetry: 19.72827785644531
  range: 0.021291301505296838
  flight_time: 2.9619588999023434
  slump: 5
  opening: 0.054329323187356095
box:
  delay_s: [0.01, 0.059999999999999998]
  pressure_pa: [200000, 800000]
  energy_j: [7.8154120136677498, 99.83391984431357]
  layer_height_m: [0.12212099507848134, 0.21828734017115228]
  spacing_m: [0.11247099078973105, 0.19913407228219387]
folds: 5
errors:
  training: {points: 54, median_relative: 0.62069156361008071, max_relative: 3.0028599260340583, rmse_kg_per_m: 3.5793887022663431, max_abs_kg_per_m: 7.3354451500676472}
  cross_validation: {points: 54, median_relative: 0.65129064448598517, max_relative: 3.0028599260337967, rmse_kg_per_m: 3.6551897751289686, max_abs_kg_per_m: 7.2116541135398666}
  holdout: {points: 16, median_relative: 0.56096001351974223, max_relative: 1.5511743689613589, rmse_kg_per_m: 3.9273159950101615, max_abs_kg_per_m: 7.2028328548270526}
