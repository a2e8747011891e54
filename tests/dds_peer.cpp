// A second process on the plant's DDS domain, for the tests and the latency benchmark.
//
//   dds_peer echo DOMAIN PARTITION LIFETIME_S
//     answers every ValveSetpoint with a ValveState of its source carrying the setpoint's
//     sequence_number (last_sequence_number) and pressure, and the time it was taken on
//     CLOCK_MONOTONIC (stamp_ns, the clock std::chrono::steady_clock reads in every process), as
//     a valve acknowledging it; ends on a setpoint with sequence_number 0, or after LIFETIME_S.
//   dds_peer publish DOMAIN PARTITION LIFETIME_S LEASE_NS write|assert
//     writes a ValveSetpoint for source 1 every 20 ms (a controller's commands with the given
//     liveliness lease) until killed, or for LIFETIME_S; with `assert`, writes one and then only
//     asserts its participant's liveliness every 20 ms.
//   dds_peer bad-state DOMAIN PARTITION LIFETIME_S
//     writes a ValveState for source 1 whose state is past the enumeration's last value, then a
//     valid one for source 2, and stays for LIFETIME_S (the states are transient-local: a reader
//     that comes later still gets them).
//   dds_peer command DOMAIN PARTITION LIFETIME_S PRESSURE_PA [CA GOVERNANCE CERT KEY PERMISSIONS]
//     writes a valid ValveSetpoint for source 0 every 20 ms for LIFETIME_S (sequence numbers
//     from 1001, fire time 20 ms ahead, valid 0.5 s), under DDS Security when the five files are
//     given (CA both identity and permissions CA); then prints "wrote N matched M", M the most
//     readers its writer matched at once.
//
// Prints "ready" on stdout once its endpoints exist. The lifetime bounds it even when the process
// that started it dies first.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "interfaces/dds/topics.hpp"

namespace {

using namespace pinblast::dds;
using Clock = std::chrono::steady_clock;

int echo(const DdsConfig& config, Clock::time_point end) {
  const Participant participant(config);
  const Topic<ValveSetpoint> setpoints(participant);
  const Topic<ValveState> states(participant);
  Reader<ValveSetpoint> reader(participant, setpoints, 16);
  const Writer<ValveState> writer(participant, states);
  WaitSet waitset(participant);
  waitset.attach(reader.data_condition(), 1);
  std::printf("ready\n");
  std::fflush(stdout);
  SampleBuffer<ValveSetpoint> in(16);
  while (Clock::now() < end) {
    waitset.wait(std::chrono::milliseconds(100));
    const std::size_t n = reader.take(in.span());
    const std::int64_t taken_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
            .count();
    for (std::size_t i = 0; i < n; ++i) {
      if (in[i].sequence_number == 0) return 0;
      ValveState s{};
      s.source = in[i].source;
      s.state = pinblast_VALVE_ARMED;
      s.last_sequence_number = in[i].sequence_number;
      s.measured_pressure_pa = in[i].pressure_pa;
      s.fault_code = pinblast_FAULT_NONE;
      s.stamp_ns = taken_ns;
      writer.write(s);
    }
  }
  return 0;
}

int publish(const DdsConfig& config, Clock::time_point end, bool assert_only) {
  const Participant participant(config);
  const Topic<ValveSetpoint> setpoints(participant);
  const Writer<ValveSetpoint> writer(participant, setpoints);
  std::printf("ready\n");
  std::fflush(stdout);
  ValveSetpoint s{};
  s.source = 1;
  writer.write(s);
  while (Clock::now() < end) {
    if (assert_only) {
      participant.assert_liveliness();
    } else {
      ++s.sequence_number;
      writer.write(s);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

int bad_state(const DdsConfig& config, Clock::time_point end) {
  const Participant participant(config);
  const Topic<ValveState> states(participant);
  const Writer<ValveState> writer(participant, states);
  ValveState s{};
  s.source = 1;
  s.state = static_cast<pinblast_ValveStateKind>(pinblast_VALVE_FAULT + 1);
  writer.write(s);
  s.source = 2;
  s.state = pinblast_VALVE_SAFE;
  writer.write(s);
  std::printf("ready\n");
  std::fflush(stdout);
  while (Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return 0;
}

int command(const DdsConfig& config, Clock::time_point end, double pressure_pa) {
  const Participant participant(config);
  const Topic<ValveSetpoint> setpoints(participant);
  const Writer<ValveSetpoint> writer(participant, setpoints);
  std::printf("ready\n");
  std::fflush(stdout);
  const auto now_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
        .count();
  };
  ValveSetpoint s{};
  s.source = 0;
  s.open_duration_ns = 5'000'000;
  s.pressure_pa = pressure_pa;
  s.sequence_number = 1000;
  std::uint32_t matched = 0;
  while (Clock::now() < end) {
    ++s.sequence_number;
    s.plan_id = s.sequence_number;
    s.issued_at_ns = now_ns();
    s.fire_time_ns = s.issued_at_ns + 20'000'000;
    s.valid_until_ns = s.issued_at_ns + 500'000'000;
    writer.write(s);
    matched = std::max(matched, writer.matched_readers());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("wrote %llu matched %u\n", static_cast<unsigned long long>(s.sequence_number - 1000),
              matched);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (argc < 5 ||
      (mode != "echo" && mode != "publish" && mode != "bad-state" && mode != "command") ||
      (mode == "publish" && argc < 7) || (mode == "command" && argc != 6 && argc != 11)) {
    std::fprintf(stderr,
                 "usage: dds_peer echo DOMAIN PARTITION LIFETIME_S\n"
                 "       dds_peer publish DOMAIN PARTITION LIFETIME_S LEASE_NS write|assert\n"
                 "       dds_peer bad-state DOMAIN PARTITION LIFETIME_S\n"
                 "       dds_peer command DOMAIN PARTITION LIFETIME_S PRESSURE_PA "
                 "[CA GOVERNANCE CERT KEY PERMISSIONS]\n");
    return 2;
  }
  DdsConfig config;
  config.domain_id = std::atoi(argv[2]);
  config.partition = argv[3];
  const Clock::time_point end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(std::atof(argv[4])));
  if (mode == "publish") config.controller_lease_ns = std::atoll(argv[5]);
  if (mode == "command" && argc == 11) {
    config.security.identity_ca = config.security.permissions_ca = argv[6];
    config.security.governance = argv[7];
    config.security.identity = {argv[8], argv[9], argv[10]};
  }
  try {
    if (mode == "command") return command(config, end, std::atof(argv[5]));
    if (mode == "echo") return echo(config, end);
    if (mode == "bad-state") return bad_state(config, end);
    return publish(config, end, std::string(argv[6]) == "assert");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_peer: %s\n", e.what());
    return 1;
  }
}
