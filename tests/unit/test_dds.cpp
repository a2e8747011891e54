// The plant's topics over the real Cyclone DDS on loopback: samples arrive whole, instances by
// key stay apart, nothing ever blocks past its timeout, and the QoS promises (lifespan, deadline,
// liveliness) are kept. Each test has a partition of its own (process id and test name), so
// parallel runs on one domain never see each other's samples.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "interfaces/dds/topics.hpp"
#include "tests/dds_peer_process.hpp"

namespace {

using namespace pinblast::dds;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// Not Cyclone's default (0) nor a round number another program would pick.
constexpr int test_domain = 173;

DdsConfig test_config() {
  DdsConfig c;
  c.domain_id = test_domain;
  c.partition = "pinblast_test_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return c;
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

ValveSetpoint setpoint(std::uint32_t source, std::uint64_t sequence) {
  ValveSetpoint s{};
  s.tray = 3;
  s.source = source;
  s.fire_time_ns = 1'000'000'000'123;
  s.open_duration_ns = 4'500'000;
  s.pressure_pa = 5.25e5;
  s.plan_id = 77;
  s.sequence_number = sequence;
  s.issued_at_ns = 999'999'000'000;
  s.valid_until_ns = 1'000'000'500'000;
  return s;
}

// Waits (at most `timeout`) until `reader` has data, returns whether it has.
template <class T>
bool wait_for_data(const Participant& p, const Reader<T>& reader, milliseconds timeout) {
  WaitSet ws(p);
  ws.attach(reader.data_condition(), 1);
  return ws.wait(timeout) > 0;
}

// Polls `done` every millisecond for at most `timeout`.
template <class F>
bool eventually(F done, milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(milliseconds(1));
  }
  return true;
}

// One participant with a writer and a reader of topic T.
template <class T>
struct Endpoints {
  explicit Endpoints(const DdsConfig& c)
      : participant(c),
        topic(participant),
        writer(participant, topic),
        reader(participant, topic) {}
  Participant participant;
  Topic<T> topic;
  Writer<T> writer;
  Reader<T> reader;
};

// Waits on the reader's statuses until `done(liveliness)` holds or `timeout` has passed, and
// returns the last liveliness status seen.
template <class T, class F>
LivelinessStatus wait_for_liveliness(const Participant& p, const Reader<T>& reader, F done,
                                     milliseconds timeout) {
  WaitSet ws(p);
  ws.attach(reader, 1);
  const auto end = Clock::now() + timeout;
  LivelinessStatus live = reader.liveliness();
  while (!done(live) && Clock::now() < end) {
    ws.wait(milliseconds(100));
    reader.deadline_missed();  // resets the other status that would wake the waitset again
    live = reader.liveliness();
  }
  return live;
}

TEST(DdsConfig, default_configuration_is_valid_and_on_loopback) {
  const DdsConfig c;
  EXPECT_TRUE(validate(c).empty());
  EXPECT_TRUE(c.loopback);
  const std::string xml = loopback_xml();
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
}

TEST(DdsConfig, domain_id_outside_0_to_230_is_refused_with_its_key) {
  for (const int bad : {-1, 231, 1000}) {
    DdsConfig c;
    c.domain_id = bad;
    const auto problems = validate(c);
    ASSERT_EQ(problems.size(), 1u) << bad;
    EXPECT_EQ(problems[0].key, "domain_id");
    std::printf("domain_id %d: %s\n", bad, problems[0].message.c_str());
  }
  for (const int good : {0, 230}) {
    DdsConfig c;
    c.domain_id = good;
    EXPECT_TRUE(validate(c).empty()) << good;
  }
}

TEST(DdsConfig, empty_or_pattern_partition_is_refused_with_its_key) {
  for (const std::string bad : {"", "plant*", "a b", "tray[1]"}) {
    DdsConfig c;
    c.partition = bad;
    const auto problems = validate(c);
    ASSERT_EQ(problems.size(), 1u) << bad;
    EXPECT_EQ(problems[0].key, "partition");
  }
}

TEST(DdsConfig, non_positive_timings_are_refused_with_their_keys) {
  DdsConfig c;
  c.command_deadline_ns = 0;
  c.command_lifespan_ns = -5;
  c.controller_lease_ns = 0;
  const auto problems = validate(c);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].key, "command_deadline_ns");
  EXPECT_EQ(problems[1].key, "command_lifespan_ns");
  EXPECT_EQ(problems[2].key, "controller_lease_ns");
}

