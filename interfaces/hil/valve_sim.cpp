// `pinblast valve-sim CONFIG`: the tray's source valves and the plant behind them, stepped every
// tick_s of the plant clock:
//   1. regulate  over the tick just past, the expected pressure follows the setpoint in force:
//                dp/dt = (p_set - p) / tau, exact over the tick (a step reaches 1 - 1/e = 63 %
//                after tau); the measured pressure is it, or (1 - sag_fraction) of it; measured
//                more than kSagTolerance below expected is a pressure sag (a fault that stays)
//   2. take      every waiting ValveSetpoint (non-blocking); some dropped when fault injection
//                asks (each drop printed, the ground truth for tests); each checked before it is
//                kept (check_setpoint): a refused one is reported in the source's ValveState
//                fault code and changes nothing else. The controller numbers each source's
//                setpoints consecutively, so sequence numbers skipped between the highest one
//                seen and a new one were lost on the way: counted in missed_commands and
//                reported as FAULT_MISSED_COMMAND (not counted across the valves going safe:
//                a restarted controller starts higher)
//   3. guard     the controller lost (its liveliness, or no accepted command for
//                safe_timeout_s): every valve goes safe, its pending firing cancelled; only a
//                command issued after that moment is accepted again
//   4. valves    dead time, opening lag and seeded jitter from the fire time to open, closed
//                after the open duration; detected against the command and reported once as
//                faults that stay: stuck closed (commanded open, still closed at its open time),
//                stuck open (still open at its close time); a transition is reported with the
//                valve's own time (its opening or closing) and the regulator's pressure then,
//                so that a tick the machine delays shifts neither
//   5. plant     when every source of a plan has fired, the plant's rate at the delay and the
//                pressure measured at each opening: gain_factor x its own reduced model, with
//                seeded noise, published as a TransportMeasurement with the delay and pressure
//                fired
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "controller/objective.hpp"
#include "interfaces/dds/topics.hpp"
#include "interfaces/hil/config.hpp"
#include "interfaces/hil/processes.hpp"
#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "reduced/from_scene.hpp"

