// Who may fire a valve (docs/dds.md): the controller, the valve simulator and the hil monitor
// under DDS Security, each with its own identity made at test time by tools/make-dds-security.sh.
// A real `pinblast valve-sim` process holds the valves' identity; this process, with the
// controller's identity (the monitor's in its own test), writes setpoints and watches the
// valves' state, and an intruder is a second process (tests/dds_peer command). An intruder is
// judged by the valve's reports and the match counts, not by return codes: a remote refusal is
// silent on the writer's side.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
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

using namespace pinblast;
using test::config;

// "loopback: true" followed by tools/dds-security.yaml, the dds.security block of a
// configuration whose folder holds the script's files in sec/ (the block docs/dds.md shows).
std::string security_block() {
  std::ifstream in(test::kSource + "/tools/dds-security.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return "loopback: true\n" + s.str();
}

// Runs the script into `out`; false (its errors printed) when it fails.
bool make_security(const std::string& out) {
  int status = -1;
  test::run("bash " + test::kSource + "/tools/make-dds-security.sh " + out + " >/dev/null",
            &status);
  return status == 0;
}

// A secured configuration in a fresh folder, the script's files in its sec/.
struct Secured {
  std::string dir;
  hil::HilConfig cfg;
};
Secured secured(const std::string& name) {
  Secured s;
  s.dir = config(name, {{"loopback: true", security_block()}});
  EXPECT_TRUE(make_security(s.dir + "/sec"));
  s.cfg = hil::load_hil_config(s.dir + "/hil.yaml");
  return s;
}

dds::ValveSetpoint setpoint(const hil::HilConfig& cfg, std::uint64_t sequence) {
  const std::int64_t now = hil::plant_now_ns();
  dds::ValveSetpoint sp{};
  sp.tray = cfg.tray;
  sp.source = 0;
  sp.fire_time_ns = now + 20'000'000;
  sp.open_duration_ns = 5'000'000;
  sp.pressure_pa =
      0.5 * (cfg.control.loop.envelope.pressure_min_pa + cfg.control.loop.envelope.pressure_max_pa);
  sp.plan_id = sequence;
  sp.sequence_number = sequence;
  sp.issued_at_ns = now;
  sp.valid_until_ns = now + 500'000'000;
  return sp;
}

// This process's participant (one identity per process and domain: Cyclone 0.10.2 keeps one
// permissions document per domain): the valves' states, remembering the highest sequence number
// source 0 has reported executed, and a setpoint writer once made.
struct Station {
  dds::Participant participant;
  dds::Topic<dds::ValveState> state_topic{participant};
  dds::Topic<dds::ValveSetpoint> setpoint_topic{participant};
  dds::Reader<dds::ValveState> reader{participant, state_topic, 64};
  std::optional<dds::Writer<dds::ValveSetpoint>> writer;
  dds::SampleBuffer<dds::ValveState> got{64};
  std::uint64_t highest_executed = 0;
  int states = 0;

  explicit Station(const dds::DdsConfig& c) : participant(c) {}
  void make_writer() { writer.emplace(participant, setpoint_topic); }
  void poll() {
    for (std::size_t n; (n = reader.take(got.span())) > 0;)
      for (std::size_t i = 0; i < n; ++i) {
        ++states;
        if (got[i].source == 0)
          highest_executed = std::max(highest_executed, got[i].last_sequence_number);
      }
  }
  // True once source 0 reported `sequence` (or a later one) executed, within `seconds`.
  bool executed(std::uint64_t sequence, double seconds) {
    return test::wait_for(seconds, [&] {
      poll();
      return highest_executed >= sequence;
    });
  }
  // True once the writer and the reader both matched the valve simulator, within `seconds`.
  bool matched(double seconds) {
    return test::wait_for(
        seconds, [&] { return writer->matched_readers() > 0 && reader.matched_writers() > 0; });
  }
};

// The handshake takes about 0.35 s on loopback; an intruder writes for four times as long.
constexpr double kIntruderLifetimeS = 1.5;

// An intruder process (tests/dds_peer command, `security_files` empty or "CA GOVERNANCE CERT KEY
// PERMISSIONS") writes valid setpoints to a secured valve simulator for kIntruderLifetimeS, while
// this process, with the controller's identity, watches the valves' state: no reader ever matches
// the intruder's writer and the valve never reports its sequence numbers; the controller's own
// command, written afterwards, is executed (so the valve was listening all along).
void expect_no_command_accepted(const Secured& s, const std::string& security_files) {
  const test::Child valves("valve-sim", s.dir + "/hil.yaml");
  ASSERT_TRUE(valves.started());
  Station controller(hil::participant_config(s.cfg, hil::Role::controller));
  controller.make_writer();
  ASSERT_TRUE(controller.matched(10)) << "the controller's identity never matched the valves";

  const dds::ValveSetpoint valid = setpoint(s.cfg, 1);
  char args[160];
  std::snprintf(args, sizeof args, " command %d %s %.3f %.6g ", s.cfg.dds.domain_id,
                s.cfg.dds.partition.c_str(), kIntruderLifetimeS, valid.pressure_pa);
  std::string out;
  std::atomic<bool> done = false;
  std::thread intruder([&] {
    out = test::run(std::string(PINBLAST_DDS_PEER) + args + security_files);
    done = true;
  });
  while (!done) {
    controller.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  intruder.join();
  controller.poll();
  unsigned long long wrote = 0;
  unsigned matched = 99;
  const std::size_t at = out.find("wrote ");
  ASSERT_NE(at, std::string::npos) << "the intruder did not run";
  std::sscanf(out.c_str() + at, "wrote %llu matched %u", &wrote, &matched);
  std::printf(
      "the intruder wrote %llu setpoints over %.1f s: at most %u matched readers; the "
      "valve's highest executed sequence %llu, %d valve states seen meanwhile\n",
      wrote, kIntruderLifetimeS, matched,
      static_cast<unsigned long long>(controller.highest_executed), controller.states);
  EXPECT_GT(wrote, 20u);
  EXPECT_EQ(matched, 0u);
  EXPECT_EQ(controller.highest_executed, 0u);
  EXPECT_GT(controller.states, 0) << "the valves reported nothing: the window proves nothing";

  const std::uint64_t own = 5000;
  ASSERT_TRUE(controller.writer->write(setpoint(s.cfg, own)));
  EXPECT_TRUE(controller.executed(own, 2)) << "the controller's own command was not executed";
  EXPECT_TRUE(valves.running());
}

TEST(HilSecurity, controller_identity_commands_a_secured_valve) {
  const Secured s = secured("sec_accept");
  const test::Child valves("valve-sim", s.dir + "/hil.yaml");
  ASSERT_TRUE(valves.started());
  const auto started = std::chrono::steady_clock::now();
  Station controller(hil::participant_config(s.cfg, hil::Role::controller));
  controller.make_writer();
  ASSERT_TRUE(controller.matched(10)) << "the secured valve simulator never matched";
  const double matched_s = test::seconds_since(started);
  ASSERT_TRUE(controller.writer->write(setpoint(s.cfg, 100)));
  const auto written = std::chrono::steady_clock::now();
  const bool executed = controller.executed(100, 3);
  std::printf(
      "secured: matched %.3f s after the valve simulator was started; sequence 100 "
      "%s after %.1f ms\n",
      matched_s, executed ? "executed" : "NOT executed", 1e3 * test::seconds_since(written));
  EXPECT_TRUE(executed);
  EXPECT_EQ(controller.writer->matched_readers(), 1u);
}

TEST(HilSecurity, identity_from_another_ca_gets_no_command_accepted) {
  const Secured s = secured("sec_other_ca");
  // Another CA's "controller": the same subject name, its own CA, governance and permissions.
  const std::string other = s.dir + "/other";
  ASSERT_TRUE(make_security(other));
  expect_no_command_accepted(s, other + "/ca.pem " + other + "/governance.p7s " + other +
                                    "/controller.pem " + other + "/controller.key " + other +
                                    "/controller-permissions.p7s");
}

TEST(HilSecurity, unsecured_participant_gets_no_command_accepted) {
  expect_no_command_accepted(secured("sec_unsecured"), "");
}

// The monitor's permissions grant no publication: its own access control refuses the writer.
// With the controller's permissions document instead, no grant names its subject and the
// participant itself is refused.
TEST(HilSecurity, monitor_identity_cannot_write_setpoints) {
  const Secured s = secured("sec_monitor");
  const test::Child valves("valve-sim", s.dir + "/hil.yaml");
  ASSERT_TRUE(valves.started());
  dds::DdsConfig borrowed = hil::participant_config(s.cfg, hil::Role::monitor);
  borrowed.security.identity.permissions = s.dir + "/sec/controller-permissions.p7s";
  std::optional<dds::DdsError> no_grant;
  try {
    const dds::Participant p(borrowed);
  } catch (const dds::DdsError& e) {
    no_grant = e;
  }
  ASSERT_TRUE(no_grant.has_value()) << "a participant was created with another's permissions";
  std::printf("the monitor with the controller's permissions: %s\n", no_grant->what());
  EXPECT_EQ(no_grant->call(), "dds_create_participant");

  Station monitor(hil::participant_config(s.cfg, hil::Role::monitor));
  std::optional<dds::DdsError> refused;
  try {
    monitor.make_writer();
  } catch (const dds::DdsError& e) {
    refused = e;
  }
  ASSERT_TRUE(refused.has_value()) << "the monitor created a ValveSetpoint writer";
  std::printf("the monitor's writer: %s\n", refused->what());
  EXPECT_EQ(refused->call(), "dds_create_writer");
  EXPECT_EQ(refused->code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);

  // It still reads the valves, which executed nothing.
  EXPECT_TRUE(test::wait_for(5, [&] {
    monitor.poll();
    return monitor.states > 0;
  }));
  EXPECT_EQ(monitor.reader.matched_writers(), 1u);
  EXPECT_EQ(monitor.highest_executed, 0u);
}

TEST(HilSecurity, second_identity_in_one_process_and_domain_is_refused) {
  const Secured s = secured("sec_second");
  const dds::Participant controller(hil::participant_config(s.cfg, hil::Role::controller));
  const dds::Participant again(hil::participant_config(s.cfg, hil::Role::controller));
  EXPECT_THROW(dds::Participant(hil::participant_config(s.cfg, hil::Role::monitor)),
               std::invalid_argument);
}

// The whole loop secured: `pinblast hil` with the controller, the valves and its own monitor
// each under its identity reaches the target. The monitor's rows begin once its handshakes are
// done (0.5-1.4 s, longer under the sanitizers), so the criterion is the end of the run, not the
// cycle count of the unsecured test: the median of the last five measured rates within 5 %.
TEST(HilSecurity, secured_loop_reaches_its_target_with_each_process_its_own_identity) {
  const Secured s = secured("sec_loop");
  test::hil(s.dir, "--seconds 3");
  const std::vector<test::Row> r = test::rows(s.dir);
  ASSERT_GE(r.size(), 10u);
  std::vector<double> last;
  for (std::size_t k = r.size() - 5; k < r.size(); ++k) last.push_back(r[k].measured);
  std::sort(last.begin(), last.end());
  std::printf("secured loop: first row at %.2f s, %zu rows, within 5 %% of %.0f from row %zu; "
              "median of the last five %.2f\n",
              r[0].t, r.size(), r[0].target, test::settled_from(r, 0.05), last[2]);
  EXPECT_NEAR(last[2], r.back().target, 0.05 * r.back().target);
  for (const test::Row& x : r) EXPECT_EQ(x.safe, 0);
}

TEST(HilSecurity, missing_security_file_is_refused_with_its_key_and_position) {
  // The block without the script's files.
  const std::string dir = config("sec_missing", {{"loopback: true", security_block()}});
  int status = 0;
  const std::string out =
      test::run(std::string(PINBLAST_CLI) + " valve-sim " + dir + "/hil.yaml", &status);
  EXPECT_EQ(status, 2);
  // The key's own line in the written file.
  std::ifstream in(dir + "/hil.yaml");
  int line = 0, at = 0;
  for (std::string text; std::getline(in, text) && at == 0;)
    if (++line, text.find("identity_ca:") != std::string::npos) at = line;
  ASSERT_GT(at, 0);
  EXPECT_NE(out.find("hil.yaml:" + std::to_string(at) +
                     ":18: dds.security.identity_ca: no such file: " + dir + "/sec/ca.pem"),
            std::string::npos)
      << out;
}

TEST(HilSecurity, unknown_security_key_is_refused_with_the_nearest_key) {
  std::string block = security_block();
  block.replace(block.find("private_key: sec/valves.key"), 11, "privat_key");
  const std::string dir = config("sec_badkey", {{"loopback: true", block}});
  ASSERT_TRUE(make_security(dir + "/sec"));
  int status = 0;
  const std::string out =
      test::run(std::string(PINBLAST_CLI) + " control " + dir + "/hil.yaml", &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(out.find("dds.security.valves.privat_key: unknown key; did you mean 'private_key'?"),
            std::string::npos);
}

}  // namespace
