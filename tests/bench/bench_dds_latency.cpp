// Setpoint publish-to-valve latency over loopback DDS between two processes: this one writes a
// ValveSetpoint, a responder (tests/dds_peer echo) takes it and answers with a ValveState that
// carries the time it took it. Per setpoint:
//   one_way = responder's take time - write time  (both CLOCK_MONOTONIC, one machine)
//   rtt     = answer taken here - write time
// reported as p50/p99/max counters in microseconds (one setpoint in flight at a time; waitsets
// on both sides, the QoS of the shipped topics, the shipped loopback configuration). A setpoint
// whose answer does not come within 1 s counts as lost; a late one (a retransmission) counts in
// the maximum.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "interfaces/dds/topics.hpp"
#include "tests/dds_peer_process.hpp"

namespace {

using namespace pinblast::dds;
using Clock = std::chrono::steady_clock;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

double percentile_us(std::vector<std::int64_t>& ns, double q) {
  if (ns.empty()) return 0.0;
  const std::size_t k = std::min(ns.size() - 1, static_cast<std::size_t>(q * ns.size()));
  std::nth_element(ns.begin(), ns.begin() + static_cast<std::ptrdiff_t>(k), ns.end());
  return ns[k] * 1e-3;
}

void report(benchmark::State& st, const std::string& name, std::vector<std::int64_t> ns) {
  st.counters[name + "_p50_us"] = percentile_us(ns, 0.50);
  st.counters[name + "_p99_us"] = percentile_us(ns, 0.99);
  st.counters[name + "_max_us"] = ns.empty() ? 0.0 : *std::max_element(ns.begin(), ns.end()) * 1e-3;
}

void BM_setpoint_to_valve(benchmark::State& st) {
  DdsConfig config;
  config.domain_id = 174;
  config.partition = "pinblast_bench_" + std::to_string(::getpid());
  pinblast::testing::PeerProcess valve(
      {PINBLAST_DDS_PEER, "echo", std::to_string(config.domain_id), config.partition, "600"});
  if (!valve.wait_ready(std::chrono::seconds(10))) {
    st.SkipWithError("responder did not start");
    return;
  }
  const Participant participant(config);
  const Topic<ValveSetpoint> setpoints(participant);
  const Topic<ValveState> states(participant);
  const Writer<ValveSetpoint> writer(participant, setpoints);
  Reader<ValveState> reader(participant, states, 4);
  WaitSet waitset(participant);
  waitset.attach(reader.data_condition(), 1);
  const auto end = Clock::now() + std::chrono::seconds(10);
  while ((writer.matched_readers() == 0 || reader.matched_writers() == 0) && Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (writer.matched_readers() == 0 || reader.matched_writers() == 0) {
    st.SkipWithError("responder not matched");
    return;
  }

  const std::size_t n = static_cast<std::size_t>(st.max_iterations);
  std::vector<std::int64_t> one_way, rtt;
  one_way.reserve(n);
  rtt.reserve(n);
  ValveSetpoint s{};
  s.source = 1;
  s.pressure_pa = 5e5;
  ValveState answer[4]{};
  std::int64_t lost = 0;
  for (auto _ : st) {
    ++s.sequence_number;
    s.issued_at_ns = now_ns();
    s.valid_until_ns = s.issued_at_ns + config.command_lifespan_ns;
    writer.write(s);
    bool answered = false;
    while (!answered && waitset.wait(std::chrono::seconds(1)) > 0) {
      const std::size_t got = reader.take(answer);
      const std::int64_t t = now_ns();
      for (std::size_t i = 0; i < got; ++i) {
        if (answer[i].last_sequence_number != s.sequence_number) continue;
        one_way.push_back(answer[i].stamp_ns - s.issued_at_ns);
        rtt.push_back(t - s.issued_at_ns);
        answered = true;
      }
    }
    lost += answered ? 0 : 1;
  }
  s.sequence_number = 0;  // ends the responder
  writer.write(s);
  valve.wait();
  report(st, "one_way", one_way);
  report(st, "rtt", rtt);
  st.counters["lost"] = static_cast<double>(lost);
}

}  // namespace

BENCHMARK(BM_setpoint_to_valve)->Iterations(20000)->Unit(benchmark::kMicrosecond)->UseRealTime();

BENCHMARK_MAIN();
