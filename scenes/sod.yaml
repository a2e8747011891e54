# Sod's shock tube along x (rho 1, p 1 | rho 0.125, p 0.1; gamma 1.4; t = 0.2), non-dimensional.
# One cell in y: the y direction is inert (walls) and does not limit the time step.
model: gas
domain: {length_m: 1.0, height_m: 0.0025, thickness_m: 1.0}
grid: {nx: 400, ny: 1}
time: {end_s: 0.2, courant: 0.4, output_every_s: 0.02}
gas: {gamma: 1.4, R_j_per_kg_k: 287.0, mu_pa_s: 1.7e-5}
boundaries: {left: outflow, right: outflow, bottom: wall, top: wall}
initial:
  gas: {rho_kg_m3: 1.0, p_pa: 1.0, u_m_s: 0.0, v_m_s: 0.0}
  regions:
    - {box_m: [0.5, 0.0, 1.0, 0.0025], gas: {rho_kg_m3: 0.125, p_pa: 0.1}}
