#include "sim/continuum/face_velocities.hpp"

#include "sim/continuum/skeleton_stress.hpp"
#include "sim/core/row_loops.hpp"

namespace pinblast {

namespace {

// Face velocity of the solid: the mean of the two cells', except at the surface of the skeleton.
// Between a packed cell (solid fraction at least half the poured one) and a looser one it is the
// packed cell's: the skeleton's surface moves with its top cell, and grains in flight above it
// neither drag it nor are pushed into it (they land through the impact stress, surface_impact).
// Beside a cell without grains it is the velocity of the cell that has them (a grain-free cell's
// velocity is the gas's, a placeholder: averaged in, the gas blowing out of a bed would drag its
// surface away).
struct SolidFaceVelocity {
  const double* a2;
  const double* vel;
  double packed;
  // Branch-free so that a row of faces runs on vectors.
  double operator()(int k, int s) const {
    const int n = k + s;
    const double vk = vel[k], vn = vel[n], mean = 0.5 * (vk + vn);  // symmetric in k and n
    const bool pk = a2[k] >= packed, pn = a2[n] >= packed;
    const bool empty_k = a2[k] < kNoGrains, empty_n = a2[n] < kNoGrains;
    const double grains_side = empty_k == empty_n ? mean : empty_k ? vn : vk;
    return pk != pn ? (pk ? vk : vn) : grains_side;
  }
};

}  // namespace

void gas_face_pressures(const Grid& g, const GasState& gs, const SolidState& ss, double packed,
                        bool distributor, TwoFluidWork& w, int threads) {
  const int sy = g.nx + 2;
  const double *P = gs.p.data(), *a2 = ss.alpha.data();
  double *pfx = w.pfx.data(), *pfy = w.pfy.data();
  auto face = [&](int k, int n) {
    const bool pk = a2[k] >= packed, pn = a2[n] >= packed;
    const double mean = 0.5 * (P[k] + P[n]);
    return pk == pn ? mean : pk ? P[n] : P[k];
  };
  for_each_row(1, g.ny, threads, [&](int j) {
#pragma omp simd
    for (int k = j * sy; k <= g.nx + j * sy; ++k) pfx[k] = face(k, k + 1);
  });
  for_each_row(0, g.ny, threads, [&](int j) {
#pragma omp simd
    for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) pfy[k] = face(k, k + sy);
  });
  // Through a distributor the gas flows with the pressure gradient of the bed above it: its face
  // takes the bottom cells' pressure continued linearly (the fictitious cell's copy would halve
  // the bottom cell's gradient).
  if (distributor && g.ny > 1) {
    for (int k = 1; k <= g.nx; ++k) pfy[k] = 1.5 * P[k + sy] - 0.5 * P[k + 2 * sy];
  }
}

