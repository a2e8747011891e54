// Stages of the two-fluid continuum model on their own (sim/continuum/): the heat exchange keeps
// the mixture's internal energy, the velocity stage's drag and added mass keep the mixture's
// momentum, and the skeleton stress of a uniform compression is Hooke's law (1.23)-(1.26).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/continuum/face_velocities.hpp"
#include "sim/continuum/heat_exchange.hpp"
#include "sim/continuum/material.hpp"
#include "sim/continuum/skeleton_stress.hpp"
#include "sim/continuum/velocity_stage.hpp"
#include "sim/core/grid.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {
namespace {

constexpr double kP0 = 1.0e5;  // Pa

// A mixture whose cells differ: solid fractions from none to dense, gas hotter than the grains,
// and a slip between the phases that changes from cell to cell, fictitious cells included.
TwoFluidState varied_mixture(const Grid& g, const GasProperties& gas) {
  TwoFluidState s(g);
  const double cv = gas.R_j_per_kg_k / (gas.gamma - 1.0);
  for (int j = 0; j < g.ny + 2; ++j) {
    for (int i = 0; i < g.nx + 2; ++i) {
      const double a2 = (i + j) % 5 == 0 ? 0.0 : 0.05 + 0.1 * ((i * 3 + j) % 6);
      const double T1 = 600.0 + 50.0 * j, rho0 = kP0 / (gas.R_j_per_kg_k * T1);
      const double u1 = 3.0 + i, v1 = -2.0 + 0.5 * j;
      s.solid.alpha(i, j) = a2;
      s.solid.u(i, j) = 0.2 * i;
      s.solid.v(i, j) = -0.1 * j;
      s.solid.T(i, j) = 293.0 + 5.0 * i;
      s.gas.rho(i, j) = (1.0 - a2) * rho0;
      s.gas.u(i, j) = u1;
      s.gas.v(i, j) = v1;
      s.gas.p(i, j) = kP0;
      s.gas.E(i, j) = cv * T1 + 0.5 * (u1 * u1 + v1 * v1);
    }
  }
  return s;
}

TEST(ContinuumStages, heat_exchange_conserves_the_mixtures_internal_energy) {
  const Grid g(8, 4, 0.08, 0.04, 0.02);
  const GasProperties gas;
  const Material m = make_material(LayerSpec{});
  const HeatParm hp = heat_parm(gas, m);
  TwoFluidState s = varied_mixture(g, gas);
  // Internal energy per unit volume of gas and grains, J/m3, summed over the interior.
  auto energies = [&](const TwoFluidState& st, double& gas_e, double& solid_e) {
    gas_e = solid_e = 0.0;
    for (int j = 1; j <= g.ny; ++j) {
      for (int i = 1; i <= g.nx; ++i) {
        const double ke = 0.5 * (st.gas.u(i, j) * st.gas.u(i, j) + st.gas.v(i, j) * st.gas.v(i, j));
        gas_e += st.gas.rho(i, j) * (st.gas.E(i, j) - ke);
        solid_e += st.solid.alpha(i, j) * m.rho_grain * m.c2 * st.solid.T(i, j);
      }
    }
  };
  double gas0 = 0.0, solid0 = 0.0, gas1 = 0.0, solid1 = 0.0;
  energies(s, gas0, solid0);
  heat_exchange(g, hp, 2.0e-3, s, 1);
  energies(s, gas1, solid1);
  const double moved = solid1 - solid0;
  const double error = std::abs((gas1 + solid1) - (gas0 + solid0)) / (gas0 + solid0);
  std::printf(
      "heat moved from gas to grains %.4g J/m3 (%.3g of the gas's), mixture energy error %.2e\n",
      moved, moved / gas0, error);
  EXPECT_GT(moved / gas0, 1e-3);  // the exchange acts
  EXPECT_LT(error, 1e-14);
}

// The velocity stage in a mixture without pressure gradient, stress or gravity: drag and added
// mass only exchange momentum between the phases.
void expect_velocity_stage_conserves_momentum(DragLaw law, const char* name) {
  const Grid g(8, 4, 0.08, 0.04, 0.02);
  const GasProperties gas;
  const Material m = make_material(LayerSpec{});
  const TwoFluidState s = varied_mixture(g, gas);
  TwoFluidWork w(g);
  std::fill(w.grain_rows.begin(), w.grain_rows.end(), 1);
  gas_face_pressures(g, s.gas, s.solid, m.packed, false, w, 1);
  const double dt = 1.0e-4;
  const VelocityParams vp{dt, 0.0, 0.5, gas.mu_pa_s, m.d, m.rho_grain, 0.0};
  velocity_stage(g, vp, law, s.gas, s.solid, w, 1);
  double px0 = 0.0, py0 = 0.0, px1 = 0.0, py1 = 0.0, scale = 0.0, slip0 = 0.0, slip1 = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double r1 = s.gas.rho(i, j), r2 = s.solid.alpha(i, j) * m.rho_grain;
      px0 += r1 * s.gas.u(i, j) + r2 * s.solid.u(i, j);
      py0 += r1 * s.gas.v(i, j) + r2 * s.solid.v(i, j);
      px1 += r1 * w.u1(i, j) + r2 * w.u2(i, j);
      py1 += r1 * w.v1(i, j) + r2 * w.v2(i, j);
      scale += r1 * std::abs(s.gas.u(i, j)) + r2 * std::abs(s.solid.u(i, j));
      if (s.solid.alpha(i, j) > 0.0) {
        slip0 += std::abs(s.gas.u(i, j) - s.solid.u(i, j));
        slip1 += std::abs(w.u1(i, j) - w.u2(i, j));
      }
    }
  }
  const double error = std::max(std::abs(px1 - px0), std::abs(py1 - py0)) / scale;
  std::printf("%s: slip reduced to %.3g of its start, mixture momentum error %.2e\n", name,
              slip1 / slip0, error);
  EXPECT_LT(slip1 / slip0, 0.99);  // the exchange acts
  EXPECT_LT(error, 1e-14);
}

