# pinblast reduced-model calibration (docs/reduced-model.md)
model_version: 1
code_version: 0.1.0+baef5d9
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
  max_settle_s: 10
  max_steps: 200000
coefficients:
  kinetic_fraction: 0.018942607160928049
  crater_width: 0.61423269828399685
  breakout: 313.32362939094361
  asymmetry: 8.0998860382018165
  range: 0.013021146602367001
  launch_angle_deg: 23.720614556112242
  slump: 0.50215119666300734
  opening: 0.028415166350452395
  cavity_reach: 5.0347425009974582
  closing: 79.061292887667122
box:
  delay_s: [0.01, 0.059999999999999998]
  pressure_pa: [200000, 800000]
  energy_j: [7.8154120136677498, 99.83391984431357]
  layer_height_m: [0.12212099507848134, 0.21828734017115228]
  spacing_m: [0.11247099078973105, 0.19913407228219387]
folds: 5
errors:
  training: {points: 54, median_relative: 0.48012079234802674, max_relative: 3.9320106110419917, rmse_kg_per_m: 3.1828863493398218, max_abs_kg_per_m: 7.5412838326752984}
  cross_validation: {points: 54, median_relative: 0.69762164126417658, max_relative: 6.0659319854911615, rmse_kg_per_m: 4.512743972113098, max_abs_kg_per_m: 16.288495258243607}
  holdout: {points: 16, median_relative: 0.29885472261910356, max_relative: 1.4509984510790479, rmse_kg_per_m: 2.4114259527497697, max_abs_kg_per_m: 4.9431992114586825}
