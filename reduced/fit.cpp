#include "reduced/fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <nlopt.hpp>
#include <thread>
#include <vector>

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
constexpr std::array<bool, kCoefficientCount> kLogarithmic = {
    true, false, true, false, true, false, true, true, false, true, false};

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

// Per sample the denominator of its relative error: |full|, at least kRelativeFloor of the set's
// largest |full|.
std::vector<double> relative_scales(const std::vector<Sample>& samples) {
  double largest = 0.0;
  for (const Sample& s : samples) largest = std::max(largest, std::abs(s.full_kg_per_m));
  const double floor = std::max(kRelativeFloor * largest, 1e-12);
  std::vector<double> scale;
  for (const Sample& s : samples) scale.push_back(std::max(std::abs(s.full_kg_per_m), floor));
  return scale;
}

// The errors of the predictions against the samples' full values.
Errors errors_of(const std::vector<Sample>& samples, const std::vector<double>& predicted) {
  const std::vector<double> scale = relative_scales(samples);
  Errors e;
  std::vector<double> rel;
  double sum = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double d = std::abs(predicted[i] - samples[i].full_kg_per_m);
    rel.push_back(d / scale[i]);
    sum += d * d;
    e.max_abs_kg_per_m = std::max(e.max_abs_kg_per_m, d);
  }
  e.points = static_cast<int>(samples.size());
  e.median_relative = median(rel);
  e.max_relative = rel.empty() ? 0.0 : *std::max_element(rel.begin(), rel.end());
  e.rmse_kg_per_m = samples.empty() ? 0.0 : std::sqrt(sum / samples.size());
  return e;
}

// The share of the layer between the sources above which the plausibility penalty acts: a
// hundredth below the bound, for the transport between the probes (it peaked 0.6 % above the
// probes' largest value on the particles with the penalty from 1).
constexpr double kPlausibleShare = 0.99;

struct FitProblem {
  const Tray* tray;
  const Settings* settings;
  const std::vector<Sample>* samples;
  const std::vector<double>* scale;  // per sample: what its error is divided by (1: kg/m)
  Workspace* ws;
  const std::vector<Operating>* probes = nullptr;  // the plausibility penalty's points
  double plausibility_weight = 0.0;
  long evaluations = 0;
};

// The scaled errors of the coefficients at u on the samples (1e3 for a prediction that is not a
// number).
void residuals_at(FitProblem& o, const std::vector<double>& u, Eigen::VectorXd& r) {
  ++o.evaluations;
  const Model model(*o.tray, coefficients_at(u), *o.settings);
  const std::size_t n = o.samples->size(), m = o.probes ? o.probes->size() : 0;
  r.resize(static_cast<Eigen::Index>(n + m));
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = (*o.samples)[i];
    Prediction p;
    model.predict(s.op, *o.ws, p);  // a point not settled in the limits is scored as it stands
    const double e = (p.transported_mass_kg_per_m - s.full_kg_per_m) / (*o.scale)[i];
    r[static_cast<Eigen::Index>(i)] = std::isfinite(e) ? e : 1e3;
  }
  for (std::size_t j = 0; j < m; ++j) {
    const Operating& op = (*o.probes)[j];
    Prediction p;
    model.predict(op, *o.ws, p);
    const double over =
        std::abs(p.transported_mass_kg_per_m) / layer_between_sources_kg_per_m(*o.tray, op) -
        kPlausibleShare;
    const double e = o.plausibility_weight * std::max(0.0, over);
    r[static_cast<Eigen::Index>(n + j)] = std::isfinite(e) ? e : 1e3;
  }
}

}  // namespace

