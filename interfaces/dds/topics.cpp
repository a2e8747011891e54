#include "interfaces/dds/topics.hpp"

namespace pinblast::dds {

namespace {

// Reliable without ever blocking the writer: with a keep-last history Cyclone drops the oldest
// unacknowledged sample of an instance instead of waiting for a slow reader.
void reliable_keep_last(dds_qos_t* q, std::int32_t depth) {
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
}

// The controller's writers: alive while its participant asserts liveliness, so a valve detects
// a lost or hung controller within one lease.
void controller_liveliness(dds_qos_t* q, const DdsConfig& c) {
  dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_PARTICIPANT, c.controller_lease_ns);
}

Qos command_qos(const DdsConfig& c, std::int32_t depth) {
  Qos q;
  reliable_keep_last(q.get(), depth);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(q.get(), c.command_deadline_ns);
  dds_qset_lifespan(q.get(), c.command_lifespan_ns);
  controller_liveliness(q.get(), c);
  return q;
}

}  // namespace

Qos valve_setpoint_qos(const DdsConfig& config) {
  return command_qos(config, setpoint_history_depth);
}

Qos pulse_plan_qos(const DdsConfig& config) { return command_qos(config, 1); }

Qos valve_state_qos(const DdsConfig&) {
  Qos q;
  reliable_keep_last(q.get(), 1);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}

Qos transport_measurement_qos(const DdsConfig&) {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, measurement_history_depth);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  return q;
}

Qos controller_status_qos(const DdsConfig& config) {
  Qos q;
  reliable_keep_last(q.get(), 1);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  controller_liveliness(q.get(), config);
  return q;
}

void TopicTraits<PulsePlan>::reserve(PulsePlan& p) {
  p.source_order._buffer = dds_sequence_unsigned_long_allocbuf(pinblast_MAX_SOURCES_PER_TRAY);
  p.source_order._maximum = pinblast_MAX_SOURCES_PER_TRAY;
  p.source_order._length = 0;
  p.source_order._release = true;
}

}  // namespace pinblast::dds
