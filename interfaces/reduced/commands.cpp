#include "interfaces/reduced/commands.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "interfaces/output/writers.hpp"
#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/reduced/training_set.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "reduced/fit.hpp"
#include "reduced/from_scene.hpp"

namespace pinblast::reduced {

namespace {

constexpr int kExitIo = 1, kExitBadInput = 2;

int usage(const std::string& what) {
  std::cerr << "pinblast: " << what << "\n(see pinblast --help)\n";
  return kExitBadInput;
}

// The value after option args[k], or nullopt when it is the last.
std::optional<std::string> value_of(const std::vector<std::string>& args, std::size_t& k) {
  if (k + 1 >= args.size()) return std::nullopt;
  return args[++k];
}

bool parse_int(const std::string& s, int lo, int hi, int& out) {
  try {
    std::size_t used = 0;
    const long v = std::stol(s, &used);
    if (used != s.size() || v < lo || v > hi) return false;
    out = static_cast<int>(v);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

void print_errors(const char* name, const Errors& e) {
  if (e.points == 0) return;
  std::printf("  %-17s %3d points: median %.2f %%, max %.2f %% (relative); RMSE %.3g kg/m, max %.3g kg/m\n",
              name, e.points, 100 * e.median_relative, 100 * e.max_relative, e.rmse_kg_per_m,
              e.max_abs_kg_per_m);
}

// Per point of `set`: its inputs, the full model's value, the model's, and how many runs the
// full value is the mean of, with their spread. Returns the model's errors on them.
Errors print_points(const char* what, const Model& model, const TrainingSet& set) {
  std::vector<double> p;
  const Errors errors = score(model, set.samples, &p);
  std::printf(
      "%-18s  delay_s  pressure_pa  energy_j   full_kg_per_m  reduced_kg_per_m  runs  "
      "spread_kg_per_m\n",
      what);
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    const Sample& s = set.samples[i];
    std::printf("%-18s %8.4f %12.4g %9.3f %15.4f %17.4f %5d %16.4f\n", s.run_id.c_str(),
                s.op.delay_s, s.op.pressure_pa, s.op.energy_j, s.full_kg_per_m, p[i], s.runs,
                s.spread_kg_per_m);
  }
  return errors;
}

// Why `runs` cannot be scored against a model fitted to runs of model `model`, on `tray`, read
// `read_s` after the last firing (0: settled); `other` names those ("the training runs", a
// calibration file). Empty when they can.
std::string unlike(const TrainingSet& runs, const std::string& model, const Tray& tray,
                   double read_s, const std::string& other) {
  if (runs.source_model != model) {
    return "its runs are of model " + runs.source_model + ", " + other + " of model " + model;
  }
  if (!same_tray(runs.tray, tray)) {
    return "its runs have another tray (length, width, material, ends) than " + other;
  }
  if (std::abs(runs.read_after_last_firing_s - read_s) > 1e-9) {
    return "its runs are read at another time after the last firing than " + other;
  }
  return {};
}

// Points with replicates: each the mean of its runs; the runs' pooled spread is the full model's
// noise in one run.
void print_replicates(const char* what, const TrainingSet& set) {
  int runs = 0, points = 0;
  double squares = 0.0, freedom = 0.0;
  for (const Sample& s : set.samples) {
    runs += s.runs;
    if (s.runs < 2) continue;
    ++points;
    squares += s.spread_kg_per_m * s.spread_kg_per_m * (s.runs - 1);
    freedom += s.runs - 1;
  }
  if (points == 0) return;
  std::fprintf(stderr,
               "pinblast: %s: %zu points from %d runs, %d of them means of replicates; the "
               "replicates' pooled spread %.3g kg/m in one run\n",
               what, set.samples.size(), runs, points, std::sqrt(squares / freedom));
}

}  // namespace

int calibrate_command(const std::vector<std::string>& args) {
  std::vector<std::string> train_dbs, holdout_dbs;
  std::string out;
  FitOptions options;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--db" || a == "--holdout" || a == "--out" || a == "--folds" || a == "--cells" ||
        a == "--objective" || a == "--hops" || a == "--launch" || a == "--plausibility-weight") {
      const auto v = value_of(args, k);
      if (!v) return usage(a + " needs a value");
      if (a == "--db") train_dbs.push_back(*v);
      else if (a == "--holdout") holdout_dbs.push_back(*v);
      else if (a == "--out") out = *v;
      else if (a == "--folds" && !parse_int(*v, 0, 100, options.folds))
        return usage("--folds: must be an integer in [0, 100] (got '" + *v + "')");
      else if (a == "--cells" && !parse_int(*v, 4, 4096, options.settings.cells))
        return usage("--cells: must be an integer in [4, 4096] (got '" + *v + "')");
      else if (a == "--hops" && !parse_int(*v, 0, 1000000, options.hops))
        return usage("--hops: must be an integer in [0, 1000000] (got '" + *v + "')");
      else if (a == "--launch" && !launch_named(*v, options.settings.launch))
        return usage("--launch: must be source or crater (got '" + *v + "')");
      else if (a == "--plausibility-weight") {
        char* end = nullptr;
        options.plausibility_weight = std::strtod(v->c_str(), &end);
        if (end == v->c_str() || *end != '\0' || !(options.plausibility_weight >= 0.0) ||
            options.plausibility_weight > 1e6)
          return usage("--plausibility-weight: must be a number in [0, 1e6] (got '" + *v + "')");
      } else if (a == "--objective" && !objective_named(*v, options.objective))
        return usage("--objective: must be relative or absolute (got '" + *v + "')");
    } else if (a == "--reach-stops-at-previous-source") {
      options.settings.reach_stops_at_previous_source = true;
    } else {
      return usage("calibrate: unknown argument '" + a + "'");
    }
  }
  if (train_dbs.empty()) return usage("calibrate needs --db FILE.sqlite");
  if (out.empty()) return usage("calibrate needs --out CALIBRATION.yaml");
  TrainingSet train, held;
  try {
    train = read_training_set(train_dbs);
    if (!holdout_dbs.empty()) held = read_training_set(holdout_dbs);
  } catch (const std::exception& e) {
    std::cerr << "pinblast: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!holdout_dbs.empty()) {
    if (const std::string why = unlike(held, train.source_model, train.tray,
                                       train.read_after_last_firing_s, "the training runs");
        !why.empty()) {
      std::cerr << "pinblast: --holdout: " << why << "\n";
      return kExitBadInput;
    }
  }
  std::fprintf(stderr, "pinblast: calibrating on %zu %s points (%d failed runs left out)%s\n",
               train.samples.size(), train.source_model.c_str(), train.failed,
               holdout_dbs.empty() ? "" : ", scoring on held-out points");
  print_replicates("training", train);
  if (!holdout_dbs.empty()) print_replicates("held out", held);
  const auto t0 = std::chrono::steady_clock::now();
  Calibration cal = calibrate(train, holdout_dbs.empty() ? nullptr : &held, options);
  cal.code_version = PINBLAST_CODE_VERSION;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!holdout_dbs.empty())
    print_points("held-out run", Model(cal.tray, cal.coefficients, cal.settings), held);
  std::printf("calibration of the reduced model on the %s model (%s), %.1f s:\n",
              cal.source_model.c_str(), cal.target.c_str(), wall);
  print_errors("training", cal.training);
  print_errors("cross-validation", cal.cross_validation);
  print_errors("held out", cal.holdout);
  try {
    write_file_atomic(out, emit_calibration(cal));
  } catch (const std::exception& e) {
    std::cerr << "pinblast: --out " << e.what() << "\n";
    return kExitIo;
  }
  std::printf("  written: %s\n", out.c_str());
  return 0;
}

