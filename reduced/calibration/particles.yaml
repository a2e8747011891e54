# pinblast reduced-model calibration (docs/reduced-model.md)
model_version: 1
code_version: 0.1.0+baef5d9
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
  max_settle_s: 10
  max_steps: 200000
coefficients:
  kinetic_fraction: 0.71901032207873661
  crater_width: 1.697812796913007
  breakout: 10000
  asymmetry: 5.3613512768532328
  range: 0.04307626768053377
  launch_angle_deg: 63.867869053311956
  slump: 0.072046905471794528
  opening: 0.0050000000041944001
  cavity_reach: 100
  closing: 0.29695943283298015
box:
  delay_s: [0.01, 0.059999999999999998]
  pressure_pa: [200000, 800000]
  energy_j: [7.8154120136677498, 77.944212310378333]
  layer_height_m: [0.17000000000000001, 0.17000000000000001]
  spacing_m: [0.14999999999999997, 0.14999999999999997]
folds: 5
errors:
  training: {points: 23, median_relative: 0.17977032632927861, max_relative: 0.67588685694526496, rmse_kg_per_m: 2.8343867599098456, max_abs_kg_per_m: 6.3489192653030742}
  cross_validation: {points: 23, median_relative: 0.064623312231731747, max_relative: 0.66111561650528683, rmse_kg_per_m: 2.0540028536327699, max_abs_kg_per_m: 6.6170655902308795}
  holdout: {points: 8, median_relative: 0.16706126819497291, max_relative: 0.62017911393405178, rmse_kg_per_m: 3.1079358535531489, max_abs_kg_per_m: 4.837588827362989}
