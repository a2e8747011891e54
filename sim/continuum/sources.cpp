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

ChargeFootprint charge_footprint(const Scene& scene) {
  const SourcesSpec& src = scene.sources;
  const double v =
      charge_volume(src.energy_j, src.pressure_pa, scene.initial.gas.p_pa, scene.gas.gamma);
  const double area = v / (scene.layer.porosity * scene.domain.thickness_m);  // of the section
  const double side = std::sqrt(area), h = scene.layer.height_m;
  return side <= h ? ChargeFootprint{side, side} : ChargeFootprint{area / h, h};
}

Charge scene_charge(const Scene& scene) {
  Charge c;
  if (!scene.sources.x_m.empty()) {
    c.volume = charge_volume(scene.sources.energy_j, scene.sources.pressure_pa,
                             scene.initial.gas.p_pa, scene.gas.gamma);
    c.width = charge_footprint(scene).width_m;
    c.rho = scene.sources.pressure_pa / (scene.gas.R_j_per_kg_k * scene.sources.T_k);
    c.T = scene.sources.T_k;
  }
  return c;
}

namespace {

// The pore volume, m3, that the footprint's columns (overlap ox(i) of each cell with them) hold in
// row j, summed from the axis outward on either side and the two sides added last: a mirrored
// state and source give the same sum bit for bit.
template <class Overlap>
double footprint_row_pores(const Grid& g, const Field& alpha, double centre, int j, Overlap&& ox) {
  auto pores = [&](int i) { return ox(i) * (1.0 - alpha(i, j)) * g.cell_volume(); };
  double on_axis = 0.0, left = 0.0, right = 0.0;
  // The cells whose centre lies left of the axis, nearest first, then those right of it.
  const int last_left = static_cast<int>(std::ceil(centre + 0.5)) - 1;
  int first_right = last_left + 1;
  if (first_right <= g.nx && (first_right - 0.5) == centre) {
    on_axis = pores(first_right);
    ++first_right;
  }
  for (int i = std::min(last_left, g.nx); i >= 1 && ox(i) > 0.0; --i) left += pores(i);
  for (int i = std::max(first_right, 1); i <= g.nx && ox(i) > 0.0; ++i) right += pores(i);
  return on_axis + (left + right);
}

}  // namespace

void fire_charge(const Grid& g, const GasProperties& gas, const Charge& charge, double xc,
                 TwoFluidState& s, double& gas_injected) {
  const double half_m = 0.5 * charge.width;
  if (xc - half_m < 0.0 || xc + half_m > g.nx * g.dx) {
    throw std::invalid_argument("a charge's footprint must lie inside the tray (scene validation)");
  }
  // Overlaps in cell units, from the distance to the charge's axis: mirrored cells see the same
  // numbers bit for bit, so a central charge fires a mirror-symmetric blast.
  const double half = half_m / g.dx, centre = xc / g.dx;
  auto overlap_x = [&](int i) {
    const double d = std::abs((i - 0.5) - centre);
    return std::min(1.0, std::min(d + 0.5, half) - std::max(d - 0.5, -half));
  };
  // The footprint's height, in cells, is the one whose pores hold the charge's volume exactly:
  // rows are filled from the bottom until their pore volume reaches it (the layer's compaction
  // makes it differ a little from the nominal footprint's).
  double top = 0.0, filled = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    const double row = footprint_row_pores(g, s.solid.alpha, centre, j, overlap_x);
    if (filled + row >= charge.volume) {
      top = (j - 1) + (charge.volume - filled) / row;
      break;
    }
    filled += row;
    top = j;
  }
  const double R = gas.R_j_per_kg_k, gm1 = gas.gamma - 1.0;
  const double e_charge = R * charge.T / gm1;
  GasState& gs = s.gas;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double ox = overlap_x(i);
      const double oy = std::min(top, static_cast<double>(j)) - (j - 1);
      if (ox <= 0.0 || oy <= 0.0) continue;
      const double f = ox * std::min(oy, 1.0);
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