namespace {

// One swept parameter: lo:hi:n.
struct Sweep {
  std::string key;
  double lo = 0, hi = 0;
  int n = 1;
};

std::string parse_sweeps(const std::string& text, std::vector<Sweep>& sweeps) {
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos)
      return "--sweep: '" + item + "' is not KEY=LOW:HIGH:N (keys: delay_s, pressure_pa)";
    Sweep s;
    s.key = item.substr(0, eq);
    if (s.key != "delay_s" && s.key != "pressure_pa")
      return "--sweep: unknown key '" + s.key + "' (keys: delay_s, pressure_pa)";
    const std::string r = item.substr(eq + 1);
    const std::size_t c1 = r.find(':'), c2 = c1 == std::string::npos ? c1 : r.find(':', c1 + 1);
    try {
      if (c2 == std::string::npos) throw std::invalid_argument("form");
      std::size_t u1 = 0, u2 = 0;
      const std::string a = r.substr(0, c1), b = r.substr(c1 + 1, c2 - c1 - 1);
      s.lo = std::stod(a, &u1);
      s.hi = std::stod(b, &u2);
      if (u1 != a.size() || u2 != b.size()) throw std::invalid_argument("number");
    } catch (const std::exception&) {
      return "--sweep: " + s.key + ": '" + r + "' is not LOW:HIGH:N";
    }
    if (!parse_int(r.substr(c2 + 1), 1, 100000, s.n))
      return "--sweep: " + s.key + ": N must be an integer in [1, 100000] (got '" +
             r.substr(c2 + 1) + "')";
    if (!(std::isfinite(s.lo) && std::isfinite(s.hi) && s.lo <= s.hi) || (s.n > 1 && s.lo == s.hi))
      return "--sweep: " + s.key + ": needs LOW < HIGH for N > 1 (got " + r + ")";
    for (const Sweep& o : sweeps)
      if (o.key == s.key) return "--sweep: " + s.key + " given twice";
    sweeps.push_back(s);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return "";
}

