# pinblast reduced-model calibration (docs/reduced-model.md)
model_version: 1
code_version: 0.1.0+42713b6-dirty
source_model: particles
campaign_hash: d3daeb03e442a82c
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
  max_settle_s: 2
  max_steps: 200000
coefficients:
  kinetic_fraction: 0.13021862837176379
  crater_width: 0.0055456634678315575
  breakout: 52.581244605307504
  asymmetry: 20
  range: 0.050459938621182046
  flight_time: 2.7145367144372843
  slump: 5
  opening: 0.050000000000000003
box:
  delay_s: [0.01, 0.059999999999999998]
  pressure_pa: [200000, 800000]
  energy_j: [7.8154120136677498, 77.944212310378333]
  layer_height_m: [0.17000000000000001, 0.17000000000000001]
  spacing_m: [0.14999999999999997, 0.14999999999999997]
folds: 5
errors:
  training: {points: 23, median_relative: 0.12692491595753852, max_relative: 0.50871057916149642, rmse_kg_per_m: 3.4605455801951766, max_abs_kg_per_m: 6.6507943562943339}
  cross_validation: {points: 23, median_relative: 0.11763054032357938, max_relative: 0.50090745640224887, rmse_kg_per_m: 5.5675240405764974, max_abs_kg_per_m: 22.617018372447074}
  holdout: {points: 8, median_relative: 0.099288894422193186, max_relative: 1.4212427855191578, rmse_kg_per_m: 7.6268715745112088, max_abs_kg_per_m: 15.265789502721745}