// The strongest charges `predict` still takes, at the shortest delays: where a throw is largest
// and the previous cavity most open.
std::vector<Operating> plausibility_probes(const std::vector<Sample>& samples, const Box& box) {
  std::vector<Operating> probes;
  const double d_lo = box.delay_s[0], d_margin = d_lo - kBoxMargin * (box.delay_s[1] - d_lo);
  const double p_top = box.pressure_pa[1] + kBoxMargin * (box.pressure_pa[1] - box.pressure_pa[0]);
  const double e_top = box.energy_j[1] + kBoxMargin * (box.energy_j[1] - box.energy_j[0]);
  for (const Sample& s : samples) {
    if (s.op.sources < 2) continue;
    for (double delay : {d_lo, 0.75 * d_lo, 0.5 * d_lo, 0.3 * d_lo, std::max(d_margin, 1e-3)})
      for (double f : {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0}) {
        Operating op = s.op;
        op.delay_s = delay;
        op.pressure_pa = box.pressure_pa[1] + f * (p_top - box.pressure_pa[1]);
        op.energy_j = box.energy_j[1] + f * (e_top - box.energy_j[1]);
        if (std::find(probes.begin(), probes.end(), op) == probes.end()) probes.push_back(op);
      }
  }
  return probes;
}

namespace {

double rms_of(const Eigen::VectorXd& r) {
  return r.size() > 0 ? std::sqrt(r.squaredNorm() / static_cast<double>(r.size())) : 0.0;
}

// The root mean square of the scaled errors of the coefficients at u on the samples.
double rms_at(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  auto* o = static_cast<FitProblem*>(data);
  Eigen::VectorXd r;
  residuals_at(*o, u, r);
  return rms_of(r);
}

// Levenberg-Marquardt on the residuals from u (on [0, 1]^n, steps clipped to the box), the
// Jacobian by forward differences: a narrow curved valley of the objective (the throw's reach
// against the plane's distance fixes a product of coefficients) is where the simplex methods
// stall. Returns the rms at the end; at most `budget` evaluations.
double levenberg_marquardt(FitProblem& o, std::vector<double>& u, long budget) {
  const std::size_t n = u.size();
  const long start = o.evaluations;
  Eigen::VectorXd r, rt;
  residuals_at(o, u, r);
  double f = r.squaredNorm(), lambda = 1e-3;
  const double h = 1e-4;  // on [0, 1]: finer steps see the coarse grid's cell edges
  Eigen::MatrixXd J(r.size(), static_cast<Eigen::Index>(n));
  std::vector<double> trial(n);
  while (o.evaluations - start + static_cast<long>(n) + 1 <= budget) {
    for (std::size_t k = 0; k < n; ++k) {
      trial = u;
      const double step = u[k] + h <= 1.0 ? h : -h;
      trial[k] += step;
      residuals_at(o, trial, rt);
      J.col(static_cast<Eigen::Index>(k)) = (rt - r) / step;
    }
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool accepted = false;
    while (lambda < 1e12 && o.evaluations - start < budget) {
      Eigen::MatrixXd M = A;
      M.diagonal().array() += lambda * A.diagonal().array() + 1e-12;
      const Eigen::VectorXd d = M.ldlt().solve(-g);
      for (std::size_t k = 0; k < n; ++k)
        trial[k] = std::clamp(u[k] + d[static_cast<Eigen::Index>(k)], 0.0, 1.0);
      residuals_at(o, trial, rt);
      const double ft = rt.squaredNorm();
      if (ft < f) {
        accepted = f - ft > 1e-12 * f;
        u = trial;
        r = rt;
        f = ft;
        lambda = std::max(lambda / 3.0, 1e-9);
        break;
      }
      lambda *= 4.0;
    }
    if (!accepted) break;
  }
  return rms_of(r);
}

// Reproducible uniform numbers on [0, 1) (splitmix64) for the starts and hops of the fit.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : state_(seed) {}
  double operator()() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
  double normal() {  // Box-Muller
    const double a = std::max((*this)(), 1e-300), b = (*this)();
    return std::sqrt(-2.0 * std::log(a)) * std::cos(6.283185307179586 * b);
  }