TEST(DdsParticipant, bad_configuration_is_refused_before_any_entity) {
  DdsConfig c = test_config();
  c.domain_id = 231;
  try {
    const Participant p(c);
    FAIL() << "participant created on domain 231";
  } catch (const std::invalid_argument& e) {
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("domain_id"), std::string::npos);
  }
}

TEST(DdsParticipant, extra_configuration_is_read_after_the_loopback_one) {
  DdsConfig c = test_config();
  const std::string log = "/tmp/pinblast_test_dds_" + std::to_string(::getpid()) + ".log";
  c.cyclone_xml =
      "<Tracing><Verbosity>config</Verbosity><OutputFile>" + log + "</OutputFile></Tracing>";
  { const Participant p(c); }
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(log.c_str());
  ASSERT_FALSE(text.empty()) << "no trace written to " << log;
  for (const std::string line :
       {"General/AllowMulticast/#text: false", "General/Interfaces/NetworkInterface[@name]: lo",
        "Discovery/Peers/Peer[@Address]: 127.0.0.1", "Discovery/ParticipantIndex/#text: auto"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line;
  }
}

TEST(DdsParticipant, configuration_cyclone_refuses_is_an_error_at_creation) {
  DdsConfig c = test_config();
  c.cyclone_xml = "<General><NoSuchSetting>1</NoSuchSetting></General>";
  try {
    const Participant p(c);
    FAIL() << "participant created with an unknown Cyclone setting";
  } catch (const DdsError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.call(), "dds_create_domain");
  }
}

TEST(DdsParticipant, second_configuration_for_a_domain_in_use_is_refused) {
  DdsConfig c = test_config();
  const Participant first(c);
  c.cyclone_xml = "<Discovery><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex></Discovery>";
  EXPECT_THROW(Participant second(c), std::invalid_argument);
  c.cyclone_xml.clear();
  const Participant same(c);  // the same configuration shares the domain
}

TEST(DdsParticipant, failing_call_throws_with_its_name_and_code) {
  const Participant p(test_config());
  WaitSet ws(p);
  Topic<ValveSetpoint> topic(p);
  const Entity deleted(topic.handle());
  topic.reset();
  try {
    ws.attach(deleted, 1);
    FAIL() << "a deleted entity was attached";
  } catch (const DdsError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.call(), "dds_waitset_attach");
    EXPECT_LT(e.code(), 0);
  }
}

TEST(DdsTopics, valve_setpoint_is_taken_back_field_for_field) {
  Endpoints<ValveSetpoint> loop(test_config());
  auto& [p, topic, writer, reader] = loop;
  const ValveSetpoint sent = setpoint(12, 41);
  ASSERT_TRUE(writer.write(sent));
  const auto t0 = Clock::now();
  ASSERT_TRUE(wait_for_data(p, reader, milliseconds(2000)));
  std::printf("arrived after %.3f ms\n", ms_since(t0));
  ValveSetpoint got[4]{};
  ASSERT_EQ(reader.take(got), 1u);
  EXPECT_EQ(got[0].tray, sent.tray);
  EXPECT_EQ(got[0].source, sent.source);
  EXPECT_EQ(got[0].fire_time_ns, sent.fire_time_ns);
  EXPECT_EQ(got[0].open_duration_ns, sent.open_duration_ns);
  EXPECT_EQ(got[0].pressure_pa, sent.pressure_pa);
  EXPECT_EQ(got[0].plan_id, sent.plan_id);
  EXPECT_EQ(got[0].sequence_number, sent.sequence_number);
  EXPECT_EQ(got[0].issued_at_ns, sent.issued_at_ns);
  EXPECT_EQ(got[0].valid_until_ns, sent.valid_until_ns);
  EXPECT_TRUE(reader.info(0).valid_data);
}

