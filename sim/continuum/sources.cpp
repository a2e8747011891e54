#include "sim/continuum/sources.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pinblast {

double charge_volume(double energy, double pressure, double p0, double gamma) {
  const double expansion = 1.0 - std::pow(p0 / pressure, (gamma - 1.0) / gamma);
  if (!(expansion > 0.0)) throw std::invalid_argument("charge pressure must exceed the ambient");
  return energy * (gamma - 1.0) / (pressure * expansion);
}

Charge scene_charge(const Scene& scene, const Grid& g, double p0) {
  Charge c;
  if (!scene.sources.x_m.empty()) {
    const double v =
        charge_volume(scene.sources.energy_j, scene.sources.pressure_pa, p0, scene.gas.gamma);
    // The pocket's gas fills the pores of a square footprint at the bottom of the layer.
    c.side = std::sqrt(v / (scene.layer.porosity * g.thickness));
    c.rho = scene.sources.pressure_pa / (scene.gas.R_j_per_kg_k * scene.sources.T_k);
    c.T = scene.sources.T_k;
  }
  return c;
}

void fire_charge(const Grid& g, const GasProperties& gas, const Charge& charge, double xc,
                 TwoFluidState& s, double& gas_injected) {
  // Overlaps in cell units, from the distance to the charge's axis: mirrored cells see the same
  // numbers bit for bit, so a central charge fires a mirror-symmetric blast.
  const double half = 0.5 * charge.side / g.dx, centre = xc / g.dx;
  const double top = charge.side / g.dy;
  const double R = gas.R_j_per_kg_k, gm1 = gas.gamma - 1.0;
  const double e_charge = R * charge.T / gm1;
  GasState& gs = s.gas;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double d = std::abs((i - 0.5) - centre);
      const double ox = std::min(d + 0.5, half) - std::max(d - 0.5, -half);
      const double oy = std::min(top, static_cast<double>(j)) - (j - 1);
      if (ox <= 0.0 || oy <= 0.0) continue;
      const double f = std::min(ox, 1.0) * std::min(oy, 1.0);
      const double a1 = 1.0 - s.solid.alpha(i, j);
      const double r_old = gs.rho(i, j);
      const double ke = 0.5 * (gs.u(i, j) * gs.u(i, j) + gs.v(i, j) * gs.v(i, j));
      const double e_old = gs.E(i, j) - ke;
      const double rho0_old = r_old / a1;
      const double rho0_new = (1.0 - f) * rho0_old + f * charge.rho;
      const double r_new = a1 * rho0_new;
      const double e_new = ((1.0 - f) * rho0_old * e_old + f * charge.rho * e_charge) / rho0_new;
      const double scale = r_old / r_new;  // the charge's gas is at rest: momentum is kept
      gs.u(i, j) *= scale;
      gs.v(i, j) *= scale;
      gs.rho(i, j) = r_new;
      gs.E(i, j) = e_new + 0.5 * (gs.u(i, j) * gs.u(i, j) + gs.v(i, j) * gs.v(i, j));
      gs.p(i, j) = gm1 * rho0_new * e_new;
      gas_injected += (r_new - r_old) * g.cell_volume();
    }
  }
}

}  // namespace pinblast
