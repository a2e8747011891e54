// Forces of the gas on one particle of the particle model (the seed's section 2), from the gas
// state at the particle's position (remap.hpp gathers it), and the particle's velocity update.
//
//   M dV2/dt = F_mu + F_A + F_m + F_G
//   F_mu = beta V_p (V1 - V2),  beta = K(alpha2, rho1^0, |w|) / alpha2     drag (1.6)-(1.10)
//   F_A  = -V_p grad P                                                     Archimedes (2.1)
//   F_m  = m_a (dV1/dt - dV2/dt),  m_a = chi alpha1 rho1^0 V_p              added mass (2.2)
//   F_G  = M g                                                              gravity
//   V_p = M / rho2^0, the volume of the particle's grains; w = V2 - V1; K of continuum/drag.hpp.
//
// Which radius enters the drag. A particle is a cell-sized lump of grains (R = [3 V_calc
// (1 - alpha1)/(4 pi)]^(1/3), 7.5 mm at 80 x 50), not a grain: the gas flows through it past
// each of its n_g = V_p / (pi d^3 / 6) grains of diameter d (LayerSpec::grain_diameter_m). The
// lump's drag is n_g times a grain's, and the grain radius a = d/2 enters Re, C_mu and (1.10); R
// is for collisions only. With R the lump would feel R/a (15) times less drag per unit mass in the
// quadratic regime and (R/a)^2 less in the Stokes regime, and it would fall like a stone. Written
// through the continuum's K (F = K w per unit volume = alpha1 n F_p), the lumps in a cell whose
// solid fraction is alpha2 together feel sum(beta V_p w) / V_calc = K w: the friction of the
// continuum, with its factor alpha1 (the buoyancy is F_A, kept apart), its Re* in the dilute law
// and its blend. So the particle model and the continuum agree. A lone lump (alpha2 -> 0) falls at
// a single grain's terminal velocity, because n_g multiplies its drag and its weight alike.
//
// Corrections of the seed:
// * (2.1) as printed, V rho1^0 (dV1/dt - g1), is the Archimedes force only in a pure gas that obeys
//   Euler's equation rho1^0 (dV1/dt - g) = -grad P. For a gas at rest it is the buoyancy. In the
//   mixture, where the gas is also driven by drag, it is the pressure on the grains' surface,
//   -V_p grad P. That is the continuum's -alpha2 grad P.
// * (2.2) is a force per unit volume of the mixture (alpha2 its solid fraction). Per particle
//   alpha2 becomes V_p: m_a = chi alpha1 rho1^0 V_p, the continuum's chi alpha2 rho1 per unit
//   volume. In a dilute suspension (alpha1 -> 1) it is the single sphere's chi rho1^0 V.
// * F_G = rho2 g W2 reads rho2 as the true density rho2^0 and W2 as V_p: F_G = M g.
//
// Velocity update over dt (advance_particle_velocity). It is semi-implicit: the gas state at the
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
#include "sim/core/scene.hpp"

namespace pinblast {

// Constants of the particle forces, taken from the scene once.
struct ParticleForceConstants {
  double rho_grain;   // rho2^0
  double d;           // grain diameter: enters Re and the per-grain drag (not the lump's radius)
  double mu;          // gas viscosity
  double chi;         // added-mass coefficient chi_m (0: added mass off)
  Eigen::Vector2d g;  // gravity, (0, -g)
};

inline ParticleForceConstants particle_force_constants(const Scene& s) {
  return {s.layer.grain_density_kg_m3, s.layer.grain_diameter_m, s.gas.mu_pa_s,
          s.physics.added_mass ? s.physics.added_mass_coefficient : 0.0,
          Eigen::Vector2d(0.0, -s.physics.gravity_m_s2)};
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

struct ParticleUpdate {
  Eigen::Vector2d velocity;      // V2 at the end of the step
  Eigen::Vector2d gas_momentum;  // given to the gas over the step, -dt (F_mu + F_A + F_m), kg m/s
};

// mass > 0, dt >= 0.
template <DragLaw Law>
inline ParticleUpdate advance_particle_velocity(const ParticleForceConstants& c,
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

}  // namespace pinblast
