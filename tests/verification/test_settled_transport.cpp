// Settled transport and continuous operation on whole runs (sim/run.cpp, sim/core/settled.hpp).
// The settled runs use a scene whose layer comes to rest today: the particle model in a closed
// 0.4 m box under a 5 cm layer, two weak charges (2 J) 0.15 m apart. The paper scene's variants
// (item (c) of docs/settled-transport.md) need the continuum's frictional stress and the particles'
// contact friction, without which neither model's layer on the open tray comes to rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "interfaces/scene/scene_yaml.hpp"
#include "run_capture.hpp"
#include "sim/core/settled.hpp"
#include "sim/run.hpp"

namespace pinblast {
namespace {

using verification::RunCapture;

constexpr const char* kBox = R"(model: particles
domain: {length_m: 0.4, height_m: 0.3, thickness_m: 0.02}
grid: {nx: 32, ny: 30}
time: {end_s: 1.5, output_every_s: 0.01, stop_when_settled: true}
boundaries: {left: wall, right: wall, bottom: wall, top: outflow}
layer: {height_m: 0.05}
sources: {x_m: [0.125, 0.275], pressure_pa: 5.0e5, energy_j: 2.0, delay_s: 0.03}
physics: {heat_exchange: false, effective_stress: false}
)";

using Settled = verification::SettledRun;

Settled run_box(const std::vector<std::string>& overrides);

// The box as given, run once for all the tests below (8 s).
const Settled& box() {
  static const Settled s = run_box({});
  return s;
}

Settled run_box(const std::vector<std::string>& overrides) {
  return verification::run_settled(parse_scene(kBox, "box.yaml", overrides));
}

TEST(SettledTransport, run_stops_when_settled_and_its_last_row_says_so) {
  const Settled& a = box();
  std::printf(
      "[settled] box: settled at %.4f s, transported %.6f kg/m, kinetic energy %.3g of "
      "its peak\n",
      a.sum.t, a.transported,
      a.sum.layer->kinetic_energy_solid_j_per_m / a.sum.layer->kinetic_energy_solid_peak_j_per_m);
  ASSERT_TRUE(a.sum.ok);
  EXPECT_LT(a.sum.t, 1.5) << "never settled";
  EXPECT_GT(a.sum.t, 0.03 + SettleWatch::kHold_s) << "stopped before the last firing's hold";
  EXPECT_EQ(a.settled_flag, 1.0);
  EXPECT_TRUE(a.sum.layer->settled);
  EXPECT_LE(a.sum.layer->kinetic_energy_solid_j_per_m,
            1e-4 * a.sum.layer->kinetic_energy_solid_peak_j_per_m);
}

TEST(SettledTransport, halving_the_threshold_moves_the_settled_mass_by_under_one_percent) {
  const Settled& a = box();
  const Settled b = run_box({"time.settle_fraction=5e-5"});
  const double change = std::abs(b.transported - a.transported) / std::abs(a.transported);
  std::printf("[settled] box: %.6f kg/m at %.4f s (1e-4), %.6f kg/m at %.4f s (5e-5): %.2e\n",
              a.transported, a.sum.t, b.transported, b.sum.t, change);
  ASSERT_TRUE(a.sum.layer->settled && b.sum.layer->settled);
  EXPECT_GE(b.sum.t, a.sum.t);
  EXPECT_LT(change, 0.01);
}

TEST(SettledTransport, settled_mass_read_at_twice_the_settling_time_moves_by_under_one_percent) {
  const Settled& a = box();
  const Settled b =
      run_box({"time.stop_when_settled=false", "time.end_s=" + std::to_string(2.0 * a.sum.t)});
  const double change = std::abs(b.transported - a.transported) / std::abs(a.transported);
  std::printf("[settled] box: %.6f kg/m at %.4f s, %.6f kg/m at %.4f s: %.2e\n", a.transported,
              a.sum.t, b.transported, b.sum.t, change);
  EXPECT_EQ(b.settled_flag, 1.0) << "came back to life";
  EXPECT_LT(change, 0.01);
}

// Continuous operation: every source fires again each len(x_m) * delay_s, and the steady rate is
// the mass across the plane over the whole cycles after the first, per second.
TEST(ContinuousOperation, sources_refire_each_cycle_and_the_steady_rate_averages_whole_cycles) {
  const auto scene = [](int cycles) {
    return parse_scene(R"(model: continuum
domain: {length_m: 1.0, height_m: 0.5, thickness_m: 0.02}
grid: {nx: 40, ny: 25}
time: {end_s: 0.045, output_every_s: 0.005}
layer: {height_m: 0.17}
sources: {x_m: [0.425, 0.575], delay_s: 0.01}
)",
                       "wave.yaml", {"sources.cycles=" + std::to_string(cycles)});
  };
  RunCapture one, three;
  ASSERT_TRUE(run_scene(scene(1), one).ok);
  const RunSummary sum = run_scene(scene(3), three);
  ASSERT_TRUE(sum.ok);
  // Frames every 5 ms: rows 2 and 3 hold t = 0.01 and 0.015 s, row 4 t = 0.02 s (cycle 1 ends).
  const double m1 = one.last_scalar("mass_gas_injected_kg");
  const double m3 = three.last_scalar("mass_gas_injected_kg");
  std::printf("[wave] gas injected by 0.045 s: %.4g g with one cycle, %.4g g with three\n",
              1e3 * m1, 1e3 * m3);
  EXPECT_DOUBLE_EQ(three.scalar(3, "mass_gas_injected_kg"), one.last_scalar("mass_gas_injected_kg"))
      << "the first cycle's two firings, by 0.015 s";
  EXPECT_GT(three.scalar(4, "mass_gas_injected_kg"), three.scalar(3, "mass_gas_injected_kg"))
      << "cycle 2 fires its first source at 0.02 s";
  EXPECT_GT(m3, 2.5 * m1) << "five firings (0, 0.01, 0.02, 0.03, 0.04 s) against two";
  // The steady rate: empty until the second cycle ends at 0.04 s, then (T(0.04) - T(0.02)) / 0.02.
  for (std::size_t r = 0; r < three.rows().size(); ++r) {
    const double t = three.scalar(r, "t_s");
    bool has = false;
    for (const NamedScalar& s : three.rows()[r])
      if (s.name == "steady_rate_kg_per_s_per_m") has = s.value.has_value();
    EXPECT_EQ(has, t >= 0.04 - 1e-12) << "t = " << t;
  }
  const double expected = (three.scalar(8, "transported_mass_kg_per_m") -
                           three.scalar(4, "transported_mass_kg_per_m")) /
                          0.02;
  const double rate = three.last_scalar("steady_rate_kg_per_s_per_m");
  std::printf("[wave] steady rate over cycle 2: %.6g kg/(s m), from the rows %.6g\n", rate,
              expected);
  EXPECT_NEAR(three.scalar(8, "t_s"), 0.04, 1e-12);
  EXPECT_DOUBLE_EQ(rate, expected);
  ASSERT_TRUE(sum.layer->steady_rate_kg_per_s_per_m);
  EXPECT_EQ(sum.layer->steady_cycles, 1);
  // The pulse-pair rate has no meaning when the transported mass sums many cycles.
  for (const NamedScalar& s : three.rows().back()) {
    if (s.name == "transport_rate_kg_per_s_per_m") {
      EXPECT_FALSE(s.value.has_value());
    }
  }
}

}  // namespace
}  // namespace pinblast