TEST(DdsTopics, pulse_plan_source_order_is_taken_into_the_reserved_buffer) {
  Endpoints<PulsePlan> loop(test_config());
  auto& [p, topic, writer, reader] = loop;
  std::uint32_t order[] = {4, 2, 7, 1, 5};
  PulsePlan sent{};
  sent.tray = 2;
  sent.delay_ns = 30'000'000;
  sent.pressure_pa = 4.0e5;
  sent.source_order._buffer = order;
  sent.source_order._length = sent.source_order._maximum = 5;
  sent.source_order._release = false;
  sent.cycle = 9;
  sent.plan_id = 10;
  ASSERT_TRUE(writer.write(sent));
  ASSERT_TRUE(wait_for_data(p, reader, milliseconds(2000)));
  SampleBuffer<PulsePlan> in(2);
  const std::uint32_t* reserved = in[0].source_order._buffer;
  ASSERT_EQ(reader.take(in.span()), 1u);
  EXPECT_EQ(in[0].source_order._buffer, reserved);  // deserialised in place, no allocation
  ASSERT_EQ(in[0].source_order._length, 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(in[0].source_order._buffer[i], order[i]);
  EXPECT_EQ(in[0].tray, 2u);
  EXPECT_EQ(in[0].delay_ns, sent.delay_ns);
  EXPECT_EQ(in[0].pressure_pa, sent.pressure_pa);
  EXPECT_EQ(in[0].cycle, 9u);
  EXPECT_EQ(in[0].plan_id, 10u);
}

TEST(DdsTopics, setpoint_instances_by_source_keep_their_own_newest_samples) {
  Endpoints<ValveSetpoint> loop(test_config());
  auto& [p, topic, writer, reader] = loop;
  const int many = setpoint_history_depth + 4;
  for (int k = 1; k <= many; ++k) ASSERT_TRUE(writer.write(setpoint(1, k)));
  ASSERT_TRUE(writer.write(setpoint(2, 100)));
  ASSERT_TRUE(writer.write(setpoint(2, 101)));
  // A named reference: clang 14 (the TSan build) cannot capture a structured binding.
  const auto& peeked = reader;
  ASSERT_TRUE(eventually(
      [&] {
        dds_sample_info_t probe[64];
        void* none[64] = {};
        // peek without taking: the number of samples waiting
        const int n = dds_read(peeked.handle(), none, probe, 64, 64);
        if (n > 0) dds_return_loan(peeked.handle(), none, n);
        return n >= setpoint_history_depth + 2;
      },
      milliseconds(2000)));
  ValveSetpoint got[64]{};
  const std::size_t n = reader.take(got);
  std::vector<std::uint64_t> one, two;
  for (std::size_t i = 0; i < n; ++i)
    (got[i].source == 1 ? one : two).push_back(got[i].sequence_number);
  std::printf("source 1 kept %zu of %d, source 2 kept %zu of 2\n", one.size(), many, two.size());
  ASSERT_EQ(one.size(), static_cast<std::size_t>(setpoint_history_depth));
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i], static_cast<std::uint64_t>(many - setpoint_history_depth + 1 + i));
  }
  EXPECT_EQ(two, (std::vector<std::uint64_t>{100, 101}));
}

TEST(DdsTopics, pulse_plan_longer_than_its_bound_is_refused_by_the_writer) {
  Endpoints<PulsePlan> loop(test_config());
  std::uint32_t order[pinblast_MAX_SOURCES_PER_TRAY + 1] = {};
  PulsePlan plan{};
  plan.source_order._buffer = order;
  plan.source_order._length = plan.source_order._maximum = pinblast_MAX_SOURCES_PER_TRAY + 1;
  try {
    loop.writer.write(plan);
    FAIL() << "a plan of " << plan.source_order._length << " sources was written";
  } catch (const DdsError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.call(), "dds_write");
  }
  PulsePlan got[2]{};
  EXPECT_EQ(loop.reader.take(got), 0u);
}

