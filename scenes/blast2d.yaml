# A 5 bar, 293 K pocket of air (6.5 cm square, about the gas charge of the seed's 40 J source)
# released at the bottom of the empty 1.0 x 0.5 m tray: a cylindrical blast reflected by the
# bottom wall, free outflow elsewhere.
model: gas
domain: {length_m: 1.0, height_m: 0.5, thickness_m: 0.02}
grid: {nx: 320, ny: 160}
time: {end_s: 1.5e-3, courant: 0.4, output_every_s: 1.0e-4}
gas: {gamma: 1.4, R_j_per_kg_k: 287.0, mu_pa_s: 1.7e-5}
boundaries: {left: outflow, right: outflow, bottom: wall, top: outflow}
initial:
  gas: {T_k: 293.0, p_pa: 1.0e5, u_m_s: 0.0, v_m_s: 0.0}
  regions:
    - {box_m: [0.4672, 0.0, 0.5328, 0.0656], gas: {T_k: 293.0, p_pa: 5.0e5}}
numerics: {viscosity_quadratic: 0.0, viscosity_linear: 0.0, threads: 1}