void gas_face_velocities(const Grid& g, const GasState& gs, const SolidState& ss, TwoFluidWork& w,
                         int threads) {
  const int sy = g.nx + 2;
  const double idx = 1.0 / g.dx, idy = 1.0 / g.dy;
  const double *P = gs.p.data(), *ut = w.u1.data(), *vt = w.v1.data(), *d = w.d1.data();
  const double *gx = w.gpx.data(), *gy = w.gpy.data(), *a2 = ss.alpha.data();
  double *uf = w.uf1.data(), *vf = w.vf1.data(), *ui = w.ui1.data(), *vi = w.vi1.data();
  // The velocity the donor-cell transport reads: the superficial flux over the donor's porosity,
  // so that the donor's bulk density alpha1 rho1^0 carries rho1^0 times the superficial flux.
  auto interstitial = [a2](double q, int k, int n) { return q / (1.0 - a2[q > 0.0 ? k : n]); };
  auto mean = [a2](const double* q, int k, int n) {
    return 0.5 * ((1.0 - a2[k]) * q[k] + (1.0 - a2[n]) * q[n]);
  };
  auto correction = [&](int k, int n, double compact, const double* central) {
    return 0.5 * ((1.0 - a2[k]) * d[k] + (1.0 - a2[n]) * d[n]) *
           (compact - 0.5 * (central[k] + central[n]));
  };
  for_rows(g, threads, [&](int j) {
    const int row = j * sy;
    uf[row] = mean(ut, row, row + 1);
#pragma omp simd
    for (int k = row + 1; k < row + g.nx; ++k) {
      const int n = k + 1;
      uf[k] = mean(ut, k, n) - correction(k, n, (P[n] - P[k]) * idx, gx);
    }
    uf[row + g.nx] = mean(ut, row + g.nx, row + g.nx + 1);
#pragma omp simd
    for (int k = row; k <= row + g.nx; ++k) ui[k] = interstitial(uf[k], k, k + 1);
  });
  for_each_row(0, g.ny, threads, [&](int j) {
    const int first = 1 + j * sy, last = g.nx + j * sy;
    if (j > 0 && j < g.ny) {
#pragma omp simd
      for (int k = first; k <= last; ++k) {
        const int n = k + sy;
        vf[k] = mean(vt, k, n) - correction(k, n, (P[n] - P[k]) * idy, gy);
      }
    } else {
#pragma omp simd
      for (int k = first; k <= last; ++k) vf[k] = mean(vt, k, k + sy);
    }
#pragma omp simd
    for (int k = first; k <= last; ++k) vi[k] = interstitial(vf[k], k, k + sy);
  });
}

void solid_face_velocities(const Grid& g, const SolidState& ss, double coefficient, double packed,
                           TwoFluidWork& w, int threads) {
  const int sy = g.nx + 2;
  const double cx = coefficient / g.dx, cy = coefficient / g.dy;
  const double* a2 = ss.alpha.data();
  const double *d = w.d2.data(), *s = w.s2.data();
  const SolidFaceVelocity fu{a2, w.u2.data(), packed}, fv{a2, w.v2.data(), packed};
  double *uf = w.uf2.data(), *vf = w.vf2.data();
  // The mean stress's odd-even part (odd_even_part: continued linearly past the skeleton, as the
  // stress cut at zero tension above a surface is not a curvature), on the stress's own packing.
  const double* ap = w.a2s.data();
  auto correction = [&](int k, int st, double c) {
    const int n = k + st;
    const bool pk = ap[k] >= packed, pn = ap[n] >= packed;
    const double df = pk && pn ? 0.5 * (d[k] + d[n]) : pk ? d[k] : pn ? d[n] : 0.0;
    return c * df * odd_even_part(s, ap, packed, k, st);
  };
  const unsigned char* grains = w.grain_rows.data();
  for_each_row_balanced(
      1, g.ny, threads, [grains](int j) { return grains[j] != 0; },
      [&](int j) {
        const int row = j * sy;
        uf[row] = fu(row, 1);
        if (grains[j]) {
#pragma omp simd
          for (int k = row + 1; k < row + g.nx; ++k) uf[k] = fu(k, 1) + correction(k, 1, cx);
        } else {
          const double* u = w.u2.data();
#pragma omp simd
          for (int k = row + 1; k < row + g.nx; ++k) uf[k] = 0.5 * (u[k] + u[k + 1]);
        }
        uf[row + g.nx] = fu(row + g.nx, 1);
      });
  auto corrected = [grains, ny = g.ny](int j) {
    return j > 0 && j < ny && (grains[j] || grains[j + 1]);
  };
  for_each_row_balanced(0, g.ny, threads, corrected, [&](int j) {
    const int first = 1 + j * sy, last = g.nx + j * sy;
    if (corrected(j)) {
#pragma omp simd
      for (int k = first; k <= last; ++k) vf[k] = fv(k, sy) + correction(k, sy, cy);
    } else if (j > 0 && j < g.ny) {
      const double* v = w.v2.data();
#pragma omp simd
      for (int k = first; k <= last; ++k) vf[k] = 0.5 * (v[k] + v[k + sy]);
    } else {
#pragma omp simd
      for (int k = first; k <= last; ++k) vf[k] = fv(k, sy);
    }
  });
}

}  // namespace pinblast