// Cyclone range-checks enumerations only when it deserialises a sample from the wire (a reader in
// another process never sees the sample: see the two-process test); a writer does not check, and
// a reader in the same process gets the value as written. Receivers must range-check
// enumerations themselves.
TEST(DdsTopics, valve_state_outside_its_enumeration_reaches_a_reader_in_the_process_unchecked) {
  Endpoints<ValveState> loop(test_config());
  ValveState s{};
  s.source = 1;
  s.state = static_cast<pinblast_ValveStateKind>(pinblast_VALVE_FAULT + 1);
  ASSERT_TRUE(loop.writer.write(s));
  ASSERT_TRUE(wait_for_data(loop.participant, loop.reader, milliseconds(2000)));
  ValveState got[2]{};
  ASSERT_EQ(loop.reader.take(got), 1u);
  std::printf("state %d taken (the last valid one is %d)\n", static_cast<int>(got[0].state),
              static_cast<int>(pinblast_VALVE_FAULT));
  EXPECT_EQ(got[0].state, s.state);
}

TEST(DdsTopics, instance_notices_without_data_are_taken_but_not_counted) {
  const Participant p(test_config());
  const Topic<ValveSetpoint> topic(p);
  Reader<ValveSetpoint> reader(p, topic);
  ValveSetpoint got[16]{};
  {
    const Writer<ValveSetpoint> first(p, topic);
    ASSERT_TRUE(first.write(setpoint(1, 1)));
    ASSERT_TRUE(first.write(setpoint(2, 1)));
    ASSERT_TRUE(wait_for_data(p, reader, milliseconds(2000)));
    ASSERT_EQ(reader.take(got), 2u);
  }  // the writer's deletion leaves a "no writers" notice on instances 1 and 2
  const Writer<ValveSetpoint> second(p, topic);
  ASSERT_TRUE(second.write(setpoint(3, 7)));
  ASSERT_TRUE(wait_for_data(p, reader, milliseconds(2000)));
  const std::size_t n = reader.take(got);
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(got[0].source, 3u);
  EXPECT_EQ(got[0].sequence_number, 7u);
  EXPECT_TRUE(reader.info(0).valid_data);
  EXPECT_EQ(reader.take(got), 0u);
}

TEST(DdsTopics, take_on_an_empty_topic_returns_zero_at_once) {
  const Participant p(test_config());
  const Topic<ValveState> topic(p);
  Reader<ValveState> reader(p, topic);
  ValveState got[8]{};
  const auto t0 = Clock::now();
  const std::size_t n = reader.take(got);
  std::printf("empty take: %.3f ms\n", ms_since(t0));
  EXPECT_EQ(n, 0u);
}

TEST(DdsTopics, waitset_with_nothing_written_returns_after_its_timeout) {
  const Participant p(test_config());
  const Topic<ValveState> topic(p);
  Reader<ValveState> reader(p, topic);
  WaitSet ws(p);
  ws.attach(reader.data_condition(), 1);
  ws.attach(reader, 2);
  const auto t0 = Clock::now();
  const int triggered = ws.wait(milliseconds(50));
  const double waited = ms_since(t0);
  std::printf("wait(50 ms) returned %d after %.3f ms\n", triggered, waited);
  EXPECT_EQ(triggered, 0);
  EXPECT_GE(waited, 50.0);
}

TEST(DdsQos, partitions_keep_two_runs_on_one_domain_apart) {
  DdsConfig a = test_config(), b = test_config();
  b.partition += "_other";
  const Participant pa(a), pb(b);
  const Topic<ValveSetpoint> ta(pa), tb(pb);
  const Writer<ValveSetpoint> writer(pa, ta);
  Reader<ValveSetpoint> other(pb, tb);
  Reader<ValveSetpoint> same(pa, ta);
  ASSERT_TRUE(writer.write(setpoint(1, 1)));
  ASSERT_TRUE(wait_for_data(pa, same, milliseconds(2000)));
  // Discovery between the two participants is done once the reader in the writer's partition
  // has its sample (same process, same domain); give the other one time it would need too.
  std::this_thread::sleep_for(milliseconds(100));
  ValveSetpoint got[4]{};
  EXPECT_EQ(other.take(got), 0u);
  EXPECT_EQ(other.matched_writers(), 0u);
  EXPECT_EQ(same.take(got), 1u);
}

