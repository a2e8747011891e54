#include "sim/continuum/skeleton_stress.hpp"

#include <algorithm>
#include <cmath>

#include "sim/core/row_loops.hpp"

namespace pinblast {

namespace {

// The face loops of the skeleton's stress: x_row(j) for every row j of cells with grains, then
// y_row(j) for every row of y faces j+1/2 (y_first <= j <= y_last) beside one, each kind of row
// shared evenly among the threads. grains: per row j, whether it holds a cell with grains (null:
// every row does).
template <class XRow, class YRow>
void for_skeleton_face_rows(const Grid& g, const unsigned char* grains, int threads, int y_first,
                            int y_last, XRow&& x_row, YRow&& y_row) {
  auto cells = [grains](int j) { return !grains || grains[j] != 0; };
  auto faces = [grains](int j) { return !grains || grains[j] != 0 || grains[j + 1] != 0; };
  for_each_row_balanced(1, g.ny, threads, cells, [&](int j) {
    if (cells(j)) x_row(j);
  });
  for_each_row_balanced(y_first, y_last, threads, faces, [&](int j) {
    if (faces(j)) y_row(j);
  });
}

template <bool Deviatoric>
void effective_stress_impl(const Grid& g, const Material& m, const SolidState& s, const Field& p,
                           double p_ref, TwoFluidWork& w, const unsigned char* grains,
                           int threads) {
  const int sy = g.nx + 2;
  const double *a2 = w.a2s.data(), *hx = s.hx.data(), *hy = s.hy.data(), *T2 = s.T.data();
  const double* P = p.data();
  const double idx = 1.0 / g.dx, idy = 1.0 / g.dy;
  const double kvol = m.lambda_f + m.mu_f;  // plane-strain bulk modulus
  const double mu = m.mu_f, th = m.theta_f, thermal = m.theta_f * m.bulk_f * m.beta_T;
  const double a_ref = m.alpha_ref, friction = m.sin_friction;
  // Beyond the densest packing of equal spheres the grains themselves would have to deform: each
  // cell then resists its own compaction, so a one-cell spike of packing (which face averages
  // do not see) is pushed apart.
  double* rep = w.rep.data();
  double* s2 = w.s2.data();
  for_each_row(0, g.ny + 1, threads, [&](int j) {
#pragma omp simd
    for (int k = j * sy; k < (j + 1) * sy; ++k) {
      rep[k] = a2[k] > kDensestPacking ? -a2[k] * kvol * (a2[k] / kDensestPacking - 1.0) : 0.0;
      // The same mean stress from the cell's own packing: the compact differences of the
      // solid's face velocity correction (solid_face_velocities) read it.
      const double a = std::max(a2[k], kNoGrains);
      s2[k] = a2[k] * std::min(0.0, kvol * (a_ref / a - 1.0) + th * (P[k] - p_ref) -
                                        thermal * (T2[k] - m.T0)) +
              rep[k];
    }
  });
  // Stress at the face between k and n, branch-free so that a row of faces runs on vectors.
  auto face = [&](int k, int n, bool xface, double& sxx, double& syy, double& sxy) {
    const double a2f = 0.5 * (a2[k] + a2[n]);
    const bool none = a2f <= 0.0;
    const double pf = 0.5 * (P[k] + P[n]) - p_ref;
    const double dT = 0.5 * (T2[k] + T2[n]) - m.T0;
    const double mean = a2f * std::min(0.0, kvol * (a_ref / a2f - 1.0) + th * pf - thermal * dT) +
                        0.5 * (rep[k] + rep[n]);
    double dxx = 0.0, dxy = 0.0;
    if constexpr (Deviatoric) {
      double exx, eyy, gxy;
      if (xface) {
        exx = (hx[n] - hx[k]) * idx;
        eyy = 0.25 * ((hy[k + sy] - hy[k - sy]) + (hy[n + sy] - hy[n - sy])) * idy;
        gxy = (hy[n] - hy[k]) * idx +
              0.25 * ((hx[k + sy] - hx[k - sy]) + (hx[n + sy] - hx[n - sy])) * idy;
      } else {
        eyy = (hy[n] - hy[k]) * idy;
        exx = 0.25 * ((hx[k + 1] - hx[k - 1]) + (hx[n + 1] - hx[n - 1])) * idx;
        gxy = (hx[n] - hx[k]) * idy +
              0.25 * ((hy[k + 1] - hy[k - 1]) + (hy[n + 1] - hy[n - 1])) * idx;
      }
      const double ex = a2f * mu * (exx - eyy);  // s_xx - s_mean = 2 mu (e_xx - e_mm / 2)
      const double ey = a2f * mu * gxy;
      const double dev = std::sqrt(ex * ex + ey * ey), cap = -friction * mean;
      const double scale = dev > 0.0 ? cap / dev : 0.0;
      const bool capped = dev > cap;
      dxx = capped ? ex * scale : ex;
      dxy = capped ? ey * scale : ey;
    }
    sxx = none ? 0.0 : mean + dxx;
    syy = none ? 0.0 : mean - dxx;
    sxy = none ? 0.0 : dxy;
  };
  double *sxx_x = w.sxx_x.data(), *sxy_x = w.sxy_x.data();
  double *sxy_y = w.sxy_y.data(), *syy_y = w.syy_y.data();
  for_skeleton_face_rows(
      g, grains, threads, 0, g.ny,
      [&](int j) {
#pragma omp simd
        for (int k = j * sy; k <= g.nx + j * sy; ++k) {
          double sxx, syy, sxy;
          face(k, k + 1, true, sxx, syy, sxy);
          sxx_x[k] = sxx;
          sxy_x[k] = sxy;
        }
      },
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) {
          double sxx, syy, sxy;
          face(k, k + sy, false, sxx, syy, sxy);
          sxy_y[k] = sxy;
          syy_y[k] = syy;
        }
      });
}

}  // namespace