 private:
  std::uint64_t state_;
};

// One fit: its samples, the scales of their errors and its own workspace.
struct FitTask {
  std::vector<Sample> samples;
  std::vector<double> scale;
  std::unique_ptr<Workspace> ws;
  std::vector<double> u;  // on [0, 1]^n: the global search's best, then the fit
  std::vector<Operating> probes;
  double plausibility_weight = 0.0;
  FitProblem problem(const Tray& tray, const Settings& settings) {
    return FitProblem{&tray, &settings, &samples, &scale, ws.get(), &probes, plausibility_weight};
  }
};

FitTask make_task(std::vector<Sample> samples, const Settings& settings, const Box& box,
                  const FitOptions& options) {
  FitTask t;
  t.samples = std::move(samples);
  if (options.plausibility_weight > 0.0) {
    t.probes = plausibility_probes(t.samples, box);
    t.plausibility_weight = options.plausibility_weight;
  }
  t.scale = options.objective == Objective::relative ? relative_scales(t.samples)
                                                     : std::vector<double>(t.samples.size(), 1.0);
  t.ws = std::make_unique<Workspace>(settings.cells);
  return t;
}

// Global stage: controlled random search with local mutation (NLopt), seeded for
// reproducibility. NLopt's generator is the process's: the tasks' global stages run one after
// another, their refinements (which draw from their own generators) side by side.
void global_search(FitTask& t, const Tray& tray, const Settings& settings,
                   const FitOptions& options) {
  FitProblem o = t.problem(tray, settings);
  const std::size_t n = kCoefficientCount;
  std::vector<double> u(n);
  const auto start = to_array(Coefficients{});
  for (std::size_t k = 0; k < n; ++k) u[k] = std::clamp(to_unit(k, start[k]), 0.0, 1.0);
  double best = 0.0;
  nlopt::srand(20261216);
  nlopt::opt global(nlopt::GN_CRS2_LM, static_cast<unsigned>(n));
  global.set_lower_bounds(std::vector<double>(n, 0.0));
  global.set_upper_bounds(std::vector<double>(n, 1.0));
  global.set_min_objective(rms_at, &o);
  global.set_maxeval(std::max(options.global_evaluations, 1));
  try {
    global.optimize(u, best);
  } catch (const nlopt::roundoff_limited&) {
  }
  t.u = u;
}

void refine(FitTask& t, const Tray& tray, const Settings& settings, const FitOptions& options) {
  FitProblem o = t.problem(tray, settings);
  const std::size_t n = kCoefficientCount;
  const std::vector<double> u = t.u;
  // The objective has wide plateaus (a charge that lifts no crater moves nothing, whatever the
  // other coefficients) and narrow curved valleys, where the global search ends far from the
  // minimum (on the model's own answers it left a median error of 33-100 %). So: a
  // Levenberg-Marquardt polish from its best and from seeded points over the box, then basin
  // hopping: each hop a polish from the chain's point moved by a normal step of up to
  // `hop_size` per coordinate (log-uniform between a tenth of it and it), kept when it improves;
  // after `hop_patience` hops in a row that gain less than a thousandth a new chain starts from
  // a seeded point. The best point of all the chains is the fit; the hops end early once the
  // answers are matched to round-off.
  Uniform uniform(0x5eed2026);
  std::vector<double> best_u = u, chain_u = u;
  double best = std::numeric_limits<double>::infinity(), chain = best;
  // A polish from x: kept as the chain's point when it improves on it; true if by a thousandth.
  auto polish = [&](std::vector<double> x) {
    const double f = levenberg_marquardt(o, x, options.local_evaluations);
    const bool gain = f < (1.0 - 1e-3) * chain;
    if (f < chain) {
      chain = f;
      chain_u = x;
    }
    if (f < best) {
      best = f;
      best_u = x;
    }
    return gain;
  };
  auto random_start = [&]() {
    std::vector<double> x(n);
    for (double& xi : x) xi = uniform();
    return x;
  };
  polish(u);
  for (int k = 1; k < options.starts; ++k) polish(random_start());
  chain = best;
  chain_u = best_u;
  for (int k = 0, idle = 0; k < options.hops && best > 1e-12; ++k) {
    if (idle >= options.hop_patience) {  // the chain is stuck in its basin: a new one
      chain = std::numeric_limits<double>::infinity();
      polish(random_start());
      idle = 0;
      continue;
    }
    std::vector<double> x = chain_u;
    const double size = options.hop_size * std::pow(0.1, uniform());
    for (double& xi : x) xi = std::clamp(xi + size * uniform.normal(), 0.0, 1.0);
    idle = polish(x) ? 0 : idle + 1;
  }
  t.u = best_u;
}

