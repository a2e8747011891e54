// References for the particle tests, not run by the particle model: the gradient of the gather's
// bilinear interpolant.
#pragma once

#include "sim/core/grid.hpp"
#include "sim/particles/remap.hpp"

namespace pinblast::testing {

// Gradient of the gather's bilinear interpolant (exact for a linear field), without the sides'
// folds. Across a column of centres the interpolant's slope jumps; exactly at a centre
// (w_next = 0) the mean of the two sides, the central difference, is taken so that mirroring the
// field negates the gradient bit for bit.
inline double gather_ddx(const Field& f, const CellWeights& w, double dx) {
  const auto slope = [&](int j) {
    if (w.x.w_next == 0.0) return (f(w.x.own + 1, j) - f(w.x.own - 1, j)) * (0.5 / dx);
    const double s = w.x.next > w.x.own ? 1.0 : -1.0;
    return s * (f(w.x.next, j) - f(w.x.own, j)) / dx;
  };
  return w.y.w_own * slope(w.y.own) + w.y.w_next * slope(w.y.next);
}

inline double gather_ddy(const Field& f, const CellWeights& w, double dy) {
  const auto slope = [&](int i) {
    if (w.y.w_next == 0.0) return (f(i, w.y.own + 1) - f(i, w.y.own - 1)) * (0.5 / dy);
    const double s = w.y.next > w.y.own ? 1.0 : -1.0;
    return s * (f(i, w.y.next) - f(i, w.y.own)) / dy;
  };
  return w.x.w_own * slope(w.x.own) + w.x.w_next * slope(w.x.next);
}

}  // namespace pinblast::testing
