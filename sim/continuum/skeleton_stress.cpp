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

// The compact strains across the face between k and n of the displacement-like pair (qx, qy):
// e_xx - e_yy and gamma_xy.
inline void face_strain(const double* qx, const double* qy, double idx, double idy, int sy, int k,
                        int n, bool xface, double& dxy_diff, double& gxy) {
  double exx, eyy;
  if (xface) {
    exx = (qx[n] - qx[k]) * idx;
    eyy = 0.25 * ((qy[k + sy] - qy[k - sy]) + (qy[n + sy] - qy[n - sy])) * idy;
    gxy = (qy[n] - qy[k]) * idx +
          0.25 * ((qx[k + sy] - qx[k - sy]) + (qx[n + sy] - qx[n - sy])) * idy;
  } else {
    eyy = (qy[n] - qy[k]) * idy;
    exx = 0.25 * ((qx[k + 1] - qx[k - 1]) + (qx[n + 1] - qx[n - 1])) * idx;
    gxy = (qx[n] - qx[k]) * idy + 0.25 * ((qy[k + 1] - qy[k - 1]) + (qy[n + 1] - qy[n - 1])) * idx;
  }
  dxy_diff = exx - eyy;
}

// The overburden of every cell: the effective weight per area of the touching grains above its
// bottom face (their weight less what the gas's pressure drop carries) and their weight, summed
// down each column from the top and restarted at every gap; which cells bear, and the surface
// layer's pressure on the faces between bearing cells. weight: rho_s g, N/m3.
void column_overburden(const Grid& g, const double* a2, const double* P, double weight,
                       double a_ref, PlasticStress& st) {
  const int sy = g.nx + 2;
  const double wdy = weight * g.dy, half_cell = 0.5 * wdy;
  double *ob = st.overburden.data(), *wt = st.weight.data(), *bear = st.bearing.data();
  double *lx = st.layer_x.data(), *ly = st.layer_y.data();
  for (int i = 0; i < g.nx + 2; ++i) {
    const int k = i + (g.ny + 1) * sy;
    ob[k] = wt[k] = bear[k] = 0.0;
  }
  for (int j = g.ny; j >= 0; --j) {
    // The bottom face's pressure: the mean of the cells on either side; on the floor (whose ghost
    // row copies the bottom row's pressure) the profile of the two lowest cells continued, and
    // none for the ghost row itself.
    const double w_below = j > 1 ? 0.5 : 0.0, w_self = j > 1 ? 0.5 : (j == 1 ? 1.5 : 1.0);
    const double w_above = j == 1 ? -0.5 : 0.0;
    const int below = j > 0 ? sy : 0;
    const bool floor_row = j <= 1;
#pragma omp simd
    for (int k = j * sy; k < (j + 1) * sy; ++k) {
      // Terzaghi's effective stress: the gas's pressure drop across the cell, face to face,
      // carries that much of the weight (all of it in a bed blown at U*). The top face of a
      // column's touching grains has the gas above's pressure: no drag bends the profile above
      // the surface.
      const double p_bottom = w_below * P[k - below] + w_self * P[k] + w_above * P[k + sy];
      const double p_top = a2[k + sy] >= kOverburdenPacking ? 0.5 * (P[k] + P[k + sy]) : P[k + sy];
      const double carried = ob[k + sy] + wdy * a2[k] - (p_bottom - p_top);
      ob[k] = a2[k] >= kOverburdenPacking ? std::max(0.0, carried) : 0.0;
      wt[k] = a2[k] >= kOverburdenPacking ? wt[k + sy] + wdy * a2[k] : 0.0;
      // Bearing: 2 for the skeleton itself, 1 for a partly filled cell at the surface (no
      // skeleton above it) resting on the skeleton or on the floor (the bottom row; the ghost
      // row counts as the floor), 0 for the rest: a loose cell under the skeleton is a void.
      const double skeleton = kSkeletonPacking * a_ref;
      const bool on_skeleton = floor_row | (a2[k - below] >= skeleton);
      const bool surface = (a2[k] >= kOverburdenPacking) & (a2[k + sy] < skeleton) & on_skeleton;
      bear[k] = a2[k] >= skeleton ? 2.0 : (surface ? 1.0 : 0.0);
    }
    // The surface layer's pressure on the faces of this row and those above it (the cap's
    // overburden of each face), where both cells bear, one of them partly filled, and the face
    // is looser than the poured packing.
    auto layer = [&](int k, int n, double ob_face) {
      const double pair = bear[k] * bear[n];  // 1 or 2
      const bool on = (0.5 * (a2[k] + a2[n]) < a_ref) & (pair > 0.5) & (pair < 3.0);
      return on ? surface_layer_pressure(ob_face) : 0.0;
    };
#pragma omp simd
    for (int k = j * sy; k < (j + 1) * sy - 1; ++k)
      lx[k] =
          layer(k, k + 1, std::min(ob[k] - half_cell * a2[k], ob[k + 1] - half_cell * a2[k + 1]));
#pragma omp simd
    for (int k = j * sy; k < (j + 1) * sy; ++k)
      ly[k] = layer(k, k + sy, ob[k] > 0.0 ? ob[k + sy] : 0.0);
  }
}

