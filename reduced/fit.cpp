#include "reduced/fit.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <numeric>
#include <stdexcept>


namespace pinblast::reduced {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  const double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

// The search runs on [0, 1] per coefficient, logarithmic for those spanning decades.
constexpr std::array<bool, kCoefficientCount> kLogarithmic = {true,  false, true, false, true,
                                                              false, true,  true, false, true};

double to_unit(std::size_t k, double v) {
  const double lo = kCoefficientLower[k], hi = kCoefficientUpper[k];
  if (kLogarithmic[k]) return std::log(v / lo) / std::log(hi / lo);
  return (v - lo) / (hi - lo);
}

double from_unit(std::size_t k, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double lo = kCoefficientLower[k], hi = kCoefficientUpper[k];
  if (kLogarithmic[k]) return lo * std::pow(hi / lo, u);
  return lo + u * (hi - lo);
}

Coefficients coefficients_at(const std::vector<double>& u) {
  std::array<double, kCoefficientCount> a{};
  for (std::size_t k = 0; k < kCoefficientCount; ++k) a[k] = from_unit(k, u[k]);
  return from_array(a);
}

struct Objective {
  const Tray* tray;
  const Settings* settings;
  const std::vector<Sample>* samples;
  Workspace* ws;
  long evaluations = 0;
};

// The root-mean-square error, kg/m, of the coefficients at u on the samples.
double rmse_at(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  auto* o = static_cast<Objective*>(data);
  ++o->evaluations;
  const Model model(*o->tray, coefficients_at(u), *o->settings);
  double sum = 0.0;
  for (const Sample& s : *o->samples) {
    Prediction p;
    model.predict(s.op, *o->ws, p);  // a point not settled in the limits is scored as it stands
    const double e = p.transported_mass_kg_per_m - s.full_kg_per_m;
    sum += std::isfinite(e) ? e * e : 1e6;
  }
  return std::sqrt(sum / static_cast<double>(o->samples->size()));
}

Coefficients fit(const Tray& tray, const Settings& settings, const std::vector<Sample>& samples,
                 const FitOptions& options) {
  Workspace ws(settings.cells);
  Objective o{&tray, &settings, &samples, &ws};
  const std::size_t n = kCoefficientCount;
  std::vector<double> u(n);
  const auto start = to_array(Coefficients{});
  for (std::size_t k = 0; k < n; ++k) u[k] = std::clamp(to_unit(k, start[k]), 0.0, 1.0);
  double best = 0.0;
  // Global stage: controlled random search with local mutation, seeded for reproducibility.
  nlopt::srand(20261216);
  nlopt::opt global(nlopt::GN_CRS2_LM, static_cast<unsigned>(n));
  global.set_lower_bounds(std::vector<double>(n, 0.0));
  global.set_upper_bounds(std::vector<double>(n, 1.0));
  global.set_min_objective(rmse_at, &o);
  global.set_maxeval(options.global_evaluations);
  try {
    global.optimize(u, best);
  } catch (const nlopt::roundoff_limited&) {
  }
  // Local polish: the subplex method, robust to the small steps of the coarse grid's answer.
  nlopt::opt local(nlopt::LN_SBPLX, static_cast<unsigned>(n));
  local.set_lower_bounds(std::vector<double>(n, 0.0));
  local.set_upper_bounds(std::vector<double>(n, 1.0));
  local.set_min_objective(rmse_at, &o);
  local.set_maxeval(options.local_evaluations);
  local.set_xtol_rel(1e-6);
  local.set_initial_step(0.05);
  try {
    local.optimize(u, best);
  } catch (const nlopt::roundoff_limited&) {
  }
  return coefficients_at(u);
}

void widen(double (&range)[2], double v, bool first) {
  if (first) {
    range[0] = range[1] = v;
    return;
  }
  range[0] = std::min(range[0], v);
  range[1] = std::max(range[1], v);
}

}  // namespace