// Fits every task: the global stages in turn, then the refinements on up to `threads` threads.
// Each task's answer depends on its samples alone, not on the threads.
void fit_all(std::vector<FitTask>& tasks, const Tray& tray, const Settings& settings,
             const FitOptions& options) {
  for (FitTask& t : tasks) global_search(t, tray, settings, options);
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  const int threads =
      std::clamp(options.threads > 0 ? options.threads : cores, 1, static_cast<int>(tasks.size()));
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (std::size_t i = next++; i < tasks.size(); i = next++)
      refine(tasks[i], tray, settings, options);
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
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
  Workspace ws(model.settings().cells);
  std::vector<double> predicted;
  for (const Sample& s : samples) {
    Prediction p;
    model.predict(s.op, ws, p);
    predicted.push_back(p.transported_mass_kg_per_m);
  }
  if (predictions) *predictions = predicted;
  return errors_of(samples, predicted);
}

Calibration calibrate(const TrainingSet& train, const TrainingSet* holdout,
                      const FitOptions& options) {
  Calibration cal;
  cal.source_model = train.source_model;
  cal.campaign_hash = train.campaign_hash;
  cal.tray = train.tray;
  cal.settings = options.settings;
  cal.objective = options.objective;
  cal.plausibility_weight = options.plausibility_weight;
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
  // The tasks: one fit per fold on the other folds' points, and the fit on all of them (last).
  std::vector<FitTask> tasks;
  std::vector<std::vector<Sample>> held_folds;
  for (int f = 0; f < cal.folds; ++f) {
    std::vector<Sample> seen, unseen;
    for (std::size_t i = 0; i < train.samples.size(); ++i)
      (static_cast<int>(i % k) == f ? unseen : seen).push_back(train.samples[i]);
    tasks.push_back(make_task(std::move(seen), cal.settings, cal.box, options));
    held_folds.push_back(std::move(unseen));
  }
  tasks.push_back(make_task(train.samples, cal.settings, cal.box, options));
  fit_all(tasks, cal.tray, cal.settings, options);
  if (cal.folds > 0) {
    std::vector<Sample> all_unseen;
    std::vector<double> predicted_unseen;
    for (int f = 0; f < k; ++f) {
      const std::vector<Sample>& unseen = held_folds[f];
      const Model m(cal.tray, coefficients_at(tasks[f].u), cal.settings);
      std::vector<double> p;
      score(m, unseen, &p);
      for (std::size_t i = 0; i < unseen.size(); ++i) {
        all_unseen.push_back(unseen[i]);
        predicted_unseen.push_back(p[i]);
      }
    }
    // Score the out-of-fold predictions together.
    cal.cross_validation = errors_of(all_unseen, predicted_unseen);
  }
  cal.coefficients = coefficients_at(tasks.back().u);
  const Model model(cal.tray, cal.coefficients, cal.settings);
  cal.training = score(model, train.samples);
  if (holdout) cal.holdout = score(model, holdout->samples);
  return cal;
}

}  // namespace pinblast::reduced
