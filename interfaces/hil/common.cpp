#include <signal.h>

#include <time.h>

#include <csignal>
#include <ctime>
#include <iostream>
#include <stdexcept>

#include "interfaces/hil/config.hpp"
#include "interfaces/hil/processes.hpp"

namespace pinblast::hil {

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }
}  // namespace

std::int64_t plant_now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t % 1'000'000'000);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0 && !stop_requested())
    ;
}

bool stop_requested() { return g_stop != 0; }

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  ::sigemptyset(&sa.sa_mask);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGINT, &sa, nullptr);
}

int run_process(const char* name, const std::vector<std::string>& args,
                int (*body)(const HilConfig&)) {
  if (args.size() != 1) {
    std::cerr << "usage: pinblast " << name << " CONFIG\n";
    return 2;
  }
  install_stop_handlers();
  HilConfig cfg;
  try {
    cfg = load_hil_config(args[0]);
    return body(cfg);
  } catch (const HilConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    // The controller's own checks, once the tray is known (its sources in valid_sources).
    std::cerr << "error: "
              << (cfg.file.empty() ? args[0] + ": " + e.what()
                                   : controller_config_error(cfg, e.what()))
              << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace pinblast::hil
