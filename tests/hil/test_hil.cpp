// The controller and the simulated valves as real processes over loopback DDS (pinblast hil):
// the loop settles against the particle-calibrated plant and a plant 20 % off in gain, the valves
// go safe when the controller is killed and resume when it is restarted, injected faults are
// reported, a bad key is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/topics.hpp"
#include "interfaces/hil/config.hpp"
#include "interfaces/hil/processes.hpp"
#include "tests/hil/harness.hpp"

namespace {

using pinblast::test::config;
using pinblast::test::run;

using pinblast::test::hil;
using pinblast::test::Row;
using pinblast::test::rows;

// Runs the loop 3 s; the row from which the 3-cycle mean stays within 5 % (harness.hpp).
std::size_t settling_cycle(const std::string& dir) {
  hil(dir, "--seconds 3");
  const std::vector<Row> r = rows(dir);
  EXPECT_GE(r.size(), 20u);
  if (r.empty()) return 0;
  const std::size_t settled = pinblast::test::settled_from(r, 0.05);
  std::printf(
      "3-cycle mean within 5 %% of %.0f from cycle %zu of %zu; after it %zu of %zu single "
      "pairs inside the band; last measured %.2f\n",
      r[0].target, settled, r.size(), pinblast::test::inside_from(r, settled, 0.05),
      r.size() - settled, r.back().measured);
  for (const Row& x : r) EXPECT_EQ(x.safe, 0);
  return settled;
}

TEST(Hil, loop_settles_within_five_percent_in_ten_cycles_on_the_particle_calibrated_plant) {
  EXPECT_LE(settling_cycle(config("settle")), 10u);
}

TEST(Hil, loop_settles_within_five_percent_in_ten_cycles_on_a_plant_twenty_percent_off) {
  const std::string particles = "calibration: " + pinblast::test::kSource +
                                "/reduced/calibration/particles.yaml";
  const std::string continuum = "calibration: " + pinblast::test::kSource +
                                "/reduced/calibration/continuum.yaml";
  const std::string dir =
      config("settle_gain", {{particles, continuum}, {"gain_factor: 1", "gain_factor: 1.2"}});
  EXPECT_LE(settling_cycle(dir), 10u);
}

TEST(Hil, killed_controller_makes_the_valves_safe_within_the_timeout_and_a_restart_resumes) {
  const std::string dir = config("kill");
  const std::string out =
      hil(dir, "--seconds 4 --kill-controller-at 1.5 --restart-controller-at 2.5");
  double safe_after = -1, resumed_after = -1;
  const std::size_t a = out.find("valves safe ");
  if (a != std::string::npos) std::sscanf(out.c_str() + a, "valves safe %lf", &safe_after);
  const std::size_t b = out.find("valves resumed ");
  if (b != std::string::npos) std::sscanf(out.c_str() + b, "valves resumed %lf", &resumed_after);
  std::printf("safe %.3f s after the kill (timeout 0.5 s), resumed %.3f s after the restart\n",
              safe_after, resumed_after);
  EXPECT_GT(safe_after, 0.0);
  EXPECT_LE(safe_after, 0.5);
  EXPECT_GT(resumed_after, 0.0);
  const std::vector<Row> r = rows(dir);
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r.back().safe, 0);
  EXPECT_NEAR(r.back().measured, r.back().target, 0.05 * r.back().target);
}

