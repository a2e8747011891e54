// Small inline kernels of the method of large particles shared by every phase: the
// fictitious-cell fill of one side, and the Lagrangian-stage face transport (donor cell, optionally
// with a minmod-limited slope). Each is written so that mirroring the grid or exchanging x and y
// maps its floating-point operations onto the same operations: the schemes built on them are
// symmetric bit for bit.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sim/core/grid.hpp"
#include "sim/core/row_loops.hpp"

namespace pinblast {

// Fill the fictitious cells of one side from the adjacent interior cells; `sign` -1 mirrors (a
// wall's normal velocity or displacement).
inline void fill_x_side(Field& f, int ghost, int inner, double sign) {
  for (int j = 0; j < f.cols(); ++j) f(ghost, j) = sign * f(inner, j);
}
inline void fill_y_side(Field& f, int ghost, int inner, double sign) {
  for (int i = 0; i < f.rows(); ++i) f(i, ghost) = sign * f(i, inner);
}

// Branch-free and odd: minmod(-a, -b) = -minmod(a, b) exactly.
inline double minmod(double a, double b) {
  return 0.5 * (std::copysign(1.0, a) + std::copysign(1.0, b)) * std::min(std::abs(a), std::abs(b));
}

// Value carried across the face from the donor cell u towards the acceptor u + st (st = +-s, s the
// stride of the direction): the donor's, plus for Limited its minmod-limited slope over the part
// of the cell the material crosses in dt, weighted by wgt = (1 - |c|) / 2, c = uf dt / h the face
// Courant number. With the donor k (uf > 0, st = s) this is q_k + (1 - c)/2 minmod(q_k - q_{k-s},
// q_n - q_k); with the donor n = k + s (st = -s) the oddness of minmod makes it exactly
// q_n - (1 + c)/2 minmod(q_n - q_k, q_{n+s} - q_n).
template <bool Limited>
inline double donor_value(const double* q, int u, int st, double wgt) {
  if constexpr (!Limited) {
    return q[u];
  } else {
    return q[u] + wgt * minmod(q[u] - q[u - st], q[u + st] - q[u]);
  }
}

// Lagrangian stage at one face: the amount of a density (mass, or solid volume fraction) that
// crosses the face between k and k + s in dt with face velocity uf, per unit cell volume, and the
// carried specific quantities that go with it.
template <bool Limited, std::size_t N>
inline void face_transport(const double* density, const std::array<const double*, N>& carried,
                           double uf, int k, int s, double dt_over_h, double* f_density,
                           const std::array<double*, N>& f_carried) {
  const double c = uf * dt_over_h;
  const bool forward = uf > 0.0;
  const int u = forward ? k : k + s;
  const int st = forward ? s : -s;
  const double wgt = 0.5 * (1.0 - std::abs(c));
  const double m = donor_value<Limited>(density, u, st, wgt) * c;
  f_density[k] = m;
  for (std::size_t q = 0; q < N; ++q)
    f_carried[q][k] = m * donor_value<Limited>(carried[q], u, st, wgt);
}

// Face velocity of the classical method: the mean of the two cells' Eulerian-stage velocities.
struct MeanFaceVelocity {
  const double* vel;
  double operator()(int k, int s) const { return 0.5 * (vel[k] + vel[k + s]); }
};

// Face transport over the whole grid: x faces i+1/2 (i = 0..nx) of rows 1..ny, and y faces j+1/2
// (j = 0..ny) of columns 1..nx, face i+1/2 stored at cell i; ux(k, 1) and vy(k, sy) give the face
// velocities. Boundary faces take donor values: the fictitious cell has no neighbour beyond it to
// form a slope.
template <bool Limited, std::size_t N, class FaceU, class FaceV>
void transport_fluxes(const Grid& g, const double* density, const std::array<const double*, N>& q,
                      const FaceU& ux, const FaceV& vy, double dt, double* fdx,
                      const std::array<double*, N>& fqx, double* fdy,
                      const std::array<double*, N>& fqy, int threads) {
  const int sy = g.nx + 2;
  const double cx = dt / g.dx, cy = dt / g.dy;
  for_rows(g, threads, [&](int j) {
    const int row = j * sy;
    face_transport<false, N>(density, q, ux(row, 1), row, 1, cx, fdx, fqx);
    if constexpr (Limited) {
      // The limited slope of each cell of the row, once per quantity and on vectors: the value
      // from the donor u towards u + st is then q_u + wgt sl_u for st = +1 and, minmod being odd,
      // q_u + wgt (-sl_u) for st = -1, as donor_value forms it.
      thread_local std::vector<double> buf;
      const int w = g.nx + 2;
      buf.resize((N + 1) * static_cast<std::size_t>(w));
      for (std::size_t d = 0; d <= N; ++d) {
        const double* f = (d == 0 ? density : q[d - 1]) + row;
        double* sl = buf.data() + d * w;
#pragma omp simd
        for (int i = 1; i <= g.nx; ++i) sl[i] = minmod(f[i] - f[i - 1], f[i + 1] - f[i]);
      }
      // Both donors' values are formed and the face's one kept, so that the row runs on vectors.
      const double* sl0 = buf.data();
#pragma omp simd
      for (int i = 1; i < g.nx; ++i) {
        const int k = row + i;
        const double uf = ux(k, 1);
        const double c = uf * cx;
        const bool forward = uf > 0.0;
        const double wgt = 0.5 * (1.0 - std::abs(c));
        const double m_f = (density[k] + wgt * sl0[i]) * c;
        const double m_b = (density[k + 1] + wgt * -sl0[i + 1]) * c;
        const double m = forward ? m_f : m_b;
        fdx[k] = m;
        for (std::size_t d = 0; d < N; ++d) {
          const double* sl = buf.data() + (d + 1) * w;
          const double v_f = q[d][k] + wgt * sl[i];
          const double v_b = q[d][k + 1] + wgt * -sl[i + 1];
          fqx[d][k] = m * (forward ? v_f : v_b);
        }
      }
    } else {
      for (int i = 1; i < g.nx; ++i) {
        face_transport<false, N>(density, q, ux(row + i, 1), row + i, 1, cx, fdx, fqx);
      }
    }
    face_transport<false, N>(density, q, ux(row + g.nx, 1), row + g.nx, 1, cx, fdx, fqx);
  });
  // The y faces j+1/2 of a row, on vectors. For the limited values the slopes come first, once per
  // quantity, in donor_value's operations for either donor (k = the cell below the face, n above):
  // sl_f = minmod(q_k - q_{k-s}, q_n - q_k), sl_b = minmod(q_n - q_{n+s}, q_k - q_n); each face
  // then forms both donors' values and keeps its donor's.
  for_each_row(0, g.ny, threads, [&](int j) {
    const int first = 1 + j * sy;
    const bool limited = Limited && j > 0 && j < g.ny;
    thread_local std::vector<double> buf;
    buf.resize(limited ? 2 * (N + 1) * static_cast<std::size_t>(g.nx) : 0);
    for (std::size_t d = 0; limited && d <= N; ++d) {
      const double* f = (d == 0 ? density : q[d - 1]) + first;
      double *sl_f = buf.data() + 2 * d * g.nx, *sl_b = sl_f + g.nx;
#pragma omp simd
      for (int i = 0; i < g.nx; ++i) {
        const double qk = f[i], qn = f[i + sy];
        sl_f[i] = minmod(qk - f[i - sy], qn - qk);
        sl_b[i] = minmod(qn - f[i + 2 * sy], qk - qn);
      }
    }
    const double* slopes = buf.data();
    auto faces = [&]<bool L>() {
      // Local copies: the compiler cannot tell that the captured pointers stay put while the loop
      // stores, and would not vectorise.
      const int k0 = first, nx = g.nx, s = sy;
      const double c_y = cy;
      const double *rho = density, *sl0 = slopes;
      const std::array<const double*, N> qs = q;
      const std::array<double*, N> fq = fqy;
      double* fd = fdy;
      const FaceV face_v = vy;
#pragma omp simd
      for (int i = 0; i < nx; ++i) {
        const int k = k0 + i, n = k + s;
        const double uf = face_v(k, s);
        const double c = uf * c_y;
        const bool forward = uf > 0.0;
        const double wgt = 0.5 * (1.0 - std::abs(c));
        auto value = [&](const double* f, std::size_t d) {
          if constexpr (L) {
            const double* sl = sl0 + 2 * d * nx;
            const double v_f = f[k] + wgt * sl[i], v_b = f[n] + wgt * sl[nx + i];
            return forward ? v_f : v_b;
          } else {
            return forward ? f[k] : f[n];
          }
        };
        const double m = value(rho, 0) * c;
        fd[k] = m;
        for (std::size_t d = 0; d < N; ++d) fq[d][k] = m * value(qs[d], d + 1);
      }
    };
    if (limited) {
      faces.template operator()<true>();
    } else {
      faces.template operator()<false>();
    }
  });
}

// Net inflow into cell k of a face-flux pair (x fluxes fx, y fluxes fy, stride sy): each
// direction's difference first, then their sum, so that mirroring and x<->y exchange are exact.
inline double net_inflow(const double* fx, const double* fy, int k, int sy) {
  return (fx[k - 1] - fx[k]) + (fy[k - sy] - fy[k]);
}

}  // namespace pinblast