TEST(DdsQos, late_reader_gets_every_valves_current_state_at_once) {
  const Participant p(test_config());
  const Topic<ValveState> topic(p);
  const Writer<ValveState> writer(p, topic);
  for (std::uint32_t source = 1; source <= 3; ++source) {
    for (std::uint64_t k = 1; k <= 2; ++k) {
      ValveState s{};
      s.source = source;
      s.state = pinblast_VALVE_ARMED;
      s.last_sequence_number = 10 * source + k;
      ASSERT_TRUE(writer.write(s));
    }
  }
  Reader<ValveState> late(p, topic);  // a controller starting after the valves
  ASSERT_TRUE(wait_for_data(p, late, milliseconds(2000)));
  ASSERT_TRUE(eventually([&] { return late.matched_writers() == 1; }, milliseconds(2000)));
  std::this_thread::sleep_for(milliseconds(20));
  ValveState got[16]{};
  const std::size_t n = late.take(got);
  std::printf("late reader took %zu states\n", n);
  ASSERT_EQ(n, 3u);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(got[i].last_sequence_number, 10 * got[i].source + 2) << got[i].source;
  }
}

TEST(DdsQos, late_valve_never_gets_a_command_written_before_it_was_there) {
  const Participant p(test_config());
  const Topic<ValveSetpoint> topic(p);
  const Writer<ValveSetpoint> writer(p, topic);
  ASSERT_TRUE(writer.write(setpoint(1, 1)));
  Reader<ValveSetpoint> late(p, topic);
  ASSERT_TRUE(eventually([&] { return late.matched_writers() == 1; }, milliseconds(2000)));
  std::this_thread::sleep_for(milliseconds(20));
  ValveSetpoint got[4]{};
  EXPECT_EQ(late.take(got), 0u);
  ASSERT_TRUE(writer.write(setpoint(1, 2)));
  ASSERT_TRUE(wait_for_data(p, late, milliseconds(2000)));
  ASSERT_EQ(late.take(got), 1u);
  EXPECT_EQ(got[0].sequence_number, 2u);
}

// Offered deadline and lease must be at most the requested ones: a valve configured for a
// shorter deadline or lease than the controller's never matches it, and no command flows.
TEST(DdsQos, valve_asking_a_shorter_deadline_than_the_controller_offers_never_matches) {
  const DdsConfig controller_config = test_config();
  DdsConfig valve_config = controller_config;
  valve_config.command_deadline_ns = controller_config.command_deadline_ns / 5;
  const Participant controller(controller_config), valve(valve_config);
  const Topic<ValveSetpoint> ct(controller), vt(valve);
  const Writer<ValveSetpoint> writer(controller, ct);
  Reader<ValveSetpoint> reader(valve, vt);
  Reader<ValveSetpoint> same(controller, ct);  // the controller's own settings: matches
  ASSERT_TRUE(eventually([&] { return same.matched_writers() == 1; }, milliseconds(2000)));
  ASSERT_TRUE(writer.write(setpoint(1, 1)));
  ASSERT_TRUE(wait_for_data(controller, same, milliseconds(2000)));
  // The refusal is reported asynchronously by discovery: wait for it (a loaded machine is slow).
  eventually([&] { return reader.incompatible_offers() >= 1; }, milliseconds(2000));
  ValveSetpoint got[4]{};
  std::printf(
      "valve deadline %lld ns < controller's %lld ns: %u matched writers, %u incompatible "
      "offers\n",
      static_cast<long long>(valve_config.command_deadline_ns),
      static_cast<long long>(controller_config.command_deadline_ns), reader.matched_writers(),
      reader.incompatible_offers());
  EXPECT_EQ(reader.matched_writers(), 0u);
  EXPECT_EQ(reader.take(got), 0u);
  EXPECT_GE(reader.incompatible_offers(), 1u);
  EXPECT_EQ(same.incompatible_offers(), 0u);
}

