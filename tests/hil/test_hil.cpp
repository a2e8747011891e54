// The controller and the simulated valves as real processes over loopback DDS (pinblast hil):
// the loop settles against the particle-calibrated plant and a plant 20 % off in gain, the valves go safe when the controller is
// killed and resume when it is restarted, injected faults are reported, a bad key is refused.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/topics.hpp"
#include "interfaces/hil/config.hpp"
#include "interfaces/hil/processes.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kSource = PINBLAST_SOURCE_DIR;

// scenes/hil.yaml with its paths made absolute, a partition of the test's own and `replace`
// applied (pairs of exact text and its replacement).
std::string config(const std::string& name,
                   const std::vector<std::pair<std::string, std::string>>& replace = {}) {
  std::ifstream in(kSource + "/scenes/hil.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto sub = [&](const std::string& a, const std::string& b) {
    const std::size_t at = text.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    text.replace(at, a.size(), b);
  };
  sub("tray_scene: paper-fig2.yaml", "tray_scene: " + kSource + "/scenes/paper-fig2.yaml");
  sub("calibration: ../reduced", "calibration: " + kSource + "/reduced");  // the controller's
  sub("calibration: ../reduced", "calibration: " + kSource + "/reduced");  // the plant's
  sub("partition: pinblast_hil", "partition: hil_test_" + std::to_string(::getpid()) + "_" + name);
  for (const auto& [a, b] : replace) sub(a, b);
  const std::string dir = "/tmp/pinblast_hil_" + std::to_string(::getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/hil.yaml") << text;
  return dir;
}

std::string run(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = ::pclose(p);
  if (status) *status = WEXITSTATUS(st);
  std::printf("%s", out.c_str());
  return out;
}

struct Row {
  double t, target, delay, pressure, predicted, measured;
  int safe, fallback;
};
std::vector<Row> rows(const std::string& dir) {
  std::ifstream in(dir + "/out/loop.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Row> r;
  while (std::getline(in, line)) {
    Row x{};
    std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%d,%d", &x.t, &x.target, &x.delay,
                &x.pressure, &x.predicted, &x.measured, &x.safe, &x.fallback);
    r.push_back(x);
  }
  return r;
}

std::string hil(const std::string& dir, const std::string& options) {
  return run(std::string(PINBLAST_CLI) + " hil " + dir + "/hil.yaml --out " + dir + "/out " +
             options);
}

// Runs the loop 3 s and returns the first control cycle from which the measured rate, as the
// mean of each three consecutive cycles, stays within 5 % of the target (the measurement in row
// k is of the plan of row k-1). One pulse pair alone varies by 2-3 % at a fixed plan (the valves'
// 0.2 ms timing jitter on the plant's steep flank, and its 1 % sensor noise: docs/hil.md), so a
// single pair cannot be held to 5 %; the share of single pairs inside the band is printed.
std::size_t settling_cycle(const std::string& dir) {
  hil(dir, "--seconds 3");
  const std::vector<Row> r = rows(dir);
  EXPECT_GE(r.size(), 20u);
  const double target = r.empty() ? 0.0 : r[0].target;
  const auto inside = [&](double rate) { return std::fabs(rate - target) <= 0.05 * target; };
  std::size_t settled = r.size();
  for (std::size_t k = r.size(); k-- > 2;) {
    if (!inside((r[k].measured + r[k - 1].measured + r[k - 2].measured) / 3.0)) break;
    settled = k;
  }
  std::size_t single = 0, after = 0;
  for (std::size_t k = settled; k < r.size(); ++k, ++after) single += inside(r[k].measured);
  std::printf(
      "3-cycle mean within 5 %% of %.0f from cycle %zu of %zu; after it %zu of %zu single "
      "pairs inside the band; last measured %.2f\n",
      target, settled, r.size(), single, after, r.empty() ? 0.0 : r.back().measured);
  for (const Row& x : r) EXPECT_EQ(x.safe, 0);
  return settled;
}

TEST(Hil, loop_settles_within_five_percent_in_ten_cycles_on_the_particle_calibrated_plant) {
  EXPECT_LE(settling_cycle(config("settle")), 10u);
}

TEST(Hil, loop_settles_within_five_percent_in_ten_cycles_on_a_plant_twenty_percent_off) {
  const std::string dir =
      config("settle_gain", {{"calibration: " + kSource + "/reduced/calibration/particles.yaml",
                              "calibration: " + kSource + "/reduced/calibration/continuum.yaml"},
                             {"gain_factor: 1", "gain_factor: 1.2"}});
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
  const pid_t valves = ::fork();
  if (valves == 0) {
    ::execl(PINBLAST_CLI, PINBLAST_CLI, "valve-sim", (dir + "/hil.yaml").c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(valves, 0);
  struct Reap {
    pid_t pid;
    ~Reap() {
      ::kill(pid, SIGTERM);
      ::waitpid(pid, nullptr, 0);
    }
  } reap{valves};
  dds::Participant p(cfg.dds);
  dds::Topic<dds::ValveSetpoint> sp_topic(p);
  dds::Topic<dds::ValveState> st_topic(p);
  dds::Writer<dds::ValveSetpoint> writer(p, sp_topic);
  dds::Reader<dds::ValveState> reader(p, st_topic, 64);
  dds::SampleBuffer<dds::ValveState> got(64);
  const auto deadline = [](double s) {
    return std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(s * 1e3));
  };
  for (auto until = deadline(10); writer.matched_readers() == 0 || reader.matched_writers() == 0;) {
    ASSERT_LT(std::chrono::steady_clock::now(), until) << "the valve simulator never matched";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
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
    bool seen = false;
    for (auto until = deadline(3); !seen && std::chrono::steady_clock::now() < until;) {
      const std::size_t n = reader.take(got.span());
      for (std::size_t i = 0; i < n; ++i)
        seen = seen || (got[i].source == sp.source && got[i].fault_code == want &&
                        (executed == 0 || got[i].last_sequence_number == executed));
      if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::printf("%-40s fault %d %s after %.0f ms\n", what, static_cast<int>(want),
                seen ? "reported" : "NOT reported",
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count());
    EXPECT_TRUE(seen) << what;
  };
  dds::ValveSetpoint good{};
  good.tray = cfg.tray;
  good.source = 0;
  good.open_duration_ns = 5'000'000;
  good.pressure_pa = 0.5 * (cfg.control.loop.envelope.pressure_min_pa +
                            cfg.control.loop.envelope.pressure_max_pa);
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
  EXPECT_EQ(::waitpid(valves, nullptr, WNOHANG), 0);
}

}  // namespace
