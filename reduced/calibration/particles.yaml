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
  max_settle_s: 2
  max_steps: 200000
coefficients:
  kinetic_fraction: 0.44441506749955689
  crater_width: 1.6907915006664853
  breakout: 9999.9999998649819
  asymmetry: 5.7696835122941037
  range: 0.05074432883360263
  launch_angle_deg: 50.895876019396539
  slump: 0.023984553959172816
  opening: 0.0050000000076434606
  cavity_reach: 100
  closing: 0.29480240010635067
box:
  delay_s: [0.01, 0.059999999999999998]
  pressure_pa: [200000, 800000]
  energy_j: [7.8154120136677498, 77.944212310378333]
  layer_height_m: [0.17000000000000001, 0.17000000000000001]
  spacing_m: [0.14999999999999997, 0.14999999999999997]
folds: 5
errors:
  training: {points: 23, median_relative: 0.12262839982721337, max_relative: 0.61669305975044109, rmse_kg_per_m: 2.817037033103472, max_abs_kg_per_m: 7.1334558948407611}
  cross_validation: {points: 23, median_relative: 0.13959831815419135, max_relative: 0.72564106549672114, rmse_kg_per_m: 3.391432560325808, max_abs_kg_per_m: 9.8075653881318985}
  holdout: {points: 8, median_relative: 0.19631217423361202, max_relative: 0.33529134459752497, rmse_kg_per_m: 2.9999628772549234, max_abs_kg_per_m: 5.6304552570311444}
