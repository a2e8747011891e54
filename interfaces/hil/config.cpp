// The strict reader of the hil configuration. The scene schema's describe() machinery lives inside
// scene_yaml.cpp for the scene's own types; this file reads the controller's and the valves'
// structs with a small reader of its own on yaml-cpp (as the calibration files are read), sharing
// the scene schema's unknown-key message.
#include "interfaces/hil/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

#include "interfaces/scene/scene_yaml.hpp"

namespace pinblast::hil {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string position(const std::string& file, const YAML::Mark& m) {
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

[[noreturn]] void fail(const std::string& file, const YAML::Mark& m, const std::string& key,
                       const std::string& why) {
  throw HilConfigError(position(file, m) + ": " + key + ": " + why);
}

using Positions = std::map<std::string, std::string>;

// One mapping: every key read is recorded, and finish() refuses the keys never asked for.
class Section {
 public:
  // Records where each key it reads is (a key left out: where this section is) in `positions`.
  Section(const std::string& file, const YAML::Node& node, std::string path, Positions& positions,
          const std::string& where)
      : file_(file), node_(node), path_(std::move(path)), positions_(positions) {
    if (node_ && !node_.IsNull() && !node_.IsMap())
      fail(file_, node_.Mark(), path_.empty() ? "(file)" : path_, "must be a mapping");
    where_ = node_ && node_.Mark().line >= 0 ? position(file_, node_.Mark()) : where;
    positions_[path_] = where_;
  }

  Section section(const char* key) {
    const YAML::Node n = get(key);
    note(key, n);
    return Section(file_, n, at(key), positions_, where_);
  }

