// One control decision: the best (delay, pressure) within the envelope and the rate limits, found
// by NLopt (docs/controller.md).
//
//   1. box      the envelope's bounds intersected with [last - max step, last + max step]
//               (the rate limits on setpoint changes are bounds, never a clip after the fact)
//   2. warm     the last plan, clipped into the box, is the first evaluation
//   3. global   global_algorithm over the box (skipped when "none")
//   4. local    local_algorithm from the best point so far (skipped when "none")
//   5. repair   a plan over the gas limit has its pressure lowered to the limit (then, if that
//               leaves the box, its delay raised): the last plan lies in the box and within the
//               limit, so a repaired plan exists
//   6. check    the envelope and the rate limits again; any failure returns the last good plan
// The time budget is hard: the evaluations are capped at budget_fraction * time_budget_s divided
// by the measured time per evaluation (measured at start, then a running mean over decisions), and
// every evaluation reads the injected clock and stops the search once the budget is spent (NLopt's
// maxtime is wall clock and not strict). A timeout, an NLopt failure, an objective that throws or
// returns NaN, or a plan outside the envelope gives a fallback: the last good plan, with the
// reason. Evaluations run on [0, 1]-scaled coordinates over the envelope's bounds.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "controller/objective.hpp"

struct nlopt_opt_s;

namespace pinblast::controller {

// Plant time in nanoseconds.
using Clock = std::function<std::int64_t()>;

struct OptimiserConfig {
  std::string global_algorithm = "GN_DIRECT_L";  // or none; see kGlobalAlgorithms
  int global_maxeval = 120;
  std::string local_algorithm = "LN_BOBYQA";  // or none; see kLocalAlgorithms
  int local_maxeval = 60;
  double xtol = 1.0e-4;            // local stage, on the [0, 1]-scaled decision
  double time_budget_s = 0.015;    // per decision, hard
  double budget_fraction = 0.8;    // of the budget the evaluation cap plans for
  double max_delay_step_s = 0.01;  // per decision
  double max_pressure_step_pa = 1.0e5;
  unsigned seed = 1;  // the randomised algorithms (CRS2, ISRES, ESCH, DIRECT_L_RAND)
  // Throws std::invalid_argument naming the field; an unknown algorithm is listed against the
  // allowed ones.
  void validate() const;
};

extern const std::string_view kGlobalAlgorithms[];
extern const std::string_view kLocalAlgorithms[];

struct Plan {
  double delay_s = 0.03;
  double pressure_pa = 5.0e5;
  double energy_j = 0.0;
  double predicted_rate_kg_per_s_per_m = 0.0;  // corrected
  double model_rate_kg_per_s_per_m = 0.0;      // uncorrected, what the estimator compares with
  double gas_use_kg_per_s = 0.0;
};

enum class Reason {
  optimised,
  timeout,           // the time budget was spent before the search ended
  nlopt_failure,     // NLopt returned a failure code
  objective_error,   // the objective threw
  not_finite,        // the objective returned NaN or infinity
  outside_envelope,  // the found plan failed the envelope or rate-limit check
};
std::string_view reason_text(Reason r);

struct Decision {
  Plan plan;
  double cost = 0.0;
  int evaluations = 0;
  int global_evaluations = 0;
  int local_evaluations = 0;
  int evaluation_cap = 0;
  double solve_time_s = 0.0;  // on the injected clock
  bool fallback = false;
  Reason reason = Reason::optimised;
  int nlopt_result = 0;  // the last stage's nlopt_result
};

class Optimiser {
 public:
  // Throws std::invalid_argument (config or envelope); the NLopt objects are made here, once.
  Optimiser(const OptimiserConfig& c, const Envelope& e, const Charge& charge);
  ~Optimiser();
  Optimiser(const Optimiser&) = delete;
  Optimiser& operator=(const Optimiser&) = delete;

  // Times `samples` evaluations spread over the envelope on `clock`; sets the time per
  // evaluation the evaluation cap is derived from (the median of five rounds' means). Each
  // decision of five or more evaluations then updates it: s <- 0.7 s + 0.3 min(its time / its
  // evaluations, budget_fraction time_budget_s / 5), so the cap follows a machine that slows
  // down or speeds up, and one stalled decision leaves it at five or more (never stuck below).
  double measure(Problem& p, const Clock& clock, int samples = 12);
  void set_seconds_per_evaluation(double s);
  double seconds_per_evaluation() const { return seconds_per_eval_; }

  // last: the plan in effect (inside the envelope): warm start, rate-limit centre, fallback.
  // No operator new; NLopt's C code calls malloc inside its stages (docs/controller.md).
  Decision decide(Problem& p, const Plan& last, const Clock& clock) noexcept;

  const OptimiserConfig& config() const { return c_; }
  const Envelope& envelope() const { return e_; }

 private:
  struct Run;
  static double callback(unsigned n, const double* u, double* grad, void* data);
  bool stage(nlopt_opt_s* o, Run& run, int maxeval, double* u, int& evals, int& result) noexcept;

  OptimiserConfig c_;
  Envelope e_;
  Charge charge_;
  std::unique_ptr<Run> run_;  // preallocated: decide() makes nothing
  nlopt_opt_s* global_ = nullptr;
  nlopt_opt_s* local_ = nullptr;
  double seconds_per_eval_ = 1.0e-4;
};

}  // namespace pinblast::controller