namespace pinblast::hil {

namespace {

// A measured pressure this far below the expected response is a sagging regulator.
constexpr double kSagTolerance = 0.1;

bool listed(const std::vector<int>& sources, int s) {
  for (const int x : sources)
    if (x == s) return true;
  return false;
}

struct Valve {
  int source = 0;
  bool stuck_closed = false, stuck_open = false, sag = false;
  std::uint64_t last_sequence = 0;  // executed
  std::uint64_t highest_seen = 0;   // of every setpoint received, executed or refused
  std::uint64_t missed = 0;         // sequence numbers skipped, never received
  bool rebase = false;              // safe since: the next executed command starts a new count
  bool armed = false, open = false;
  std::int64_t open_at = 0, close_at = 0;
  std::uint64_t plan_id = 0;
  double pressure_set = 0.0, pressure = 0.0, measured = 0.0;  // expected, measured
  double pressure_before = 0.0, set_before = 0.0;  // at the previous tick, and the setpoint since
  pinblast_ValveStateKind state = pinblast_VALVE_IDLE;
  pinblast_ValveFault fault = pinblast_FAULT_NONE;
  std::int64_t last_report = 0;
};

// Why a setpoint is refused, FAULT_NONE when it may be kept. Every field is range-checked: a
// hostile or malformed sample is refused, never trusted.
pinblast_ValveFault check_setpoint(const dds::ValveSetpoint& sp, const Valve* v,
                                   const HilConfig& cfg, std::int64_t now) {
  const controller::Envelope& e = cfg.control.loop.envelope;
  if (!v || controller::check_source(e, static_cast<int>(sp.source)) != controller::Violation::none)
    return pinblast_FAULT_UNKNOWN_SOURCE;
  if (now > sp.valid_until_ns) return pinblast_FAULT_STALE;
  if (v->last_sequence != 0 && sp.sequence_number == v->last_sequence)
    return pinblast_FAULT_DUPLICATE;
  if (sp.sequence_number < v->last_sequence) return pinblast_FAULT_OUT_OF_ORDER;
  const double horizon = cfg.valves.fire_horizon_s * 1e9;
  const double max_open = cfg.valves.max_open_duration_s * 1e9;
  const bool ok = std::isfinite(sp.pressure_pa) && sp.pressure_pa >= e.pressure_min_pa &&
                  sp.pressure_pa <= e.pressure_max_pa && sp.open_duration_ns > 0 &&
                  static_cast<double>(sp.open_duration_ns) <= max_open &&
                  sp.fire_time_ns >= sp.issued_at_ns && sp.issued_at_ns <= now + 1'000'000'000 &&
                  static_cast<double>(sp.fire_time_ns) - static_cast<double>(now) <= horizon &&
                  sp.valid_until_ns >= sp.issued_at_ns && sp.sequence_number > 0;
  return ok ? pinblast_FAULT_NONE : pinblast_FAULT_OUT_OF_ENVELOPE;
}

int run_valve_sim(const HilConfig& cfg) {
  const reduced::Calibration own = reduced::load_calibration(cfg.control.calibration);
  const reduced::Calibration cal = cfg.valves.plant.calibration.empty()
                                       ? own
                                       : reduced::load_calibration(cfg.valves.plant.calibration);
  const reduced::Model model(cal.tray, cal.coefficients, cal.settings);
  const reduced::Operating tray_point = reduced::operating_of(load_scene(cfg.tray_scene));
  controller::ObjectiveInputs in;
  in.model = &model;
  in.tray_point = tray_point;
  in.charge = cfg.control.loop.charge;
  in.envelope = cfg.control.loop.envelope;
  controller::ModelObjective plant(in);

  const ValveConfig& vc = cfg.valves;
  std::vector<Valve> valves(static_cast<std::size_t>(tray_point.sources));
  for (int k = 0; k < tray_point.sources; ++k) {
    Valve& v = valves[static_cast<std::size_t>(k)];
    v.source = k;
    v.stuck_closed = listed(vc.faults.stuck_closed, k);
    v.stuck_open = listed(vc.faults.stuck_open, k);
    v.sag = listed(vc.faults.pressure_sag, k);
  }
  const auto valve_of = [&](std::uint32_t source) -> Valve* {
    return source < valves.size() ? &valves[source] : nullptr;
  };

  dds::Participant participant(participant_config(cfg, Role::valves));
  dds::Topic<dds::ValveSetpoint> setpoint_topic(participant);
  dds::Topic<dds::ValveState> state_topic(participant);
  dds::Topic<dds::TransportMeasurement> measurement_topic(participant);
  dds::Reader<dds::ValveSetpoint> setpoints(participant, setpoint_topic, 64);
  dds::Writer<dds::ValveState> states(participant, state_topic);
  dds::Writer<dds::TransportMeasurement> measurements(participant, measurement_topic);
  dds::SampleBuffer<dds::ValveSetpoint> taken(64);

  std::mt19937_64 timing(vc.seed), noise(vc.plant.seed), drops(vc.seed + 1);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto ns = [](double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); };

  // A valve's state as of `now`, its gauge reading `measured` (the last tick's unless a
  // transition between ticks is reported at its own time).
  const auto report_reading = [&](const Valve& v, double measured, pinblast_ValveFault code,
                                  std::int64_t now) {
    dds::ValveState s{};
    s.source = static_cast<std::uint32_t>(v.source);
    s.state = v.state;
    s.last_sequence_number = v.last_sequence;
    s.missed_commands = v.missed;
    s.measured_pressure_pa = measured;
    s.fault_code = code;
    s.stamp_ns = now;
    states.write(s);
  };
  const auto report = [&](const Valve& v, pinblast_ValveFault code, std::int64_t now) {
    report_reading(v, v.measured, code, now);
  };

  // The plan whose firings are being collected for the plant.
  struct Firings {
    std::uint64_t plan_id = 0;
    int count = 0;
    std::int64_t first = 0, last = 0;
    double pressure_sum = 0.0;
  } firings;

