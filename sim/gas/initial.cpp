#include "sim/gas/initial.hpp"

#include <stdexcept>

namespace pinblast {

double state_density(const GasStateSpec& s, const GasProperties& gas) {
  if (s.rho_kg_m3) return *s.rho_kg_m3;
  if (s.T_k) return s.p_pa / (gas.R_j_per_kg_k * *s.T_k);
  throw std::invalid_argument("gas state needs T_k or rho_kg_m3");
}

GasState initial_gas_state(const Scene& scene, const Grid& g) {
  GasState s(g);
  auto paint = [&](const GasStateSpec& spec, int i, int j) {
    const double rho = state_density(spec, scene.gas);
    s.rho(i, j) = rho;
    s.u(i, j) = spec.u_m_s;
    s.v(i, j) = spec.v_m_s;
    s.p(i, j) = spec.p_pa;
    s.E(i, j) = ideal_gas_total_energy(scene.gas.gamma, rho, spec.p_pa, spec.u_m_s, spec.v_m_s);
  };
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      paint(scene.initial.gas, i, j);
      const double x = g.xc(i), y = g.yc(j);
      for (const Region& r : scene.initial.regions) {
        if (r.gas && x >= r.box_m[0] && x < r.box_m[2] && y >= r.box_m[1] && y < r.box_m[3]) {
          paint(*r.gas, i, j);
        }
      }
    }
  }
  return s;
}

}  // namespace pinblast
