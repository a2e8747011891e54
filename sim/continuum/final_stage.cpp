#include "sim/continuum/final_stage.hpp"

#include <algorithm>
#include <cmath>

#include "sim/continuum/time_step.hpp"
#include "sim/core/cell_check.hpp"
#include "sim/core/row_loops.hpp"

namespace pinblast {

int mixture_end_row(const MixtureEndParm& mp, const TwoFluidState& s, const TwoFluidWork& w,
                    const GasEndInputs& gas_in, int first, int last, int sy, TwoFluidState& next) {
  // The row reads and writes through local pointers: the vectoriser would load each pointer of a
  // container again in every lane.
  const GasEndInputs gas = gas_in;
  const double gm1 = mp.gm1, T0 = mp.T0;
  const bool track_h = mp.track_h, track_T = mp.track_T;
  const int t_slot = solid_temperature_slot(track_h);
  const SolidState& ss = s.solid;
  GasState& gn = next.gas;
  SolidState& sn = next.solid;
  const double *a2_o = ss.alpha.data(), *fax = w.fa_x.data(), *fay = w.fa_y.data();
  const double *u2_o = w.u2.data(), *v2_o = w.v2.data(), *hx_o = w.hx.data(), *hy_o = w.hy.data(),
               *T2_o = ss.T.data();
  const double *fux = w.fs_x[0].data(), *fuy = w.fs_y[0].data(), *fvx = w.fs_x[1].data(),
               *fvy = w.fs_y[1].data();
  // Untracked slots point at a tracked one: the vectoriser may load both sides of a select, so
  // every pointer the loop names stays valid; their values are not used.
  const double *fhxx = w.fs_x[track_h ? 2 : 0].data(), *fhxy = w.fs_y[track_h ? 2 : 0].data();
  const double *fhyx = w.fs_x[track_h ? 3 : 0].data(), *fhyy = w.fs_y[track_h ? 3 : 0].data();
  const double *fTx = w.fs_x[track_T ? t_slot : 0].data(),
               *fTy = w.fs_y[track_T ? t_slot : 0].data();
  double *hx_n = sn.hx.data(), *hy_n = sn.hy.data();
  double *r1_w = gn.rho.data(), *u1_w = gn.u.data(), *v1_w = gn.v.data(), *e1_w = gn.E.data(),
         *p1_w = gn.p.data();
  double *a2_w = sn.alpha.data(), *u2_w = sn.u.data(), *v2_w = sn.v.data(), *t2_w = sn.T.data();
  int bad_row = 0;
#pragma omp simd reduction(| : bad_row)
  for (int k = first; k <= last; ++k) {
    const double a2o = a2_o[k];
    const double a2 = a2o + net_inflow(fax, fay, k, sy);
    const double q0 = a2o * u2_o[k] + net_inflow(fux, fuy, k, sy);
    const double q1 = a2o * v2_o[k] + net_inflow(fvx, fvy, k, sy);
    const double q2 = track_h ? a2o * hx_o[k] + net_inflow(fhxx, fhxy, k, sy) : 0.0;
    const double q3 = track_h ? a2o * hy_o[k] + net_inflow(fhyx, fhyy, k, sy) : 0.0;
    const double q4 = track_T ? a2o * T2_o[k] + net_inflow(fTx, fTy, k, sy) : 0.0;
    const double a1 = 1.0 - a2;
    const auto [r1, U1, V1, E1, P] = gas_cell_end(gas, k, sy, gm1, a1);
    const bool empty = a2 < kNoGrains;
    const double inv = 1.0 / a2;
    const double U2 = empty ? U1 : q0 * inv, V2 = empty ? V1 : q1 * inv;
    const bool good = mixture_cell_ok(a2, r1, U1, V1, P, U2, V2);
    bad_row |= static_cast<int>(!good);
    r1_w[k] = r1;
    u1_w[k] = U1;
    v1_w[k] = V1;
    e1_w[k] = E1;
    p1_w[k] = P;
    a2_w[k] = a2;
    u2_w[k] = U2;
    v2_w[k] = V2;
    hx_n[k] = empty ? hx_o[k] : q2 * inv;
    hy_n[k] = empty ? hy_o[k] : q3 * inv;
    t2_w[k] = empty || !track_T ? T0 : q4 * inv;
  }
  return bad_row;
}

bool final_stage(const Grid& g, const MixtureEndParm& mp, const HeatParm* heat, double dt,
                 double gamma, double cs, const TwoFluidState& s, TwoFluidWork& w,
                 TwoFluidState& next, int threads) {
  const int sy = g.nx + 2;
  const GasEndInputs gas_in = gas_end_inputs(s.gas, w);
  GasState& gn = next.gas;
  SolidState& sn = next.solid;
  const HeatRow cells{sn.alpha.data(), gn.rho.data(), gn.u.data(), gn.v.data(), sn.u.data(),
                      sn.v.data(),     gn.E.data(),   gn.p.data(), sn.T.data()};
  for_each_row_balanced(
      1, g.ny, threads, [&w](int j) { return w.grain_rows[j] != 0; },
      [&](int j) {
        const int first = 1 + j * sy, last = g.nx + j * sy;
        w.row_bad[j] =
            static_cast<unsigned char>(mixture_end_row(mp, s, w, gas_in, first, last, sy, next));
        if (heat) heat_exchange_row(*heat, dt, cells, first, last);
        const double *a2 = cells.a2, *r1 = cells.r1, *u1 = cells.u1, *v1 = cells.v1, *u2 = cells.u2,
                     *v2 = cells.v2, *p = cells.p;
        double smax_row = 0.0;
#pragma omp simd reduction(max : smax_row)
        for (int k = first; k <= last; ++k) {
          smax_row = std::max(
              smax_row, signal_speed(gamma, cs, a2[k], p[k], r1[k], u1[k], v1[k], u2[k], v2[k]));
        }
        w.row_speed[j] = smax_row;
      });
  // The rows' verdicts: | is exact in any order.
  return std::none_of(w.row_bad.begin(), w.row_bad.end(), [](unsigned char b) { return b != 0; });
}

bool gas_final_stage(const Grid& g, double gm1, const TwoFluidState& s, TwoFluidWork& w,
                     TwoFluidState& next, int threads) {
  const int sy = g.nx + 2;
  GasState& gn = next.gas;
  const SolidState& sn = next.solid;
  const double* a_new = sn.alpha.data();
  const GasEndInputs gas_in = gas_end_inputs(s.gas, w);
  for_rows(g, threads, [&](int j) {
    unsigned char bad_row = 0;
    for (int i = 1; i <= g.nx; ++i) {
      const int k = i + j * sy;
      const double a2 = a_new[k], a1 = 1.0 - a2;
      const auto [r1, U1, V1, E1, P] = gas_cell_end(gas_in, k, sy, gm1, a1);
      gn.rho.data()[k] = r1;
      gn.u.data()[k] = U1;
      gn.v.data()[k] = V1;
      gn.E.data()[k] = E1;
      gn.p.data()[k] = P;
      const bool good = mixture_cell_ok(a2, r1, U1, V1, P, sn.u.data()[k], sn.v.data()[k]);
      bad_row |= static_cast<unsigned char>(!good);
    }
    w.row_bad[j] = bad_row;
  });
  return std::none_of(w.row_bad.begin(), w.row_bad.end(), [](unsigned char b) { return b != 0; });
}

}  // namespace pinblast
