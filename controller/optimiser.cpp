#include "controller/optimiser.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "controller/require.hpp"

namespace pinblast::controller {

using detail::positive;
using detail::require;
using detail::require_in;
using detail::require_positive;

namespace {

// How a decision's measured time per evaluation enters the cap's estimate.
constexpr int kMinEvaluationsToLearn = 5;
constexpr double kLearnRate = 0.3;

struct Named {
  std::string_view name;
  nlopt_algorithm algorithm;
};

// The algorithms offered: derivative-free, bound-constrained, and (global) needing only bounds.
constexpr Named kGlobal[] = {
    {"GN_DIRECT", NLOPT_GN_DIRECT},
    {"GN_DIRECT_L", NLOPT_GN_DIRECT_L},
    {"GN_DIRECT_L_RAND", NLOPT_GN_DIRECT_L_RAND},
    {"GN_CRS2_LM", NLOPT_GN_CRS2_LM},
    {"GN_ISRES", NLOPT_GN_ISRES},
    {"GN_ESCH", NLOPT_GN_ESCH},
};
constexpr Named kLocal[] = {
    {"LN_BOBYQA", NLOPT_LN_BOBYQA},
    {"LN_SBPLX", NLOPT_LN_SBPLX},
    {"LN_COBYLA", NLOPT_LN_COBYLA},
    {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD},
    {"LN_NEWUOA_BOUND", NLOPT_LN_NEWUOA_BOUND},
};

template <std::size_t N>
const Named* find(const Named (&table)[N], std::string_view name) {
  for (const Named& n : table)
    if (n.name == name) return &n;
  return nullptr;
}

template <std::size_t N>
void require_algorithm(const Named (&table)[N], const std::string& name, const std::string& field) {
  if (name == "none" || find(table, name)) return;
  std::string allowed = "none";
  for (const Named& n : table) allowed += ", " + std::string(n.name);
  throw std::invalid_argument("optimiser." + field + ": unknown algorithm '" + name +
                              "' (allowed: " + allowed + ")");
}

nlopt_opt_s* create(const Named* n) {
  if (!n) return nullptr;
  nlopt_opt o = nlopt_create(n->algorithm, 2);
  if (!o) throw std::runtime_error("NLopt could not create " + std::string(n->name));
  return o;
}

}  // namespace

const std::string_view kGlobalAlgorithms[] = {
    "none", "GN_DIRECT", "GN_DIRECT_L", "GN_DIRECT_L_RAND", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH"};
const std::string_view kLocalAlgorithms[] = {"none",      "LN_BOBYQA",     "LN_SBPLX",
                                             "LN_COBYLA", "LN_NELDERMEAD", "LN_NEWUOA_BOUND"};

void OptimiserConfig::validate() const {
  require_algorithm(kGlobal, global_algorithm, "global_algorithm");
  require_algorithm(kLocal, local_algorithm, "local_algorithm");
  require(global_maxeval >= 0, "optimiser.global_maxeval", "must be >= 0");
  require(local_maxeval >= 0, "optimiser.local_maxeval", "must be >= 0");
  require(global_maxeval + local_maxeval > 0, "optimiser.local_maxeval",
          "global_maxeval + local_maxeval must be > 0");
  require(positive(xtol) && xtol < 1.0, "optimiser.xtol", "must lie in (0, 1)");
  require_positive(time_budget_s, "optimiser.time_budget_s");
  require_in(budget_fraction, 0.0, 1.0, true, "optimiser.budget_fraction");
  require_positive(max_delay_step_s, "optimiser.max_delay_step_s");
  require_positive(max_pressure_step_pa, "optimiser.max_pressure_step_pa");
}

std::string_view reason_text(Reason r) {
  switch (r) {
    case Reason::optimised:
      return "optimised";
    case Reason::timeout:
      return "time budget spent";
    case Reason::nlopt_failure:
      return "NLopt failure";
    case Reason::objective_error:
      return "objective threw";
    case Reason::not_finite:
      return "objective not finite";
    case Reason::outside_envelope:
      return "plan outside the envelope or rate limits";
  }
  return "unknown";
}

// One decision's state, shared with the callback: the box, the budget, the best point so far and
// the error that stopped the search (NLopt turns a callback's exception into a bare failure code).
struct Optimiser::Run {
  Problem* problem = nullptr;
  const Clock* clock = nullptr;
  nlopt_opt active = nullptr;
  std::int64_t deadline_ns = 0;
  double d_lo = 0, d_hi = 0, p_lo = 0, p_hi = 0;        // the box, physical
  double d_min = 0, d_span = 1, p_min = 0, p_span = 1;  // the scaling
  bool failed = false;
  Reason reason = Reason::optimised;
  int evals = 0;
  bool have_best = false;
  double best_d = 0, best_p = 0;
  Evaluation best;

  void fail(Reason r) {
    if (!failed) reason = r;
    failed = true;
    if (active) nlopt_force_stop(active);
  }
  double to_d(double u) const { return std::clamp(d_min + u * d_span, d_lo, d_hi); }
  double to_p(double u) const { return std::clamp(p_min + u * p_span, p_lo, p_hi); }
  double from_d(double d) const { return (d - d_min) / d_span; }
  double from_p(double p) const { return (p - p_min) / p_span; }
  // Evaluates one physical point: false once the search must stop.
  bool evaluate(double d, double p, Evaluation& e) {
    if (failed) return false;
    try {
      if ((*clock)() >= deadline_ns) {
        fail(Reason::timeout);
        return false;
      }
      e = problem->evaluate(d, p);
    } catch (...) {
      fail(Reason::objective_error);
      return false;
    }
    ++evals;
    if (!std::isfinite(e.cost) || !std::isfinite(e.rate_kg_per_s_per_m)) {
      fail(Reason::not_finite);
      return false;
    }
    if (!have_best || e.cost < best.cost) {
      have_best = true;
      best = e;
      best_d = d;
      best_p = p;
    }
    return true;
  }
};

Optimiser::Optimiser(const OptimiserConfig& c, const Envelope& e, const Charge& charge)
    : c_(c), e_(e), charge_(charge), run_(std::make_unique<Run>()) {
  c_.validate();
  e_.validate();
  charge_.validate();
  validate_gas_limit(e_, charge_);
  global_ = create(find(kGlobal, c_.global_algorithm));
  local_ = create(find(kLocal, c_.local_algorithm));
  for (nlopt_opt o : {global_, local_})
    if (o) nlopt_set_min_objective(o, &Optimiser::callback, run_.get());
  if (local_) nlopt_set_xtol_abs1(local_, c_.xtol);
}

Optimiser::~Optimiser() {
  if (global_) nlopt_destroy(global_);
  if (local_) nlopt_destroy(local_);
}

void Optimiser::set_seconds_per_evaluation(double s) {
  if (!positive(s)) throw std::invalid_argument("seconds per evaluation must be finite and > 0");
  seconds_per_eval_ = s;
}

double Optimiser::measure(Problem& p, const Clock& clock, int samples) {
  constexpr int kRounds = 5;
  double round_s[kRounds];
  for (double& r : round_s) {
    const std::int64_t t0 = clock();
    for (int k = 0; k < samples; ++k) {
      const double a = (k % 4) / 3.0, b = ((k / 4) % 3) / 2.0;
      p.evaluate(e_.delay_min_s + a * (e_.delay_max_s - e_.delay_min_s),
                 e_.pressure_min_pa + b * (e_.pressure_max_pa - e_.pressure_min_pa));
    }
    r = 1e-9 * static_cast<double>(clock() - t0) / samples;
  }
  std::nth_element(round_s, round_s + kRounds / 2, round_s + kRounds);
  set_seconds_per_evaluation(std::max(round_s[kRounds / 2], 1e-9));
  return seconds_per_eval_;
}

double Optimiser::callback(unsigned, const double* u, double*, void* data) {
  Run& r = *static_cast<Run*>(data);
  Evaluation e;
  if (!r.evaluate(r.to_d(u[0]), r.to_p(u[1]), e)) return HUGE_VAL;
  return e.cost;
}

bool Optimiser::stage(nlopt_opt_s* o, Run& run, int maxeval, double* u, int& evals,
                      int& result) noexcept {
  if (!o || maxeval <= 0 || run.failed) return !run.failed;
  const double lb[2] = {run.from_d(run.d_lo), run.from_p(run.p_lo)};
  const double ub[2] = {run.from_d(run.d_hi), run.from_p(run.p_hi)};
  for (int i = 0; i < 2; ++i) u[i] = std::clamp(u[i], lb[i], ub[i]);
  nlopt_set_lower_bounds(o, lb);
  nlopt_set_upper_bounds(o, ub);
  nlopt_set_maxeval(o, maxeval);
  if (o == local_) {
    // BOBYQA wants ub - lb >= 2 * step.
    const double step[2] = {std::min(0.1, 0.25 * (ub[0] - lb[0])),
                            std::min(0.1, 0.25 * (ub[1] - lb[1]))};
    nlopt_set_initial_step(o, step);
  }
  run.active = o;
  const int before = run.evals;
  double f = 0.0;
  const nlopt_result res = nlopt_optimize(o, u, &f);
  run.active = nullptr;
  evals = run.evals - before;
  result = res;
  if (run.failed) return false;
  if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED && res != NLOPT_FORCED_STOP) {
    run.reason = Reason::nlopt_failure;
    run.failed = true;
    return false;
  }
  return true;
}

Decision Optimiser::decide(Problem& p, const Plan& last, const Clock& clock) noexcept {
  Decision d;
  Run& run = *run_;
  run = Run{};
  run.problem = &p;
  run.clock = &clock;
  std::int64_t t0 = 0;
  try {
    t0 = clock();
  } catch (...) {
    d.plan = last;
    d.fallback = true;
    d.reason = Reason::objective_error;
    return d;
  }
  run.deadline_ns = t0 + static_cast<std::int64_t>(std::llround(c_.time_budget_s * 1e9));
  run.d_min = e_.delay_min_s;
  run.d_span = e_.delay_max_s - e_.delay_min_s;
  run.p_min = e_.pressure_min_pa;
  run.p_span = e_.pressure_max_pa - e_.pressure_min_pa;
  const double d_last = std::clamp(last.delay_s, e_.delay_min_s, e_.delay_max_s);
  const double p_last = std::clamp(last.pressure_pa, e_.pressure_min_pa, e_.pressure_max_pa);
  run.d_lo = std::max(e_.delay_min_s, d_last - c_.max_delay_step_s);
  run.d_hi = std::min(e_.delay_max_s, d_last + c_.max_delay_step_s);
  run.p_lo = std::max(e_.pressure_min_pa, p_last - c_.max_pressure_step_pa);
  run.p_hi = std::min(e_.pressure_max_pa, p_last + c_.max_pressure_step_pa);

  // The evaluation cap: the warm start and a repair besides the two stages.
  const int cap = static_cast<int>(
      std::min(1.0e6, std::floor(c_.budget_fraction * c_.time_budget_s / seconds_per_eval_)));
  d.evaluation_cap = cap;
  const int g_want = global_ ? c_.global_maxeval : 0, l_want = local_ ? c_.local_maxeval : 0;
  const int share = std::max(0, cap - 2);
  const int g_n = g_want + l_want > 0
                      ? std::min(g_want, static_cast<int>(static_cast<long>(share) * g_want /
                                                          (g_want + l_want)))
                      : 0;
  const int l_n = std::min(l_want, share - g_n);

  Evaluation e;
  nlopt_srand(c_.seed);
  bool ok = cap >= 3;
  if (!ok) run.fail(Reason::timeout);
  if (ok) ok = run.evaluate(d_last, p_last, e);
  double u[2] = {run.from_d(d_last), run.from_p(p_last)};
  if (ok) ok = stage(global_, run, g_n, u, d.global_evaluations, d.nlopt_result);
  u[0] = run.from_d(run.best_d);
  u[1] = run.from_p(run.best_p);
  if (ok) ok = stage(local_, run, l_n, u, d.local_evaluations, d.nlopt_result);

  // Repair a plan over the gas limit (the penalty lets the search cross it a little).
  const double g_max = e_.gas_use_max_kg_per_s;
  if (ok && g_max > 0.0 && run.best.gas_use_kg_per_s > g_max) {
    double dd = run.best_d;
    const double k = g_max * charge_.gas_constant_j_per_kg_k * charge_.temperature_k /
                     charge_.chamber_volume_m3;  // P / delay at the limit
    double pp = std::max(run.p_lo, k * dd * (1.0 - 1e-9));
    if (gas_use_kg_per_s(charge_, dd, pp) > g_max) dd = std::min(run.d_hi, pp / k * (1.0 + 1e-9));
    run.have_best = false;
    ok = run.evaluate(dd, pp, e);
  }

  d.evaluations = run.evals;
  d.solve_time_s = 0.0;
  try {
    d.solve_time_s = 1e-9 * static_cast<double>(clock() - t0);
  } catch (...) {
  }
  // The cap follows the machine: each decision's time per evaluation enters a running mean,
  // at most the time that still leaves kMinEvaluationsToLearn in the budget. A stall inside one
  // decision (the process descheduled for a second) otherwise drives the cap below three, and a
  // decision that makes no evaluation never learns again: every later one fell back.
  const double most = c_.budget_fraction * c_.time_budget_s / kMinEvaluationsToLearn;
  if (run.evals >= kMinEvaluationsToLearn)
    seconds_per_eval_ =
        std::max(1e-9, (1.0 - kLearnRate) * seconds_per_eval_ +
                           kLearnRate * std::min(most, d.solve_time_s / run.evals));
  if (ok && run.have_best) {
    Plan q;
    q.delay_s = run.best_d;
    q.pressure_pa = run.best_p;
    q.energy_j = run.best.energy_j;
    q.predicted_rate_kg_per_s_per_m = run.best.rate_kg_per_s_per_m;
    q.model_rate_kg_per_s_per_m = run.best.model_rate_kg_per_s_per_m;
    q.gas_use_kg_per_s = run.best.gas_use_kg_per_s;
    const bool limited =
        std::abs(q.delay_s - last.delay_s) <= c_.max_delay_step_s * (1.0 + 1e-9) &&
        std::abs(q.pressure_pa - last.pressure_pa) <= c_.max_pressure_step_pa * (1.0 + 1e-9);
    if (limited &&
        check_plan(e_, q.delay_s, q.pressure_pa, q.gas_use_kg_per_s) == Violation::none) {
      d.plan = q;
      d.cost = run.best.cost;
      return d;
    }
    run.reason = Reason::outside_envelope;
  } else if (!run.failed) {
    run.reason = Reason::nlopt_failure;
  }
  d.plan = last;
  d.fallback = true;
  d.reason = run.reason;
  return d;
}

}  // namespace pinblast::controller
