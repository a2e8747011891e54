// The controller and the simulated valves as real processes over loopback DDS (pinblast hil):
// the loop settles against the particle-calibrated plant and a plant 20 % off in gain, the valves
// go safe when the controller is killed and resume when it is restarted, a bad key or value is
// refused with its position; a test process speaking to a real valve simulator (fixture ValveSim)
// sees bad commands refused, injected faults reported and the regulator and the firing times
// behave as configured.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/topics.hpp"
#include "interfaces/hil/config.hpp"
#include "interfaces/hil/processes.hpp"
#include "tests/hil/harness.hpp"

namespace {

using pinblast::test::config;
using pinblast::test::kSource;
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
std::string position_of(const std::string& dir, const std::string& what, std::size_t skip = 0) {
  std::ifstream in(dir + "/hil.yaml");
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  if (at == std::string::npos) return "(not in the file)";
  const std::size_t newline = text.rfind('\n', at);
  const std::size_t line_start = newline == std::string::npos ? 0 : newline + 1;
  const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
  return "hil.yaml:" + std::to_string(line) + ":" + std::to_string(at + skip - line_start + 1);
}

// Values the reader takes but the controller's or the DDS configuration's checks refuse, and a
// required key left out: exit 2, the key named at its line and column (a key left out: at its
// section's first key), for both processes.
TEST(Hil, bad_configuration_values_are_refused_naming_the_key_at_its_position) {
  const std::string cal = "calibration: " + kSource + "/reduced/calibration/continuum.yaml";
  struct Case {
    const char* name;
    std::string from, to, key, locate;
    std::size_t skip;
  };
  const std::vector<Case> cases = {
      {"inverted", "pressure_min_pa: 2.0e5", "pressure_min_pa: 9.0e5",
       "controller.envelope.pressure_max_pa", "pressure_max_pa: 8.0e5", 17},
      {"algorithm", "  objective:\n",
       "  optimiser:\n    global_algorithm: GN_DIRCET_L\n  objective:\n",
       "controller.optimiser.global_algorithm", "GN_DIRCET_L", 0},
      {"no_calibration", "  " + cal + "\n", "", "controller.calibration", "control_period_s", 0},
      {"no_calibration_file", "continuum.yaml", "continum.yaml", "controller.calibration",
       "calibration: " + kSource, 13},
      {"initial_plan", "initial_pressure_pa: 3.0e5", "initial_pressure_pa: 9.0e5",
       "controller.initial_delay_s, initial_pressure_pa", "initial_delay_s: 0.03", 17},
      {"period", "control_period_s: 0.1", "control_period_s: 0.05", "controller.control_period_s",
       "control_period_s: 0.05", 18},
      {"partition", "partition: hil_test_", "partition: hil_*_test_", "dds.partition",
       "partition: hil_*", 11},
      {"deadline", "  loopback: true\n", "  loopback: true\n  command_deadline_s: 1.0e-10\n",
       "dds.command_deadline_s", "command_deadline_s: 1.0e-10", 20},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const std::string dir = config(std::string("config_") + c.name, {{c.from, c.to}});
    const char* process = k % 2 ? " valve-sim " : " control ";
    int status = 0;
    const std::string out =
        run("timeout 20 " + std::string(PINBLAST_CLI) + process + dir + "/hil.yaml", &status);
    const std::string want = position_of(dir, c.locate, c.skip) + ": " + c.key + ": ";
    EXPECT_EQ(status, 2) << c.name;
    EXPECT_NE(out.find(want), std::string::npos) << c.name << ": wanted '" << want << "'";
  }
}

// A real `pinblast valve-sim` on a partition of the test's own (its standard output, where it
// prints each setpoint its fault injection drops, in DIR/valve-sim.log), and this process in the
// controller's place: a ValveSetpoint writer and a ValveState reader on that partition.
class ValveSim : public ::testing::Test {
 protected:
  using State = pinblast::dds::ValveState;
  using Setpoint = pinblast::dds::ValveSetpoint;