  bool safe = false, had_controller = false;
  std::int64_t safe_since = 0;
  std::int64_t last_command = plant_now_ns();
  std::int64_t prev = last_command;
  std::printf("ready\n");
  std::fflush(stdout);
  for (Valve& v : valves) report(v, pinblast_FAULT_NONE, prev);

  while (!stop_requested()) {
    const std::int64_t now = plant_now_ns();
    // 1. regulate
    const double relax =
        1.0 - std::exp(-static_cast<double>(now - prev) * 1e-9 / vc.regulator_time_constant_s);
    // What the valve's gauge reads of the regulator's pressure p (a sagging one reads less).
    const auto gauge = [&](const Valve& v, double p) {
      return v.sag ? p * (1.0 - vc.faults.sag_fraction) : p;
    };
    for (Valve& v : valves) {
      v.pressure_before = v.pressure;
      v.set_before = v.pressure_set;
      v.pressure += (v.pressure_set - v.pressure) * relax;
      v.measured = gauge(v, v.pressure);
      if (v.fault == pinblast_FAULT_NONE && v.measured < (1.0 - kSagTolerance) * v.pressure) {
        v.fault = pinblast_FAULT_PRESSURE_SAG;
        v.state = pinblast_VALVE_FAULT;
        report(v, v.fault, now);
      }
    }
    // 2. take
    for (std::size_t n; (n = setpoints.take(taken.span())) > 0;)
      for (std::size_t i = 0; i < n; ++i) {
        const dds::ValveSetpoint& sp = taken[i];
        if (vc.faults.drop_fraction > 0.0 && uniform(drops) < vc.faults.drop_fraction) {
          std::printf("dropped setpoint source %u sequence %llu (fault injection)\n", sp.source,
                      static_cast<unsigned long long>(sp.sequence_number));
          std::fflush(stdout);
          continue;
        }
        Valve* v = valve_of(sp.source);
        pinblast_ValveFault why = check_setpoint(sp, v, cfg, now);
        if (why == pinblast_FAULT_NONE && safe && sp.issued_at_ns <= safe_since)
          why = pinblast_FAULT_STALE;  // a command from before the valves went safe
        bool gap = false;
        if (v && sp.sequence_number > v->highest_seen) {
          if (v->highest_seen != 0 && !v->rebase && sp.sequence_number > v->highest_seen + 1) {
            v->missed += sp.sequence_number - v->highest_seen - 1;
            gap = true;
          }
          v->highest_seen = sp.sequence_number;
        }
        if (why != pinblast_FAULT_NONE) {
          if (v) {
            report(*v, why, now);
          } else {
            Valve unknown;
            unknown.source = static_cast<int>(std::min<std::uint32_t>(sp.source, 1u << 30));
            unknown.state = pinblast_VALVE_FAULT;
            report(unknown, why, now);
          }
          continue;
        }
        if (safe) {
          safe = false;
          for (Valve& w : valves)
            w.state = w.fault != pinblast_FAULT_NONE ? pinblast_VALVE_FAULT : pinblast_VALVE_IDLE;
        }
        had_controller = true;
        last_command = now;
        v->rebase = false;
        v->last_sequence = sp.sequence_number;
        v->armed = true;
        v->plan_id = sp.plan_id;
        v->pressure_set = sp.pressure_pa;
        const double jitter = vc.jitter_s > 0.0 ? vc.jitter_s * gauss(timing) : 0.0;
        v->open_at = sp.fire_time_ns + ns(vc.dead_time_s + vc.opening_lag_s + jitter);
        v->close_at = v->open_at + sp.open_duration_ns;
        if (v->state != pinblast_VALVE_FAULT) v->state = pinblast_VALVE_ARMED;
        report(*v, gap ? pinblast_FAULT_MISSED_COMMAND : v->fault, now);
      }

    // 3. guard
    const dds::LivelinessStatus live = setpoints.liveliness();
    const bool lost = (had_controller && live.alive_count == 0) ||
                      (had_controller && now - last_command > ns(vc.safe_timeout_s));
    if (lost && !safe) {
      safe = true;
      safe_since = now;
      for (Valve& v : valves) {
        v.armed = false;
        v.rebase = true;
        if (!v.stuck_open) v.open = false;
        v.state = pinblast_VALVE_SAFE;
        report(v, v.fault, now);
      }
    }

    // 4. valves
    // The measured pressure at time t of the tick just past (prev, now]: the regulator's exact
    // response under the setpoint in force over it.
    const auto measured_at = [&](const Valve& v, std::int64_t t) {
      const double since = static_cast<double>(std::max<std::int64_t>(0, t - prev)) * 1e-9;
      const double p = v.set_before + (v.pressure_before - v.set_before) *
                                          std::exp(-since / vc.regulator_time_constant_s);
      return t >= now ? v.measured : gauge(v, p);
    };
    for (Valve& v : valves) {
      bool changed = false;
      // A transition's report carries the time the valve model made it (its opening or closing
      // time), not the tick that noticed it: a late tick delays the report, not the valve.
      std::int64_t event = now;
      if (v.armed && now >= v.open_at) {
        event = v.open_at;
        v.armed = false;
        if (v.stuck_closed) {
          v.fault = pinblast_FAULT_STUCK_CLOSED;  // commanded open, position still closed
          v.state = pinblast_VALVE_FAULT;
        } else {
          v.open = true;
          v.state = v.fault != pinblast_FAULT_NONE ? pinblast_VALVE_FAULT : pinblast_VALVE_FIRING;
          if (v.plan_id != firings.plan_id)
            firings = Firings{v.plan_id, 0, v.open_at, v.open_at, 0.0};
          firings.count += 1;
          firings.first = std::min(firings.first, v.open_at);
          firings.last = std::max(firings.last, v.open_at);
          firings.pressure_sum += measured_at(v, v.open_at);
        }
        changed = true;
      }
      if (v.open && now >= v.close_at && v.fault != pinblast_FAULT_STUCK_OPEN) {
        event = v.close_at;
        if (v.stuck_open) {
          v.fault = pinblast_FAULT_STUCK_OPEN;  // commanded closed, position still open
          v.state = pinblast_VALVE_FAULT;
        } else {
          v.open = false;
          if (v.state == pinblast_VALVE_FIRING)
            v.state = safe ? pinblast_VALVE_SAFE : pinblast_VALVE_IDLE;
        }
        changed = true;
      }
      if (changed || now - v.last_report >= ns(vc.state_period_s)) {
        v.last_report = now;
        if (changed)
          report_reading(v, measured_at(v, event), v.fault, event);
        else
          report(v, v.fault, now);
      }
    }

    // 5. plant
    if (firings.count == tray_point.sources && firings.count >= 2) {
      const double delay =
          static_cast<double>(firings.last - firings.first) * 1e-9 / (firings.count - 1);
      const double pressure = firings.pressure_sum / firings.count;
      const controller::Evaluation ev = plant.evaluate(delay, pressure);
      double rate = vc.plant.gain_factor * ev.model_rate_kg_per_s_per_m;
      if (vc.plant.noise_fraction > 0.0) rate *= 1.0 + vc.plant.noise_fraction * gauss(noise);
      dds::TransportMeasurement m{};
      m.tray = cfg.tray;
      m.time_ns = now;
      m.rate_kg_per_s_per_m = rate;
      m.quality = std::isfinite(rate) ? 1.0 : 0.0;
      m.delay_s = delay;
      m.pressure_pa = pressure;
      measurements.write(m);
      firings.count = -1000;  // this plan is measured
    }
    prev = now;
    sleep_until_ns(now + ns(vc.tick_s));
  }
  return 0;
}

}  // namespace

int valve_sim_command(const std::vector<std::string>& args) {
  return run_process("valve-sim", args, run_valve_sim);
}

}  // namespace pinblast::hil