double spacing(const Operating& op) {
  if (op.sources < 2) return std::nan("");
  double lo = op.x_m[0], next = 1e300;
  for (int k = 1; k < op.sources; ++k) lo = std::min(lo, op.x_m[k]);
  for (int k = 0; k < op.sources; ++k)
    if (op.x_m[k] > lo) next = std::min(next, op.x_m[k]);
  return next - lo;
}

}  // namespace

// pinblast score CALIBRATION --db FILE [--db FILE]...: a calibration's errors on campaign runs
// (one sample a point: its replicates' mean), per point and in summary; nothing is written.
int score_command(const std::vector<std::string>& args) {
  std::string file;
  std::vector<std::string> dbs;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--db") {
      const auto v = value_of(args, k);
      if (!v) return usage("--db: needs a value");
      dbs.push_back(*v);
    } else if (!a.empty() && a[0] == '-') {
      return usage("score: unknown option '" + a + "'");
    } else if (file.empty()) {
      file = a;
    } else {
      return usage("score: one calibration file (got '" + file + "' and '" + a + "')");
    }
  }
  if (file.empty()) return usage("score: give the calibration file");
  if (dbs.empty()) return usage("score: give --db FILE (the campaign runs to score on)");
  Calibration cal;
  TrainingSet set;
  try {
    cal = load_calibration(file);
    set = read_training_set(dbs);
  } catch (const std::exception& e) {
    std::cerr << "pinblast: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (const std::string why =
          unlike(set, cal.source_model, cal.tray, cal.settings.read_after_last_firing_s, file);
      !why.empty()) {
    std::cerr << "pinblast: --db: " << why << "\n";
    return kExitBadInput;
  }
  print_replicates("scored", set);
  const Model model(cal.tray, cal.coefficients, cal.settings);
  const Errors errors = print_points("run", model, set);
  std::printf("%s on the %s model's runs:\n", file.c_str(), set.source_model.c_str());
  print_errors("scored", errors);
  return 0;
}

namespace {

// An installed pinblast's calibrations lie at a fixed path relative to its own binary
// (bin/../share/pinblast/calibration); a binary in the build tree reads the source tree's.
std::string default_calibration() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        (exe.parent_path() / PINBLAST_CALIBRATION_FROM_BINDIR / "continuum.yaml")
            .lexically_normal();
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
  return PINBLAST_DEFAULT_CALIBRATION;
}

std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

