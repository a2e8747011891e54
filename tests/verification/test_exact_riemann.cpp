// The exact Riemann solver is the yardstick for the gas solver's shock-tube tests, so it is checked
// first on its own: against the star states Toro tabulates (Table 4.3 of "Riemann Solvers and
// Numerical Methods for Fluid Dynamics", given there to 5-6 significant digits), and against
// properties any exact solution must have whatever the table says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "tests/verification/exact_riemann.hpp"

namespace pinblast::verification {
namespace {

constexpr double kGamma = 1.4;

const PrimitiveState kSodLeft{1.0, 0.0, 1.0};
const PrimitiveState kSodRight{0.125, 0.0, 0.1};

// The table rounds to the digits shown, so the tolerance is half a unit in the last one.
constexpr double half_unit(double last_digit) { return 0.5 * last_digit; }

TEST(ExactRiemann, sod_star_state_matches_toro_table) {
  const ExactRiemann exact(kSodLeft, kSodRight, kGamma);
  EXPECT_NEAR(exact.star().p, 0.30313, half_unit(1e-5));
  EXPECT_NEAR(exact.star().u, 0.92745, half_unit(1e-5));
  EXPECT_NEAR(exact.rho_star_left(), 0.42632, half_unit(1e-5));
  EXPECT_NEAR(exact.rho_star_right(), 0.26557, half_unit(1e-5));
}

TEST(ExactRiemann, strong_123_problem_star_state_matches_toro_table) {
  const ExactRiemann exact({1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, kGamma);
  EXPECT_NEAR(exact.star().p, 0.00189, half_unit(1e-5));
  // The data are mirror images, so the contact cannot move; anything but rounding is an error.
  EXPECT_NEAR(exact.star().u, 0.0, 1e-14);
  EXPECT_NEAR(exact.rho_star_left(), 0.02185, half_unit(1e-5));
  EXPECT_NEAR(exact.rho_star_right(), 0.02185, half_unit(1e-5));
  // Both waves must be rarefactions: the star pressure lies below both initial pressures.
  EXPECT_LT(exact.star().p, 0.4);
}

TEST(ExactRiemann, left_half_blast_wave_star_state_matches_toro_table) {
  const ExactRiemann exact({1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, kGamma);
  EXPECT_NEAR(exact.star().p, 460.894, half_unit(1e-3));
  EXPECT_NEAR(exact.star().u, 19.5975, half_unit(1e-4));
  EXPECT_NEAR(exact.rho_star_left(), 0.57506, half_unit(1e-5));
  EXPECT_NEAR(exact.rho_star_right(), 5.99924, half_unit(1e-5));
}

TEST(ExactRiemann, one_shot_sample_agrees_with_solver_object) {
  const ExactRiemann exact(kSodLeft, kSodRight, kGamma);
  for (double xi : {-2.0, -1.0, -0.5, 0.0, 0.5, 0.9, 1.0, 1.5, 1.8, 2.0}) {
    const PrimitiveState a = exact.sample(xi);
    const PrimitiveState b = sample(kSodLeft, kSodRight, kGamma, xi);
    EXPECT_EQ(a.rho, b.rho) << "xi = " << xi;
    EXPECT_EQ(a.u, b.u) << "xi = " << xi;
    EXPECT_EQ(a.p, b.p) << "xi = " << xi;
  }
}

TEST(ExactRiemann, sod_shock_satisfies_rankine_hugoniot) {
  const ExactRiemann exact(kSodLeft, kSodRight, kGamma);
  const double s = exact.wave_speeds()[4];
  const PrimitiveState behind = exact.sample(s - 1e-9);
  const PrimitiveState ahead = exact.sample(s + 1e-9);
  EXPECT_DOUBLE_EQ(ahead.rho, kSodRight.rho);
  auto energy = [](const PrimitiveState& q) {
    return q.p / (kGamma - 1.0) + 0.5 * q.rho * q.u * q.u;
  };
  // Fluxes in the frame of the shock must be continuous across it.
  const double m_behind = behind.rho * (behind.u - s);
  const double m_ahead = ahead.rho * (ahead.u - s);
  EXPECT_NEAR(m_behind, m_ahead, 1e-12);
  EXPECT_NEAR(m_behind * (behind.u - s) + behind.p, m_ahead * (ahead.u - s) + ahead.p, 1e-12);
  EXPECT_NEAR((energy(behind) + behind.p) * behind.u - s * energy(behind),
              (energy(ahead) + ahead.p) * ahead.u - s * energy(ahead), 1e-12);
}

TEST(ExactRiemann, rarefaction_fan_is_continuous_and_isentropic) {
  const ExactRiemann exact(kSodLeft, kSodRight, kGamma);
  const auto w = exact.wave_speeds();
  const double eps = 1e-10;
  for (double edge : {w[0], w[1]}) {
    const PrimitiveState before = exact.sample(edge - eps);
    const PrimitiveState after = exact.sample(edge + eps);
    EXPECT_NEAR(before.rho, after.rho, 1e-8) << "fan edge at xi = " << edge;
    EXPECT_NEAR(before.u, after.u, 1e-8) << "fan edge at xi = " << edge;
    EXPECT_NEAR(before.p, after.p, 1e-8) << "fan edge at xi = " << edge;
  }
  // Through the fan entropy p / rho^gamma stays that of the left state, and the left Riemann
  // invariant is carried unchanged.
  const double entropy = kSodLeft.p / std::pow(kSodLeft.rho, kGamma);
  const double a_left = std::sqrt(kGamma * kSodLeft.p / kSodLeft.rho);
  const double invariant = kSodLeft.u + 2.0 * a_left / (kGamma - 1.0);
  for (int k = 1; k < 10; ++k) {
    const double xi = w[0] + (w[1] - w[0]) * k / 10.0;
    const PrimitiveState q = exact.sample(xi);
    EXPECT_NEAR(q.p / std::pow(q.rho, kGamma), entropy, 1e-13) << "xi = " << xi;
    const double a = std::sqrt(kGamma * q.p / q.rho);
    EXPECT_NEAR(q.u + 2.0 * a / (kGamma - 1.0), invariant, 1e-13) << "xi = " << xi;
    EXPECT_NEAR(q.u - a, xi, 1e-13) << "the fan is centred: u - a = xi";
  }
}

TEST(ExactRiemann, mirrored_problem_gives_mirrored_solution) {
  const PrimitiveState left{1.0, 0.3, 2.0};
  const PrimitiveState right{0.4, -0.5, 0.7};
  const ExactRiemann exact(left, right, kGamma);
  const ExactRiemann mirror({right.rho, -right.u, right.p}, {left.rho, -left.u, left.p}, kGamma);
  EXPECT_NEAR(mirror.star().p, exact.star().p, 1e-14);
  EXPECT_NEAR(mirror.star().u, -exact.star().u, 1e-14);
  for (double xi = -3.0; xi <= 3.0; xi += 0.0625) {
    // Skip the contact itself, where the two sides hold different densities by definition.
    if (std::abs(xi - exact.star().u) < 1e-9) continue;
    const PrimitiveState a = exact.sample(xi);
    const PrimitiveState b = mirror.sample(-xi);
    EXPECT_NEAR(a.rho, b.rho, 1e-13) << "xi = " << xi;
    EXPECT_NEAR(a.u, -b.u, 1e-13) << "xi = " << xi;
    EXPECT_NEAR(a.p, b.p, 1e-13) << "xi = " << xi;
  }
}

// Integral of q(state) over [a, b] at time t, split at the waves and refined far beyond what the
// piecewise-smooth solution needs, so the check below tests the solution, not the quadrature. A
// different rule from the solver's own cell average, so the two do not share a mistake.
double integrate(const ExactRiemann& exact, const std::function<double(const PrimitiveState&)>& q,
                 double a, double b, double x0, double t) {
  std::vector<double> cuts{a, b};
  for (double s : exact.wave_speeds()) {
    const double xw = x0 + s * t;
    if (xw > a && xw < b) cuts.push_back(xw);
  }
  std::sort(cuts.begin(), cuts.end());
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const int n = 2000;
    const double h = (cuts[k + 1] - cuts[k]) / n;
    for (int m = 0; m < n; ++m) {
      // Two-point Gauss on each sub-interval: it never evaluates on a cut, where a discontinuous
      // solution has no single value.
      const double mid = cuts[k] + (m + 0.5) * h;
      const double off = 0.5 * h / std::sqrt(3.0);
      sum += 0.5 * h * (q(exact.at(mid - off, x0, t)) + q(exact.at(mid + off, x0, t)));
    }
  }
  return sum;
}

TEST(ExactRiemann, sod_exact_solution_conserves_mass_momentum_energy) {
  const ExactRiemann exact(kSodLeft, kSodRight, kGamma);
  const double t = 0.2;
  auto mass = [](const PrimitiveState& q) { return q.rho; };
  auto momentum = [](const PrimitiveState& q) { return q.rho * q.u; };
  auto energy = [](const PrimitiveState& q) {
    return q.p / (kGamma - 1.0) + 0.5 * q.rho * q.u * q.u;
  };
  // At t = 0.2 no wave has reached x = 0 or 1, where the gas is at rest: no mass or energy has
  // crossed them, and the momentum gained is the pressure impulse (p_L - p_R) t.
  EXPECT_NEAR(integrate(exact, mass, 0.0, 1.0, 0.5, t), 0.5 * (1.0 + 0.125), 1e-12);
  EXPECT_NEAR(integrate(exact, momentum, 0.0, 1.0, 0.5, t), (1.0 - 0.1) * t, 1e-12);
  EXPECT_NEAR(integrate(exact, energy, 0.0, 1.0, 0.5, t), 0.5 * (1.0 + 0.1) / (kGamma - 1.0),
              1e-12);
}

TEST(ExactRiemann, cell_average_matches_fine_subsampling) {
  const ExactRiemann exact(kSodLeft, kSodRight, kGamma);
  const double t = 0.2;
  const double dx = 1.0 / 100.0;
  const auto w = exact.wave_speeds();
  // Cells holding a fan edge, the contact, the shock, and one inside the fan.
  for (double xc : {0.5 + w[0] * t, 0.5 + w[1] * t, 0.5 + w[2] * t, 0.5 + w[4] * t, 0.4}) {
    const double xa = xc - 0.3 * dx;  // off-centre, so the wave cuts the cell unevenly
    const double xb = xa + dx;
    const int n = 200000;
    double sum = 0.0;
    for (int m = 0; m < n; ++m) sum += exact.at(xa + (m + 0.5) * dx / n, 0.5, t).rho;
    // Midpoint sub-sampling is good to about one sub-cell's share of the jump.
    EXPECT_NEAR(cell_average_density(exact, xa, xb, 0.5, t), sum / n, 1e-5) << "cell at " << xc;
  }
  // A cell entirely inside a constant state returns that state exactly.
  EXPECT_DOUBLE_EQ(cell_average_density(exact, 0.95, 0.96, 0.5, t), kSodRight.rho);
  EXPECT_DOUBLE_EQ(cell_average_density(exact, 0.02, 0.03, 0.5, t), kSodLeft.rho);
}

TEST(ExactRiemann, cell_averages_at_time_zero_are_the_initial_data) {
  const ExactRiemann exact(kSodLeft, kSodRight, kGamma);
  EXPECT_DOUBLE_EQ(cell_average_density(exact, 0.45, 0.55, 0.5, 0.0), 0.5 * (1.0 + 0.125));
  EXPECT_DOUBLE_EQ(cell_average_density(exact, 0.40, 0.45, 0.5, 0.0), 1.0);
}

TEST(ExactRiemann, vacuum_generating_data_are_rejected) {
  // Receding at 10 each way against sound speeds near 1.2: no star region exists.
  EXPECT_THROW(ExactRiemann({1.0, -10.0, 1.0}, {1.0, 10.0, 1.0}, kGamma), std::domain_error);
  EXPECT_THROW(ExactRiemann({1.0, 0.0, -1.0}, {1.0, 0.0, 1.0}, kGamma), std::invalid_argument);
}

}  // namespace
}  // namespace pinblast::verification
