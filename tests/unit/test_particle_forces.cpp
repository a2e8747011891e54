// The particle model's velocity stage (sim/particles/forces.hpp): the particles receive exactly the
// cells' momentum change, their deviations from the cell's mean relax by the lone lump's implicit
// drag factor and the kinetic energy they lose heats the gas. The forces on a lone lump in a frozen
// gas and its exact implicit update (the reference, tests/particle_lump.hpp): it falls at the
// terminal velocity of the seed's drag law, the implicit drag is stable at any dt, a particle of
// the gas's density floats in a hydrostatic gas, and the gas receives the reaction exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <utility>

#include "sim/core/grid.hpp"
#include "sim/particles/forces.hpp"
#include "sim/particles/remap.hpp"
#include "tests/particle_lump.hpp"

namespace pinblast {
namespace {

using Eigen::Vector2d;
using namespace pinblast::testing;

constexpr double kG = 9.81;
constexpr double kMu = 1.7e-5;
constexpr double kD = 1.0e-3;
constexpr double kRhoGrain = 2650.0;
const double kRhoAir = 1.0e5 / (287.0 * 293.0);  // 1 bar, 293 K

ParticleForceConstants quartz() { return {kRhoGrain, kD, kMu, 0.5, Vector2d(0.0, -kG)}; }

// The seed's lump at 80 x 50 on the 1 x 0.5 x 0.02 m tray, porosity 0.3.
constexpr double kLumpMass = 0.7 * kRhoGrain * 0.0125 * 0.01 * 0.02;

// Still air in hydrostatic balance: grad P = rho1^0 g.
GasAtParticle still_air(double alpha2, double rho = kRhoAir) {
  return {Vector2d::Zero(), Vector2d::Zero(), rho * Vector2d(0.0, -kG), rho, alpha2};
}

// The drag coefficient of the seed as printed, (1.6)-(1.9), with Re* in the dilute law only
// (docs/model-particles.md), written out independently of sim/continuum/drag.hpp.
double seed_c_mu(double alpha2, double re) {
  const double a1 = 1.0 - alpha2;
  const double re_star = a1 * re / (1.0 - 1.16 * std::pow(alpha2, 2.0 / 3.0));
  const double c1 = 24.0 / re_star + 4.4 / std::sqrt(re_star) + 0.42;
  if (alpha2 <= 0.08) return c1;
  const double c2 = 4.0 / (3.0 * a1) * (1.75 + 150.0 * alpha2 / (a1 * re));
  if (alpha2 >= 0.45) return c2;
  return ((alpha2 - 0.08) * c2 + (0.45 - alpha2) * c1) / 0.37;
}

// Terminal slip of one grain: the friction alpha1 F_p of (1.10) (the continuum's F = alpha1 n F_p)
// equals its weight less buoyancy, (rho2^0 - rho1^0) pi d^3 / 6 g. Bisection: the friction grows
// with w.
double terminal_velocity(double alpha2, double rho = kRhoAir, double mu = kMu, double d = kD) {
  const double a = d / 2;
  const double weight = (kRhoGrain - rho) * 4.0 / 3.0 * std::numbers::pi * a * a * a * kG;
  auto excess = [&](double w) {
    const double re = 2.0 * a * rho * w / mu;
    return (1.0 - alpha2) * seed_c_mu(alpha2, re) * std::numbers::pi * a * a * rho * w * w / 2 -
           weight;
  };
  double lo = 1e-9, hi = 1e3;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// Falls from rest at step dt until the velocity stops changing; returns the settling speed.
double fall_until_steady(double alpha2, double dt, double rho = kRhoAir, double mu = kMu,
                         double d = kD) {
  ParticleForceConstants c = quartz();
  c.mu = mu;
  c.d = d;
  const GasAtParticle gas = still_air(alpha2, rho);
  Vector2d v = Vector2d::Zero();
  for (long n = 0; n < 2000000; ++n) {
    const Vector2d next = advance_lump_velocity<DragLaw::seed>(c, gas, kLumpMass, v, dt).velocity;
    const double change = (next - v).norm();
    v = next;
    if (n > 10 && change <= 1e-14 * v.norm()) break;
  }
  return -v.y();
}

TEST(ParticleForces, single_particle_reaches_terminal_velocity_of_the_drag_law) {
  // alpha2 = 0: a lone lump in open air; 0.05: dilute with Re*; 0.2: the blend; 0.7: dense (1.8).
  for (double alpha2 : {0.0, 0.05, 0.2, 0.7}) {
    const double simulated = fall_until_steady(alpha2, 1e-3);
    const double reference = terminal_velocity(alpha2);
    std::printf("alpha2 %.2f: terminal velocity %.6f m/s integrated at dt 1e-3 s, %.6f m/s root\n",
                alpha2, simulated, reference);
    EXPECT_NEAR(simulated, reference, 0.01 * reference);
  }
  // ../shared/NOTES-physics.md: 6.47 m/s (1 mm), 3.79 m/s (0.5 mm). Those numbers are for air of
  // 1.205 kg/m3 and 1.8e-5 Pa s (textbook air at 20 C, 1 atm). At the project's 1 bar, 293 K,
  // 1.7e-5 Pa s the same law gives 6.556 m/s, checked above.
  const double v1 = fall_until_steady(0.0, 1e-3, 1.205, 1.8e-5, 1e-3);
  const double v05 = fall_until_steady(0.0, 1e-3, 1.205, 1.8e-5, 0.5e-3);
  std::printf("NOTES air (1.205 kg/m3, 1.8e-5 Pa s): 1 mm %.4f m/s, 0.5 mm %.4f m/s\n", v1, v05);
  EXPECT_NEAR(v1, 6.47, 0.005);
  EXPECT_NEAR(v05, 3.79, 0.005);
}

TEST(ParticleForces, drag_is_implicit_and_stable_at_large_dt) {
  const ParticleForceConstants c = quartz();
  // One step of 1e8 s from rest lands on the terminal velocity. The drag is implicit, and what
  // remains of the inertia, m v / dt, is 7e-9 of the weight.
  {
    const double v =
        -advance_lump_velocity<DragLaw::seed>(c, still_air(0.0), kLumpMass, Vector2d::Zero(), 1e8)
             .velocity.y();
    std::printf("one step of 1e8 s from rest: %.9f m/s (root %.9f)\n", v, terminal_velocity(0.0));
    EXPECT_NEAR(v, terminal_velocity(0.0), 1e-7 * v);
  }
  // A blast: gas at 300 m/s across a dense lump at rest, dt 40 times the drag's relaxation time
  // at that slip. Explicit drag would multiply the slip by 1 - dt/tau = -39 per step. The
  // implicit step shrinks it monotonically and never past the gas velocity.
  ParticleForceConstants weightless = c;
  weightless.g = Vector2d::Zero();
  const GasAtParticle blast{Vector2d(300.0, 0.0), Vector2d::Zero(), Vector2d::Zero(), kRhoAir, 0.7};
  const double m = kLumpMass + added_mass(weightless, blast, kLumpMass);
  const double tau = m / (drag_rate<DragLaw::seed>(weightless, 0.7, kRhoAir, 300.0) *
                          grain_volume(weightless, kLumpMass));
  const double dt = 40.0 * tau;
  const double force_scale = m * 300.0 / dt;
  Vector2d v = Vector2d::Zero();
  double slip = 300.0;
  for (int n = 0; n < 200; ++n) {
    const LumpUpdate up = advance_lump_velocity<DragLaw::seed>(weightless, blast, kLumpMass, v, dt);
    // The backward-Euler equation holds at the end of the step: the implicit solve converged.
    const Vector2d residual = m * (up.velocity - v) / dt -
                              drag_force<DragLaw::seed>(weightless, blast, kLumpMass, up.velocity);
    EXPECT_LE(residual.norm(), 1e-12 * force_scale) << n;
    v = up.velocity;
    const double new_slip = (blast.velocity - v).norm();
    EXPECT_LE(new_slip, slip) << n;
    EXPECT_LE(v.x(), 300.0) << n;
    EXPECT_EQ(v.y(), 0.0);
    slip = new_slip;
  }
  std::printf("blast, dt = 40 tau = %.3e s: slip after 200 steps %.3e m/s\n", dt, slip);
  EXPECT_LE(slip, 1e-12 * 300.0);
  // Huge dt and a particle thrown against the gas: the slip shrinks along its own direction, so
  // the particle ends between its old velocity and the gas's.
  const Vector2d thrown(-1e3, 50.0);
  const LumpUpdate up =
      advance_lump_velocity<DragLaw::seed>(weightless, blast, kLumpMass, thrown, 1e6);
  const Vector2d w0 = thrown - blast.velocity, w1 = up.velocity - blast.velocity;
  EXPECT_TRUE(up.velocity.allFinite());
  EXPECT_LT(w1.norm(), 1e-6 * w0.norm());
  EXPECT_GT(w1.dot(w0), 0.0);
  // Parallel to the rounding of V1 + w' (ulp(300 m/s) against a slip of 6e-4 m/s).
  EXPECT_LE(std::abs(w1.x() * w0.y() - w1.y() * w0.x()), 1e-9 * w1.norm() * w0.norm());
}

TEST(ParticleForces, archimedes_balances_hydrostatic_gas) {
  // A hydrostatic pressure field on a grid; the particle reads grad P through the gather.
  const Grid g(10, 10, 1.0, 1.0, 0.02);
  const double p0 = 1.0e5;
  Field p = g.make_field();
  for (int j = 0; j <= g.ny + 1; ++j) p.col(j).setConstant(p0 - kRhoAir * kG * g.yc(j));
  for (const auto& [x, y] : {std::pair{0.37, 0.61}, std::pair{g.xc(4), g.yc(7)}}) {
    const CellWeights w = cell_weights(g, x, y);
    const Vector2d grad(gather_ddx(p, w, g.dx), gather_ddy(p, w, g.dy));
    // A particle of the gas's own density, at rest in the gas at rest.
    ParticleForceConstants c = quartz();
    c.rho_grain = kRhoAir;
    const double mass = 1e-3;
    const GasAtParticle gas{Vector2d::Zero(), Vector2d::Zero(), grad, kRhoAir, 0.01};
    const Vector2d net = archimedes_force(c, gas, mass) + mass * c.g;
    std::printf("gas-density particle at (%.3f, %.3f): net force %.2e N against weight %.2e N\n", x,
                y, net.norm(), mass * kG);
    EXPECT_LE(net.norm(), 1e-9 * mass * kG);
    for (double dt : {1e-3, 10.0}) {
      const LumpUpdate up =
          advance_lump_velocity<DragLaw::seed>(c, gas, mass, Vector2d::Zero(), dt);
      EXPECT_LE(up.velocity.norm(), 1e-9 * kG * dt);
      // The gas carries the particle's weight: it receives dt M g through the pressure.
      EXPECT_NEAR(up.gas_momentum.y(), -dt * mass * kG, 1e-9 * dt * mass * kG);
    }
    // A sand lump in the same gas starts with the buoyant, added-mass-loaded acceleration
    // -g (rho2^0 - rho1^0) / (rho2^0 + chi alpha1 rho1^0).
    const ParticleForceConstants q = quartz();
    const double dt = 1e-7;
    const double a = -advance_lump_velocity<DragLaw::seed>(q, gas, kLumpMass, Vector2d::Zero(), dt)
                          .velocity.y() /
                     dt;
    const double expected = kG * (kRhoGrain - kRhoAir) / (kRhoGrain + 0.5 * 0.99 * kRhoAir);
    EXPECT_NEAR(a, expected, 1e-6 * expected);
  }
}

TEST(ParticleForces, momentum_given_to_gas_balances_the_particle) {
  const ParticleForceConstants c = quartz();
  // Every force at work: slip, pressure gradient, gas acceleration, a blended drag regime.
  const GasAtParticle gas{Vector2d(30.0, -5.0), Vector2d(1e3, 2e2), Vector2d(-2e5, 1e4), 1.7, 0.3};
  const Vector2d v0(-3.0, 7.0);
  for (double dt : {1e-6, 1e-4, 1.0}) {
    const LumpUpdate up = advance_lump_velocity<DragLaw::seed>(c, gas, kLumpMass, v0, dt);
    const Vector2d particle = kLumpMass * (up.velocity - v0);
    const Vector2d balance = particle + up.gas_momentum - dt * kLumpMass * c.g;
    // Exact but for the rounding of the velocities: scale by the momenta they carry.
    const double scale =
        kLumpMass * (v0.norm() + gas.velocity.norm() + up.velocity.norm()) + up.gas_momentum.norm();
    EXPECT_LE(balance.norm(), 1e-14 * scale) << dt;
  }
}

// A small tray (walls left, right, bottom; open top) with the gas of one state and the particles'
// deposit as the solid: the state at the start of the velocity stage.
struct StageSetup {
  Grid g{6, 5, 0.075, 0.05, 0.02};
  ParticleBox box{0.075, 0.05};
  Particles p;
  ParticleDeposit dep{g};
  TwoFluidState before{g};
  Field u2 = g.make_field(), v2 = g.make_field(), src = g.make_field();
  CellVelocityUpdate cells{g};

  // Deposits the particles, gives the gas a slip and the cells' solid a velocity change.
  void prepare(std::mt19937_64& rng, double dt, const ParticleForceConstants& c) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    deposit(g, box, p, dep);
    cell_solid(g, dep, c.rho_grain, before.solid.alpha, before.solid.u, before.solid.v);
    before.gas.rho.setConstant(1.19);
    for (Eigen::Index k = 0; k < before.gas.u.size(); ++k) {
      before.gas.u.data()[k] = 30.0 * unit(rng);
      before.gas.v.data()[k] = 30.0 * unit(rng);
    }
    before.gas.rho *= 1.0 - before.solid.alpha;
    for (Eigen::Index k = 0; k < u2.size(); ++k) {
      u2.data()[k] = before.solid.u.data()[k] + unit(rng);
      v2.data()[k] = before.solid.v.data()[k] + unit(rng);
    }
    src.setZero();
    cell_velocity_update<DragLaw::seed>(g, c, dt, before, u2, v2, dep, cells, src);
  }

  void advance() {
    for (std::size_t k = 0; k < p.size(); ++k) {
      advance_particle_velocity(part_weights(g, box, p.x[k], p.y[k], p.radius[k]), cells,
                                before.solid.u, before.solid.v, p.u[k], p.v[k]);
    }
  }
};

TEST(ParticleVelocityStage, particles_receive_exactly_the_cells_momentum_change) {
  const ParticleForceConstants c = quartz();
  const double lump = 0.7 * kRhoGrain * 0.0125 * 0.01 * 0.02;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  for (double dt : {1e-6, 1e-4, 1e-2}) {
    StageSetup st;
    // Particles anywhere below the open top, boxes beyond the walls included.
    for (int k = 0; k < 60; ++k) {
      st.p.add(unit(rng) * 0.075, unit(rng) * 0.045, 5.0 * (unit(rng) - 0.5),
               5.0 * (unit(rng) - 0.5), lump * (0.2 + unit(rng)), 0.004);
    }
    st.prepare(rng, dt, c);
    const std::vector<double> u0 = st.p.u, v0 = st.p.v;
    st.advance();
    // Sum over the particles of m dV against the sum over the cells of M_cell dV2 (free fall where
    // a cell has no grains), in long double so that the test's own sums do not count.
    long double px = 0.0L, py = 0.0L, cx = 0.0L, cy = 0.0L, scale = 0.0L;
    for (std::size_t k = 0; k < st.p.size(); ++k) {
      px += st.p.mass[k] * (st.p.u[k] - u0[k]);
      py += st.p.mass[k] * (st.p.v[k] - v0[k]);
      scale += st.p.mass[k] *
               (std::abs(u0[k]) + std::abs(v0[k]) + std::abs(st.p.u[k]) + std::abs(st.p.v[k]));
    }
    for (Eigen::Index k = 0; k < st.dep.mass.size(); ++k) {
      cx += st.dep.mass.data()[k] * st.cells.du.data()[k];
      cy += st.dep.mass.data()[k] * st.cells.dv.data()[k];
    }
    const double err = static_cast<double>((std::abs(px - cx) + std::abs(py - cy)) / scale);
    worst = std::max(worst, err);
    EXPECT_LE(err, 1e-14) << dt;
  }
  std::printf("particles' momentum change against the cells' M dV2: %.2e of the momenta\n", worst);
}

TEST(ParticleVelocityStage, deviations_relax_by_the_lone_lumps_implicit_drag_and_heat_the_gas) {
  const ParticleForceConstants c = quartz();
  std::mt19937_64 rng(5);
  for (double dt : {1e-5, 1e-3, 1e3}) {
    // Four particles at the centre of one cell (their whole box in it), of different velocities.
    StageSetup st;
    const int ci = 3, cj = 2;
    for (int k = 0; k < 4; ++k) {
      st.p.add(st.g.xc(ci), st.g.yc(cj), 2.0 * k - 3.0, 1.0 - k, 1e-3 * (1.0 + k), 0.004);
    }
    st.prepare(rng, dt, c);
    const double uc = st.before.solid.u(ci, cj), vc = st.before.solid.v(ci, cj);
    const double du = st.cells.du(ci, cj), dv = st.cells.dv(ci, cj), f = st.cells.relax(ci, cj);
    const std::vector<double> u0 = st.p.u, v0 = st.p.v;
    st.advance();
    // f is the lone lump's m / (m + dt V_p beta) under the drag of the cell's slip: the added mass
    // chi alpha1 rho1^0 V_p of a particle is the cell's chi alpha2 rho1 per grain volume.
    const double a2 = st.before.solid.alpha(ci, cj), rho0 = st.before.gas.rho(ci, cj) / (1.0 - a2);
    const double slip = std::hypot(st.before.gas.u(ci, cj) - uc, st.before.gas.v(ci, cj) - vc);
    const GasAtParticle gas{Vector2d::Zero(), Vector2d::Zero(), Vector2d::Zero(), rho0, a2};
    const double vp = grain_volume(c, 1e-3), m = 1e-3 + added_mass(c, gas, 1e-3);
    const double f_lump = m / (m + dt * vp * drag_rate<DragLaw::seed>(c, a2, rho0, slip));
    std::printf("dt %.0e s: relaxation factor %.6e, lone lump %.6e\n", dt, f, f_lump);
    EXPECT_NEAR(f, f_lump, 1e-13);
    EXPECT_GT(f, 0.0);
    EXPECT_LE(f, 1.0);
    double ke = 0.0, dev0 = 0.0;
    for (std::size_t k = 0; k < st.p.size(); ++k) {
      // Each deviation shrinks by f about the cell's new mean.
      EXPECT_NEAR(st.p.u[k] - (uc + du), f * (u0[k] - uc), 1e-13) << k;
      EXPECT_NEAR(st.p.v[k] - (vc + dv), f * (v0[k] - vc), 1e-13) << k;
      ke += 0.5 * st.p.mass[k] * (st.p.u[k] * st.p.u[k] + st.p.v[k] * st.p.v[k]);
      dev0 += 0.5 * st.p.mass[k] * ((u0[k] - uc) * (u0[k] - uc) + (v0[k] - vc) * (v0[k] - vc));
    }
    // Kinetic energy: the cell's mean motion, what is left of the deviations, and the heat.
    const double M = st.dep.mass(ci, cj);
    const double mean = 0.5 * M * ((uc + du) * (uc + du) + (vc + dv) * (vc + dv));
    const double heat = st.src(ci, cj) * st.g.cell_volume();
    EXPECT_NEAR(ke + heat, mean + dev0, 1e-12 * (mean + dev0));
    EXPECT_NEAR(heat, (1.0 - f * f) * dev0, 1e-12 * dev0);
  }
}

}  // namespace
}  // namespace pinblast