Errors score(const Model& model, const std::vector<Sample>& samples,
             std::vector<double>* predictions) {
  Errors e;
  Workspace ws(model.settings().cells);
  std::vector<double> rel;
  double sum = 0.0, largest = 0.0;
  for (const Sample& s : samples) largest = std::max(largest, std::abs(s.full_kg_per_m));
  const double floor = std::max(kRelativeFloor * largest, 1e-12);
  if (predictions) predictions->clear();
  for (const Sample& s : samples) {
    Prediction p;
    model.predict(s.op, ws, p);
    const double d = std::abs(p.transported_mass_kg_per_m - s.full_kg_per_m);
    if (predictions) predictions->push_back(p.transported_mass_kg_per_m);
    rel.push_back(d / std::max(std::abs(s.full_kg_per_m), floor));
    sum += d * d;
    e.max_abs_kg_per_m = std::max(e.max_abs_kg_per_m, d);
  }
  e.points = static_cast<int>(samples.size());
  e.median_relative = median(rel);
  e.max_relative = rel.empty() ? 0.0 : *std::max_element(rel.begin(), rel.end());
  e.rmse_kg_per_m = samples.empty() ? 0.0 : std::sqrt(sum / samples.size());
  return e;
}

Calibration calibrate(const TrainingSet& train, const TrainingSet* holdout,
                      const FitOptions& options) {
  Calibration cal;
  cal.source_model = train.source_model;
  cal.campaign_hash = train.campaign_hash;
  cal.tray = train.tray;
  cal.settings.cells = options.cells;
  cal.settings.read_after_last_firing_s = train.read_after_last_firing_s;
  cal.target = train.read_after_last_firing_s > 0
                   ? "read " + std::to_string(train.read_after_last_firing_s) +
                         " s after the last firing"
                   : "settled";
  bool first = true;
  for (const Sample& s : train.samples) {
    widen(cal.box.delay_s, s.op.delay_s, first);
    widen(cal.box.pressure_pa, s.op.pressure_pa, first);
    widen(cal.box.energy_j, s.op.energy_j, first);
    widen(cal.box.layer_height_m, s.op.layer_height_m, first);
    std::array<double, kMaxSources> xs{};
    std::copy(s.op.x_m.begin(), s.op.x_m.begin() + s.op.sources, xs.begin());
    std::sort(xs.begin(), xs.begin() + s.op.sources);
    widen(cal.box.spacing_m, s.op.sources >= 2 ? xs[1] - xs[0] : 0.0, first);
    first = false;
  }
  // k-fold cross-validation: every point predicted by a fit that did not see it.
  const int k = std::clamp(options.folds, 0, static_cast<int>(train.samples.size()));
  cal.folds = k >= 2 ? k : 0;
  if (cal.folds > 0) {
    std::vector<Sample> seen, unseen, all_unseen;
    std::vector<double> predicted_unseen;
    std::vector<double> residual_preds;
    std::vector<Sample> order;
    for (int f = 0; f < k; ++f) {
      seen.clear();
      unseen.clear();
      for (std::size_t i = 0; i < train.samples.size(); ++i)
        (static_cast<int>(i % k) == f ? unseen : seen).push_back(train.samples[i]);
      const Model m(cal.tray, fit(cal.tray, cal.settings, seen, options), cal.settings);
      std::vector<double> p;
      score(m, unseen, &p);
      for (std::size_t i = 0; i < unseen.size(); ++i) {
        all_unseen.push_back(unseen[i]);
        predicted_unseen.push_back(p[i]);
      }
    }
    // Score the out-of-fold predictions together.
    std::vector<double> rel;
    double sum = 0.0, largest = 0.0;
    for (const Sample& s : all_unseen) largest = std::max(largest, std::abs(s.full_kg_per_m));
    const double floor = std::max(kRelativeFloor * largest, 1e-12);
    Errors e;
    for (std::size_t i = 0; i < all_unseen.size(); ++i) {
      const double d = std::abs(predicted_unseen[i] - all_unseen[i].full_kg_per_m);
      rel.push_back(d / std::max(std::abs(all_unseen[i].full_kg_per_m), floor));
      sum += d * d;
      e.max_abs_kg_per_m = std::max(e.max_abs_kg_per_m, d);
    }
    e.points = static_cast<int>(all_unseen.size());
    e.median_relative = median(rel);
    e.max_relative = *std::max_element(rel.begin(), rel.end());
    e.rmse_kg_per_m = std::sqrt(sum / all_unseen.size());
    cal.cross_validation = e;
  }
  cal.coefficients = fit(cal.tray, cal.settings, train.samples, options);
  const Model model(cal.tray, cal.coefficients, cal.settings);
  cal.training = score(model, train.samples);
  if (holdout) cal.holdout = score(model, holdout->samples);
  return cal;
}

}  // namespace pinblast::reduced
