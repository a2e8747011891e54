// The continuum's time-step limits: the Courant condition on the fastest signal of the mixture,
// the gas's sound speed plus its speed and, where a cell holds grains, the solid's signal speed
// (the skeleton's longitudinal wave speed sqrt((lambda_f + 2 mu_f) / rho2^0) of (1.26), or none
// for particles, whose speed alone limits the step) plus theirs; and after a charge fires, the
// bound on the gas's pressure-driven acceleration of (1.3).
#pragma once

#include <algorithm>
#include <cmath>

#include "sim/continuum/two_fluid_state.hpp"

namespace pinblast {

// Fastest signal of a cell: the gas's sound speed plus its speed, and where the cell holds
// grains the solid's signal speed cs plus theirs.
inline double signal_speed(double gamma, double cs, double a2, double p, double rho, double u1,
                           double v1, double u2, double v2) {
  const double a1 = 1.0 - a2;
  const double a = std::sqrt(gamma * p * a1 / rho);
  const double s1 = a + norm(u1, v1);
  const double s2 = a2 > kNoGrains ? cs + norm(u2, v2) : 0.0;
  return std::max(s1, s2);
}

// The fastest signal of the state's interior cells.
double signal_speed_max(const Grid& g, double gamma, double cs, const TwoFluidState& s,
                        int threads);

// The longest step for which the face velocity the gas's pressure gradient can produce crosses at
// most half a cell of size h (min of dx, dy).
double pressure_step_limit(const Grid& g, const TwoFluidState& s, double h, int threads);

}  // namespace pinblast