TEST(DdsQos, command_past_its_lifespan_is_not_delivered) {
  DdsConfig c = test_config();
  c.command_lifespan_ns = 50'000'000;
  Endpoints<ValveSetpoint> loop(c);
  auto& [p, topic, writer, reader] = loop;
  ASSERT_TRUE(writer.write(setpoint(1, 1)));
  std::this_thread::sleep_for(milliseconds(150));
  ValveSetpoint got[4]{};
  const std::size_t expired = reader.take(got);
  ASSERT_TRUE(writer.write(setpoint(1, 2)));
  ASSERT_TRUE(wait_for_data(p, reader, milliseconds(2000)));
  const std::size_t fresh = reader.take(got);
  std::printf("after 150 ms (lifespan 50 ms): %zu taken; a fresh one: %zu taken\n", expired, fresh);
  EXPECT_EQ(expired, 0u);
  ASSERT_EQ(fresh, 1u);
  EXPECT_EQ(got[0].sequence_number, 2u);
}

TEST(DdsQos, reader_reports_a_missed_deadline_when_the_writer_stops) {
  DdsConfig c = test_config();
  c.command_deadline_ns = 100'000'000;
  Endpoints<ValveSetpoint> loop(c);
  auto& [p, topic, writer, reader] = loop;
  WaitSet ws(p);
  ws.attach(reader, 1);
  ASSERT_TRUE(writer.write(setpoint(5, 1)));
  const auto t0 = Clock::now();
  EXPECT_EQ(reader.deadline_missed().total_count, 0u);
  DeadlineStatus missed;
  while (missed.total_count == 0 && ms_since(t0) < 2000) {
    ws.wait(milliseconds(500));
    missed = reader.deadline_missed();
  }
  std::printf("deadline 100 ms: missed reported after %.1f ms (count %u)\n", ms_since(t0),
              missed.total_count);
  EXPECT_GE(missed.total_count, 1u);
  EXPECT_GE(missed.total_count_change, 1);
  EXPECT_EQ(reader.deadline_missed().total_count_change, 0);  // the poll reset it
}

TEST(DdsQos, liveliness_is_lost_when_the_writers_participant_is_deleted) {
  const DdsConfig c = test_config();
  const Participant valve(c);
  const Topic<ValveSetpoint> topic(valve);
  Reader<ValveSetpoint> reader(valve, topic);
  auto controller = std::make_unique<Participant>(c);
  {
    const Topic<ValveSetpoint> ctopic(*controller);
    const Writer<ValveSetpoint> writer(*controller, ctopic);
    ASSERT_TRUE(eventually([&] { return writer.matched_readers() == 1; }, milliseconds(2000)));
    ASSERT_TRUE(writer.write(setpoint(1, 1)));
    ASSERT_TRUE(
        eventually([&] { return reader.liveliness().alive_count == 1; }, milliseconds(2000)));
    // The writer and topic go first, as a program ends; then the participant.
  }
  const auto t0 = Clock::now();
  controller.reset();
  const LivelinessStatus live = wait_for_liveliness(
      valve, reader, [](const LivelinessStatus& l) { return l.alive_count == 0; },
      milliseconds(2000));
  std::printf("alive writers 0 after %.3f ms\n", ms_since(t0));
  EXPECT_EQ(live.alive_count, 0u);
}

