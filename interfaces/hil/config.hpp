// The configuration of the hardware-in-the-loop pair: the controller process (`pinblast control`)
// and the simulated valves with the plant behind them (`pinblast valve-sim`), one YAML file for
// both (scenes/hil.yaml; every key in docs/hil.md). Read strictly: an unknown key is refused at
// its line and column with the nearest valid key.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "controller/loop.hpp"
#include "interfaces/dds/config.hpp"

namespace pinblast::hil {

// A configuration that cannot be used: "FILE:LINE:COL: key.path: why" (exit 2).
class HilConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ControlConfig {
  std::string calibration;         // the controller's reduced model (a calibration file)
  double control_period_s = 0.1;   // one decision per period, wall time
  double fire_lead_s = 0.005;      // a plan's first firing follows its decision by this much
  double open_duration_s = 0.005;  // how long each valve stays open
  controller::ControllerConfig loop;
};

// Fault injection, per source listed.
struct FaultConfig {
  std::vector<int> stuck_closed;
  std::vector<int> stuck_open;
  std::vector<int> pressure_sag;
  double sag_fraction = 0.3;   // a sagging regulator delivers (1 - this) of its setpoint
  double drop_fraction = 0.0;  // share of setpoints lost before the valve sees them
};

// The plant behind the valves: a reduced model whose calibration differs from the controller's.
struct PlantConfig {
  std::string calibration;       // empty: the controller's calibration
  double gain_factor = 1.2;      // the plant's rate is this times its model's
  double noise_fraction = 0.01;  // relative standard deviation of the measured rate
  unsigned seed = 7;
};

struct ValveConfig {
  double dead_time_s = 0.002;               // command fire time -> valve starts opening
  double opening_lag_s = 0.001;             // starts opening -> open
  double regulator_time_constant_s = 0.02;  // first-order pressure regulator
  double jitter_s = 0.0002;                 // standard deviation of the firing time
  double max_open_duration_s = 0.05;        // longer open durations are out of the envelope
  double fire_horizon_s = 1.0;              // a fire time further ahead is out of the envelope
  double safe_timeout_s = 0.5;              // no fresh command or liveliness lost this long: safe
  double state_period_s = 0.05;             // ValveState of every valve at least this often
  double tick_s = 0.001;                    // the simulator's step
  unsigned seed = 3;
  FaultConfig faults;
  PlantConfig plant;
};

// The processes, each a DDS participant with its own identity under DDS Security.
enum class Role { controller, valves, monitor };

struct HilConfig {
  std::string file;        // where it was read from
  std::string tray_scene;  // the tray's scene (sources, layer), resolved against the file's folder
  unsigned tray = 0;
  // dds.security's shared files (CAs, governance) are in dds.security; the identities, one per
  // role (dds.security.controller, .valves, .monitor), below. participant_config() joins them.
  dds::DdsConfig dds;
  struct Identities {
    dds::Identity controller, valves, monitor;
  } identities;
  ControlConfig control;
  ValveConfig valves;
  // Where each key was read, "FILE:LINE:COL" by its dotted path ("controller.envelope"), a key
  // left out at its section's position.
  std::map<std::string, std::string> positions;
};

// "FILE:LINE:COL: KEY: WHY": an error about a key of the file, at the key's position, else its
// nearest enclosing section's, else the file's alone.
std::string config_error(const HilConfig& c, const std::string& key, const std::string& why);
// The same for a controller validation message "FIELD: WHY" (FIELD below controller., several
// fields separated by ", ": the first one's position); "FILE: MESSAGE" when FIELD is no key of
// the file.
std::string controller_config_error(const HilConfig& c, const std::string& message);

// Reads, resolves the paths against the file's folder, and validates (the controller's own
// validate() and the DDS configuration's); throws HilConfigError.
HilConfig load_hil_config(const std::string& path);
HilConfig parse_hil_config(const std::string& text, const std::string& file);

// The DDS configuration of `role`'s participant: cfg.dds with that role's identity when
// dds.security is set. Throws HilConfigError when the file gives no identity for the role.
dds::DdsConfig participant_config(const HilConfig& cfg, Role role);

}  // namespace pinblast::hil
