#include "interfaces/reduced/calibration_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "reduced/version.hpp"

namespace pinblast::reduced {

namespace {

std::string full(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void errors(YAML::Emitter& y, const char* name, const Errors& e) {
  y << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap;
  y << YAML::Key << "points" << YAML::Value << e.points;
  y << YAML::Key << "median_relative" << YAML::Value << full(e.median_relative);
  y << YAML::Key << "max_relative" << YAML::Value << full(e.max_relative);
  y << YAML::Key << "rmse_kg_per_m" << YAML::Value << full(e.rmse_kg_per_m);
  y << YAML::Key << "max_abs_kg_per_m" << YAML::Value << full(e.max_abs_kg_per_m);
  y << YAML::EndMap;
}

void range(YAML::Emitter& y, const char* name, const double (&r)[2]) {
  y << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginSeq << full(r[0])
    << full(r[1]) << YAML::EndSeq;
}

// A strict reader: every key known, every value in range, each error at its line and column.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& why) const {
    const YAML::Mark m = at.Mark();
    throw CalibrationFileError(file_ + ":" + std::to_string(m.line + 1) + ":" +
                               std::to_string(m.column + 1) + ": " + key + ": " + why);
  }

  // The mapping at `key` of `parent`, its keys checked against `known`.
  YAML::Node map(const YAML::Node& parent, const std::string& key, const std::string& path,
                 std::initializer_list<const char*> known) const {
    const YAML::Node n = key.empty() ? parent : parent[key];
    if (!n) fail(parent, path, "missing");
    if (!n.IsMap()) fail(n, path, "must be a mapping");
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        fail(kv.first, path.empty() ? "(document)" : path,
             "keys must be plain names (got a complex key)");
      const std::string k = kv.first.as<std::string>();
      if (!seen.insert(k).second) fail(kv.first, join(path, k), "given twice");
      bool ok = false;
      for (const char* name : known) ok = ok || k == name;
      if (!ok) {
        std::string list;
        for (const char* name : known) list += (list.empty() ? "" : ", ") + std::string(name);
        fail(kv.first, join(path, k), "unknown key (known here: " + list + ")");
      }
    }
    return n;
  }

  double number(const YAML::Node& parent, const std::string& key, const std::string& path,
                double lo, double hi) const {
    const YAML::Node n = parent[key];
    const std::string at = join(path, key);
    if (!n) fail(parent, at, "missing");
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, at, "must be a number");
    }
    if (!(std::isfinite(v) && v >= lo && v <= hi))
      fail(n, at, "must be a finite number in [" + full(lo) + ", " + full(hi) + "] (got " +
                      n.as<std::string>() + ")");
    return v;
  }

  std::string text(const YAML::Node& parent, const std::string& key,
                   const std::string& path) const {
    const YAML::Node n = parent[key];
    if (!n || !n.IsScalar()) fail(parent, join(path, key), "missing (a text)");
    return n.as<std::string>();
  }

  bool flag(const YAML::Node& parent, const std::string& key, const std::string& path) const {
    const YAML::Node n = parent[key];
    if (!n) fail(parent, join(path, key), "missing");
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, join(path, key), "must be true or false");
    }
  }

  void pair(const YAML::Node& parent, const std::string& key, const std::string& path,
            double (&r)[2]) const {
    const YAML::Node n = parent[key];
    const std::string at = join(path, key);
    if (!n || !n.IsSequence() || n.size() != 2) fail(n ? n : parent, at, "must be [low, high]");
    for (int k = 0; k < 2; ++k) {
      try {
        r[k] = n[k].as<double>();
      } catch (const YAML::Exception&) {
        fail(n, at, "must be [low, high] numbers");
      }
    }
    if (!(std::isfinite(r[0]) && std::isfinite(r[1]) && r[0] <= r[1]))
      fail(n, at, "must be finite with low <= high");
  }

  Errors errors(const YAML::Node& parent, const std::string& key, const std::string& path) const {
    const std::string at = join(path, key);
    const YAML::Node n = map(parent, key, at,
                             {"points", "median_relative", "max_relative", "rmse_kg_per_m",
                              "max_abs_kg_per_m"});
    Errors e;
    e.points = static_cast<int>(number(n, "points", at, 0, 1e9));
    e.median_relative = number(n, "median_relative", at, 0, 1e300);
    e.max_relative = number(n, "max_relative", at, 0, 1e300);
    e.rmse_kg_per_m = number(n, "rmse_kg_per_m", at, 0, 1e300);
    e.max_abs_kg_per_m = number(n, "max_abs_kg_per_m", at, 0, 1e300);
    return e;
  }

  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

 private:
  std::string file_;
};

}  // namespace

