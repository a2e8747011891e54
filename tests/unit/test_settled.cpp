// When a layer counts as settled (sim/core/settled.hpp), on kinetic-energy histories given by hand:
// an exponential decay settles once below the fraction for the hold time, an oscillation of any
// period under 7.8 s never does, and a firing starts the hold again.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "sim/core/settled.hpp"

namespace pinblast {
namespace {

constexpr double kDt = 1e-5;  // s, a step of the paper scene's size

// The first time the watch calls K(t) settled, stepping by kDt up to t_end (infinity: never).
template <class Energy>
double settling_time(SettleWatch& w, Energy&& energy, double t_end) {
  for (long k = 0; k * kDt <= t_end; ++k) {
    const double t = k * kDt;
    w.observe(t, energy(t));
    if (w.settled()) return t;
  }
  return INFINITY;
}

TEST(SettleWatch, exponential_decay_settles_a_hold_after_falling_below_the_fraction) {
  // K = K0 exp(-t / tau) after a peak at t = 0.01 s: below 1e-4 of it from 0.01 + tau ln(1e4).
  const double tau = 0.02;
  const auto energy = [&](double t) { return t < 0.01 ? 100.0 * t : std::exp(-(t - 0.01) / tau); };
  SettleWatch w;
  const double t = settling_time(w, energy, 2.0);
  const double expected = 0.01 + tau * std::log(1e4) + SettleWatch::kHold_s;
  std::printf("[settle] exponential decay: settled at %.5f s, expected %.5f s\n", t, expected);
  EXPECT_NEAR(t, expected, 2 * kDt);
  EXPECT_DOUBLE_EQ(w.peak(), 1.0);
}

TEST(SettleWatch, halving_the_fraction_delays_settling_by_tau_ln2) {
  const double tau = 0.02;
  const auto energy = [&](double t) { return std::exp(-t / tau); };
  SettleWatch a(SettleWatch::kFraction), b(0.5 * SettleWatch::kFraction);
  const double ta = settling_time(a, energy, 2.0), tb = settling_time(b, energy, 2.0);
  std::printf("[settle] halved fraction: %.5f s against %.5f s (tau ln 2 = %.5f s)\n", tb, ta,
              tau * std::numbers::ln2);
  EXPECT_NEAR(tb - ta, tau * std::numbers::ln2, 2 * kDt);
}

TEST(SettleWatch, an_oscillation_is_never_taken_for_rest) {
  // A sloshing layer: K ~ sin^2(pi t / T) stays below 1e-4 of its peak for 2 sqrt(1e-4) T / pi =
  // 0.0064 T around each zero, less than the hold for T < 7.8 s.
  for (const double period : {0.01, 0.1, 1.0, 5.0}) {
    SettleWatch w;
    const double t = settling_time(
        w, [&](double s) { return std::pow(std::sin(std::numbers::pi * s / period), 2); },
        std::max(3.0, 2.5 * period));
    std::printf("[settle] oscillation of period %g s: settled at %g s\n", period, t);
    EXPECT_TRUE(std::isinf(t)) << "period " << period << " s";
  }
}

TEST(SettleWatch, a_firing_starts_the_hold_again) {
  SettleWatch w;
  w.observe(0.0, 1.0);
  w.observe(0.01, 0.0);  // at rest from 0.01 s
  w.observe(0.05, 0.0);
  w.disturb(0.05);  // a source fires at 0.05 s; the solid has not answered yet
  w.observe(0.08, 0.0);
  EXPECT_FALSE(w.settled()) << "0.03 s after the firing";
  w.observe(0.1, 0.0);
  EXPECT_TRUE(w.settled()) << "0.05 s after the firing";
  std::printf("[settle] after a firing at 0.05 s: below since %g s, settled at 0.1 s\n", w.since());
  w.observe(0.11, 2.0);  // the blast arrives: a new peak
  EXPECT_FALSE(w.settled());
  EXPECT_DOUBLE_EQ(w.peak(), 2.0);
}

}  // namespace
}  // namespace pinblast
