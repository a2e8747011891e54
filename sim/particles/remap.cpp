// Deposit of the particles' mass on the grid and the porosity it gives (remap.hpp has the
// equations and the corrections of the seed's Fig. 4).
#include "sim/particles/remap.hpp"

#include <stdexcept>
#include <string>

namespace pinblast {

Field deposit_mass(const Grid& g, std::span<const double> x, std::span<const double> y,
                   std::span<const double> mass) {
  if (y.size() != x.size() || mass.size() != x.size()) {
    throw std::invalid_argument("deposit_mass: x, y and mass differ in length");
  }
  Field m = g.make_field();
  // Serial on purpose: particles scatter into shared cells, and a fixed order of the additions
  // keeps the result reproducible bit for bit.
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!inside_ghost_layer(g, x[k], y[k])) {
      throw std::out_of_range("deposit_mass: particle " + std::to_string(k) + " at (" +
                              std::to_string(x[k]) + ", " + std::to_string(y[k]) +
                              ") m is outside the domain and its ghost layer");
    }
    const CellWeights w = cell_weights(g, x[k], y[k]);
    const double mk = mass[k];
    m(w.x.own, w.y.own) += mk * (w.x.w_own * w.y.w_own);
    m(w.x.next, w.y.own) += mk * (w.x.w_next * w.y.w_own);
    m(w.x.own, w.y.next) += mk * (w.x.w_own * w.y.w_next);
    m(w.x.next, w.y.next) += mk * (w.x.w_next * w.y.w_next);
  }
  return m;
}

Field porosity(const Grid& g, const Field& solid_mass, double rho_grain) {
  return 1.0 - solid_mass / (rho_grain * g.cell_volume());
}

}  // namespace pinblast
