// `pinblast hil CONFIG --seconds N --out DIR [--kill-controller-at S] [--restart-controller-at S]`:
// the controller and the valve simulator as two child processes over the configured (loopback)
// DDS domain, N seconds of wall time. This process only listens (ControllerStatus, PulsePlan,
// TransportMeasurement, ValveState) and writes DIR/loop.csv: a row per control cycle (each
// ControllerStatus), and a row per control period while no controller runs.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>

#include "interfaces/dds/topics.hpp"
#include "interfaces/hil/config.hpp"
#include "interfaces/hil/processes.hpp"

extern char** environ;

namespace pinblast::hil {

namespace {

pid_t spawn(const std::string& command, const std::string& config) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  std::vector<std::string> args{self, command, config};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start " + self + " " + command);
  return pid;
}

void stop(pid_t& pid, int sig) {
  if (pid <= 0) return;
  ::kill(pid, sig);
  int st = 0;
  ::waitpid(pid, &st, 0);
  pid = 0;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

int hil_command(const std::vector<std::string>& args) {
  std::string config_path, out;
  double seconds = 10.0, kill_at = -1.0, restart_at = -1.0;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    const auto value = [&]() -> double {
      if (k + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return std::stod(args[++k]);
    };
    try {
      if (a == "--seconds")
        seconds = value();
      else if (a == "--kill-controller-at")
        kill_at = value();
      else if (a == "--restart-controller-at")
        restart_at = value();
      else if (a == "--out") {
        if (k + 1 >= args.size()) throw std::invalid_argument("--out needs a value");
        out = args[++k];
      } else if (config_path.empty() && a.rfind("--", 0) != 0)
        config_path = a;
      else
        throw std::invalid_argument("unknown option '" + a + "'");
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what()
                << "\nusage: pinblast hil CONFIG --seconds N --out DIR "
                   "[--kill-controller-at S] [--restart-controller-at S]\n";
      return 2;
    }
  }
  if (config_path.empty() || out.empty() || !(seconds > 0)) {
    std::cerr << "usage: pinblast hil CONFIG --seconds N --out DIR [--kill-controller-at S] "
                 "[--restart-controller-at S]\n";
    return 2;
  }
  HilConfig cfg;
  dds::DdsConfig monitor;  // this process only listens: the monitor's identity when secured
  try {
    cfg = load_hil_config(config_path);
    monitor = participant_config(cfg, Role::monitor);
  } catch (const HilConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  install_stop_handlers();
  std::filesystem::create_directories(out);
  std::ofstream csv(std::filesystem::path(out) / "loop.csv");
  csv << "t,target_rate,delay_s,pressure_pa,predicted_rate,measured_rate,valves_safe,fallback\n";

  dds::Participant participant(monitor);
  dds::Topic<dds::ControllerStatus> status_topic(participant);
  dds::Topic<dds::PulsePlan> plan_topic(participant);
  dds::Topic<dds::TransportMeasurement> measurement_topic(participant);
  dds::Topic<dds::ValveState> state_topic(participant);
  dds::Reader<dds::ControllerStatus> status(participant, status_topic, 8);
  dds::Reader<dds::PulsePlan> plans(participant, plan_topic, 8);
  dds::Reader<dds::TransportMeasurement> measurements(participant, measurement_topic, 16);
  dds::Reader<dds::ValveState> states(participant, state_topic, 64);
  dds::SampleBuffer<dds::ControllerStatus> st(8);
  dds::SampleBuffer<dds::PulsePlan> pl(8);
  dds::SampleBuffer<dds::TransportMeasurement> ms(16);
  dds::SampleBuffer<dds::ValveState> vs(64);

  pid_t valves = spawn("valve-sim", config_path);
  pid_t controller = spawn("control", config_path);
  const std::int64_t t0 = plant_now_ns();
  const auto since = [&](std::int64_t t) { return static_cast<double>(t - t0) * 1e-9; };
  const auto period_ns = static_cast<std::int64_t>(cfg.control.control_period_s * 1e9);

  double delay = kNaN, pressure = kNaN, predicted = kNaN, measured = kNaN;
  bool fallback = false;
  std::map<std::uint32_t, pinblast_ValveStateKind> valve_state;
  std::int64_t killed_ns = -1, restarted_ns = -1, last_row_ns = t0;
  bool reported_safe = false, reported_resumed = false;
  const auto all_safe = [&] {
    if (valve_state.empty()) return false;
    for (const auto& [source, kind] : valve_state)
      if (kind != pinblast_VALVE_SAFE) return false;
    return true;
  };

  const double target = cfg.control.loop.objective.target_rate_kg_per_s_per_m;
  while (!stop_requested()) {
    const std::int64_t now = plant_now_ns();
    if (since(now) >= seconds) break;
    if (kill_at >= 0 && killed_ns < 0 && since(now) >= kill_at) {
      stop(controller, SIGKILL);
      killed_ns = plant_now_ns();
      std::printf("controller killed at %.3f s\n", since(killed_ns));
    }
    if (restart_at >= 0 && killed_ns >= 0 && restarted_ns < 0 && since(now) >= restart_at) {
      controller = spawn("control", config_path);
      restarted_ns = plant_now_ns();
      std::printf("controller restarted at %.3f s\n", since(restarted_ns));
    }
    for (std::size_t n; (n = plans.take(pl.span())) > 0;)
      for (std::size_t i = 0; i < n; ++i) {
        delay = static_cast<double>(pl[i].delay_ns) * 1e-9;
        pressure = pl[i].pressure_pa;
      }
    for (std::size_t n; (n = measurements.take(ms.span())) > 0;)
      for (std::size_t i = 0; i < n; ++i) measured = ms[i].rate_kg_per_s_per_m;
    for (std::size_t n; (n = states.take(vs.span())) > 0;)
      for (std::size_t i = 0; i < n; ++i) {
        valve_state[vs[i].source] = vs[i].state;
        if (killed_ns >= 0 && !reported_safe && all_safe()) {
          reported_safe = true;
          std::printf("valves safe %.3f s after the controller was killed (timeout %.3f s)\n",
                      static_cast<double>(vs[i].stamp_ns - killed_ns) * 1e-9,
                      cfg.valves.safe_timeout_s);
        }
        if (restarted_ns >= 0 && reported_safe && !reported_resumed &&
            vs[i].state != pinblast_VALVE_SAFE) {
          reported_resumed = true;
          std::printf("valves resumed %.3f s after the controller was restarted\n",
                      static_cast<double>(vs[i].stamp_ns - restarted_ns) * 1e-9);
        }
      }
    bool row = false;
    for (std::size_t n; (n = status.take(st.span())) > 0;)
      for (std::size_t i = 0; i < n; ++i) {
        if (st[i].mode == pinblast_CONTROLLER_STOPPED || st[i].mode == pinblast_CONTROLLER_STARTING)
          continue;
        predicted = st[i].predicted_rate_kg_per_s_per_m;
        fallback = st[i].fallback_used;
        row = true;
      }
    if (!row && now - last_row_ns > period_ns * 3 / 2 && !std::isnan(delay)) row = true;
    if (row) {
      last_row_ns = now;
      // While every valve is safe nothing fires and nothing moves: the rate is 0, not the last
      // measurement of a plan no longer fired.
      const bool safe = all_safe();
      char line[256];
      std::snprintf(line, sizeof line, "%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%d\n", since(now), target,
                    delay, pressure, predicted, safe ? 0.0 : measured, safe ? 1 : 0,
                    fallback ? 1 : 0);
      csv << line;
      csv.flush();
    }
    sleep_until_ns(now + 2'000'000);
  }
  stop(controller, SIGTERM);
  stop(valves, SIGTERM);
  if (killed_ns >= 0 && !reported_safe) std::printf("valves never went safe\n");
  std::printf("wrote %s\n", (std::filesystem::path(out) / "loop.csv").c_str());
  return 0;
}

}  // namespace pinblast::hil