void effective_stress(const Grid& g, const Material& m, const SolidState& s, const Field& p,
                      double p_ref, bool deviatoric, TwoFluidWork& w, const unsigned char* grains,
                      int threads) {
  if (deviatoric) {
    effective_stress_impl<true>(g, m, s, p, p_ref, w, grains, threads);
  } else {
    effective_stress_impl<false>(g, m, s, p, p_ref, w, grains, threads);
  }
}

void skeleton_viscosity(const Grid& g, const Material& m, double coefficient, const SolidState& s,
                        TwoFluidWork& w, const unsigned char* grains, int threads) {
  const int sy = g.nx + 2;
  const double *a2 = s.alpha.data(), *u = s.u.data(), *v = s.v.data();
  const double c = coefficient * m.rho_grain * m.wave_speed;  // mu_v / (alpha2f h)
  const double a_ref = m.alpha_ref;
  auto contact = [a_ref](double a) { return std::clamp(2.0 * a - a_ref, 0.0, a); };
  // Only faces between cells in contact get it (mu_h > 0), so both face cells are packed.
  const double packed = m.packed;
  auto odd_even = [a2, packed](const double* q, int k, int st) {
    return odd_even_part(q, a2, packed, k, st);
  };
  double *sxx_x = w.sxx_x.data(), *sxy_x = w.sxy_x.data();
  double *sxy_y = w.sxy_y.data(), *syy_y = w.syy_y.data();
  for_skeleton_face_rows(
      g, grains, threads, 1, g.ny - 1,
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k < g.nx + j * sy; ++k) {
          const double mu_h = c * contact(std::min(a2[k], a2[k + 1]));
          sxx_x[k] += mu_h * odd_even(u, k, 1);
          sxy_x[k] += mu_h * odd_even(v, k, 1);
        }
      },
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) {
          const double mu_h = c * contact(std::min(a2[k], a2[k + sy]));
          sxy_y[k] += mu_h * odd_even(u, k, sy);
          syy_y[k] += mu_h * odd_even(v, k, sy);
        }
      });
}

void surface_impact(const Grid& g, const Material& m, const SolidState& s, double dt,
                    TwoFluidWork& w, const unsigned char* grains, int threads) {
  const int sy = g.nx + 2;
  const double *a2 = s.alpha.data(), *u = s.u.data(), *v = s.v.data();
  const double packed = m.packed, rho = m.rho_grain;
  // Normal stress on face k|n (n = k + st, vel the normal velocity): the loose side's grains
  // approaching the packed side.
  auto impact = [&](int k, int st, const double* vel, double h_over_dt) {
    const int n = k + st;
    const bool pk = a2[k] >= packed, pn = a2[n] >= packed;
    const double closing = vel[k] - vel[n];  // > 0: the two sides approach
    const double loose = pk ? a2[n] : a2[k];
    const bool hit = pk != pn && closing > 0.0 && loose >= kNoGrains;
    const double reduced = loose * a2[pk ? k : n] / (loose + a2[pk ? k : n]);
    return hit ? -reduced * rho * closing * h_over_dt : 0.0;
  };
  double *sxx_x = w.sxx_x.data(), *syy_y = w.syy_y.data();
  for_skeleton_face_rows(
      g, grains, threads, 1, g.ny - 1,
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k < g.nx + j * sy; ++k) sxx_x[k] += impact(k, 1, u, g.dx / dt);
      },
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) syy_y[k] += impact(k, sy, v, g.dy / dt);
      });
}

}  // namespace pinblast