// Deviatoric: whether the deviatoric part is formed. Frictional: physics.friction mohr_coulomb,
// the mean stress at least the Johnson-Jackson pressure and the deviator the stored plastic one
// (fr), instead of the seed's elastic stress on h2 with its cap. IntegerExponents: the
// Johnson-Jackson exponents are n = 2, p = 5 (frictional_pressure<true>).
template <bool Deviatoric, bool Frictional, bool IntegerExponents = false>
void effective_stress_impl(const Grid& g, const Material& m, const SolidState& s, const Field& p,
                           double p_ref, TwoFluidWork& w, const unsigned char* grains, int threads,
                           const FrictionStep* fr) {
  const int sy = g.nx + 2;
  const double *a2 = w.a2s.data(), *hx = s.hx.data(), *hy = s.hy.data(), *T2 = s.T.data();
  const double* P = p.data();
  const double idx = 1.0 / g.dx, idy = 1.0 / g.dy;
  const double kvol = m.lambda_f + m.mu_f;  // plane-strain bulk modulus
  const double mu = m.mu_f, th = m.theta_f, thermal = m.theta_f * m.bulk_f * m.beta_T;
  const double a_ref = m.alpha_ref, friction = m.sin_friction;
  const FrictionalPressure fp = Frictional ? fr->pressure : FrictionalPressure{};
  // The seed's mean stress (1.24) at packing a and the face's gas pressure and temperature
  // differences, and the frictional pressure of the contacts on top of it (constant above the
  // poured packing, so that Hooke's law alone sets the stiffness there).
  auto mean_stress = [&](double a, double a_eff, double dp, double dT) {
    const double hooke = a * std::min(0.0, kvol * (a_ref / a_eff - 1.0) + th * dp - thermal * dT);
    if constexpr (Frictional) return hooke - frictional_pressure<IntegerExponents>(fp, a);
    return hooke;
  };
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
      s2[k] = mean_stress(a2[k], a, P[k] - p_ref, T2[k] - m.T0) + rep[k];
    }
  });
  // The stored plastic deviator and the increment's field (Frictional only).
  double *pdx = nullptr, *psx = nullptr, *pdy = nullptr, *psy = nullptr;
  const double *qx = hx, *qy = hy;
  double q_scale = 1.0;
  bool commit = false;
  if constexpr (Deviatoric && Frictional) {
    pdx = fr->stress->dev_x.data();
    psx = fr->stress->shear_x.data();
    pdy = fr->stress->dev_y.data();
    psy = fr->stress->shear_y.data();
    qx = fr->qx->data();
    qy = fr->qy->data();
    q_scale = fr->scale;
    commit = fr->commit;
  }
  // The overburden of every cell (column_overburden); none for the initial state's elastic
  // stress (weight 0), so that the cap is Hooke's alone.
  const double *over = nullptr, *lay_x = nullptr, *lay_y = nullptr;
  double half_cell = 0.0;
  if constexpr (Deviatoric && Frictional) {
    PlasticStress& st = *fr->stress;
    if (fr->weight > 0.0) {
      column_overburden(g, a2, P, fr->weight, a_ref, st);
    } else {
      st.overburden.setZero();
      st.layer_x.setZero();
      st.layer_y.setZero();
    }
    over = st.overburden.data();
    lay_x = st.layer_x.data();
    lay_y = st.layer_y.data();
    half_cell = 0.5 * fr->weight * g.dy;
  }
  // Stress at the face between k and n, branch-free so that a row of faces runs on vectors.
  auto face = [&](int k, int n, bool xface, double& sxx, double& syy, double& sxy)
      __attribute__((always_inline)) {
    const double a2f = 0.5 * (a2[k] + a2[n]);
    const bool none = a2f <= 0.0;
    const double pf = 0.5 * (P[k] + P[n]) - p_ref;
    const double dT = 0.5 * (T2[k] + T2[n]) - m.T0;
    // Between bearing cells a loose face carries the surface layer's pressure (column_overburden);
    // the cap's pressure -mean below is then at least it.
    double p_layer = 0.0;
    if constexpr (Deviatoric && Frictional) p_layer = (xface ? lay_x : lay_y)[k];
    const double mean_skeleton = mean_stress(a2f, a2f, pf, dT) + 0.5 * (rep[k] + rep[n]);
    const double mean =
        Deviatoric && Frictional ? std::min(mean_skeleton, -p_layer) : mean_skeleton;
    double dxx = 0.0, dxy = 0.0;
    if constexpr (Deviatoric) {
      double diff, gxy;
      face_strain(qx, qy, idx, idy, sy, k, n, xface, diff, gxy);
      double ex = a2f * mu * diff;  // s_xx - s_mean = 2 mu (e_xx - e_mm / 2)
      double ey = a2f * mu * gxy;
      if constexpr (Frictional) {
        double* sd = xface ? pdx : pdy;
        double* ss = xface ? psx : psy;
        ex = sd[k] + q_scale * ex;
        ey = ss[k] + q_scale * ey;
        // The cap's pressure: on a face looser than the poured packing, where Hooke's branch
        // carries nothing, at least the overburden of the face if both its cells hold touching
        // grains (y faces: the upper cell's; x faces: the smaller of the two cells' at
        // mid-height). A denser face keeps Hooke's pressure, which knows what the gas carries.
        double pcap = -mean;
        const double ob = xface ? std::min(over[k] - half_cell * a2[k], over[n] - half_cell * a2[n])
                                : (over[k] > 0.0 ? over[n] : 0.0);
        pcap = std::max(pcap, a2f < a_ref ? active_mean_stress(ob, friction) : 0.0);
        // Already true through -mean, but without it GCC 12 leaves the hottest row loop scalar
        // (the stress stage at 11 % of a paper-fig2 run against under 7 %, `perf record`).
        pcap = std::max(pcap, p_layer);
        radial_return(ex, ey, friction * pcap);
        ex = none ? 0.0 : ex;
        ey = none ? 0.0 : ey;
        if (commit) {
          sd[k] = ex;
          ss[k] = ey;
        }
        dxx = ex;
        dxy = ey;
      } else {
        const double dev = std::sqrt(ex * ex + ey * ey), cap = -friction * mean;
        const double scale = dev > 0.0 ? cap / dev : 0.0;
        const bool capped = dev > cap;
        dxx = capped ? ex * scale : ex;
        dxy = capped ? ey * scale : ey;
      }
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
                      int threads, const FrictionStep* friction) {
  if (friction) {
    auto run = [&]<bool Integer>() {
      if (deviatoric) {
        effective_stress_impl<true, true, Integer>(g, m, s, p, p_ref, w, grains, threads, friction);
      } else {
        effective_stress_impl<false, true, Integer>(g, m, s, p, p_ref, w, grains, threads,
                                                    friction);
      }
    };
    if (johnson_jackson_exponents(friction->pressure)) {
      run.template operator()<true>();
    } else {
      run.template operator()<false>();
    }
  } else if (deviatoric) {
    effective_stress_impl<true, false>(g, m, s, p, p_ref, w, grains, threads, nullptr);
  } else {
    effective_stress_impl<false, false>(g, m, s, p, p_ref, w, grains, threads, nullptr);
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
                    TwoFluidWork& w, const unsigned char* grains, int threads, bool frictional,
                    bool floor) {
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
    // With friction only loose grains moving toward the packed side land on it.
    const bool lands = !frictional || (pk ? vel[n] < 0.0 : vel[k] > 0.0);
    const bool hit = pk != pn && closing > 0.0 && loose >= kNoGrains && lands;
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
  if (!(frictional && floor)) return;
  // Loose grains reaching the floor land on it in the same way (the floor is the packed side).
  for (int k = 1 + sy; k <= g.nx + sy; ++k) {
    const double a = a2[k];
    const bool hit = a < packed && a >= kNoGrains && v[k] < 0.0;
    syy_y[k - sy] += hit ? a * rho * v[k] * g.dy / dt : 0.0;
  }
}

}  // namespace pinblast