std::string emit_calibration(const Calibration& c) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "model_version" << YAML::Value << c.model_version;
  y << YAML::Key << "code_version" << YAML::Value << c.code_version;
  y << YAML::Key << "source_model" << YAML::Value << c.source_model;
  y << YAML::Key << "campaign_hash" << YAML::Value << c.campaign_hash;
  y << YAML::Key << "target" << YAML::Value << c.target;
  const Tray& t = c.tray;
  y << YAML::Key << "tray" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "length_m" << YAML::Value << full(t.length_m);
  y << YAML::Key << "thickness_m" << YAML::Value << full(t.thickness_m);
  y << YAML::Key << "porosity" << YAML::Value << full(t.porosity);
  y << YAML::Key << "grain_density_kg_m3" << YAML::Value << full(t.grain_density_kg_m3);
  y << YAML::Key << "gravity_m_s2" << YAML::Value << full(t.gravity_m_s2);
  y << YAML::Key << "ambient_pa" << YAML::Value << full(t.ambient_pa);
  y << YAML::Key << "gamma" << YAML::Value << full(t.gamma);
  y << YAML::Key << "repose_angle_deg" << YAML::Value << full(t.repose_angle_deg);
  y << YAML::Key << "left_wall" << YAML::Value << t.left_wall;
  y << YAML::Key << "right_wall" << YAML::Value << t.right_wall;
  y << YAML::EndMap;
  const Settings& s = c.settings;
  y << YAML::Key << "settings" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "cells" << YAML::Value << s.cells;
  y << YAML::Key << "read_after_last_firing_s" << YAML::Value << full(s.read_after_last_firing_s);
  y << YAML::Key << "max_settle_s" << YAML::Value << full(s.max_settle_s);
  y << YAML::Key << "max_steps" << YAML::Value << s.max_steps;
  // Written only for the crater's own launch: a file without it throws from the source.
  if (s.launch == Launch::crater)
    y << YAML::Key << "launch" << YAML::Value << std::string(launch_name(s.launch));
  // Written only when set: a file without it lets the reach alone set the crater's extent.
  if (s.reach_stops_at_previous_source)
    y << YAML::Key << "reach_stops_at_previous_source" << YAML::Value << true;
  y << YAML::EndMap;
  y << YAML::Key << "coefficients" << YAML::Value << YAML::BeginMap;
  const auto a = to_array(c.coefficients);
  for (std::size_t k = 0; k < kCoefficientCount; ++k)
    y << YAML::Key << std::string(kCoefficientNames[k]) << YAML::Value << full(a[k]);
  y << YAML::EndMap;
  y << YAML::Key << "box" << YAML::Value << YAML::BeginMap;
  range(y, "delay_s", c.box.delay_s);
  range(y, "pressure_pa", c.box.pressure_pa);
  range(y, "energy_j", c.box.energy_j);
  range(y, "layer_height_m", c.box.layer_height_m);
  range(y, "spacing_m", c.box.spacing_m);
  y << YAML::EndMap;
  y << YAML::Key << "folds" << YAML::Value << c.folds;
  // Written only for a fit with the plausibility penalty.
  if (c.plausibility_weight > 0.0)
    y << YAML::Key << "plausibility_weight" << YAML::Value << full(c.plausibility_weight);
  y << YAML::Key << "objective" << YAML::Value << std::string(objective_name(c.objective));
  y << YAML::Key << "errors" << YAML::Value << YAML::BeginMap;
  errors(y, "training", c.training);
  errors(y, "cross_validation", c.cross_validation);
  errors(y, "holdout", c.holdout);
  y << YAML::EndMap;
  y << YAML::EndMap;
  return "# pinblast reduced-model calibration (docs/reduced-model.md)\n" +
         std::string(y.c_str()) + "\n";
}

