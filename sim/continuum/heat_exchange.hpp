// Interphase heat exchange of the two-fluid model, (1.17)-(1.22): per unit volume
//   Q1 = -Q2 = H (T2 - T1),  H = S12 h,  S12 = 6 alpha2 / d,
//   h = (lambda1 Nu1) (lambda2 Nu2) / (lambda1 Nu1 + lambda2 Nu2) / d,
//   Nu1 = 2 + 0.459 Re^0.55 Pr^0.33,  Re = d rho1^0 |V1 - V2| / mu,  Pr = gamma cv mu / lambda1,
// with heat capacities C1 = rho1 cv (at constant volume: the cell's gas volume is frozen over the
// exchange) and C2 = alpha2 rho2^0 c2. For coefficients frozen over dt the exchange is exact:
//   Tm = (C1 T1 + C2 T2) / (C1 + C2),  T_k(dt) = Tm + (T_k - Tm) exp(-H dt (1/C1 + 1/C2)),
// so C1 T1 + C2 T2 (the mixture's internal energy) is kept to round-off. The gas's E1
// and P follow its T1 at its material density.
#pragma once

#include <cmath>

#include "sim/continuum/material.hpp"
#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

// The exchange's constants, resolved once.
struct HeatParm {
  double R, cv;      // gas constant and cv = R / (gamma - 1), J/(kg K)
  double lambda1;    // W/(m K), the gas's conductivity
  double mu;         // Pa s, the gas's viscosity
  double pr033;      // Pr^0.33
  double ln2;        // lambda2 Nu2, W/(m K)
  double d;          // m, grain diameter
  double rho_grain;  // kg/m3
  double c2;         // J/(kg K), the grains' specific heat
};

inline HeatParm heat_parm(const GasProperties& gas, const Material& m) {
  const double gm1 = gas.gamma - 1.0;
  const double R = gas.R_j_per_kg_k, cv = R / gm1;
  const double lam1 = gas.conductivity_w_per_m_k, mu = gas.mu_pa_s;
  return {R,   cv,          lam1, mu, std::pow(gas.gamma * cv * mu / lam1, 0.33), m.lambda2 * m.nu2,
          m.d, m.rho_grain, m.c2};
}

// One row's cells of the new state, exchanged in place: interior cells first..last of the flat
// arrays (E1, P and T2 written).
struct HeatRow {
  const double *a2, *r1, *u1, *v1, *u2, *v2;
  double *E1, *p, *T2;
};

// The exchange in the cells first..last (one row) that hold grains, over dt. In passes: the
// exchange's inputs on vectors, the two transcendental functions by themselves in the cells that
// exchange heat, and the remaining arithmetic on vectors again.
void heat_exchange_row(const HeatParm& hp, double dt, const HeatRow& c, int first, int last);

// The exchange over the whole grid's interior, in place.
void heat_exchange(const Grid& g, const HeatParm& hp, double dt, TwoFluidState& s, int threads);

}  // namespace pinblast
