// References for the particle tests, not run by the particle model: the gradient of the gather's
// bilinear interpolant, and the forces on a single lump in a frozen gas with its exact implicit
// velocity update (the equations of sim/particles/forces.hpp, per particle).
//
// Velocity update over dt (advance_lump_velocity). It is semi-implicit: the gas state at the
// particle is frozen, and the drag and the particle's added inertia are implicit (backward Euler):
//   (M + m_a)(V2' - V2) = dt [beta(|w'|) V_p (V1 - V2') + G],   G = F_A + m_a dV1/dt + M g.
// With w' = V2' - V1 this is w' (m + dt V_p beta(|w'|)) = R = dt G + m (V2 - V1), m = M + m_a. So
// w' is parallel to R, and its magnitude s solves s (m + dt V_p beta(s)) = |R|. The left side is
// increasing and convex in s for every regime and blend (s beta(s) sums s, s^1.5 and s^2 terms
// with non-negative coefficients). Newton's method from s0 = |R| / (m + dt V_p beta(0)), which lies
// at or above the root, with a forward-difference slope (never below the true slope of a convex
// function) decreases monotonically to the root. The step is stable at any dt and does not
// overshoot the gas velocity. At dt -> infinity one step gives the steady slip, the terminal
// velocity.
//
// The gas receives -dt (F_mu + F_A + F_m), the reaction of every interphase force, so that
// M (V2' - V2) + gas momentum = dt M g exactly. This is the seed's F_s in its gas equations, which
// carry the whole grad P: the reaction of F_A turns it into the continuum's -alpha1 grad P. A gas
// step that carries -alpha1 grad P itself must leave the F_A part (-dt archimedes_force) out.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "sim/continuum/drag.hpp"
#include "sim/core/grid.hpp"
#include "sim/particles/forces.hpp"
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

// The gas as a particle sees it, gathered at its position.
struct GasAtParticle {
  Eigen::Vector2d velocity;      // V1
  Eigen::Vector2d acceleration;  // dV1/dt following the gas, for the added mass (zero if unknown)
  Eigen::Vector2d grad_p;        // grad P
  double rho;                    // rho1^0, the gas's material density
  double alpha2;                 // solid fraction at the particle (< 1)
};

// Below this solid fraction beta is taken at it. K / alpha2 is regular as alpha2 -> 0, but
// evaluating it there directly would give 0/0. At 1e-12 the limit is reached to 1e-8 relative
// (through b alpha2^(2/3) of Re*).
inline constexpr double kLoneParticleAlpha2 = 1e-12;

// beta = K / alpha2: the drag on a lump per unit volume of its grains per unit slip, kg/(m3 s).
template <DragLaw Law>
inline double drag_rate(const ParticleForceConstants& c, double alpha2, double rho_gas,
                        double slip) {
  const double a2 = std::max(alpha2, kLoneParticleAlpha2);
  return drag_coefficient<Law>({a2, rho_gas, slip, c.mu, c.d}) / a2;
}

inline double grain_volume(const ParticleForceConstants& c, double mass) {
  return mass / c.rho_grain;
}

template <DragLaw Law>
inline Eigen::Vector2d drag_force(const ParticleForceConstants& c, const GasAtParticle& gas,
                                  double mass, const Eigen::Vector2d& v2) {
  const Eigen::Vector2d w = v2 - gas.velocity;
  return -drag_rate<Law>(c, gas.alpha2, gas.rho, w.norm()) * grain_volume(c, mass) * w;
}

inline Eigen::Vector2d archimedes_force(const ParticleForceConstants& c, const GasAtParticle& gas,
                                        double mass) {
  return -grain_volume(c, mass) * gas.grad_p;
}

// m_a of (2.2) per particle.
inline double added_mass(const ParticleForceConstants& c, const GasAtParticle& gas, double mass) {
  return c.chi * (1.0 - gas.alpha2) * gas.rho * grain_volume(c, mass);
}

// Magnitude s of the end-of-step slip: the root of s (m + vp_dt beta(s)) = r (see the top).
template <DragLaw Law>
inline double implicit_slip(const ParticleForceConstants& c, const GasAtParticle& gas, double m,
                            double vp_dt, double r) {
  const auto h = [&](double s) {
    return s * (m + vp_dt * drag_rate<Law>(c, gas.alpha2, gas.rho, s)) - r;
  };
  double s = r / (m + vp_dt * drag_rate<Law>(c, gas.alpha2, gas.rho, 0.0));
  // Each pass about halves the distance to the root or better (the left side grows no faster than
  // s^2), so the cap is reached only if the inputs are not finite.
  for (int pass = 0; pass < 200; ++pass) {
    const double hs = h(s);
    if (!(hs > 0.0)) break;  // at the root to round-off (hs > 0 also means s > 0)
    const double ds = 1e-7 * s;
    const double dh = h(s + ds) - hs;
    if (!(dh > 0.0)) break;
    const double next = s - hs * ds / dh;
    if (!(next < s)) break;  // no further decrease: converged
    s = std::max(next, 0.0);
  }
  return s;
}

struct LumpUpdate {
  Eigen::Vector2d velocity;      // V2 at the end of the step
  Eigen::Vector2d gas_momentum;  // given to the gas over the step, -dt (F_mu + F_A + F_m), kg m/s
};

// mass > 0, dt >= 0.
template <DragLaw Law>
inline LumpUpdate advance_lump_velocity(const ParticleForceConstants& c,
                                                const GasAtParticle& gas, double mass,
                                                const Eigen::Vector2d& v2, double dt) {
  const double vp_dt = grain_volume(c, mass) * dt;
  const double ma = added_mass(c, gas, mass);
  const double m = mass + ma;
  const Eigen::Vector2d f_a = archimedes_force(c, gas, mass);
  const Eigen::Vector2d r =
      dt * (f_a + ma * gas.acceleration + mass * c.g) + m * (v2 - gas.velocity);
  const double beta =
      drag_rate<Law>(c, gas.alpha2, gas.rho, implicit_slip<Law>(c, gas, m, vp_dt, r.norm()));
  const Eigen::Vector2d w = r / (m + vp_dt * beta);
  const Eigen::Vector2d v_new = gas.velocity + w;
  const Eigen::Vector2d drag_impulse = -vp_dt * beta * w;
  const Eigen::Vector2d added_mass_impulse = ma * (dt * gas.acceleration - (v_new - v2));
  return {v_new, -(drag_impulse + dt * f_a + added_mass_impulse)};
}

}  // namespace pinblast::testing
