# Continuous operation: a 2.0 m tray with ten sources at the seed's spacing (0.15 m) under the
# seed's 0.17 m layer, 5e5 Pa and 40 J each (as scenes/paper-fig2.yaml), fired as a travelling wave
# 0.03 s apart and repeated (sources.cycles): each source fires again every 10 x 0.03 = 0.3 s. The
# seed's cell size (dx = 12.5 mm, dy = 10 mm). steady_rate_kg_per_s_per_m in series.csv and
# summary.yaml: the mass per second and metre of width across the plane midway between the two
# middle sources (x = 1.0 m), averaged over the whole cycles after the first
# (docs/continuous-operation.md).
model: continuum
domain: {length_m: 2.0, height_m: 0.5, thickness_m: 0.02}
grid: {nx: 160, ny: 50}
time: {end_s: 0.6, courant: 0.4, output_every_s: 0.01}
gas: {gamma: 1.4, R_j_per_kg_k: 287.0, mu_pa_s: 1.7e-5}
boundaries: {left: outflow, right: outflow, bottom: wall, top: outflow}
initial:
  gas: {T_k: 293.0, p_pa: 1.0e5, u_m_s: 0.0, v_m_s: 0.0}
layer: {height_m: 0.17, porosity: 0.3, grain_diameter_m: 1.0e-3, grain_density_kg_m3: 2650.0}
sources: {x_m: [0.325, 0.475, 0.625, 0.775, 0.925, 1.075, 1.225, 1.375, 1.525, 1.675],
          pressure_pa: 5.0e5, energy_j: 40.0, delay_s: 0.03, first_fire_s: 0.0, order: forward,
          cycles: 2}
physics: {added_mass: true, heat_exchange: true, effective_stress: true}