TEST(DdsQos, liveliness_is_lost_when_the_writers_lease_runs_out) {
  DdsConfig c = test_config();
  c.controller_lease_ns = 100'000'000;
  const Participant valve(c);
  const Participant controller(c);
  const Topic<ValveSetpoint> topic(valve), ctopic(controller);
  Reader<ValveSetpoint> reader(valve, topic);
  const Writer<ValveSetpoint> writer(controller, ctopic);
  ASSERT_TRUE(eventually([&] { return writer.matched_readers() == 1; }, milliseconds(2000)));
  ASSERT_TRUE(writer.write(setpoint(1, 1)));
  const auto t0 = Clock::now();
  ASSERT_TRUE(eventually([&] { return reader.liveliness().alive_count == 1; }, milliseconds(2000)));
  // The controller is silent from here on: no writes, no assert_liveliness.
  const LivelinessStatus live = wait_for_liveliness(
      valve, reader, [](const LivelinessStatus& l) { return l.not_alive_count > 0; },
      milliseconds(2000));
  std::printf("lease 100 ms: not alive after %.1f ms\n", ms_since(t0));
  EXPECT_EQ(live.not_alive_count, 1u);
  EXPECT_EQ(live.alive_count, 0u);
  // A write brings it back. (Participant::assert_liveliness reaches remote readers only: see
  // the two-process test.)
  ASSERT_TRUE(writer.write(setpoint(1, 2)));
  EXPECT_TRUE(eventually([&] { return reader.liveliness().alive_count == 1; }, milliseconds(2000)));
}

TEST(DdsProcesses, setpoint_written_in_one_process_is_answered_by_another_over_loopback) {
  const DdsConfig c = test_config();
  pinblast::testing::PeerProcess peer(
      {PINBLAST_DDS_PEER, "echo", std::to_string(c.domain_id), c.partition, "20"});
  ASSERT_TRUE(peer.wait_ready(milliseconds(10000)));
  const Participant p(c);
  const Topic<ValveSetpoint> setpoints(p);
  const Topic<ValveState> states(p);
  const Writer<ValveSetpoint> writer(p, setpoints);
  Reader<ValveState> reader(p, states);
  const auto t0 = Clock::now();
  ASSERT_TRUE(
      eventually([&] { return writer.matched_readers() == 1 && reader.matched_writers() == 1; },
                 milliseconds(10000)));
  std::printf("matched the other process after %.1f ms\n", ms_since(t0));
  const ValveSetpoint sent = setpoint(9, 1234);
  const auto t1 = Clock::now();
  ASSERT_TRUE(writer.write(sent));
  ASSERT_TRUE(wait_for_data(p, reader, milliseconds(5000)));
  std::printf("round trip %.3f ms\n", ms_since(t1));
  ValveState got[4]{};
  ASSERT_EQ(reader.take(got), 1u);
  EXPECT_EQ(got[0].source, 9u);
  EXPECT_EQ(got[0].last_sequence_number, 1234u);
  EXPECT_EQ(got[0].measured_pressure_pa, sent.pressure_pa);
  ASSERT_TRUE(writer.write(setpoint(9, 0)));  // asks the peer to end
  EXPECT_EQ(peer.wait(), 0);
}

TEST(DdsProcesses, writes_never_wait_for_a_stopped_reader_process) {
  const DdsConfig c = test_config();
  pinblast::testing::PeerProcess valve(
      {PINBLAST_DDS_PEER, "echo", std::to_string(c.domain_id), c.partition, "20"});
  ASSERT_TRUE(valve.wait_ready(milliseconds(10000)));
  const Participant p(c);
  const Topic<ValveSetpoint> setpoints(p);
  const Writer<ValveSetpoint> writer(p, setpoints);
  ASSERT_TRUE(eventually([&] { return writer.matched_readers() == 1; }, milliseconds(10000)));
  valve.signal(SIGSTOP);  // matched, reliable, and never acknowledging again
  // Far more than the keep-last histories hold unacknowledged (8 per source).
  const int sources = 16, per_source = 200;
  int accepted = 0;
  double longest_ms = 0;
  for (int k = 1; k <= per_source; ++k) {
    for (int src = 1; src <= sources; ++src) {
      const auto t0 = Clock::now();
      accepted += writer.write(setpoint(src, k)) ? 1 : 0;
      longest_ms = std::max(longest_ms, ms_since(t0));
    }
  }
  valve.signal(SIGCONT);
  std::printf("%d of %d setpoints accepted with the reader stopped, longest write %.3f ms\n",
              accepted, sources * per_source, longest_ms);
  EXPECT_EQ(accepted, sources * per_source);
}