TEST(Hil, unknown_key_is_refused_with_its_position_and_the_nearest_key) {
  const std::string dir = config("badkey", {{"safe_timeout_s:", "safe_timout_s:"}});
  int status = 0;
  const std::string out =
      run(std::string(PINBLAST_CLI) + " valve-sim " + dir + "/hil.yaml", &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(out.find("hil.yaml:"), std::string::npos);
  EXPECT_NE(out.find("valves.safe_timout_s"), std::string::npos);
  EXPECT_NE(out.find("did you mean 'safe_timeout_s'"), std::string::npos);
}

// A test process on the valves' partition, writing setpoints as a hostile or broken peer would:
// the valve simulator (a real process) refuses each and says why in its ValveState, and a valve
// configured stuck closed reports it when commanded open.
TEST(Hil, valves_refuse_bad_commands_and_report_injected_faults) {
  using namespace pinblast;
  const std::string dir = config("refuse", {{"stuck_closed: []", "stuck_closed: [1]"}});
  const hil::HilConfig cfg = hil::load_hil_config(dir + "/hil.yaml");
  const test::Child valves("valve-sim", dir + "/hil.yaml");
  ASSERT_TRUE(valves.started());
  const auto started = std::chrono::steady_clock::now();
  dds::Participant p(cfg.dds);
  dds::Topic<dds::ValveSetpoint> sp_topic(p);
  dds::Topic<dds::ValveState> st_topic(p);
  dds::Writer<dds::ValveSetpoint> writer(p, sp_topic);
  dds::Reader<dds::ValveState> reader(p, st_topic, 64);
  dds::SampleBuffer<dds::ValveState> got(64);
  ASSERT_TRUE(test::wait_for(10, [&] {
    return writer.matched_readers() > 0 && reader.matched_writers() > 0;
  })) << "the valve simulator never matched";
  std::printf("unsecured: matched %.3f s after the valve simulator was started\n",
              test::seconds_since(started));
  // Writes `sp` and waits for the source's state to report `want` (and, when given, to have
  // taken sequence number `executed` as its last), or 3 s.
  const auto expect_fault = [&](dds::ValveSetpoint sp, pinblast_ValveFault want, const char* what,
                                std::uint64_t executed = 0) {
    const std::int64_t now = hil::plant_now_ns();
    if (sp.issued_at_ns == 0) sp.issued_at_ns = now;
    if (sp.valid_until_ns == 0) sp.valid_until_ns = now + 500'000'000;
    if (sp.fire_time_ns == 0) sp.fire_time_ns = now + 50'000'000;
    ASSERT_TRUE(writer.write(sp));
    const auto t0 = std::chrono::steady_clock::now();
    const bool seen = test::wait_for(3, [&] {
      bool hit = false;
      const std::size_t n = reader.take(got.span());
      for (std::size_t i = 0; i < n; ++i)
        hit = hit || (got[i].source == sp.source && got[i].fault_code == want &&
                      (executed == 0 || got[i].last_sequence_number == executed));
      return hit;
    });
    std::printf("%-40s fault %d %s after %.0f ms\n", what, static_cast<int>(want),
                seen ? "reported" : "NOT reported", 1e3 * test::seconds_since(t0));
    EXPECT_TRUE(seen) << what;
  };
  dds::ValveSetpoint good{};
  good.tray = cfg.tray;
  good.source = 0;
  good.open_duration_ns = 5'000'000;
  good.pressure_pa =
      0.5 * (cfg.control.loop.envelope.pressure_min_pa + cfg.control.loop.envelope.pressure_max_pa);
  good.plan_id = 1;
  good.sequence_number = 100;
  expect_fault(good, pinblast_FAULT_NONE, "a valid command, accepted", 100);
  expect_fault(good, pinblast_FAULT_DUPLICATE, "the same sequence number again");
  dds::ValveSetpoint older = good;
  older.sequence_number = 50;
  expect_fault(older, pinblast_FAULT_OUT_OF_ORDER, "an older sequence number");
  dds::ValveSetpoint stale = good;
  stale.sequence_number = 200;
  stale.issued_at_ns = hil::plant_now_ns() - 2'000'000'000;
  stale.valid_until_ns = hil::plant_now_ns() - 1'000'000'000;
  stale.fire_time_ns = stale.issued_at_ns;
  expect_fault(stale, pinblast_FAULT_STALE, "past its valid-until");
  dds::ValveSetpoint strong = good;
  strong.sequence_number = 300;
  strong.pressure_pa = 10.0 * cfg.control.loop.envelope.pressure_max_pa;
  expect_fault(strong, pinblast_FAULT_OUT_OF_ENVELOPE, "ten times the highest pressure");
  dds::ValveSetpoint broken = good;
  broken.sequence_number = 400;
  broken.pressure_pa = std::nan("");
  broken.open_duration_ns = -1;
  expect_fault(broken, pinblast_FAULT_OUT_OF_ENVELOPE, "a NaN pressure, a negative duration");
  dds::ValveSetpoint stuck = good;
  stuck.source = 1;
  stuck.sequence_number = 100;
  expect_fault(stuck, pinblast_FAULT_STUCK_CLOSED, "source 1 stuck closed, commanded open");
  // Still alive after all of it: the simulator has not crashed.
  EXPECT_TRUE(valves.running());
}

}  // namespace