int predict_command(const std::vector<std::string>& args) {
  std::string scene_path, calibration_path = default_calibration(), format = "text";
  std::vector<std::string> overrides;
  std::vector<Sweep> sweeps;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--set" || a == "--calibration" || a == "--format" || a == "--sweep") {
      const auto v = value_of(args, k);
      if (!v) return usage(a + " needs a value");
      if (a == "--set") overrides.push_back(*v);
      else if (a == "--calibration") calibration_path = *v;
      else if (a == "--format") format = *v;
      else if (const std::string why = parse_sweeps(*v, sweeps); !why.empty()) return usage(why);
    } else if (!a.empty() && a[0] == '-') {
      return usage("predict: unknown option '" + a + "'");
    } else if (scene_path.empty()) {
      scene_path = a;
    } else {
      return usage("one scene file only (got '" + scene_path + "' and '" + a + "')");
    }
  }
  if (scene_path.empty()) return usage("predict needs a SCENE file");
  if (format != "text" && format != "csv")
    return usage("--format: must be text or csv (got '" + format + "')");
  Scene scene;
  Calibration cal;
  try {
    scene = load_scene(scene_path, overrides);
    cal = load_calibration(calibration_path);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  if (scene.layer.height_m <= 0 || scene.sources.x_m.empty()) {
    std::cerr << scene_path << ": sources.x_m: the reduced model predicts the transport of a "
              << "layer fired by sources (the scene has " << (scene.layer.height_m > 0 ? "no sources" : "no layer") << ")\n";
    return kExitBadInput;
  }
  Operating base;
  try {
    base = operating_of(scene);
  } catch (const std::exception& e) {
    std::cerr << scene_path << ": sources.x_m: " << e.what() << "\n";
    return kExitBadInput;
  }
  // The tray the calibration holds is the tray predicted for (its material and length).
  const Tray tray = tray_of(scene);
  if (tray.length_m != cal.tray.length_m || tray.porosity != cal.tray.porosity ||
      tray.grain_density_kg_m3 != cal.tray.grain_density_kg_m3 ||
      tray.thickness_m != cal.tray.thickness_m) {
    std::cerr << calibration_path << ": tray: calibrated for a tray " << cal.tray.length_m
              << " m long, " << cal.tray.thickness_m << " m wide, porosity " << cal.tray.porosity
              << ", grains of " << cal.tray.grain_density_kg_m3 << " kg/m3; the scene's differs"
              << " (calibrate on runs of this tray)\n";
    return kExitBadInput;
  }
  // A plant's chamber is fixed: over a pressure sweep the energy follows the pressure, in the
  // scene's chamber (sources.chamber_volume_m3) or the one that holds its charge.
  const double chamber =
      scene.sources.chamber_volume_m3.value_or(base.energy_j * (tray.gamma - 1.0) /
                                               (base.pressure_pa *
                                                (1.0 - std::pow(tray.ambient_pa / base.pressure_pa,
                                                                (tray.gamma - 1.0) / tray.gamma))));
  std::vector<Operating> points;
  const Sweep none{"", 0, 0, 1};
  const Sweep& sd = [&]() -> const Sweep& {
    for (const Sweep& s : sweeps)
      if (s.key == "delay_s") return s;
    return none;
  }();
  const Sweep& sp = [&]() -> const Sweep& {
    for (const Sweep& s : sweeps)
      if (s.key == "pressure_pa") return s;
    return none;
  }();
  for (int i = 0; i < sd.n; ++i) {
    for (int j = 0; j < sp.n; ++j) {
      Operating op = base;
      if (!sd.key.empty()) op.delay_s = sd.n > 1 ? sd.lo + (sd.hi - sd.lo) * i / (sd.n - 1) : sd.lo;
      if (!sp.key.empty()) {
        op.pressure_pa = sp.n > 1 ? sp.lo + (sp.hi - sp.lo) * j / (sp.n - 1) : sp.lo;
        op.energy_j = chamber_energy_j(chamber, op.pressure_pa, tray.ambient_pa, tray.gamma);
      }
      points.push_back(op);
    }
  }
  // Refused beyond the box's margin (nothing printed); warned inside the margin.
  const Model model(cal.tray, cal.coefficients, cal.settings);
  bool warned = false;
  for (const Operating& op : points) {
    if (const Status st = model.check(op); st != Status::ok) {
      std::cerr << scene_path << ": the reduced model cannot take this point: " << status_text(st)
                << " (delay_s " << op.delay_s << ", pressure_pa " << op.pressure_pa << ")\n";
      return kExitBadInput;
    }
    if (const std::string why = outside_box(cal.box, op); !why.empty()) {
      std::cerr << calibration_path << ": box: refused, too far outside the calibration: " << why
                << "\n";
      return kExitBadInput;
    }
    const bool inside = inside_box(cal.box, op);
    if (!inside && !warned) {
      std::cerr << "pinblast: warning: a point lies outside the calibration's box (within its "
                   "margin): an extrapolation\n";
      warned = true;
    }
  }
  Workspace ws(cal.settings.cells);
  std::string text;
  if (format == "csv")
    text = "delay_s,pressure_pa,energy_j,layer_height_m,spacing_m,transported_mass_kg_per_m,"
           "transport_rate_kg_per_s_per_m,steady_rate_kg_per_s_per_m,ejection_height_m,"
           "lost_kg_per_m,settled\n";
  for (const Operating& op : points) {
    Prediction p;
    const Status st = model.predict(op, ws, p);
    if (st != Status::ok && st != Status::not_settled) {
      std::cerr << "pinblast: " << status_text(st) << "\n";
      return kExitBadInput;
    }
    const bool settled = st == Status::ok && cal.settings.read_after_last_firing_s <= 0;
    if (format == "csv") {
      text += cell(op.delay_s) + "," + cell(op.pressure_pa) + "," + cell(op.energy_j) + "," +
              cell(op.layer_height_m) + "," + cell(spacing(op)) + "," +
              cell(p.transported_mass_kg_per_m) + "," + cell(p.transport_rate_kg_per_s_per_m) +
              "," + cell(p.steady_rate_kg_per_s_per_m) + "," + cell(p.ejection_height_m) + "," +
              cell(p.lost_kg_per_m) + "," + (settled ? "1" : "0") + "\n";
    } else {
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "delay %.4g s, pressure %.4g Pa, energy %.4g J, layer %.4g m: transported "
                    "%.4g kg/m (%s), rate %s kg/(s m), ejection height %.3g m, lost %.3g kg/m\n",
                    op.delay_s, op.pressure_pa, op.energy_j, op.layer_height_m,
                    p.transported_mass_kg_per_m, cal.target.c_str(),
                    cell(p.transport_rate_kg_per_s_per_m).c_str(), p.ejection_height_m,
                    p.lost_kg_per_m);
      text += buf;
    }
  }
  std::fwrite(text.data(), 1, text.size(), stdout);
  return std::fflush(stdout) == 0 ? 0 : kExitIo;
}