TEST(DdsProcesses, state_past_its_enumeration_from_another_process_is_dropped_on_receipt) {
  const DdsConfig c = test_config();
  pinblast::testing::PeerProcess valve(
      {PINBLAST_DDS_PEER, "bad-state", std::to_string(c.domain_id), c.partition, "20"});
  ASSERT_TRUE(valve.wait_ready(milliseconds(10000)));
  const Participant p(c);
  const Topic<ValveState> topic(p);
  Reader<ValveState> reader(p, topic);
  ValveState got[8]{};
  std::size_t n = 0;
  ASSERT_TRUE(eventually(
      [&] {
        n += reader.take(std::span(got).subspan(n));
        return n > 0;
      },
      milliseconds(10000)));
  std::this_thread::sleep_for(milliseconds(200));  // the bad one would have come by now
  n += reader.take(std::span(got).subspan(n));
  std::printf("%zu state(s) taken, the first of source %u\n", n, got[0].source);
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(got[0].source, 2u);
  EXPECT_EQ(got[0].state, pinblast_VALVE_SAFE);
}

// A controller in another process (dds_peer publish), ready to write with c's lease.
std::unique_ptr<pinblast::testing::PeerProcess> start_controller(const DdsConfig& c,
                                                                 const std::string& mode) {
  auto peer = std::make_unique<pinblast::testing::PeerProcess>(
      std::vector<std::string>{PINBLAST_DDS_PEER, "publish", std::to_string(c.domain_id),
                               c.partition, "20", std::to_string(c.controller_lease_ns), mode});
  EXPECT_TRUE(peer->wait_ready(milliseconds(10000)));
  return peer;
}

// A controller process (start_controller) with a 200 ms lease, and a setpoint reader here.
struct LeasedController {
  static DdsConfig leased() {
    DdsConfig c = test_config();
    c.controller_lease_ns = 200'000'000;
    return c;
  }
  explicit LeasedController(const std::string& mode)
      : c(leased()), controller(start_controller(c, mode)), p(c), topic(p), reader(p, topic) {}
  // Whether the reader sees the controller's writer alive within 10 s.
  bool seen_alive() {
    return eventually([&] { return reader.liveliness().alive_count == 1; }, milliseconds(10000));
  }
  DdsConfig c;
  std::unique_ptr<pinblast::testing::PeerProcess> controller;
  const Participant p;
  const Topic<ValveSetpoint> topic;
  Reader<ValveSetpoint> reader;
};

TEST(DdsProcesses, killed_controller_process_loses_liveliness_within_its_lease) {
  LeasedController lc("write");
  ASSERT_TRUE(lc.seen_alive());
  ValveSetpoint got[16]{};
  lc.reader.take(got);
  const auto t0 = Clock::now();
  lc.controller->kill();
  const LivelinessStatus live = wait_for_liveliness(
      lc.p, lc.reader, [](const LivelinessStatus& l) { return l.alive_count == 0; },
      milliseconds(5000));
  std::printf("lease 200 ms: killed writer's liveliness lost after %.1f ms\n", ms_since(t0));
  EXPECT_EQ(live.alive_count, 0u);
}

TEST(DdsProcesses, asserted_liveliness_keeps_a_silent_controller_alive_past_its_lease) {
  // Writes once, then only asserts its participant's liveliness every 20 ms.
  LeasedController lc("assert");
  ASSERT_TRUE(lc.seen_alive());
  std::this_thread::sleep_for(milliseconds(1000));  // five leases without a sample
  const LivelinessStatus live = lc.reader.liveliness();
  ValveSetpoint got[16]{};
  const std::size_t samples = lc.reader.take(got);
  std::printf("after 5 leases: %zu samples, alive %u, lost %u times\n", samples, live.alive_count,
              live.not_alive_count_change);
  EXPECT_LE(samples, 1u);
  EXPECT_EQ(live.alive_count, 1u);
  EXPECT_EQ(live.not_alive_count, 0u);
}

}  // namespace
