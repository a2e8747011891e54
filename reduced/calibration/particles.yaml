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
  kinetic_fraction: 0.32113488317973604
  crater_width: 0
  breakout: 52.361601480819679
  asymmetry: 20
  range: 0.020421103028017838
  flight_time: 1.7266342984859053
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
  training: {points: 23, median_relative: 0.12782160012150812, max_relative: 0.51309518451158964, rmse_kg_per_m: 3.4648399587419187, max_abs_kg_per_m: 6.6607440223154875}
  cross_validation: {points: 23, median_relative: 0.16773265114901836, max_relative: 0.51053418571339471, rmse_kg_per_m: 4.1537696781453635, max_abs_kg_per_m: 8.4743951540563671}
  holdout: {points: 8, median_relative: 0.34683480191334504, max_relative: 1.4223845065475746, rmse_kg_per_m: 10.513288158379057, max_abs_kg_per_m: 20.494171052370049}