  void number(const char* key, double& out, double lo, double hi, bool lo_open = false) {
    const YAML::Node n = get(key);
    note(key, n);
    if (!n) return;
    double v = 0;
    bool ok = n.IsScalar();
    if (ok) {
      try {
        v = n.as<double>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    ok = ok && std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
    if (!ok)
      fail(file_, n.Mark(), at(key),
           "must be a number " + std::string(lo_open ? "> " : ">= ") + text(lo) +
               (std::isfinite(hi) ? " and <= " + text(hi) : std::string()) + " (got " + shown(n) +
               ")");
    out = v;
  }

  template <class Int>
  void integer(const char* key, Int& out, double lo, double hi) {
    double v = static_cast<double>(out);
    number(key, v, lo, hi);
    if (v != std::floor(v)) fail(file_, get(key).Mark(), at(key), "must be an integer");
    out = static_cast<Int>(v);
  }

  void nanoseconds(const char* key, std::int64_t& out, double lo_s, double hi_s) {
    double s = static_cast<double>(out) * 1e-9;
    number(key, s, lo_s, hi_s, true);
    out = static_cast<std::int64_t>(std::llround(s * 1e9));
  }

  void flag(const char* key, bool& out) {
    const YAML::Node n = get(key);
    note(key, n);
    if (!n) return;
    try {
      out = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(file_, n.Mark(), at(key), "must be true or false (got " + shown(n) + ")");
    }
  }

  void word(const char* key, std::string& out) {
    const YAML::Node n = get(key);
    note(key, n);
    if (!n) return;
    if (!n.IsScalar()) fail(file_, n.Mark(), at(key), "must be a text");
    out = n.as<std::string>();
  }

  // One of a few words, each naming a value of E, as the scene's enums are read.
  template <class E>
  void choice(const char* key, E& out,
              std::initializer_list<std::pair<const char*, E>> names) {
    const YAML::Node n = get(key);
    note(key, n);
    if (!n) return;
    const std::string w = n.IsScalar() ? n.as<std::string>() : std::string();
    std::string list;
    for (const auto& [name, value] : names) {
      if (w == name) {
        out = value;
        return;
      }
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    fail(file_, n.Mark(), at(key), "must be one of " + list + " (got " + shown(n) + ")");
  }

  void sources(const char* key, std::vector<int>& out) {
    const YAML::Node n = get(key);
    note(key, n);
    if (!n) return;
    if (!n.IsSequence()) fail(file_, n.Mark(), at(key), "must be a list of source ids");
    out.clear();
    for (const auto& item : n) {
      int s = -1;
      try {
        s = item.as<int>();
      } catch (const YAML::Exception&) {
      }
      if (s < 0 || s >= 32) fail(file_, item.Mark(), at(key), "a source id is in [0, 32)");
      out.push_back(s);
    }
  }

  // Refuses every key not read above, with the nearest known one.
  void finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      for (const auto name : known_) ok = ok || name == k;
      if (!ok) fail(file_, kv.first.Mark(), at(k.c_str()), unknown_key_message(k, known_));
    }
  }

  const YAML::Mark mark() const { return node_ ? node_.Mark() : YAML::Mark::null_mark(); }
  // Where the key's value is, the section's own place when the key is absent.
  const YAML::Mark mark_of(const char* key) const {
    const YAML::Node n = get(key);
    return n ? n.Mark() : mark();
  }
  bool has(const char* key) const { return static_cast<bool>(get(key)); }

  // Refuses the value of a key read before, at its position.
  [[noreturn]] void refuse(const char* key, const std::string& why) const {
    throw HilConfigError(positions_.at(at(key)) + ": " + at(key) + ": " + why);
  }

 private:
  // A key known (finish() accepts it) and where it is.
  void note(const char* key, const YAML::Node& n) {
    known_.emplace_back(key);
    positions_[at(key)] = n && n.Mark().line >= 0 ? position(file_, n.Mark()) : where_;
  }
  YAML::Node get(const char* key) const {
    if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    return node_[key];
  }
  std::string at(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  static std::string text(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  static std::string shown(const YAML::Node& n) {
    if (!n.IsScalar()) return "a collection";
    std::string s = "'";
    s += n.Scalar();
    s += '\'';
    return s;
  }

  const std::string& file_;
  YAML::Node node_;
  std::string path_;
  Positions& positions_;
  std::string where_;
  std::vector<std::string_view> known_;
};

void read(Section s, controller::Envelope& e) {
  s.number("pressure_min_pa", e.pressure_min_pa, 0, kInf, true);
  s.number("pressure_max_pa", e.pressure_max_pa, 0, kInf, true);
  s.number("delay_min_s", e.delay_min_s, 0, kInf, true);
  s.number("delay_max_s", e.delay_max_s, 0, kInf, true);
  s.number("gas_use_max_kg_per_s", e.gas_use_max_kg_per_s, 0, kInf);
  s.sources("valid_sources", e.valid_sources);
  s.finish();
}

void read(Section s, controller::Charge& c) {
  s.number("chamber_volume_m3", c.chamber_volume_m3, 0, kInf, true);
  s.number("gas_constant_j_per_kg_k", c.gas_constant_j_per_kg_k, 0, kInf, true);
  s.number("temperature_k", c.temperature_k, 0, kInf, true);
  s.finish();
}

void read(Section s, controller::ObjectiveConfig& o) {
  s.choice("mode", o.mode,
           {{"track_target", controller::Mode::track_target},
            {"maximise_rate", controller::Mode::maximise_rate}});
  s.number("target_rate_kg_per_s_per_m", o.target_rate_kg_per_s_per_m, 0, kInf, true);
  s.number("rate_scale_kg_per_s_per_m", o.rate_scale_kg_per_s_per_m, 0, kInf, true);
  s.number("gas_weight", o.gas_weight, 0, kInf);
  s.number("penalty_weight", o.penalty_weight, 0, kInf, true);
  s.number("move_weight", o.move_weight, 0, kInf);
  s.finish();
}

void read(Section s, controller::OptimiserConfig& o) {
  s.word("global_algorithm", o.global_algorithm);
  s.integer("global_maxeval", o.global_maxeval, 0, 1e6);
  s.word("local_algorithm", o.local_algorithm);
  s.integer("local_maxeval", o.local_maxeval, 0, 1e6);
  s.number("xtol", o.xtol, 0, 1, true);
  s.number("time_budget_s", o.time_budget_s, 0, 10, true);
  s.number("budget_fraction", o.budget_fraction, 0, 1, true);
  s.number("max_delay_step_s", o.max_delay_step_s, 0, kInf, true);
  s.number("max_pressure_step_pa", o.max_pressure_step_pa, 0, kInf, true);
  s.integer("seed", o.seed, 0, 4294967295.0);
  s.finish();
}

void read(Section s, controller::EstimatorConfig& e) {
  s.flag("enabled", e.enabled);
  s.choice("kind", e.kind,
           {{"modifier", controller::EstimatorKind::modifier},
            {"gain", controller::EstimatorKind::gain}});
  s.number("forgetting", e.forgetting, 0, 1, true);
  s.number("initial_gain", e.initial_gain, 0, kInf, true);
  s.number("gain_min", e.gain_min, 0, kInf, true);
  s.number("gain_max", e.gain_max, 0, kInf, true);
  s.flag("estimate_bias", e.estimate_bias);
  s.number("bias_max_kg_per_s_per_m", e.bias_max_kg_per_s_per_m, 0, kInf);
  s.number("initial_covariance", e.initial_covariance, 0, kInf, true);
  s.number("max_covariance", e.max_covariance, 0, kInf, true);
  s.number("min_quality", e.min_quality, 0, 1);
  s.flag("zero_is_dropout", e.zero_is_dropout);
  s.number("min_regressor", e.min_regressor, 0, kInf);
  s.number("slope_min_step", e.slope_min_step, 0, kInf, true);
  s.number("slope_max", e.slope_max, 0, kInf);
  s.finish();
}

std::string resolved(const std::string& file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(file).parent_path() / path).lexically_normal().string();
}

// A file key: resolved against the configuration's folder, and refused at its place when the
// file does not exist.
void existing_file(Section& s, const std::string& file, const char* key, const std::string& path,
                   std::string& out) {
  s.word(key, out);
  if (out.empty()) return;
  out = resolved(file, out);
  if (!std::filesystem::is_regular_file(out))
    fail(file, s.mark_of(key), path + "." + key, "no such file: " + out);
}

// dds.security: the shared files and one identity per role; a role's block, when given, names
// all three of its files, and any block needs the shared ones.
void read_security(Section s, const std::string& file, dds::SecurityConfig& sec,
                   HilConfig::Identities& ids) {
  const std::string at = "dds.security";
  existing_file(s, file, "identity_ca", at, sec.identity_ca);
  existing_file(s, file, "permissions_ca", at, sec.permissions_ca);
  existing_file(s, file, "governance", at, sec.governance);
  bool any_role = false;
  for (const auto& [name, id] :
       {std::pair{"controller", &ids.controller}, std::pair{"valves", &ids.valves},
        std::pair{"monitor", &ids.monitor}}) {
    if (!s.has(name)) {
      s.section(name);
      continue;
    }
    any_role = true;
    Section r = s.section(name);
    const std::string role = at + "." + name;
    existing_file(r, file, "certificate", role, id->certificate);
    existing_file(r, file, "private_key", role, id->private_key);
    existing_file(r, file, "permissions", role, id->permissions);
    r.finish();
    for (const auto& [key, value] :
         {std::pair{"certificate", &id->certificate}, std::pair{"private_key", &id->private_key},
          std::pair{"permissions", &id->permissions}})
      if (value->empty()) fail(file, r.mark(), role + "." + key, "required (a file)");
  }
  s.finish();
  if (!any_role && !sec.enabled()) return;
  for (const auto& [key, value] :
       {std::pair{"identity_ca", &sec.identity_ca},
        std::pair{"permissions_ca", &sec.permissions_ca}, std::pair{"governance", &sec.governance}})
    if (value->empty()) fail(file, s.mark(), at + "." + key, "required with DDS Security (a file)");
}

void read(Section s, dds::DdsConfig& d, HilConfig::Identities& ids, const std::string& file) {
  s.integer("domain_id", d.domain_id, 0, 230);
  s.word("partition", d.partition);
  s.flag("loopback", d.loopback);
  s.nanoseconds("command_deadline_s", d.command_deadline_ns, 0, 3600);
  s.nanoseconds("command_lifespan_s", d.command_lifespan_ns, 0, 3600);
  s.nanoseconds("controller_lease_s", d.controller_lease_ns, 0, 3600);
  read_security(s.section("security"), file, d.security, ids);
  s.finish();
}

void read(Section s, ControlConfig& c) {
  s.word("calibration", c.calibration);
  s.number("control_period_s", c.control_period_s, 0.001, 10);
  s.number("fire_lead_s", c.fire_lead_s, 0, 10);
  s.number("open_duration_s", c.open_duration_s, 0, 1, true);
  s.number("initial_delay_s", c.loop.initial_delay_s, 0, kInf, true);
  s.number("initial_pressure_pa", c.loop.initial_pressure_pa, 0, kInf, true);
  read(s.section("envelope"), c.loop.envelope);
  read(s.section("charge"), c.loop.charge);
  read(s.section("objective"), c.loop.objective);
  read(s.section("optimiser"), c.loop.optimiser);
  read(s.section("estimator"), c.loop.estimator);
  s.finish();
}

void read(Section s, ValveConfig& v) {
  s.number("dead_time_s", v.dead_time_s, 0, 1);
  s.number("opening_lag_s", v.opening_lag_s, 0, 1);
  s.number("regulator_time_constant_s", v.regulator_time_constant_s, 0, 10, true);
  s.number("jitter_s", v.jitter_s, 0, 0.1);
  s.number("max_open_duration_s", v.max_open_duration_s, 0, 10, true);
  s.number("fire_horizon_s", v.fire_horizon_s, 0, 60, true);
  s.number("safe_timeout_s", v.safe_timeout_s, 0, 60, true);
  s.number("state_period_s", v.state_period_s, 0, 10, true);
  s.number("tick_s", v.tick_s, 1e-4, 0.1);
  s.integer("seed", v.seed, 0, 4294967295.0);
  {
    Section f = s.section("faults");
    f.sources("stuck_closed", v.faults.stuck_closed);
    f.sources("stuck_open", v.faults.stuck_open);
    f.sources("pressure_sag", v.faults.pressure_sag);
    f.number("sag_fraction", v.faults.sag_fraction, 0, 1, true);
    f.number("drop_fraction", v.faults.drop_fraction, 0, 1);
    f.finish();
  }
  {
    Section p = s.section("plant");
    p.word("calibration", v.plant.calibration);
    p.number("gain_factor", v.plant.gain_factor, 0, 100, true);
    p.number("noise_fraction", v.plant.noise_fraction, 0, 1);
    p.integer("seed", v.plant.seed, 0, 4294967295.0);
    p.finish();
  }
  s.finish();
}

}  // namespace

namespace {

// The position of a key, else of its nearest enclosing section, else of the file.
std::string where(const HilConfig& c, const std::string& key) {
  for (std::string k = key;; k = k.substr(0, k.rfind('.'))) {
    const auto at = c.positions.find(k);
    if (at != c.positions.end()) return at->second;
    if (k.find('.') == std::string::npos) break;
  }
  const auto root = c.positions.find("");
  return root != c.positions.end() ? root->second : c.file;
}

}  // namespace

std::string config_error(const HilConfig& c, const std::string& key, const std::string& why) {
  return where(c, key) + ": " + key + ": " + why;
}

std::string controller_config_error(const HilConfig& c, const std::string& message) {
  const std::size_t colon = message.find(": ");
  if (colon == std::string::npos) return config_error(c, "controller", message);
  const std::string fields = message.substr(0, colon);
  const std::string first = "controller." + fields.substr(0, fields.find(", "));
  // Not a key of the file (the tray's scene, say): the file alone.
  if (!c.positions.count(first)) return c.file + ": " + message;
  return c.positions.at(first) + ": controller." + message;
}

HilConfig parse_hil_config(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(file, e.mark, "(file)", e.msg);
  }
  HilConfig c;
  c.file = file;
  Section top(file, root, "", c.positions, file);
  top.word("tray_scene", c.tray_scene);
  top.integer("tray", c.tray, 0, 4294967295.0);
  read(top.section("dds"), c.dds, c.identities, file);
  read(top.section("controller"), c.control);
  read(top.section("valves"), c.valves);
  top.finish();

