#include "sim/continuum/heat_exchange.hpp"

#include <cstddef>
#include <vector>

#include "sim/core/row_loops.hpp"

namespace pinblast {

void heat_exchange_row(const HeatParm& hp, double dt, const HeatRow& c, int first, int last) {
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

void heat_exchange(const Grid& g, const HeatParm& hp, double dt, TwoFluidState& s, int threads) {
  GasState& gs = s.gas;
  SolidState& ss = s.solid;
  const HeatRow c{ss.alpha.data(), gs.rho.data(), gs.u.data(), gs.v.data(), ss.u.data(),
                  ss.v.data(),     gs.E.data(),   gs.p.data(), ss.T.data()};
  const int sy = g.nx + 2;
  for_rows(g, threads, [&](int j) { heat_exchange_row(hp, dt, c, 1 + j * sy, g.nx + j * sy); });
}

}  // namespace pinblast
