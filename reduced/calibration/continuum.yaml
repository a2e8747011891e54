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
  kinetic_fraction: 0.003411354767746331
  crater_width: 0.020597219440705472
  breakout: 32.157024455833465
  asymmetry: 19.714187856822278
  range: 1.8065063206642789
  flight_time: 2.9912263091404481
  slump: 5
  opening: 1.7875559030764625
box:
  delay_s: [0.01, 0.059999999999999998]
  pressure_pa: [200000, 800000]
  energy_j: [7.8154120136677498, 99.83391984431357]
  layer_height_m: [0.12212099507848134, 0.21828734017115228]
  spacing_m: [0.11247099078973105, 0.19913407228219387]
folds: 5
errors:
  training: {points: 54, median_relative: 0.61193578274554628, max_relative: 2.9637188729755466, rmse_kg_per_m: 3.5826071103504242, max_abs_kg_per_m: 7.3220226065594538}
  cross_validation: {points: 54, median_relative: 0.63894283334857715, max_relative: 2.9875278022928788, rmse_kg_per_m: 3.6792908007222072, max_abs_kg_per_m: 7.2903345097624772}
  holdout: {points: 16, median_relative: 0.56286251270678833, max_relative: 1.5141553608321623, rmse_kg_per_m: 3.9397538537169865, max_abs_kg_per_m: 7.2372578175373077}