int run_reduced_scene(const Scene& scene, const std::string& out_dir) {
  const std::string calibration_path = default_calibration();
  Calibration cal;
  try {
    cal = load_calibration(calibration_path);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  const Operating op = operating_of(scene);
  const Model model(cal.tray, cal.coefficients, cal.settings);
  if (const Status st = model.check(op); st != Status::ok) {
    std::cerr << "pinblast: the reduced model cannot take this scene: " << status_text(st) << "\n";
    return kExitBadInput;
  }
  if (const std::string why = outside_box(cal.box, op); !why.empty()) {
    std::cerr << calibration_path << ": box: refused, too far outside the calibration: " << why
              << "\n";
    return kExitBadInput;
  }
  Workspace ws(cal.settings.cells);
  Prediction p;
  const auto t0 = std::chrono::steady_clock::now();
  const Status st = model.predict(op, ws, p);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool settled = st == Status::ok && cal.settings.read_after_last_firing_s <= 0;
  std::string y = "model: reduced\n";
  y += "calibration: " + calibration_path + "\n";
  y += "source_model: " + cal.source_model + "\n";
  y += "target: " + cal.target + "\n";
  y += "inside_box: " + std::string(inside_box(cal.box, op) ? "true" : "false") + "\n";
  const auto num = [](double v) { return std::isfinite(v) ? cell(v) : std::string("null"); };
  y += "wall_s: " + num(wall) + "\n";
  y += "t_s: " + num(p.end_s) + "\n";
  y += "layer:\n";
  y += "  transported_mass_kg_per_m: " + num(p.transported_mass_kg_per_m) + "\n";
  y += "  transported_mass_kg: " + num(p.transported_mass_kg_per_m * scene.domain.thickness_m) + "\n";
  y += "  transport_rate_kg_per_s_per_m: " + num(p.transport_rate_kg_per_s_per_m) + "\n";
  y += "  steady_rate_kg_per_s_per_m: " + num(p.steady_rate_kg_per_s_per_m) + "\n";
  y += "  ejection_height_m: " + num(p.ejection_height_m) + "\n";
  y += "  lost_kg_per_m: " + num(p.lost_kg_per_m) + "\n";
  y += "  settled: " + std::string(settled ? "true" : "false") + "\n";
  try {
    write_file_atomic(std::filesystem::path(out_dir) / "summary.yaml", y);
  } catch (const std::exception& e) {
    std::cerr << "pinblast: " << e.what() << "\n";
    return kExitIo;
  }
  std::printf("pinblast: reduced model (%s calibration, %s) in %.3g ms\n", cal.source_model.c_str(),
              cal.target.c_str(), 1e3 * wall);
  std::printf("  transported: %.4g kg/m, rate %s kg/(s m), ejection height %.3g m, lost %.3g kg/m%s\n",
              p.transported_mass_kg_per_m, cell(p.transport_rate_kg_per_s_per_m).c_str(),
              p.ejection_height_m, p.lost_kg_per_m,
              inside_box(cal.box, op) ? "" : " (outside the calibration's box: an extrapolation)");
  std::printf("  outputs: %s\n", out_dir.c_str());
  return 0;
}

}  // namespace pinblast::reduced
