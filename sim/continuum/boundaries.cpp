#include "sim/continuum/boundaries.hpp"

#include <algorithm>
#include <cmath>

#include "sim/core/kernels.hpp"

namespace pinblast {

namespace {

double sign_of(const BoundarySpec& b) { return b.kind == BoundaryKind::wall ? -1.0 : 1.0; }

// Fill the fictitious cells of a vector pair (u, v) and any scalars: x-normal u takes the per-row
// sign on the left/right sides, y-normal v the side sign at bottom/top; tangential and scalars
// copy.
void fill_vector(const Grid& g, Field& u, Field& v, const std::vector<double>& left,
                 const std::vector<double>& right, double bottom, double top) {
  for (int j = 0; j < g.ny + 2; ++j) {
    u(0, j) = left[j] * u(1, j);
    u(g.nx + 1, j) = right[j] * u(g.nx, j);
    v(0, j) = v(1, j);
    v(g.nx + 1, j) = v(g.nx, j);
  }
  fill_y_side(u, 0, 1, 1.0);
  fill_y_side(u, g.ny + 1, g.ny, 1.0);
  fill_y_side(v, 0, 1, bottom);
  fill_y_side(v, g.ny + 1, g.ny, top);
}

}  // namespace

void fill_scalar(const Grid& g, Field& f) {
  fill_x_side(f, 0, 1, 1.0);
  fill_x_side(f, g.nx + 1, g.nx, 1.0);
  fill_y_side(f, 0, 1, 1.0);
  fill_y_side(f, g.ny + 1, g.ny, 1.0);
}

TwoFluidBoundaries two_fluid_boundaries(const Grid& g, const Scene& scene) {
  TwoFluidBoundaries b;
  const Boundaries& sb = scene.boundaries;
  b.gas = sb;
  b.inflow_superficial = sb.bottom.inflow_superficial_m_s;
  b.inflow_T = sb.bottom.inflow_T_k;
  b.inflow_ramp = sb.bottom.inflow_ramp_s;
  b.gas_left_sign.assign(g.ny + 2, sign_of(sb.left));
  b.gas_right_sign.assign(g.ny + 2, sign_of(sb.right));
  b.solid_left_sign.assign(g.ny + 2, sign_of(sb.left));
  b.solid_right_sign.assign(g.ny + 2, sign_of(sb.right));
  // Open sides hold the layer in below its surface: the tray's side walls.
  for (int j = 0; j < g.ny + 2; ++j) {
    if ((j - 0.5) * g.dy < scene.layer.height_m) {
      b.solid_left_sign[j] = -1.0;
      b.solid_right_sign[j] = -1.0;
    }
  }
  b.solid_bottom_sign = sb.bottom.inflow_superficial_m_s ? -1.0 : sign_of(sb.bottom);
  b.solid_top_sign = sign_of(sb.top);
  return b;
}

double distributor_inflow(const TwoFluidBoundaries& b, double t) {
  const double ramp = b.inflow_ramp;
  return *b.inflow_superficial * (ramp > 0.0 ? std::min(1.0, t / ramp) : 1.0);
}

void fill_solid_volume(const Grid& g, const TwoFluidBoundaries& b, Field& a) {
  // Nothing lies outside an open side: grains leave through it but never enter.
  for (int j = 0; j < g.ny + 2; ++j) {
    a(0, j) = b.solid_left_sign[j] < 0.0 ? a(1, j) : 0.0;
    a(g.nx + 1, j) = b.solid_right_sign[j] < 0.0 ? a(g.nx, j) : 0.0;
  }
  for (int i = 0; i < g.nx + 2; ++i) {
    a(i, 0) = b.solid_bottom_sign < 0.0 ? a(i, 1) : 0.0;
    a(i, g.ny + 1) = b.solid_top_sign < 0.0 ? a(i, g.ny) : 0.0;
  }
}

void fill_solid_velocity(const Grid& g, const TwoFluidBoundaries& b, Field& u, Field& v) {
  fill_vector(g, u, v, b.solid_left_sign, b.solid_right_sign, b.solid_bottom_sign,
              b.solid_top_sign);
}

void fill_gas_velocity(const Grid& g, const TwoFluidBoundaries& b, const Field& alpha2,
                       double inflow, Field& u, Field& v) {
  fill_vector(g, u, v, b.gas_left_sign, b.gas_right_sign, sign_of(b.gas.bottom),
              sign_of(b.gas.top));
  if (b.inflow_superficial) {
    // Distributor: the gas enters at the interstitial inflow velocity of the bottom cell (the
    // face flux itself is set in velocity_phase).
    for (int i = 1; i <= g.nx; ++i) {
      v(i, 0) = inflow / (1.0 - alpha2(i, 1));
    }
  }
}

void stress_packing(const Grid& g, const TwoFluidBoundaries& b, double packed, const Field& a,
                    Field& a2s, bool limited) {
  // Behind a wall the packing continues linearly (not copied), so that the wall face carries the
  // stress of the packing extrapolated to it: a layer whose packing grows linearly with depth is
  // then in equilibrium with gravity in every cell, the bottom one included, without an odd-even
  // alternation of the packing.
  a2s = a;
  // Only where both cells hold packed grains: beside a layer one cell deep the wall face copies.
  auto cont = [packed, limited](double inner, double next) {
    const double step = limited ? std::min(inner - next, next - packed) : inner - next;
    return inner > packed && next > packed ? std::max(0.0, inner + step) : inner;
  };
  for (int j = 1; j <= g.ny; ++j) {
    if (b.solid_left_sign[j] < 0.0) a2s(0, j) = cont(a(1, j), a(2, j));
    if (b.solid_right_sign[j] < 0.0) a2s(g.nx + 1, j) = cont(a(g.nx, j), a(g.nx - 1, j));
  }
  for (int i = 1; i <= g.nx; ++i) {
    if (b.solid_bottom_sign < 0.0) a2s(i, 0) = cont(a(i, 1), a(i, 2));
    if (b.solid_top_sign < 0.0) a2s(i, g.ny + 1) = cont(a(i, g.ny), a(i, g.ny - 1));
  }
}

void open_to_ambient(const Grid& g, const TwoFluidBoundaries& bounds, double gamma, double p_ref,
                     double rho_ambient, TwoFluidState& s) {
  // An open side is a far-field pressure outlet: unless the gas leaves faster than sound, the
  // fictitious cell holds the ambient pressure (and, where gas enters, the ambient density), so a
  // blast in an open tray neither reflects from the sides nor drains the tray below ambient.
  GasState& gs = s.gas;
  const double gm1 = gamma - 1.0;
  auto side = [&](int gi, int gj, int ii, int jj, double outward_u, double outward_v) {
    const double a1 = 1.0 - s.solid.alpha(ii, jj);
    const double rho0 = gs.rho(ii, jj) / a1;
    const double un = outward_u * gs.u(ii, jj) + outward_v * gs.v(ii, jj);
    if (un >= std::sqrt(gamma * gs.p(ii, jj) / rho0)) return;  // supersonic outflow: extrapolate
    const double a1g = 1.0 - s.solid.alpha(gi, gj);
    const double rho_g = un > 0.0 ? rho0 : rho_ambient;
    const double u = gs.u(gi, gj), v = gs.v(gi, gj);
    gs.p(gi, gj) = p_ref;
    gs.rho(gi, gj) = a1g * rho_g;
    gs.E(gi, gj) = p_ref / (gm1 * rho_g) + 0.5 * (u * u + v * v);
  };
  const Boundaries& b = bounds.gas;
  for (int j = 1; j <= g.ny; ++j) {
    if (b.left.kind == BoundaryKind::outflow) side(0, j, 1, j, -1.0, 0.0);
    if (b.right.kind == BoundaryKind::outflow) side(g.nx + 1, j, g.nx, j, 1.0, 0.0);
  }
  for (int i = 1; i <= g.nx; ++i) {
    if (b.bottom.kind == BoundaryKind::outflow && !bounds.inflow_superficial)
      side(i, 0, i, 1, 0.0, -1.0);
    if (b.top.kind == BoundaryKind::outflow) side(i, g.ny + 1, i, g.ny, 0.0, 1.0);
  }
}

void apply_two_fluid_boundaries(const Grid& g, const TwoFluidBoundaries& b,
                                const GasProperties& gas, double p_ref, double rho_ambient,
                                double inflow, TwoFluidState& s) {
  GasState& gs = s.gas;
  SolidState& ss = s.solid;
  fill_solid_volume(g, b, ss.alpha);
  fill_scalar(g, ss.T);
  fill_solid_velocity(g, b, ss.u, ss.v);
  fill_solid_velocity(g, b, ss.hx, ss.hy);
  fill_scalar(g, gs.rho);
  fill_scalar(g, gs.E);
  fill_scalar(g, gs.p);
  fill_gas_velocity(g, b, ss.alpha, inflow, gs.u, gs.v);
  open_to_ambient(g, b, gas.gamma, p_ref, rho_ambient, s);
  if (b.inflow_superficial) {
    const double cv = gas.R_j_per_kg_k / (gas.gamma - 1.0);
    for (int i = 1; i <= g.nx; ++i) {
      const double a1 = 1.0 - ss.alpha(i, 1);
      gs.rho(i, 0) = a1 * gs.p(i, 1) / (gas.R_j_per_kg_k * b.inflow_T);
      gs.E(i, 0) = cv * b.inflow_T + 0.5 * (gs.u(i, 0) * gs.u(i, 0) + gs.v(i, 0) * gs.v(i, 0));
    }
  }
}

}  // namespace pinblast
