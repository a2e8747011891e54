// The hardware-in-the-loop processes (docs/hil.md):
//   pinblast control CONFIG      the controller: a decision per control period, setpoints out
//   pinblast valve-sim CONFIG    the simulated valves and the plant behind them
//   pinblast hil CONFIG ...      both as child processes over loopback DDS, and DIR/loop.csv
// Each returns the process's exit code (2: bad configuration or usage).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pinblast::hil {

int control_command(const std::vector<std::string>& args);
int valve_sim_command(const std::vector<std::string>& args);
int hil_command(const std::vector<std::string>& args);

// The plant clock: CLOCK_MONOTONIC in ns, one clock for every process on the machine.
std::int64_t plant_now_ns();
// Sleeps until plant time t (absolute: no drift), or until a stop is requested.
void sleep_until_ns(std::int64_t t);

struct HilConfig;
// The life of `pinblast control` and `pinblast valve-sim`: one argument, the configuration;
// installs the stop handlers, loads the configuration and runs `body` on it. Exit codes: 2 for a
// usage or configuration error (HilConfigError, std::invalid_argument), 1 for any other failure,
// else what body returns.
int run_process(const char* name, const std::vector<std::string>& args,
                int (*body)(const HilConfig&));

// Set by SIGTERM or SIGINT: the processes' loops end at their next cycle.
bool stop_requested();
void install_stop_handlers();

}  // namespace pinblast::hil
