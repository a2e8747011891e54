// The plant's topics (pinblast.idl) and the QoS each is declared with. One function per topic
// gives the QoS of the topic, its writers and its readers alike, so both sides always match;
// docs/dds.md tabulates them.
#pragma once

#include "interfaces/dds/dds.hpp"
#include "pinblast.h"

namespace pinblast::dds {

using ValveSetpoint = ::pinblast_ValveSetpoint;
using PulsePlan = ::pinblast_PulsePlan;
using ValveState = ::pinblast_ValveState;
using TransportMeasurement = ::pinblast_TransportMeasurement;
using ControllerStatus = ::pinblast_ControllerStatus;

// Depth of the keep-last histories, per instance.
inline constexpr std::int32_t setpoint_history_depth = 8;
inline constexpr std::int32_t measurement_history_depth = 16;

// Controller -> valves. Reliable, volatile (a restarted valve never executes an old command),
// keep-last setpoint_history_depth per source, deadline command_deadline_ns per source, lifespan
// command_lifespan_ns, liveliness manual by participant with lease controller_lease_ns.
Qos valve_setpoint_qos(const DdsConfig& config);
// Controller -> valves. As ValveSetpoint, keep-last 1 per tray (only the newest plan counts).
Qos pulse_plan_qos(const DdsConfig& config);
// Valve -> controller. Reliable, keep-last 1 per source, transient-local (a late or restarted
// reader gets every valve's current state at once), automatic liveliness.
Qos valve_state_qos(const DdsConfig& config);
// Plant -> controller. Best effort (a lost measurement is replaced by the next one, never
// resent late), keep-last measurement_history_depth per tray, volatile.
Qos transport_measurement_qos(const DdsConfig& config);
// Controller -> anyone. Reliable, keep-last 1 per tray, transient-local, liveliness as the
// controller's commands.
Qos controller_status_qos(const DdsConfig& config);

// The part of TopicTraits every topic has alike: its descriptor and its QoS function.
// reserve() readies a sample to be taken into without allocating (nothing to do without
// sequences).
template <const dds_topic_descriptor_t& Descriptor, Qos (*QosOf)(const DdsConfig&)>
struct TopicTraitsOf {
  static const dds_topic_descriptor_t& descriptor() { return Descriptor; }
  static Qos qos(const DdsConfig& c) { return QosOf(c); }
  template <class T>
  static void reserve(T&) {}
};

template <>
struct TopicTraits<ValveSetpoint> : TopicTraitsOf<pinblast_ValveSetpoint_desc, valve_setpoint_qos> {
  static constexpr const char* name = "pinblast_ValveSetpoint";
};

template <>
struct TopicTraits<PulsePlan> : TopicTraitsOf<pinblast_PulsePlan_desc, pulse_plan_qos> {
  static constexpr const char* name = "pinblast_PulsePlan";
  // source_order at its bound: a take then never allocates (Cyclone reuses a buffer at least as
  // long as the incoming sequence, and frees it with the sample).
  static void reserve(PulsePlan& p);
};

template <>
struct TopicTraits<ValveState> : TopicTraitsOf<pinblast_ValveState_desc, valve_state_qos> {
  static constexpr const char* name = "pinblast_ValveState";
};

template <>
struct TopicTraits<TransportMeasurement>
    : TopicTraitsOf<pinblast_TransportMeasurement_desc, transport_measurement_qos> {
  static constexpr const char* name = "pinblast_TransportMeasurement";
};

template <>
struct TopicTraits<ControllerStatus>
    : TopicTraitsOf<pinblast_ControllerStatus_desc, controller_status_qos> {
  static constexpr const char* name = "pinblast_ControllerStatus";
};

}  // namespace pinblast::dds
