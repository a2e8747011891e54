// The controller's core on the real continuum calibration: the objective's optimum against a
// brute-force grid, tracking, the time budget on a simulated clock, the fallbacks, the rate
// limits, the estimator, the closed loop against mismatched plants, no allocation once running,
// the envelope and the refused configurations.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "controller/envelope.hpp"
#include "controller/estimator.hpp"
#include "controller/loop.hpp"
#include "controller/objective.hpp"
#include "controller/optimiser.hpp"
#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "reduced/from_scene.hpp"
#include "tests/count_allocations.hpp"  // a running loop must make none

namespace pinblast::controller {
namespace {

const std::string kCalibrations = std::string(PINBLAST_SOURCE_DIR) + "/reduced/calibration/";

reduced::Model model_of(const std::string& name) {
  const reduced::Calibration c = reduced::load_calibration(kCalibrations + name + ".yaml");
  return reduced::Model(c.tray, c.coefficients, c.settings);
}

reduced::Operating paper_point() {
  return reduced::operating_of(
      load_scene(std::string(PINBLAST_SOURCE_DIR) + "/scenes/paper-fig2.yaml"));
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// A configuration whose search is never cut by the evaluation cap (a generous budget), whose
// rate limits span the envelope and without the move term: one decision reaches any point and
// the objective is the rate's alone.
ControllerConfig unlimited() {
  ControllerConfig c;
  c.objective.move_weight = 0.0;
  c.optimiser.time_budget_s = 2.0;
  c.optimiser.max_delay_step_s = 1.0;
  c.optimiser.max_pressure_step_pa = 1.0e7;
  return c;
}

ObjectiveInputs inputs(const reduced::Model& m, const ControllerConfig& c) {
  ObjectiveInputs in;
  in.model = &m;
  in.tray_point = paper_point();
  in.charge = c.charge;
  in.envelope = c.envelope;
  in.config = c.objective;
  return in;
}

// The best feasible point of a grid of predictions (gas limit respected), and its steps.
struct GridBest {
  double delay_s = 0, pressure_pa = 0, rate = -1e300, d_step = 0, p_step = 0;
};
GridBest grid_maximum(const reduced::Model& m, const ControllerConfig& c, int nd, int np) {
  ModelObjective obj(inputs(m, c));
  const Envelope& e = c.envelope;
  GridBest g;
  g.d_step = (e.delay_max_s - e.delay_min_s) / (nd - 1);
  g.p_step = (e.pressure_max_pa - e.pressure_min_pa) / (np - 1);
  for (int i = 0; i < nd; ++i)
    for (int j = 0; j < np; ++j) {
      const double d = e.delay_min_s + i * g.d_step, p = e.pressure_min_pa + j * g.p_step;
      const Evaluation ev = obj.evaluate(d, p);
      if (e.gas_use_max_kg_per_s > 0 && ev.gas_use_kg_per_s > e.gas_use_max_kg_per_s) continue;
      if (ev.rate_kg_per_s_per_m > g.rate) g = {d, p, ev.rate_kg_per_s_per_m, g.d_step, g.p_step};
    }
  return g;
}

TEST(Controller, maximise_mode_finds_the_grid_maximum) {
  const reduced::Model m = model_of("continuum");
  for (double gas_limit : {0.0, 0.025}) {
    ControllerConfig c = unlimited();
    c.objective.mode = Mode::maximise_rate;
    c.envelope.gas_use_max_kg_per_s = gas_limit;
    const GridBest g = grid_maximum(m, c, 51, 61);
    Loop loop(m, paper_point(), c, wall_ns);
    const Decision d = loop.step(std::nullopt);
    std::printf(
        "gas limit %.3f kg/s: grid max %.2f kg/s/m at (%.4f s, %.0f Pa); optimiser %.2f at "
        "(%.4f s, %.0f Pa), gas %.4f kg/s, %d evaluations\n",
        gas_limit, g.rate, g.delay_s, g.pressure_pa, d.plan.predicted_rate_kg_per_s_per_m,
        d.plan.delay_s, d.plan.pressure_pa, d.plan.gas_use_kg_per_s, d.evaluations);
    EXPECT_FALSE(d.fallback) << reason_text(d.reason);
    EXPECT_LE(std::abs(d.plan.delay_s - g.delay_s), g.d_step);
    EXPECT_LE(std::abs(d.plan.pressure_pa - g.pressure_pa), g.p_step);
    EXPECT_GE(d.plan.predicted_rate_kg_per_s_per_m, 0.99 * g.rate);
    EXPECT_TRUE(gas_limit == 0 || d.plan.gas_use_kg_per_s <= gas_limit);
  }
}

TEST(Controller, tracking_mode_reaches_a_reachable_target_within_one_percent) {
  const reduced::Model m = model_of("continuum");
  ControllerConfig c = unlimited();
  const GridBest g = grid_maximum(m, c, 26, 31);
  for (double share : {0.3, 0.6, 0.9}) {
    c.objective.target_rate_kg_per_s_per_m = share * g.rate;
    Loop loop(m, paper_point(), c, wall_ns);
    const Decision d = loop.step(std::nullopt);
    const double err = d.plan.predicted_rate_kg_per_s_per_m / (share * g.rate) - 1.0;
    std::printf(
        "target %.2f kg/s/m: plan (%.4f s, %.0f Pa) predicts %.2f (%+.3f %%), gas %.4f "
        "kg/s, %d evaluations\n",
        share * g.rate, d.plan.delay_s, d.plan.pressure_pa, d.plan.predicted_rate_kg_per_s_per_m,
        100 * err, d.plan.gas_use_kg_per_s, d.evaluations);
    EXPECT_FALSE(d.fallback);
    EXPECT_LE(std::abs(err), 0.01);
  }
  // With the move term (the default) and the default rate limits, a few decisions get there.
  ControllerConfig def;
  def.optimiser.time_budget_s = 1.0;
  def.objective.target_rate_kg_per_s_per_m = 0.6 * g.rate;
  Loop loop(m, paper_point(), def, wall_ns);
  Decision d;
  int k = 0;
  while (++k <= 10) {
    d = loop.step(std::nullopt);
    if (std::abs(d.plan.predicted_rate_kg_per_s_per_m / (0.6 * g.rate) - 1.0) <= 0.01) break;
  }
  std::printf(
      "with the move term: within 1 %% after %d decisions, (%.4f s, %.0f Pa) predicts "
      "%.2f\n",
      k, d.plan.delay_s, d.plan.pressure_pa, d.plan.predicted_rate_kg_per_s_per_m);
  EXPECT_LE(k, 10);
}

// Plant time that moves only when the plant computes: every prediction costs a fixed time.
struct SimClock {
  std::int64_t now = 0;
};
class Slow final : public Problem {
 public:
  Slow(ModelObjective& inner, SimClock& clock, std::int64_t ns)
      : inner_(inner), c_(clock), ns_(ns) {}
  Evaluation evaluate(double d, double p) override {
    c_.now += ns_;
    return inner_.evaluate(d, p);
  }

 private:
  ModelObjective& inner_;
  SimClock& c_;
  std::int64_t ns_;
};

TEST(Controller, decision_keeps_the_time_budget_on_a_slow_clock) {
  const reduced::Model m = model_of("continuum");
  ControllerConfig c;
  c.optimiser.time_budget_s = 0.015;
  ModelObjective obj(inputs(m, c));
  SimClock sim;
  Slow slow_model(obj, sim, 1'000'000);  // 1 ms per prediction
  Optimiser opt(c.optimiser, c.envelope, c.charge);
  const Clock plant = [&sim] { return sim.now; };
  Plan last;
  // The evaluation cap from the measured time per evaluation: the search ends inside the budget.
  opt.measure(slow_model, plant);
  const Decision capped = opt.decide(slow_model, last, plant);
  std::printf(
      "measured %.3f ms per evaluation: cap %d, %d evaluations (%d global, %d local), "
      "%.1f ms of 15, fallback %d\n",
      1e3 * opt.seconds_per_evaluation(), capped.evaluation_cap, capped.evaluations,
      capped.global_evaluations, capped.local_evaluations, 1e3 * capped.solve_time_s,
      capped.fallback);
  EXPECT_FALSE(capped.fallback) << reason_text(capped.reason);
  EXPECT_LE(capped.solve_time_s, 0.015);
  // A cap measured on a faster machine, a plant that has slowed down since: the clock read in
  // every evaluation stops the search at the budget and the last good plan stands.
  opt.set_seconds_per_evaluation(1e-5);
  const Decision slow = opt.decide(slow_model, capped.plan, plant);
  std::printf("cap %d, stopped after %d evaluations at %.1f ms: fallback %d (%s)\n",
              slow.evaluation_cap, slow.evaluations, 1e3 * slow.solve_time_s, slow.fallback,
              std::string(reason_text(slow.reason)).c_str());
  EXPECT_TRUE(slow.fallback);
  EXPECT_EQ(slow.reason, Reason::timeout);
  EXPECT_LE(slow.solve_time_s, 0.015 + 1e-3);  // at most the evaluation under way
  EXPECT_EQ(slow.plan.delay_s, capped.plan.delay_s);
  EXPECT_EQ(slow.plan.pressure_pa, capped.plan.pressure_pa);
}

// An objective that fails after a number of good evaluations.
class Failing final : public Problem {
 public:
  enum Kind { throws, throws_other, nan, infinite };
  Failing(ModelObjective& inner, Kind k, int after) : inner_(inner), kind_(k), after_(after) {}
  Evaluation evaluate(double d, double p) override {
    Evaluation e = inner_.evaluate(d, p);
    if (++calls_ <= after_) return e;
    if (kind_ == throws) throw std::runtime_error("model failure");
    if (kind_ == throws_other) throw 42;  // not even a std::exception
    e.cost = kind_ == nan ? std::numeric_limits<double>::quiet_NaN()
                          : std::numeric_limits<double>::infinity();
    return e;
  }

 private:
  ModelObjective& inner_;
  Kind kind_;
  int after_, calls_ = 0;
};

// A decision that fell back for `why`: the last good plan, unchanged.
void expect_fallback(const Decision& d, Reason why, const Plan& last) {
  EXPECT_TRUE(d.fallback);
  EXPECT_EQ(d.reason, why) << reason_text(d.reason);
  EXPECT_EQ(d.plan.delay_s, last.delay_s);
  EXPECT_EQ(d.plan.pressure_pa, last.pressure_pa);
}

// An optimiser on the unlimited configuration after one good decision: the plan a failure must
// fall back to.
struct AfterAGoodDecision {
  reduced::Model m = model_of("continuum");
  ControllerConfig c = unlimited();
  ModelObjective obj{inputs(m, c)};
  Optimiser opt{c.optimiser, c.envelope, c.charge};
  Clock clock = wall_ns;
  Decision good = opt.decide(obj, Plan{}, clock);
};

TEST(Controller, failing_objective_falls_back_to_the_last_good_plan) {
  AfterAGoodDecision a;
  auto& [m, c, obj, opt, clock, good] = a;
  ASSERT_FALSE(good.fallback);
  for (auto [kind, reason] : {std::pair{Failing::throws, Reason::objective_error},
                              std::pair{Failing::nan, Reason::not_finite},
                              std::pair{Failing::infinite, Reason::not_finite}})
    for (int after : {0, 5, 100}) {
      Failing bad(obj, kind, after);
      const Decision d = opt.decide(bad, good.plan, clock);
      std::printf("failure after %d evaluations: fallback %d (%s), plan (%.4f s, %.0f Pa)\n", after,
                  d.fallback, std::string(reason_text(d.reason)).c_str(), d.plan.delay_s,
                  d.plan.pressure_pa);
      expect_fallback(d, reason, good.plan);
    }
  // And the next good decision proceeds from there.
  EXPECT_FALSE(opt.decide(obj, good.plan, clock).fallback);
}

// Rate limits below a double's resolution at the plan collapse the box to the plan itself: NLopt
// takes a fixed dimension out of the search (lb == ub is no failure), so the decision is the plan
// itself, found without a fallback. (No configuration makes NLopt return a failure code here:
// the box is never inverted, NaN or empty, the warm start is clipped into it, and BOBYQA's step
// fits it; the nlopt_failure fallback guards NLopt's own errors, such as running out of memory.)
TEST(Controller, rate_limits_below_a_doubles_resolution_keep_the_plan_without_a_fallback) {
  AfterAGoodDecision a;
  auto& [m, c, obj, opt, clock, good] = a;
  ASSERT_FALSE(good.fallback);
  c.optimiser.max_delay_step_s = 1e-300;
  c.optimiser.max_pressure_step_pa = 1e-300;
  for (const auto& [global, local] : {std::pair{"GN_DIRECT_L", "none"},
                                      std::pair{"none", "LN_BOBYQA"},
                                      std::pair{"GN_DIRECT_L", "LN_BOBYQA"}}) {
    c.optimiser.global_algorithm = global;
    c.optimiser.local_algorithm = local;
    Optimiser collapsed(c.optimiser, c.envelope, c.charge);
    const Decision d = collapsed.decide(obj, good.plan, clock);
    std::printf("%s + %s on a collapsed box: nlopt_result %d, fallback %d (%s)\n", global, local,
                d.nlopt_result, d.fallback, std::string(reason_text(d.reason)).c_str());
    EXPECT_GT(d.nlopt_result, 0);
    EXPECT_FALSE(d.fallback);
    EXPECT_EQ(d.plan.delay_s, good.plan.delay_s);
    EXPECT_EQ(d.plan.pressure_pa, good.plan.pressure_pa);
  }
}

// An exception escaping the objective while NLopt runs, in its global stage or in its local
// polish, of any type, or from the injected clock, never crosses NLopt's C code: the search
// stops and the last good plan stands.
TEST(Controller, exception_inside_either_nlopt_stage_falls_back_to_the_last_good_plan) {
  AfterAGoodDecision a;
  auto& [m, c, obj, opt, clock, good] = a;
  ASSERT_FALSE(good.fallback);
  const Decision ref = opt.decide(obj, good.plan, clock);  // the same search, unbroken
  ASSERT_FALSE(ref.fallback);
  ASSERT_GT(ref.global_evaluations, 5);
  ASSERT_GT(ref.local_evaluations, 3);
  // After the warm start and 5 global evaluations; after every global one and 3 local ones.
  for (const auto kind : {Failing::throws, Failing::throws_other})
    for (const int after : {1 + 5, 1 + ref.global_evaluations + 3}) {
      Failing bad(obj, kind, after);
      const Decision d = opt.decide(bad, good.plan, clock);
      std::printf("%s after %d evaluations: %d global, %d local; fallback %d (%s)\n",
                  kind == Failing::throws ? "std::runtime_error" : "an int", after,
                  d.global_evaluations, d.local_evaluations, d.fallback,
                  std::string(reason_text(d.reason)).c_str());
      expect_fallback(d, Reason::objective_error, good.plan);
      EXPECT_EQ(d.global_evaluations, after == 6 ? 5 : ref.global_evaluations);
      EXPECT_EQ(d.local_evaluations, after == 6 ? 0 : 3);
    }
  // A clock that throws: at the decision's start, and in the middle of the global stage.
  for (const int on_read : {1, 10}) {
    int reads = 0;
    const Clock failing = [&]() -> std::int64_t {
      if (++reads == on_read) throw std::runtime_error("clock failure");
      return wall_ns();
    };
    const Decision d = opt.decide(obj, good.plan, failing);
    std::printf("clock throwing on read %d: fallback %d (%s)\n", on_read, d.fallback,
                std::string(reason_text(d.reason)).c_str());
    expect_fallback(d, Reason::objective_error, good.plan);
  }
}

// The loop as the controller process runs it, on an injected clock: a decision overrun (the
// clock jumps a second in the middle of the search, as a process descheduled would see) or a
// clock that throws leaves the loop on its last good plan with the fallback flagged, and the
// next decision on a sound clock proceeds from that plan.
TEST(Controller, loop_keeps_its_last_good_plan_through_an_overrun_and_a_failing_clock) {
  const reduced::Model m = model_of("continuum");
  ControllerConfig c;
  c.optimiser.time_budget_s = 0.015;
  SimClock sim;
  int reads = 0, jump_on = -1, throw_on = -1;
  Loop loop(m, paper_point(), c, [&]() -> std::int64_t {
    ++reads;
    if (reads == throw_on) throw std::runtime_error("clock failure");
    sim.now += reads == jump_on ? 1'000'000'000 : 1'000;  // 1 us a read, or a second
    return sim.now;
  });
  const Decision first = loop.step(std::nullopt);
  ASSERT_FALSE(first.fallback) << reason_text(first.reason);
  const Plan good = loop.plan();
  jump_on = reads + 20;
  const Decision overrun = loop.step(std::nullopt);
  throw_on = reads + 3;  // the first global evaluation (after the start and the warm start)
  const Decision thrown = loop.step(std::nullopt);
  const Decision next = loop.step(std::nullopt);
  std::printf("overrun: fallback %d (%s) after %.3f s; throwing clock: fallback %d (%s); next: "
              "fallback %d, (%.4f s, %.0f Pa) from (%.4f s, %.0f Pa)\n",
              overrun.fallback, std::string(reason_text(overrun.reason)).c_str(),
              overrun.solve_time_s, thrown.fallback,
              std::string(reason_text(thrown.reason)).c_str(), next.fallback, next.plan.delay_s,
              next.plan.pressure_pa, good.delay_s, good.pressure_pa);
  expect_fallback(overrun, Reason::timeout, good);
  expect_fallback(thrown, Reason::objective_error, good);
  EXPECT_EQ(loop.plan().delay_s, next.plan.delay_s);
  EXPECT_FALSE(next.fallback) << reason_text(next.reason);
  EXPECT_LE(std::abs(next.plan.delay_s - good.delay_s), c.optimiser.max_delay_step_s * (1 + 1e-9));
  EXPECT_LE(std::abs(next.plan.pressure_pa - good.pressure_pa),
            c.optimiser.max_pressure_step_pa * (1 + 1e-9));
}

TEST(Controller, rate_limits_hold_on_every_decision) {
  const reduced::Model m = model_of("continuum");
  ControllerConfig c;
  c.optimiser.time_budget_s = 1.0;
  c.objective.mode = Mode::maximise_rate;
  c.optimiser.max_delay_step_s = 0.004;
  c.optimiser.max_pressure_step_pa = 3.0e4;
  c.initial_delay_s = 0.06;
  c.initial_pressure_pa = 8.0e5;
  Loop loop(m, paper_point(), c, wall_ns);
  Plan prev = loop.plan();
  double worst_d = 0, worst_p = 0;
  for (int k = 0; k < 25; ++k) {
    const Decision d = loop.step(std::nullopt);
    worst_d = std::max(worst_d, std::abs(d.plan.delay_s - prev.delay_s));
    worst_p = std::max(worst_p, std::abs(d.plan.pressure_pa - prev.pressure_pa));
    prev = d.plan;
  }
  std::printf(
      "largest steps in 25 decisions: %.5f s (limit 0.004), %.0f Pa (limit 30000); "
      "reached (%.4f s, %.0f Pa), %.1f kg/s/m\n",
      worst_d, worst_p, prev.delay_s, prev.pressure_pa, prev.predicted_rate_kg_per_s_per_m);
  EXPECT_LE(worst_d, 0.004 * (1 + 1e-9));
  EXPECT_LE(worst_p, 3.0e4 * (1 + 1e-9));
  EXPECT_GT(worst_d, 0.5 * 0.004);  // the limits did bind: the search wanted to go further
  EXPECT_GT(worst_p, 0.5 * 3.0e4);
}

// The closed loop on simulated time: the plant is another model (times a gain), measured at the
// plan in effect; the loop decides once per cycle. Returns the first cycle from which every rate
// stays within `band` of the target, or -1.
struct Trajectory {
  int settled_at = -1;
  double final_error = 0, final_gain = 0;
};
Trajectory closed_loop(const reduced::Model& controller_model, const reduced::Model& plant_model,
                       double plant_gain, double target, int cycles, double band, bool print,
                       ControllerConfig c = {}) {
  c.objective.target_rate_kg_per_s_per_m = target;
  c.optimiser.time_budget_s = 1.0;  // the decisions, not the machine's speed, are under test
  SimClock sim;
  Loop loop(controller_model, paper_point(), c, [&sim] { return sim.now; });
  ModelObjective plant(inputs(plant_model, c));
  Trajectory t;
  std::optional<Measurement> m;
  for (int k = 1; k <= cycles; ++k) {
    sim.now += 1'000'000'000;  // one control cycle per second of plant time
    const Decision d = loop.step(m);
    const double y =
        plant_gain * plant.evaluate(d.plan.delay_s, d.plan.pressure_pa).model_rate_kg_per_s_per_m;
    m = Measurement{sim.now, y, 1.0};
    const double err = y / target - 1.0;
    if (std::abs(err) > band)
      t.settled_at = -1;
    else if (t.settled_at < 0)
      t.settled_at = k;
    t.final_error = err;
    t.final_gain = loop.estimator().correction().gain;
    if (print)
      std::printf(
          "  cycle %2d: delay %.4f s, pressure %6.0f Pa, predicted %7.2f, measured %7.2f "
          "(%+6.2f %%), gain %.4f%s\n",
          k, d.plan.delay_s, d.plan.pressure_pa, d.plan.predicted_rate_kg_per_s_per_m, y, 100 * err,
          loop.estimator().correction().gain, d.fallback ? " fallback" : "");
  }
  return t;
}

TEST(Controller, gain_estimator_converges_to_a_plant_twenty_percent_off_in_gain) {
  const reduced::Model m = model_of("continuum");
  ControllerConfig c;
  c.estimator.kind = EstimatorKind::gain;
  std::printf("gain estimator, plant = continuum model x 1.2, target 150 kg/s/m:\n");
  const Trajectory t = closed_loop(m, m, 1.2, 150.0, 15, 0.05, true, c);
  std::printf("gain %.5f after 15 cycles; within 5 %% from cycle %d\n", t.final_gain, t.settled_at);
  EXPECT_NEAR(t.final_gain, 1.2, 1e-3);
  EXPECT_GE(t.settled_at, 1);
  EXPECT_LE(t.settled_at, 10);
  EXPECT_LE(std::abs(t.final_error), 0.01);
}

TEST(Controller, modifier_loop_settles_on_a_plant_twenty_percent_off_in_gain) {
  const reduced::Model m = model_of("continuum");
  for (double target : {100.0, 150.0, 250.0}) {
    std::printf("modifier (default), plant = continuum model x 1.2, target %.0f kg/s/m:\n",
                target);
    const Trajectory t = closed_loop(m, m, 1.2, target, 20, 0.05, true);
    std::printf("within 5 %% from cycle %d (of 20); final error %+.2f %%\n", t.settled_at,
                100 * t.final_error);
    EXPECT_GE(t.settled_at, 1);
    EXPECT_LE(t.settled_at, 10);
  }
}

// The harder mismatch: the plant is the particle model's calibration, whose rate rises with the
// pressure where the continuum's (the controller's model) falls (docs/controller.md, "The
// mismatched plant"). A gain cannot follow a slope of the other sign; the modifier's does.
TEST(Controller, modifier_loop_settles_on_the_particle_calibrated_plant) {
  const reduced::Model m = model_of("continuum");
  const reduced::Model plant = model_of("particles");
  ControllerConfig c;
  c.initial_pressure_pa = 3.0e5;  // scenes/hil.yaml's start
  for (double target : {60.0, 100.0, 150.0, 250.0, 400.0}) {
    std::printf("modifier (default), plant = particles calibration, target %.0f kg/s/m:\n",
                target);
    const Trajectory t = closed_loop(m, plant, 1.0, target, 20, 0.05, true, c);
    std::printf("within 5 %% from cycle %d (of 20); final error %+.2f %%\n", t.settled_at,
                100 * t.final_error);
    EXPECT_GE(t.settled_at, 1);
    EXPECT_LE(t.settled_at, 10);
  }
}

// The gain estimator on the same plant, as the record of why the modifier is the default: the
// gain runs to its bound where the slopes disagree.
TEST(Controller, gain_estimator_does_not_settle_on_the_particle_calibrated_plant) {
  const reduced::Model m = model_of("continuum");
  const reduced::Model plant = model_of("particles");
  ControllerConfig c;
  c.initial_pressure_pa = 3.0e5;
  c.estimator.kind = EstimatorKind::gain;
  const Trajectory t = closed_loop(m, plant, 1.0, 100.0, 20, 0.05, false, c);
  std::printf("gain estimator, target 100: final error %+.2f %%, gain %.4f\n",
              100 * t.final_error, t.final_gain);
  EXPECT_EQ(t.settled_at, -1);
  EXPECT_EQ(t.final_gain, c.estimator.gain_max);
}

// On a plant whose error against the model is affine in the plan, e = a + c . u, two orthogonal
// steps give the modifier the error's value and both slopes exactly (the secant along each).
TEST(Controller, modifier_meets_an_affine_error_in_value_and_slope_after_two_orthogonal_steps) {
  EstimatorConfig c;
  c.kind = EstimatorKind::modifier;
  const Envelope env;
  Estimator est(c, 100.0, env);
  const double a = 40.0, c_delay = -3000.0, c_pressure = 2.0e-4;  // kg/s/m, per s, per Pa
  const auto plant = [&](double r, double d, double p) { return r + a + c_delay * d + c_pressure * p; };
  const double plans[3][2] = {{0.03, 4.0e5}, {0.04, 4.0e5}, {0.04, 5.0e5}};
  const double model_rates[3] = {120.0, 90.0, 110.0};
  for (int k = 0; k < 3; ++k) {
    const auto [d, p] = plans[k];
    EXPECT_EQ(est.update({k, plant(model_rates[k], d, p), 1.0}, model_rates[k], d, p),
              Update::used);
  }
  const Correction k = est.correction();
  std::printf("slopes %.6g per s, %.6g per Pa (plant %.6g, %.6g); bias %.6g at (%.3f, %.0f)\n",
              k.slope_delay, k.slope_pressure, c_delay, c_pressure, k.bias_kg_per_s_per_m,
              k.anchor_delay_s, k.anchor_pressure_pa);
  EXPECT_NEAR(k.slope_delay, c_delay, 1e-9 * std::abs(c_delay));
  EXPECT_NEAR(k.slope_pressure, c_pressure, 1e-9 * std::abs(c_pressure));
  // Anywhere in the envelope the corrected model is the plant.
  for (double d : {0.01, 0.035, 0.06})
    for (double p : {2.0e5, 6.5e5}) {
      const double r = 75.0;
      const double corrected = k.gain * r + k.bias_kg_per_s_per_m +
                               k.slope_delay * (d - k.anchor_delay_s) +
                               k.slope_pressure * (p - k.anchor_pressure_pa);
      EXPECT_NEAR(corrected, plant(r, d, p), 1e-9 * 100.0);
    }
}

// A step shorter than slope_min_step leaves the slopes alone (the difference of two noisy
// measurements so close says nothing), while the bias follows every measurement.
TEST(Controller, modifier_keeps_its_slopes_over_steps_below_slope_min_step) {
  EstimatorConfig c;
  c.kind = EstimatorKind::modifier;
  c.slope_min_step = 0.02;
  const Envelope env;  // spans 0.05 s, 6e5 Pa: a step of 0.01 of both is 0.014 < 0.02
  Estimator est(c, 100.0, env);
  est.update({0, 150.0, 1.0}, 100.0, 0.03, 4.0e5);
  est.update({1, 157.0, 1.0}, 100.0, 0.03 + 0.0005, 4.0e5 + 6000.0);
  const Correction k = est.correction();
  EXPECT_EQ(k.slope_delay, 0.0);
  EXPECT_EQ(k.slope_pressure, 0.0);
  EXPECT_DOUBLE_EQ(k.bias_kg_per_s_per_m, 57.0);
  EXPECT_EQ(k.anchor_delay_s, 0.03 + 0.0005);
}

TEST(Controller, loop_allocates_nothing_after_the_first_cycle) {
  const reduced::Model m = model_of("continuum");
  ControllerConfig c;
  c.envelope.gas_use_max_kg_per_s = 0.03;
  Loop loop(m, paper_point(), c, wall_ns);
  loop.step(std::nullopt);
  const long before = g_allocations.load();
  double y = 80.0;
  for (int k = 0; k < 50; ++k) {
    loop.set_mode(k % 10 < 5 ? Mode::track_target : Mode::maximise_rate);
    loop.set_target(100.0 + k);
    y = k % 7 == 3 ? std::numeric_limits<double>::quiet_NaN() : 90.0 + k;
    // Every other measurement carries the pulses as fired: the model is asked there.
    const Plan& p = loop.plan();
    loop.step(k % 2 ? Measurement{k, y, k % 5 == 0 ? 0.1 : 1.0, p.delay_s * 1.01,
                                  p.pressure_pa * 0.98}
                    : Measurement{k, y, k % 5 == 0 ? 0.1 : 1.0});
  }
  const long made = g_allocations.load() - before;
  std::printf("allocations in 50 control cycles: %ld\n", made);
  EXPECT_EQ(made, 0);
}

// Where the loop reaches its target and what it does where it cannot (docs/controller.md, "Where
// the loop fails"): targets across and beyond each plant's range in the envelope. Reachable ones
// well inside the plant's range (up to a third of its largest rate) settle within 5 % in 10
// cycles; beyond its largest rate the loop ends above half of it. The rest is measured.
TEST(Controller, map_of_targets_reached_and_beyond_each_plant_s_range) {
  const reduced::Model cont = model_of("continuum");
  const reduced::Model part = model_of("particles");
  struct PlantCase {
    const char* name;
    const reduced::Model* model;
    double gain;
  };
  const PlantCase plants[] = {{"particles", &part, 1.0},
                              {"continuum x 0.5", &cont, 0.5},
                              {"continuum x 2", &cont, 2.0}};
  ControllerConfig c;
  c.initial_pressure_pa = 3.0e5;
  std::printf("%-16s %8s %10s %10s %8s %10s\n", "plant", "target", "plant min", "plant max",
              "settled", "final");
  for (const PlantCase& pc : plants) {
    // The plant's range over the envelope (a 41 x 41 grid).
    ModelObjective plant(inputs(*pc.model, c));
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        const Envelope& e = c.envelope;
        const double r =
            pc.gain * plant
                          .evaluate(e.delay_min_s + i * (e.delay_max_s - e.delay_min_s) / 40,
                                    e.pressure_min_pa + j * (e.pressure_max_pa - e.pressure_min_pa) / 40)
                          .model_rate_kg_per_s_per_m;
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
    for (double target : {30.0, 100.0, 300.0, 1000.0, 3000.0, 10000.0}) {
      const Trajectory t = closed_loop(cont, *pc.model, pc.gain, target, 20, 0.05, false, c);
      const double final_rate = target * (1.0 + t.final_error);
      std::printf("%-16s %8.0f %10.1f %10.1f %8d %10.1f\n", pc.name, target, lo, hi,
                  t.settled_at, final_rate);
      if (target <= hi / 3.0) {  // well inside the plant's range
        EXPECT_GE(t.settled_at, 1) << pc.name << " " << target;
        EXPECT_LE(t.settled_at, 10) << pc.name << " " << target;
      }
      if (target > hi) {
        EXPECT_GT(final_rate, 0.5 * hi) << pc.name << " " << target;
      }
    }
  }
}

// A measurement that carries the pulses as fired (a regulator still settling delivers another
// pressure than the plan's) is compared with the model there, not at the plan.
TEST(Controller, loop_corrects_the_model_at_the_pulses_as_fired) {
  const reduced::Model m = model_of("continuum");
  ControllerConfig c;
  Loop loop(m, paper_point(), c, wall_ns);
  loop.step(std::nullopt);
  const Plan planned = loop.plan();
  const double fired_delay = planned.delay_s + 0.004, fired_pressure = planned.pressure_pa - 4e4;
  ModelObjective model(inputs(m, c));
  const double at_fired = model.evaluate(fired_delay, fired_pressure).model_rate_kg_per_s_per_m;
  loop.step(Measurement{1, 120.0, 1.0, fired_delay, fired_pressure});
  const Correction k = loop.estimator().correction();
  EXPECT_EQ(k.anchor_delay_s, fired_delay);
  EXPECT_EQ(k.anchor_pressure_pa, fired_pressure);
  EXPECT_DOUBLE_EQ(k.bias_kg_per_s_per_m, 120.0 - at_fired);
  // Without them, at the plan in effect.
  const Plan second = loop.plan();
  loop.step(Measurement{2, 120.0, 1.0});
  EXPECT_EQ(loop.estimator().correction().anchor_delay_s, second.delay_s);
  EXPECT_DOUBLE_EQ(loop.estimator().correction().bias_kg_per_s_per_m,
                   120.0 - second.model_rate_kg_per_s_per_m);
}

TEST(Controller, out_of_envelope_plan_is_never_returned) {
  const reduced::Model m = model_of("continuum");
  ControllerConfig c;
  c.envelope = {3.0e5, 6.0e5, 0.015, 0.05, 0.02, {0, 1}};
  c.initial_pressure_pa = 3.0e5;
  c.initial_delay_s = 0.05;
  c.optimiser.max_pressure_step_pa = 2.0e5;
  c.optimiser.max_delay_step_s = 0.02;
  c.optimiser.time_budget_s = 1.0;
  int outside = 0, fallbacks = 0, gas_bound = 0;
  for (Mode mode : {Mode::maximise_rate, Mode::track_target}) {
    c.objective.mode = mode;
    Loop loop(m, paper_point(), c, wall_ns);
    for (int k = 0; k < 30; ++k) {
      loop.set_target(20.0 + 15.0 * k);                        // some out of reach
      const double y = 50.0 + 400.0 * ((k * 37) % 11) / 10.0;  // a plant far off the model
      const Decision d = loop.step(Measurement{k, y, 1.0});
      outside += check_plan(c.envelope, d.plan.delay_s, d.plan.pressure_pa,
                            gas_use_kg_per_s(c.charge, d.plan.delay_s, d.plan.pressure_pa)) !=
                 Violation::none;
      fallbacks += d.fallback;
      gas_bound += d.plan.gas_use_kg_per_s > 0.98 * 0.02;
    }
  }
  std::printf("60 decisions: %d outside the envelope, %d fallbacks, %d at the gas limit\n", outside,
              fallbacks, gas_bound);
  EXPECT_EQ(outside, 0);
  EXPECT_GT(gas_bound, 0);  // the gas limit was reached and held
  // An objective whose every plan is over the gas limit: the repair cannot help, the check
  // refuses, the last plan stands.
  struct Greedy final : Problem {
    ModelObjective& inner;
    explicit Greedy(ModelObjective& o) : inner(o) {}
    Evaluation evaluate(double d, double p) override {
      Evaluation e = inner.evaluate(d, p);
      e.gas_use_kg_per_s = 1.0;
      return e;
    }
  };
  ModelObjective obj(inputs(m, c));
  Greedy greedy(obj);
  Optimiser opt(c.optimiser, c.envelope, c.charge);
  Plan last;
  last.delay_s = 0.05;
  last.pressure_pa = 3.0e5;
  const Decision d = opt.decide(greedy, last, wall_ns);
  std::printf("every plan over the gas limit: fallback %d (%s)\n", d.fallback,
              std::string(reason_text(d.reason)).c_str());
  expect_fallback(d, Reason::outside_envelope, last);
}

TEST(Controller, envelope_check_names_each_violation) {
  const Envelope e{2.0e5, 8.0e5, 0.01, 0.06, 0.05, {0, 1}};
  EXPECT_EQ(check_plan(e, 0.03, 5e5, 0.01), Violation::none);
  EXPECT_EQ(check_plan(e, 0.03, 1.9e5, 0.01), Violation::pressure_below_min);
  EXPECT_EQ(check_plan(e, 0.03, 8.1e5, 0.01), Violation::pressure_above_max);
  EXPECT_EQ(check_plan(e, 0.009, 5e5, 0.01), Violation::delay_below_min);
  EXPECT_EQ(check_plan(e, 0.061, 5e5, 0.01), Violation::delay_above_max);
  EXPECT_EQ(check_plan(e, 0.03, 5e5, 0.051), Violation::gas_use_above_max);
  EXPECT_EQ(check_plan(e, std::nan(""), 5e5, 0.01), Violation::not_finite);
  EXPECT_EQ(check_source(e, 1), Violation::none);
  EXPECT_EQ(check_source(e, 2), Violation::invalid_source);
  EXPECT_EQ(check_source(e, -1), Violation::invalid_source);
}

// The message of the std::invalid_argument a call throws, or "" when it does not throw.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Controller, bad_configurations_are_refused_naming_the_field) {
  const auto with = [](auto edit) {
    ControllerConfig c;
    edit(c);
    return refusal([&] { c.validate(); });
  };
  const std::string inverted =
      with([](ControllerConfig& c) { c.envelope.pressure_min_pa = 9.0e5; });
  const std::string empty = with([](ControllerConfig& c) { c.envelope.delay_max_s = 0.01; });
  const std::string algorithm =
      with([](ControllerConfig& c) { c.optimiser.global_algorithm = "GN_DIRCET_L"; });
  const std::string local =
      with([](ControllerConfig& c) { c.optimiser.local_algorithm = "LD_LBFGS"; });
  const std::string gain = with([](ControllerConfig& c) { c.estimator.gain_max = 0.1; });
  const std::string initial = with([](ControllerConfig& c) { c.initial_pressure_pa = 1e6; });
  const std::string source = with([](ControllerConfig& c) { c.envelope.valid_sources = {40}; });
  for (const std::string* s : {&inverted, &empty, &algorithm, &local, &gain, &initial, &source})
    std::printf("refused: %s\n", s->c_str());
  EXPECT_NE(inverted.find("envelope.pressure_max_pa"), std::string::npos);
  EXPECT_NE(empty.find("envelope.delay_max_s"), std::string::npos);
  EXPECT_NE(algorithm.find("optimiser.global_algorithm: unknown algorithm 'GN_DIRCET_L'"),
            std::string::npos);
  EXPECT_NE(algorithm.find("GN_DIRECT_L, "), std::string::npos);
  EXPECT_NE(local.find("optimiser.local_algorithm"), std::string::npos);
  EXPECT_NE(local.find("LN_BOBYQA"), std::string::npos);
  EXPECT_NE(gain.find("estimator.gain_max"), std::string::npos);
  EXPECT_NE(initial.find("initial_pressure_pa"), std::string::npos);
  EXPECT_NE(source.find("envelope.valid_sources"), std::string::npos);
  // A tray firing a source the envelope does not list, and a gas limit no plan meets.
  const reduced::Model m = model_of("continuum");
  ControllerConfig c;
  c.envelope.valid_sources = {0};
  EXPECT_NE(refusal([&] { Loop(m, paper_point(), c, wall_ns); }).find("envelope.valid_sources"),
            std::string::npos);
  c = ControllerConfig{};
  c.envelope.gas_use_max_kg_per_s = 1e-4;
  c.initial_pressure_pa = 2e5;
  c.initial_delay_s = 0.06;
  EXPECT_NE(refusal([&] {
              Optimiser(c.optimiser, c.envelope, c.charge);
            }).find("envelope.gas_use_max_kg_per_s"),
            std::string::npos);
  EXPECT_NE(refusal([&] { c.validate(); }).find("envelope.gas_use_max_kg_per_s"),
            std::string::npos);
}

TEST(Controller, estimator_ignores_bad_measurements_and_stays_in_range) {
  EstimatorConfig c;
  c.kind = EstimatorKind::gain;
  Estimator est(c, 100.0, Envelope{});
  EXPECT_EQ(est.update({0, std::nan(""), 1.0}, 100.0, 0.03, 5e5), Update::not_finite);
  EXPECT_EQ(est.update({0, 120.0, 1.0}, std::nan(""), 0.03, 5e5), Update::not_finite);
  EXPECT_EQ(est.update({0, 0.0, 1.0}, 100.0, 0.03, 5e5), Update::zero);
  EXPECT_EQ(est.update({0, 120.0, 0.2}, 100.0, 0.03, 5e5), Update::low_quality);
  EXPECT_EQ(est.update({0, 120.0, 1.0}, 0.0, 0.03, 5e5), Update::no_information);
  EXPECT_EQ(est.correction().gain, 1.0);
  EXPECT_EQ(est.ignored(), 5);
  EXPECT_EQ(est.update({0, 1e9, 1.0}, 100.0, 0.03, 5e5), Update::used);
  EXPECT_EQ(est.correction().gain, c.gain_max);
  EXPECT_EQ(est.update({0, -1e9, 1.0}, 100.0, 0.03, 5e5), Update::used);
  EXPECT_EQ(est.correction().gain, c.gain_min);
  for (int k = 0; k < 30; ++k) est.update({k, 130.0, 1.0}, 100.0, 0.03, 5e5);
  std::printf("gain after 30 measurements of a plant 1.3 x the model: %.6f\n",
              est.correction().gain);
  EXPECT_NEAR(est.correction().gain, 1.3, 1e-4);  // the error shrinks as lambda^n
  // With a bias: a plant y = 0.9 r + 20 seen at two operating points.
  c.estimate_bias = true;
  Estimator eb(c, 100.0, Envelope{});
  for (int k = 0; k < 60; ++k) {
    const double r = k % 2 ? 50.0 : 150.0;
    eb.update({k, 0.9 * r + 20.0, 1.0}, r, 0.03, 5e5);
  }
  std::printf("gain %.5f, bias %.4f kg/s/m (plant 0.9, 20)\n", eb.correction().gain,
              eb.correction().bias_kg_per_s_per_m);
  EXPECT_NEAR(eb.correction().gain, 0.9, 1e-3);
  EXPECT_NEAR(eb.correction().bias_kg_per_s_per_m, 20.0, 0.1);
}

}  // namespace
}  // namespace pinblast::controller
