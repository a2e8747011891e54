#include "controller/loop.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace pinblast::controller {

void ControllerConfig::validate() const {
  envelope.validate();
  charge.validate();
  objective.validate();
  optimiser.validate();
  estimator.validate();
  validate_gas_limit(envelope, charge);
  if (check_plan(envelope, initial_delay_s, initial_pressure_pa,
                 gas_use_kg_per_s(charge, initial_delay_s, initial_pressure_pa)) != Violation::none)
    throw std::invalid_argument(
        "initial_delay_s, initial_pressure_pa: the initial plan lies outside the envelope (" +
        std::string(violation_text(
            check_plan(envelope, initial_delay_s, initial_pressure_pa,
                       gas_use_kg_per_s(charge, initial_delay_s, initial_pressure_pa)))) +
        ")");
}

namespace {

ObjectiveInputs inputs_of(const reduced::Model& model, const reduced::Operating& tray_point,
                          const ControllerConfig& c) {
  c.validate();
  ObjectiveInputs in;
  in.model = &model;
  in.tray_point = tray_point;
  in.charge = c.charge;
  in.envelope = c.envelope;
  in.config = c.objective;
  return in;
}

}  // namespace

Loop::Loop(const reduced::Model& model, const reduced::Operating& tray_point,
           const ControllerConfig& config, Clock clock)
    : config_(config),
      clock_(std::move(clock)),
      objective_(inputs_of(model, tray_point, config)),
      estimator_(config.estimator, config.objective.rate_scale_kg_per_s_per_m, config.envelope),
      optimiser_(config.optimiser, config.envelope, config.charge) {
  if (!clock_) throw std::invalid_argument("clock: none given");
  optimiser_.measure(objective_, clock_);
  objective_.set_correction(estimator_.correction());
  const Evaluation e = objective_.evaluate(config.initial_delay_s, config.initial_pressure_pa);
  plan_.delay_s = config.initial_delay_s;
  plan_.pressure_pa = config.initial_pressure_pa;
  plan_.energy_j = e.energy_j;
  plan_.predicted_rate_kg_per_s_per_m = e.rate_kg_per_s_per_m;
  plan_.model_rate_kg_per_s_per_m = e.model_rate_kg_per_s_per_m;
  plan_.gas_use_kg_per_s = e.gas_use_kg_per_s;
}

Decision Loop::step(const std::optional<Measurement>& m) noexcept {
  if (m) {
    // The model's rate at the pulses measured: as fired where the plant says, else the plan.
    double delay = plan_.delay_s, pressure = plan_.pressure_pa;
    double model_rate = plan_.model_rate_kg_per_s_per_m;
    if (m->delay_s > 0.0 && m->pressure_pa > 0.0 && std::isfinite(m->delay_s) &&
        std::isfinite(m->pressure_pa)) {
      delay = m->delay_s;
      pressure = m->pressure_pa;
      model_rate = objective_.evaluate(delay, pressure).model_rate_kg_per_s_per_m;
    }
    last_update_ = estimator_.update(*m, model_rate, delay, pressure);
  }
  objective_.set_correction(estimator_.correction());
  objective_.set_reference(plan_.delay_s, plan_.pressure_pa);
  Decision d = optimiser_.decide(objective_, plan_, clock_);
  // The optimiser checks its plan; this is the loop's own guard on what leaves it.
  if (check_plan(config_.envelope, d.plan.delay_s, d.plan.pressure_pa, d.plan.gas_use_kg_per_s) !=
      Violation::none) {
    d.plan = plan_;
    d.fallback = true;
    d.reason = Reason::outside_envelope;
  }
  plan_ = d.plan;
  return d;
}

}  // namespace pinblast::controller
