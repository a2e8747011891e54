// Deposit of the particles on the grid and the cells' solid it gives (remap.hpp has the equations
// and the corrections of the seed's Fig. 4).
#include "sim/particles/remap.hpp"

#include <stdexcept>
#include <string>

namespace pinblast {

namespace {

template <ParticleRepresentation R>
void deposit_as(const Grid& g, const ParticleBox& box, const Particles& p, ParticleDeposit& d) {
  // Serial on purpose: particles scatter into shared cells, and a fixed order of the additions
  // keeps the result reproducible bit for bit.
  const std::size_t n = p.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double x = p.x[k], y = p.y[k];
    if (!inside_ghost_layer(g, x, y)) {
      throw std::out_of_range("deposit: particle " + std::to_string(k) + " at (" +
                              std::to_string(x) + ", " + std::to_string(y) +
                              ") m is outside the domain and its ghost layer");
    }
    const double m = p.mass[k], u = p.u[k], v = p.v[k];
    const double mu = m * u, mv = m * v, e = m * (u * u + v * v);
    for_parts(particle_parts<R>(g, box, x, y, p.radius[k]), [&](int i, int j, double w) {
      d.mass(i, j) += w * m;
      d.px(i, j) += w * mu;
      d.py(i, j) += w * mv;
      d.ke(i, j) += w * e;
    });
  }
}

}  // namespace

void deposit(const Grid& g, const ParticleBox& box, const Particles& p, ParticleDeposit& d,
             ParticleRepresentation rep) {
  for (Field* f : {&d.mass, &d.px, &d.py, &d.ke}) f->setZero();
  if (rep == ParticleRepresentation::pic) {
    deposit_as<ParticleRepresentation::pic>(g, box, p, d);
  } else {
    deposit_as<ParticleRepresentation::cellular>(g, box, p, d);
  }
}

void cell_solid(const Grid& g, const ParticleDeposit& d, double rho_grain, Field& alpha2, Field& u2,
                Field& v2) {
  const double grains = rho_grain * g.cell_volume();
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double M = d.mass(i, j);
      alpha2(i, j) = M / grains;
      u2(i, j) = M > 0.0 ? d.px(i, j) / M : 0.0;
      v2(i, j) = M > 0.0 ? d.py(i, j) / M : 0.0;
    }
  }
}

}  // namespace pinblast
