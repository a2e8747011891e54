// Interphase heat exchange of the two-fluid model, (1.17)-(1.22): per unit volume
//   Q1 = -Q2 = S12 h (T2 - T1),  S12 = 6 alpha2 / d,  h = lambda1 lambda2 Nu1 Nu2 / (d (lambda1 Nu1
//   + lambda2 Nu2)), Nu1 = 2 + 0.459 Re^0.55 Pr^0.33,  Re = d rho1^0 |V1 - V2| / mu,  Pr = gamma cv
//   mu / lambda1,
// with heat capacities C1 = rho1 cv (at constant volume: the cell's gas volume is frozen over the
// exchange) and C2 = alpha2 rho2^0 c2. For coefficients frozen over dt the exchange is exact:
//   Tm = (C1 T1 + C2 T2) / (C1 + C2),  T_k(dt) = Tm + (T_k - Tm) exp(-H dt (1/C1 + 1/C2)),
// H = S12 h, so C1 T1 + C2 T2 (the mixture's internal energy) is kept to round-off. The gas's E1
// and P follow its T1 at its material density.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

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
inline void heat_exchange_row(const HeatParm& hp, double dt, const HeatRow& c, int first,
                              int last) {
  // The row's values, indexed by i = k - row (a row's worth stays in the cache): 1 where the cell
  // exchanges heat, rho1^0, T1, Re (then Re^0.55, the exponent, the decay) and the mixture
  // temperature.
  const int row = first - 1, n = last - row + 1;
  thread_local std::vector<double> heat_row;
  heat_row.resize(5 * static_cast<std::size_t>(n));
  double *hot_w = heat_row.data(), *rho0_w = hot_w + n, *t1_w = rho0_w + n, *re_w = t1_w + n,
         *tm_w = re_w + n;
  // Local copies: the vectoriser would load each pointer of the struct again in every lane.
  const double *a2_w = c.a2, *r1_w = c.r1, *u1_w = c.u1, *v1_w = c.v1, *u2_w = c.u2, *v2_w = c.v2;
  double *e1_w = c.E1, *p1_w = c.p, *t2_w = c.T2;
  const double R = hp.R, cv = hp.cv, lam1 = hp.lambda1, mu = hp.mu, pr033 = hp.pr033;
  const double ln2 = hp.ln2, d = hp.d, rho_g = hp.rho_grain, c2 = hp.c2;
#pragma omp simd
  for (int k = first; k <= last; ++k) {
    const double a2 = a2_w[k], a1 = 1.0 - a2;
    const double rho0 = r1_w[k] / a1;
    const double T1 = p1_w[k] / (rho0 * R);
    const double slip = norm(u1_w[k] - u2_w[k], v1_w[k] - v2_w[k]);
    hot_w[k - row] = a2 < kNoGrains ? 0.0 : 1.0;
    rho0_w[k - row] = rho0;
    t1_w[k - row] = T1;
    re_w[k - row] = d * rho0 * slip / mu;  // Re
  }
  for (int i = 1; i < n; ++i) {
    if (hot_w[i] != 0.0) re_w[i] = std::pow(re_w[i], 0.55);
  }
#pragma omp simd
  for (int k = first; k <= last; ++k) {
    const int i = k - row;
    const double a2 = a2_w[k], r1 = r1_w[k], T1 = t1_w[i], T2 = t2_w[k];
    const double ln1 = lam1 * (2.0 + 0.459 * re_w[i] * pr033);
    const double H = 6.0 * a2 / d * (ln1 * ln2 / (ln1 + ln2)) / d;  // S12 h, W/(m3 K)
    const double C1 = r1 * cv, C2 = a2 * rho_g * c2;
    tm_w[i] = (C1 * T1 + C2 * T2) / (C1 + C2);
    re_w[i] = -H * dt * (1.0 / C1 + 1.0 / C2);
  }
  for (int i = 1; i < n; ++i) {
    if (hot_w[i] != 0.0) re_w[i] = std::exp(re_w[i]);
  }
#pragma omp simd
  for (int k = first; k <= last; ++k) {
    const int i = k - row;
    const double Tm = tm_w[i], T1 = t1_w[i], decay = re_w[i];
    const double T1n = Tm + (T1 - Tm) * decay;
    const bool h = hot_w[i] != 0.0;
    const double E = e1_w[k], P = p1_w[k], T2 = t2_w[k];
    const double E_h = E + cv * (T1n - T1), P_h = rho0_w[i] * R * T1n;
    const double T2_h = Tm + (T2 - Tm) * decay;
    e1_w[k] = h ? E_h : E;
    p1_w[k] = h ? P_h : P;
    t2_w[k] = h ? T2_h : T2;
  }
}

// The exchange over the whole grid's interior, in place.
void heat_exchange(const Grid& g, const HeatParm& hp, double dt, TwoFluidState& s, int threads);

}  // namespace pinblast