Calibration parse_calibration(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw CalibrationFileError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                               std::to_string(e.mark.column + 1) + ": (yaml): " + e.msg);
  }
  const Reader r(file);
  const YAML::Node top = r.map(
      root, "", "",
      {"model_version", "code_version", "source_model", "campaign_hash", "target", "tray",
       "settings", "coefficients", "box", "folds", "objective", "plausibility_weight", "errors"});
  Calibration c;
  c.model_version = static_cast<int>(r.number(top, "model_version", "", 0, 1e9));
  if (c.model_version != kModelVersion)
    r.fail(top["model_version"], "model_version",
           "written for reduced-model version " + std::to_string(c.model_version) +
               "; this pinblast reads version " + std::to_string(kModelVersion) +
               " (recalibrate: pinblast calibrate)");
  c.code_version = r.text(top, "code_version", "");
  // The code version's major (MAJOR.MINOR.PATCH[+commit]) must be this pinblast's: within a
  // major version the file format and the model's meaning of the coefficients stay the same.
  const std::size_t digits = c.code_version.find_first_not_of("0123456789");
  if (digits == 0 || digits == std::string::npos || c.code_version[digits] != '.')
    r.fail(top["code_version"], "code_version",
           "must begin with the writer's version MAJOR.MINOR (got '" + c.code_version + "')");
  if (const std::string major = c.code_version.substr(0, digits);
      major != std::to_string(kVersionMajor))
    r.fail(top["code_version"], "code_version",
           "written by pinblast " + c.code_version + " (major version " + major +
               "); this pinblast " + std::string(kVersion) +
               " reads calibrations of major version " + std::to_string(kVersionMajor) +
               " only (recalibrate: pinblast calibrate)");
  c.source_model = r.text(top, "source_model", "");
  if (c.source_model != "continuum" && c.source_model != "particles")
    r.fail(top["source_model"], "source_model", "must be continuum or particles");
  c.campaign_hash = r.text(top, "campaign_hash", "");
  c.target = r.text(top, "target", "");
  const YAML::Node tray =
      r.map(top, "tray", "tray",
            {"length_m", "thickness_m", "porosity", "grain_density_kg_m3", "gravity_m_s2",
             "ambient_pa", "gamma", "repose_angle_deg", "left_wall", "right_wall"});
  Tray& t = c.tray;
  t.length_m = r.number(tray, "length_m", "tray", 1e-6, 1e3);
  t.thickness_m = r.number(tray, "thickness_m", "tray", 1e-6, 1e3);
  t.porosity = r.number(tray, "porosity", "tray", 0.01, 0.99);
  t.grain_density_kg_m3 = r.number(tray, "grain_density_kg_m3", "tray", 1, 3e4);
  t.gravity_m_s2 = r.number(tray, "gravity_m_s2", "tray", 0.01, 100);
  t.ambient_pa = r.number(tray, "ambient_pa", "tray", 1, 1e9);
  t.gamma = r.number(tray, "gamma", "tray", 1.0001, 3);
  t.repose_angle_deg = r.number(tray, "repose_angle_deg", "tray", 0, 80);
  t.left_wall = r.flag(tray, "left_wall", "tray");
  t.right_wall = r.flag(tray, "right_wall", "tray");
  const YAML::Node set = r.map(top, "settings", "settings",
                               {"cells", "read_after_last_firing_s", "max_settle_s", "max_steps",
                                "launch", "reach_stops_at_previous_source"});
  Settings& s = c.settings;
  s.cells = static_cast<int>(r.number(set, "cells", "settings", 4, 4096));
  s.read_after_last_firing_s = r.number(set, "read_after_last_firing_s", "settings", 0, 1e4);
  s.max_settle_s = r.number(set, "max_settle_s", "settings", 1e-3, 1e4);
  s.max_steps = static_cast<long>(r.number(set, "max_steps", "settings", 1, 1e9));
  if (set["launch"] && !launch_named(r.text(set, "launch", "settings"), s.launch))
    r.fail(set["launch"], "settings.launch", "must be source or crater");
  if (set["reach_stops_at_previous_source"])
    s.reach_stops_at_previous_source = r.flag(set, "reach_stops_at_previous_source", "settings");
  const YAML::Node co =
      r.map(top, "coefficients", "coefficients",
            {"kinetic_fraction", "crater_width", "breakout", "asymmetry", "range",
             "launch_angle_deg", "slump", "opening", "cavity_reach", "closing", "capture"});
  // Written since the cavity's capture came in; a file without it was fitted without (0).
  std::array<double, kCoefficientCount> a = to_array(Coefficients{});
  for (std::size_t k = 0; k < kCoefficientCount; ++k)
    if (kCoefficientNames[k] != "capture" || co["capture"])
      a[k] = r.number(co, std::string(kCoefficientNames[k]), "coefficients", kCoefficientLower[k],
                      kCoefficientUpper[k]);
  c.coefficients = from_array(a);
  const YAML::Node box = r.map(top, "box", "box",
                               {"delay_s", "pressure_pa", "energy_j", "layer_height_m",
                                "spacing_m"});
  r.pair(box, "delay_s", "box", c.box.delay_s);
  r.pair(box, "pressure_pa", "box", c.box.pressure_pa);
  r.pair(box, "energy_j", "box", c.box.energy_j);
  r.pair(box, "layer_height_m", "box", c.box.layer_height_m);
  r.pair(box, "spacing_m", "box", c.box.spacing_m);
  c.folds = static_cast<int>(r.number(top, "folds", "", 0, 1e6));
  if (top["plausibility_weight"])
    c.plausibility_weight = r.number(top, "plausibility_weight", "", 0, 1e6);
  // Written since the relative objective came in; a file without it was fitted on kg/m.
  if (top["objective"] && !objective_named(r.text(top, "objective", ""), c.objective))
    r.fail(top["objective"], "objective", "must be relative or absolute");
  const YAML::Node err =
      r.map(top, "errors", "errors", {"training", "cross_validation", "holdout"});
  c.training = r.errors(err, "training", "errors");
  c.cross_validation = r.errors(err, "cross_validation", "errors");
  c.holdout = r.errors(err, "holdout", "errors");
  return c;
}

Calibration load_calibration(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CalibrationFileError(path + ": cannot open the calibration file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_calibration(text.str(), path);
}

}  // namespace pinblast::reduced