  void start(const std::string& name,
             const std::vector<std::pair<std::string, std::string>>& replace = {}) {
    using namespace pinblast;
    dir_ = config(name, replace);
    cfg_ = hil::load_hil_config(dir_ + "/hil.yaml");
    const std::string log = dir_ + "/valve-sim.log";
    valves_ = ::fork();
    if (valves_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) ::dup2(fd, 1);
      ::execl(PINBLAST_CLI, PINBLAST_CLI, "valve-sim", (dir_ + "/hil.yaml").c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ASSERT_GT(valves_, 0);
    dds_ = std::make_unique<Endpoints>(cfg_.dds);
    for (auto until = deadline(10);
         dds_->writer.matched_readers() == 0 || dds_->reader.matched_writers() == 0;) {
      ASSERT_LT(std::chrono::steady_clock::now(), until) << "the valve simulator never matched";
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  void TearDown() override {
    if (valves_ > 0) {
      // Still alive after all of it: the simulator has not crashed.
      EXPECT_EQ(::waitpid(valves_, nullptr, WNOHANG), 0);
      ::kill(valves_, SIGTERM);
      ::waitpid(valves_, nullptr, 0);
    }
  }

  // A command the valves accept: mid-envelope pressure, 5 ms open, fired 50 ms after its issue
  // (when written), or `fire_after_ns` after now.
  Setpoint command(std::uint32_t source, std::uint64_t sequence,
                   std::int64_t fire_after_ns = 0) const {
    Setpoint sp{};
    if (fire_after_ns > 0) {
      sp.issued_at_ns = pinblast::hil::plant_now_ns();
      sp.fire_time_ns = sp.issued_at_ns + fire_after_ns;
    }
    sp.tray = cfg_.tray;
    sp.source = source;
    sp.open_duration_ns = 5'000'000;
    sp.pressure_pa = 0.5 * (cfg_.control.loop.envelope.pressure_min_pa +
                            cfg_.control.loop.envelope.pressure_max_pa);
    sp.plan_id = sequence;
    sp.sequence_number = sequence;
    return sp;
  }

  // Writes `sp`, its issue, fire and valid-until times filled in where 0 (now, now + 50 ms,
  // now + 500 ms); the plant time it was written at.
  std::int64_t write(Setpoint sp) {
    const std::int64_t now = pinblast::hil::plant_now_ns();
    if (sp.issued_at_ns == 0) sp.issued_at_ns = now;
    if (sp.valid_until_ns == 0) sp.valid_until_ns = now + 500'000'000;
    if (sp.fire_time_ns == 0) sp.fire_time_ns = now + 50'000'000;
    EXPECT_TRUE(dds_->writer.write(sp));
    return now;
  }

  // Every ValveState taken until `done` holds for one of them (true: that one) or `seconds` pass.
  std::optional<State> wait_for(const std::function<bool(const State&)>& done,
                                double seconds = 3) {
    for (auto until = deadline(seconds); std::chrono::steady_clock::now() < until;) {
      const std::size_t n = dds_->reader.take(dds_->got.span());
      for (std::size_t i = 0; i < n; ++i)
        if (done(dds_->got[i])) return dds_->got[i];
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return std::nullopt;
  }

  // Writes `sp` and waits for its source to report `want` (and, when given, to have executed
  // sequence number `executed` last), or 3 s; prints what came and how soon.
  std::optional<State> expect_fault(const Setpoint& sp, pinblast_ValveFault want, const char* what,
                                    std::uint64_t executed = 0) {
    const auto t0 = std::chrono::steady_clock::now();
    write(sp);
    const std::optional<State> got = wait_for([&](const State& s) {
      return s.source == sp.source && s.fault_code == want &&
             (executed == 0 || s.last_sequence_number == executed);
    });
    std::printf("%-44s fault %d %s after %.0f ms\n", what, static_cast<int>(want),
                got ? "reported" : "NOT reported",
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count());
    EXPECT_TRUE(got) << what;
    return got;
  }

  std::string log() const {
    std::ifstream in(dir_ + "/valve-sim.log");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  static std::chrono::steady_clock::time_point deadline(double s) {
    return std::chrono::steady_clock::now() +
           std::chrono::microseconds(static_cast<long>(s * 1e6));
  }

  struct Endpoints {
    explicit Endpoints(const pinblast::dds::DdsConfig& c)
        : participant(c),
          setpoints(participant),
          states(participant),
          writer(participant, setpoints),
          reader(participant, states, 64),
          got(64) {}
    pinblast::dds::Participant participant;
    pinblast::dds::Topic<Setpoint> setpoints;
    pinblast::dds::Topic<State> states;
    pinblast::dds::Writer<Setpoint> writer;
    pinblast::dds::Reader<State> reader;
    pinblast::dds::SampleBuffer<State> got;
  };

  std::string dir_;
  pinblast::hil::HilConfig cfg_;
  pid_t valves_ = -1;
  std::unique_ptr<Endpoints> dds_;
};

// ValveState is keep-last 1 per source: a one-off report (a refusal) is the newest only until
// the valve's next state. For the tests of one-off reports, no periodic states (one per 10 s)
// and no firing while they run (fired 0.9 s after issue).
const std::pair<std::string, std::string> kNoPeriodicStates{
    "safe_timeout_s: 0.5", "safe_timeout_s: 0.5\n  state_period_s: 10"};
constexpr std::int64_t kLateFire = 900'000'000;

// Setpoints as a hostile or broken peer would write them: each refused, with the reason in the
// source's ValveState; a valve configured stuck closed reports it when commanded open.
TEST_F(ValveSim, valves_refuse_bad_commands_and_report_injected_faults) {
  start("refuse", {{"stuck_closed: []", "stuck_closed: [1]"}, kNoPeriodicStates});
  const pinblast::controller::Envelope& e = cfg_.control.loop.envelope;
  const Setpoint good = command(0, 100, kLateFire);
  expect_fault(good, pinblast_FAULT_NONE, "a valid command, accepted", 100);
  expect_fault(good, pinblast_FAULT_DUPLICATE, "the same sequence number again");
  expect_fault(command(0, 50), pinblast_FAULT_OUT_OF_ORDER, "an older sequence number");
  Setpoint stale = command(0, 101);
  stale.issued_at_ns = pinblast::hil::plant_now_ns() - 2'000'000'000;
  stale.valid_until_ns = pinblast::hil::plant_now_ns() - 1'000'000'000;
  stale.fire_time_ns = stale.issued_at_ns;
  expect_fault(stale, pinblast_FAULT_STALE, "past its valid-until");
  Setpoint strong = command(0, 102);
  strong.pressure_pa = 10.0 * e.pressure_max_pa;
  expect_fault(strong, pinblast_FAULT_OUT_OF_ENVELOPE, "ten times the highest pressure");
  Setpoint broken = command(0, 103);
  broken.pressure_pa = std::nan("");
  broken.open_duration_ns = -1;
  expect_fault(broken, pinblast_FAULT_OUT_OF_ENVELOPE, "a NaN pressure, a negative duration");
  expect_fault(command(1, 100), pinblast_FAULT_STUCK_CLOSED,
               "source 1 stuck closed, commanded open");
}

// Source 1 stays open past its close time; source 0, commanded alike, closes and reports nothing.
TEST_F(ValveSim, valve_stuck_open_is_reported_as_fault) {
  start("stuck_open", {{"stuck_open: []", "stuck_open: [1]"}});
  write(command(0, 10));
  const std::optional<State> stuck =
      expect_fault(command(1, 10), pinblast_FAULT_STUCK_OPEN, "source 1 stuck open, shut");
  ASSERT_TRUE(stuck);
  EXPECT_EQ(stuck->state, pinblast_VALVE_FAULT);
  EXPECT_EQ(stuck->last_sequence_number, 10u);
  // Source 0 fired and closed (its periodic state after its close time): idle, no fault.
  const std::int64_t closed = pinblast::hil::plant_now_ns();
  const std::optional<State> healthy = wait_for([&](const State& s) {
    return s.source == 0 && s.last_sequence_number == 10 && s.stamp_ns > closed;
  });
  ASSERT_TRUE(healthy);
  EXPECT_EQ(healthy->fault_code, pinblast_FAULT_NONE);
  EXPECT_EQ(healthy->state, pinblast_VALVE_IDLE);
}

// Source 1's regulator delivers 70 % of what it should: reported once its pressure rises, its
// measured pressure 0.7 of the expected one. Source 0, opened 8 ms after the same step from 0
// (as the controller's fire lead has it: its pressure a third of the way up, tau 20 ms), is not.
TEST_F(ValveSim, valve_pressure_sag_is_reported_as_fault) {
  start("sag", {{"pressure_sag: []", "pressure_sag: [1]"}});
  const Setpoint healthy = command(0, 10, 5'000'000), sagging = command(1, 10, 5'000'000);
  const std::int64_t now = healthy.issued_at_ns;
  write(healthy);
  const std::optional<State> sag =
      expect_fault(sagging, pinblast_FAULT_PRESSURE_SAG, "source 1 sagging, commanded");
  ASSERT_TRUE(sag);
  EXPECT_EQ(sag->state, pinblast_VALVE_FAULT);
  EXPECT_GT(sag->measured_pressure_pa, 0.0);
  EXPECT_LT(sag->measured_pressure_pa, 0.7 * healthy.pressure_pa * (1 + 1e-9));
  const std::int64_t closed = now + 20'000'000;  // fire lead, dead time, lag, open, margin
  const std::optional<State> ok = wait_for([&](const State& s) {
    return s.source == 0 && s.last_sequence_number == 10 && s.stamp_ns > closed;
  });
  ASSERT_TRUE(ok);
  std::printf("source 0 at %.0f Pa, source 1 at %.0f Pa (setpoint %.0f Pa)\n",
              ok->measured_pressure_pa, sag->measured_pressure_pa, healthy.pressure_pa);
  EXPECT_EQ(ok->fault_code, pinblast_FAULT_NONE);
  EXPECT_NE(ok->state, pinblast_VALVE_FAULT);
}

// A gap in a source's sequence numbers is setpoints lost on the way: 101 and 102 never sent.
TEST_F(ValveSim, skipped_sequence_numbers_are_reported_as_missed_commands) {
  start("gap", {kNoPeriodicStates});
  const auto late = [&](std::uint64_t sequence) { return command(0, sequence, kLateFire); };
  expect_fault(late(100), pinblast_FAULT_NONE, "sequence 100", 100);
  const std::optional<State> gap =
      expect_fault(late(103), pinblast_FAULT_MISSED_COMMAND, "sequence 103 after 100", 103);
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->missed_commands, 2u);
  const std::optional<State> next =
      expect_fault(late(104), pinblast_FAULT_NONE, "sequence 104 after 103", 104);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->missed_commands, 2u);
}

// Half the setpoints dropped by fault injection (each printed by the simulator, the ground
// truth): the valve counts as missed exactly the dropped ones between the first and the last
// it executed. Each setpoint is written once the one before was executed or dropped: the valve's
// reader keeps the last 8 per source, and a valve process stalled 8 setpoints long (10 ms apart,
// a loaded machine) lost one more in DDS, rightly counted as missed too (21 against 20).
TEST_F(ValveSim, dropped_setpoints_are_counted_by_the_valve) {
  start("drops", {{"drop_fraction: 0", "drop_fraction: 0.5"}});
  constexpr std::uint64_t first = 1001, count = 40;
  for (std::uint64_t k = first; k < first + count; ++k) {
    write(command(0, k));
    const std::string drop = "dropped setpoint source 0 sequence " + std::to_string(k) + " ";
    bool done = false;
    for (auto until = deadline(3); !done && std::chrono::steady_clock::now() < until;)
      done = wait_for([&](const State& s) { return s.source == 0 && s.last_sequence_number == k; },
                      0.002) ||
             log().find(drop) != std::string::npos;
    ASSERT_TRUE(done) << "setpoint " << k << " neither executed nor dropped";
  }
  std::set<std::uint64_t> dropped;
  const std::string text = log();
  const std::regex line("dropped setpoint source 0 sequence (\\d+)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line);
       it != std::sregex_iterator(); ++it)
    dropped.insert(std::stoull((*it)[1]));
  std::uint64_t lo = 0, hi = 0, between = 0;
  for (std::uint64_t k = first; k < first + count; ++k)
    if (!dropped.count(k)) {
      if (lo == 0) lo = k;
      hi = k;
    }
  for (const std::uint64_t k : dropped) between += k > lo && k < hi;
  const std::optional<State> last = wait_for(
      [&](const State& s) { return s.source == 0 && s.last_sequence_number == hi; });
  ASSERT_TRUE(last) << "the last command not dropped, " << hi << ", never executed";
  std::printf("%zu of %llu setpoints dropped, %llu of them between the first and the last "
              "executed (%llu, %llu); the valve counts %llu missed\n",
              dropped.size(), static_cast<unsigned long long>(count),
              static_cast<unsigned long long>(between), static_cast<unsigned long long>(lo),
              static_cast<unsigned long long>(hi),
              static_cast<unsigned long long>(last->missed_commands));
  EXPECT_GT(dropped.size(), 0u);
  EXPECT_LT(dropped.size(), count);
  EXPECT_GE(last->missed_commands, between);  // every injected drop is seen
  EXPECT_EQ(last->missed_commands, between);  // and nothing else was lost
}

// The regulator is a first-order lag: after a step from 0 at t0 (the tick the command was taken
// in) the measured pressure is P (1 - exp(-(t - t0) / tau)), 63 % of the step at t0 + tau
// (tau 0.1 s, a state every 10 ms, each stamped with the tick it was sampled in). ValveState is
// keep-last 1, so t0 is not read off the state reporting the command (a later one may replace it
// before this process takes it) but implied by the first state taken; every later one must agree.
TEST_F(ValveSim, regulator_reaches_sixty_three_percent_of_a_step_after_its_time_constant) {
  start("regulator", {{"regulator_time_constant_s: 0.02", "regulator_time_constant_s: 0.1\n  "
                                                           "state_period_s: 0.01"}});
  constexpr double tau = 0.1;
  const Setpoint step = command(0, 10);
  const std::int64_t written = write(step);
  std::vector<std::pair<std::int64_t, double>> states;  // stamp, share of the step
  wait_for(
      [&](const State& s) {
        if (s.source != 0 || s.last_sequence_number != 10) return false;
        states.emplace_back(s.stamp_ns, s.measured_pressure_pa / step.pressure_pa);
        return static_cast<double>(s.stamp_ns - states[0].first) * 1e-9 > 3 * tau;
      },
      2.0);
  ASSERT_GE(states.size(), 10u);
  const double t0 =
      static_cast<double>(states[0].first) * 1e-9 + tau * std::log1p(-states[0].second);
  double worst = 0.0, share_near_tau = -1.0, t_near_tau = 1.0;
  for (const auto& [stamp, share] : states) {
    const double t = static_cast<double>(stamp) * 1e-9 - t0;
    worst = std::max(worst, std::abs(share - (1.0 - std::exp(-t / tau))));
    if (std::abs(t - tau) < std::abs(t_near_tau - tau)) {
      t_near_tau = t;
      share_near_tau = share;
    }
  }
  std::printf("%zu states over 3 tau, the step %.2f ms after the write: largest deviation from "
              "1 - exp(-t/tau) %.2g of the step; at t = %.1f ms (tau %.0f ms) %.4f of the step\n",
              states.size(), 1e3 * (t0 - static_cast<double>(written) * 1e-9), worst,
              1e3 * t_near_tau, 1e3 * tau, share_near_tau);
  EXPECT_GE(t0, static_cast<double>(written) * 1e-9 - 1e-6);  // taken after it was written
  EXPECT_LE(std::abs(t_near_tau - tau), 0.01);
  // 63 % at tau, give or take the steepest slope between the nearest state and tau times their
  // distance.
  EXPECT_NEAR(share_near_tau, 1.0 - std::exp(-1.0),
              std::exp(-std::min(t_near_tau, tau) / tau) / tau * std::abs(t_near_tau - tau) + 1e-6);
  EXPECT_LE(worst, 1e-6);
}

// A valve opens dead_time_s + opening_lag_s after its fire time, plus seeded normal jitter of
// standard deviation jitter_s (10 ms here, tick 0.5 ms): over 40 firings the mean lateness is
// the dead time and lag, the spread the jitter, each within 3 standard errors. The opening's
// state carries the valve's opening time, so a tick the machine's load delays shifts neither
// (a tick-time stamp once gave a 33 ms spread with the suite running beside it).
TEST_F(ValveSim, valve_opens_after_dead_time_and_lag_with_the_configured_jitter) {
  // Open 0.2 s and no periodic states: the state reporting an opening stays the newest until the
  // next round's command (keep-last 1), however late this process takes it.
  start("jitter",
        {{"jitter_s: 0.0002", "jitter_s: 0.01\n  tick_s: 0.0005\n  max_open_duration_s: 0.5"},
         kNoPeriodicStates});
  constexpr double sigma = 0.01, tick = 0.0005;
  const double delay = cfg_.valves.dead_time_s + cfg_.valves.opening_lag_s;
  std::vector<double> late;
  for (std::uint64_t round = 1; round <= 20; ++round) {
    Setpoint sp = command(0, round, 45'000'000);
    const std::int64_t fire = sp.fire_time_ns;
    sp.open_duration_ns = 200'000'000;
    write(sp);
    sp.source = 1;
    write(sp);
    bool opened[2] = {false, false};
    const std::optional<State> both = wait_for([&](const State& s) {
      if (s.source < 2 && s.last_sequence_number == round && s.state == pinblast_VALVE_FIRING &&
          !opened[s.source]) {
        opened[s.source] = true;
        late.push_back(static_cast<double>(s.stamp_ns - fire) * 1e-9 - delay);
      }
      return opened[0] && opened[1];
    });
    ASSERT_TRUE(both) << "round " << round << ": a valve never reported opening";
  }
  double mean = 0.0, var = 0.0;
  for (const double x : late) mean += x / late.size();
  for (const double x : late) var += (x - mean) * (x - mean) / (late.size() - 1);
  const double sd = std::sqrt(var), n = static_cast<double>(late.size());
  std::printf("%zu openings: lateness past dead time + lag %.2f ms mean, %.2f ms std "
              "(jitter %.1f ms, tick %.1f ms)\n",
              late.size(), 1e3 * mean, 1e3 * sd, 1e3 * sigma, 1e3 * tick);
  EXPECT_NEAR(mean, 0.0, 3 * sigma / std::sqrt(n));
  EXPECT_NEAR(sd, sigma, 3 * sigma / std::sqrt(2 * (n - 1)));
}

}  // namespace