TEST(ContinuumStages, velocity_stage_with_drag_and_added_mass_conserves_mixture_momentum) {
  expect_velocity_stage_conserves_momentum(DragLaw::seed, "seed drag");
  expect_velocity_stage_conserves_momentum(DragLaw::ergun, "Ergun drag");
}

TEST(ContinuumStages, skeleton_stress_of_uniaxial_compression_matches_hookes_law) {
  // The K0 compaction of a layer: strain e along y, none along x; the packing follows it by mass
  // conservation, alpha2 = alpha_ref / (1 + e). Hooke's law in plane strain (1.23)-(1.26), on the
  // solid's share alpha2: sxx = alpha2 lambda e, syy = alpha2 (lambda + 2 mu) e, sxy = 0.
  const Grid g(6, 6, 0.06, 0.06, 0.02);
  const Material m = make_material(LayerSpec{});
  const double e = -1.0e-3;
  TwoFluidState s(g);
  TwoFluidWork w(g);
  const double a2 = m.alpha_ref / (1.0 + e);
  for (int j = 0; j < g.ny + 2; ++j) {
    for (int i = 0; i < g.nx + 2; ++i) {
      s.solid.alpha(i, j) = a2;
      w.a2s(i, j) = a2;
      s.solid.hy(i, j) = e * g.yc(j);
      s.solid.T(i, j) = m.T0;
      s.gas.p(i, j) = kP0;
    }
  }
  effective_stress(g, m, s.solid, s.gas.p, kP0, true, w, nullptr, 1);
  const double sxx = a2 * m.lambda_f * e, syy = a2 * (m.lambda_f + 2.0 * m.mu_f) * e;
  double worst = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 0; i <= g.nx; ++i) {
      worst = std::max({worst, std::abs(w.sxx_x(i, j) / sxx - 1.0), std::abs(w.sxy_x(i, j) / syy)});
    }
  }
  for (int j = 0; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      worst = std::max({worst, std::abs(w.syy_y(i, j) / syy - 1.0), std::abs(w.sxy_y(i, j) / syy)});
    }
  }
  std::printf("uniaxial compression e = %g: sxx %.6g Pa, syy %.6g Pa, worst relative error %.2e\n",
              e, w.sxx_x(3, 3), w.syy_y(3, 3), worst);
  EXPECT_LT(worst, 1e-10);
}

}  // namespace
}  // namespace pinblast
