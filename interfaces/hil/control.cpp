// `pinblast control CONFIG`: the controller process. Each control period:
//   1. take      every TransportMeasurement waiting (non-blocking); the newest of this tray
//                measured after the last plan was issued is the one the plan produced
//   2. step      the controller's Loop (estimate, correct, optimise on its time budget)
//   3. check     the plan against the envelope; a plan outside it is never published
//   4. publish   a ValveSetpoint per source of the tray (fire time on the plant clock, open
//                duration, pressure, plan id, sequence number, issued-at, valid-until), the
//                PulsePlan and the ControllerStatus; every write asserts the liveliness
//   5. sleep     until the next period (absolute time: no drift); no call here ever waits on a
//                peer, so a lost or slow valve never blocks the loop
#include <cmath>
#include <cstdio>
#include <optional>

#include "controller/loop.hpp"
#include "interfaces/dds/topics.hpp"
#include "interfaces/hil/config.hpp"
#include "interfaces/hil/processes.hpp"
#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "reduced/from_scene.hpp"

namespace pinblast::hil {

namespace {

int run_control(const HilConfig& cfg) {
  const reduced::Calibration cal = reduced::load_calibration(cfg.control.calibration);
  const reduced::Model model(cal.tray, cal.coefficients, cal.settings);
  const reduced::Operating tray_point = reduced::operating_of(load_scene(cfg.tray_scene));
  controller::Loop loop(model, tray_point, cfg.control.loop, plant_now_ns);
  const controller::Envelope& envelope = cfg.control.loop.envelope;

  dds::Participant participant(participant_config(cfg, Role::controller));
  dds::Topic<dds::ValveSetpoint> setpoint_topic(participant);
  dds::Topic<dds::PulsePlan> plan_topic(participant);
  dds::Topic<dds::ControllerStatus> status_topic(participant);
  dds::Topic<dds::TransportMeasurement> measurement_topic(participant);
  dds::Writer<dds::ValveSetpoint> setpoints(participant, setpoint_topic);
  dds::Writer<dds::PulsePlan> plans(participant, plan_topic);
  dds::Writer<dds::ControllerStatus> status(participant, status_topic);
  dds::Reader<dds::TransportMeasurement> measurements(participant, measurement_topic, 16);
  dds::SampleBuffer<dds::TransportMeasurement> taken(16);
  dds::SampleBuffer<dds::PulsePlan> plan_sample(1);

  const auto period_ns =
      static_cast<std::int64_t>(std::llround(cfg.control.control_period_s * 1e9));
  const auto lead_ns = static_cast<std::int64_t>(std::llround(cfg.control.fire_lead_s * 1e9));
  const auto open_ns = static_cast<std::int64_t>(std::llround(cfg.control.open_duration_s * 1e9));
  // Sequence numbers and plan ids start from the plant clock in microseconds, so those of a
  // restarted controller are above every one its predecessor issued. Every source's sequence
  // number grows by one per plan published: a valve reads a gap as setpoints lost on the way.
  const std::int64_t start_ns = plant_now_ns();
  std::uint64_t sequence = static_cast<std::uint64_t>(start_ns / 1000);
  std::uint64_t plan_id = sequence;
  std::int64_t last_issue_ns = start_ns;
  std::printf("ready\n");
  std::fflush(stdout);

  std::int64_t next = start_ns;
  for (std::uint64_t cycle = 0; !stop_requested(); ++cycle) {
    std::optional<controller::Measurement> m;
    for (std::size_t n; (n = measurements.take(taken.span())) > 0;)
      for (std::size_t i = 0; i < n; ++i) {
        const dds::TransportMeasurement& s = taken[i];
        if (s.tray != cfg.tray || s.time_ns <= last_issue_ns) continue;
        if (!m || s.time_ns > m->time_ns)
          m = controller::Measurement{s.time_ns, s.rate_kg_per_s_per_m, s.quality, s.delay_s,
                                      s.pressure_pa};
      }
    const controller::Decision d = loop.step(m);
    const controller::Plan& p = d.plan;
    const bool inside = controller::check_plan(envelope, p.delay_s, p.pressure_pa,
                                               p.gas_use_kg_per_s) == controller::Violation::none;
    const std::int64_t now = plant_now_ns();
    if (inside) {
      ++plan_id;
      ++sequence;
      const auto delay_ns = static_cast<std::int64_t>(std::llround(p.delay_s * 1e9));
      dds::PulsePlan& plan = plan_sample[0];
      plan.tray = cfg.tray;
      plan.delay_ns = delay_ns;
      plan.pressure_pa = p.pressure_pa;
      plan.cycle = cycle;
      plan.plan_id = plan_id;
      plan.source_order._length = 0;
      for (int k = 0; k < tray_point.sources; ++k) {
        const int source = tray_point.reverse ? tray_point.sources - 1 - k : k;
        dds::ValveSetpoint sp{};
        sp.tray = cfg.tray;
        sp.source = static_cast<std::uint32_t>(source);
        sp.fire_time_ns = now + lead_ns + k * delay_ns;
        sp.open_duration_ns = open_ns;
        sp.pressure_pa = p.pressure_pa;
        sp.plan_id = plan_id;
        sp.sequence_number = sequence;
        sp.issued_at_ns = now;
        sp.valid_until_ns = now + period_ns;
        setpoints.write(sp);
        if (plan.source_order._length < plan.source_order._maximum)
          plan.source_order._buffer[plan.source_order._length++] = sp.source;
      }
      plans.write(plan);
      last_issue_ns = now;
    }
    dds::ControllerStatus st{};
    st.tray = cfg.tray;
    st.mode = d.fallback ? pinblast_CONTROLLER_FALLBACK : pinblast_CONTROLLER_RUNNING;
    st.objective = d.cost;
    st.predicted_rate_kg_per_s_per_m = p.predicted_rate_kg_per_s_per_m;
    st.iterations = static_cast<std::uint32_t>(d.evaluations);
    st.solve_time_ns = static_cast<std::int64_t>(d.solve_time_s * 1e9);
    st.fallback_used = d.fallback || !inside;
    st.plan_id = plan_id;
    st.stamp_ns = now;
    status.write(st);
    participant.assert_liveliness();
    next += period_ns;
    if (next < plant_now_ns()) next = plant_now_ns();  // overran: the next cycle at once
    sleep_until_ns(next);
  }
  dds::ControllerStatus st{};
  st.tray = cfg.tray;
  st.mode = pinblast_CONTROLLER_STOPPED;
  st.plan_id = plan_id;
  st.stamp_ns = plant_now_ns();
  status.write(st);
  return 0;
}

}  // namespace

int control_command(const std::vector<std::string>& args) {
  return run_process("control", args, run_control);
}

}  // namespace pinblast::hil