  const auto refuse = [&](const std::string& key, const std::string& why) {
    throw HilConfigError(config_error(c, key, why));
  };
  if (c.tray_scene.empty()) refuse("tray_scene", "required (the tray's scene file)");
  if (c.control.calibration.empty())
    refuse("controller.calibration", "required (a calibration file)");
  c.tray_scene = resolved(file, c.tray_scene);
  c.control.calibration = resolved(file, c.control.calibration);
  c.valves.plant.calibration = resolved(file, c.valves.plant.calibration);
  using Path = std::pair<const char*, const std::string*>;
  for (const auto& [key, path] : {Path{"tray_scene", &c.tray_scene},
                                  Path{"controller.calibration", &c.control.calibration},
                                  Path{"valves.plant.calibration", &c.valves.plant.calibration}})
    if (!path->empty() && !std::filesystem::exists(*path)) refuse(key, "no such file: " + *path);
  try {
    c.control.loop.validate();
  } catch (const std::invalid_argument& e) {
    throw HilConfigError(controller_config_error(c, e.what()));
  }
  // The DDS configuration names its fields in nanoseconds, the file its keys in seconds.
  // The shared part alone: each identity is checked above, and again as its participant's.
  dds::DdsConfig shared = c.dds;
  shared.security = {};
  for (const auto& p : dds::validate(shared)) {
    std::string key = p.key;
    if (key.size() > 3 && key.compare(key.size() - 3, 3, "_ns") == 0)
      key.replace(key.size() - 3, 3, "_s");
    refuse("dds." + key, p.message);
  }
  if (c.control.control_period_s <= c.control.fire_lead_s + c.control.loop.envelope.delay_max_s)
    refuse("controller.control_period_s",
           "must exceed fire_lead_s + envelope.delay_max_s (a plan's firings end within its "
           "cycle)");
  return c;
}

dds::DdsConfig participant_config(const HilConfig& cfg, Role role) {
  dds::DdsConfig d = cfg.dds;
  if (!d.security.enabled()) return d;
  const char* name = role == Role::controller ? "controller"
                     : role == Role::valves   ? "valves"
                                              : "monitor";
  d.security.identity = role == Role::controller ? cfg.identities.controller
                        : role == Role::valves   ? cfg.identities.valves
                                                 : cfg.identities.monitor;
  if (d.security.identity.certificate.empty())
    throw HilConfigError(cfg.file + ": dds.security." + name +
                         ": required: this process's identity (certificate, private_key, "
                         "permissions)");
  return d;
}

HilConfig load_hil_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw HilConfigError(path + ": (file): cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return parse_hil_config(text.str(), path);
}

}  // namespace pinblast::hil
