// Forces of the gas on the particles of the particle model (the seed's section 2), and the
// particles' velocity stage, which applies them per cell.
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
// The velocity stage. The forces act on the parts of a lump in each cell (remap.hpp), implicitly:
// the continuum's velocity stage (two_fluid.hpp) solves drag and added mass implicitly with the
// pressure (-alpha2 grad P: F_A) and gravity explicit, one 2x2 solve per cell, and gives the cell's
// solid the change dV2 with the gas's reaction. Then each part of a particle receives its cell's
// dV2, and its deviation from the cell's mean velocity V2c relaxes under the same implicit drag
// (cell_velocity_update per cell, advance_particle_velocity per particle),
//
//   f = (rho2 + m) / (rho2 + m + dt K),   rho2 = alpha2 rho2^0, m = chi alpha2 rho1 (added mass)
//   V2' = V2 + sum over the parts of w [dV2 + (f - 1)(V2 - V2c)]
//
// The cell's momentum changes by exactly M_cell dV2 (sum of m_k w (V2_k - V2c) = 0 for the
// deposit's V2c), the reaction the gas received, so gas and particles exchange momentum to
// round-off. f is in (0, 1] at any dt: the deviations shrink and never change sign. Their kinetic
// energy, (sum m |V2|^2 - M_cell |V2c|^2) / 2, drops by f^2, and the rest heats the gas. Outside
// the domain (the fictitious cells beyond an open side) and in a cell the continuum's velocity
// stage treats as gas alone, a part falls freely. For a single lump in a frozen gas, the reference
// update that the unit tests solve exactly is tests/particle_lump.hpp.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "sim/continuum/drag.hpp"
#include "sim/continuum/two_fluid.hpp"
#include "sim/core/scene.hpp"
#include "sim/particles/remap.hpp"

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

// Per cell, ghost cells included: the solid's velocity change over the step and the deviations'
// relaxation factor f.
struct CellVelocityUpdate {
  Field du, dv, relax;
  explicit CellVelocityUpdate(const Grid& g)
      : du(g.make_field()), dv(g.make_field()), relax(g.make_field()) {}
};

// before: the state at the start of the step, its solid the deposit dep; u2, v2: the solid's cell
// velocities after the continuum's velocity stage. Fills out and adds the deviations' lost kinetic
// energy to the gas energy source src (J/m3 over dt).
template <DragLaw Law>
inline void cell_velocity_update(const Grid& g, const ParticleForceConstants& c, double dt,
                                 const TwoFluidState& before, const Field& u2, const Field& v2,
                                 const ParticleDeposit& dep, CellVelocityUpdate& out, Field& src) {
  const GasState& gs = before.gas;
  const SolidState& ss = before.solid;
  const double per_volume = 1.0 / g.cell_volume();
  out.du.setZero();
  out.dv.setConstant(dt * c.g.y());
  out.relax.setOnes();
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double a2 = ss.alpha(i, j);
      if (a2 < kNoGrains) continue;
      out.du(i, j) = u2(i, j) - ss.u(i, j);
      out.dv(i, j) = v2(i, j) - ss.v(i, j);
      const double a1 = 1.0 - a2, r1 = gs.rho(i, j);
      const double slip = std::sqrt((gs.u(i, j) - ss.u(i, j)) * (gs.u(i, j) - ss.u(i, j)) +
                                    (gs.v(i, j) - ss.v(i, j)) * (gs.v(i, j) - ss.v(i, j)));
      const double K = drag_coefficient<Law>({a2, r1 / a1, slip, c.mu, c.d});
      const double inertia = a2 * c.rho_grain + c.chi * a2 * r1;
      const double f = inertia / (inertia + dt * K);
      out.relax(i, j) = f;
      const double M = dep.mass(i, j);
      const double dev =
          std::max(0.0, dep.ke(i, j) - M * (ss.u(i, j) * ss.u(i, j) + ss.v(i, j) * ss.v(i, j)));
      src(i, j) += 0.5 * (1.0 - f * f) * dev * per_volume;
    }
  }
}

// One particle's velocity (u, v) over the step; uc, vc: the cells' mean solid velocity at the start
// of the step (read only where relax < 1, cells with grains, so the fictitious cells' boundary
// values never enter). Parts: a cellular lump's PartWeights or a particle-in-cell NearestCell.
template <class Parts>
inline void advance_particle_velocity(const Parts& parts, const CellVelocityUpdate& c,
                                      const Field& uc, const Field& vc, double& u, double& v) {
  const double u0 = u, v0 = v;
  u = u0 + gather(parts, [&](int i, int j) {
        return c.du(i, j) + (c.relax(i, j) - 1.0) * (u0 - uc(i, j));
      });
  v = v0 + gather(parts, [&](int i, int j) {
        return c.dv(i, j) + (c.relax(i, j) - 1.0) * (v0 - vc(i, j));
      });
}

}  // namespace pinblast
