// The control loop: one step per control cycle (docs/controller.md).
//
//   step(measurement or none):
//     1. estimate   the measured rate against the model's rate at the plan in effect
//                   updates the correction (estimator.hpp)
//     2. correct    the objective uses the corrected prediction
//     3. optimise   NLopt within the envelope and the rate limits, on the time budget
//                   (optimiser.hpp), falling back to the last good plan
//     4. check      the plan against the envelope once more; a plan outside is never returned
// The clock is injected (plant time in ns), so tests run on simulated time. Everything is made at
// construction: a step allocates nothing.
#pragma once

#include <optional>

#include "controller/estimator.hpp"
#include "controller/objective.hpp"
#include "controller/optimiser.hpp"

namespace pinblast::controller {

struct ControllerConfig {
  Envelope envelope;
  Charge charge;
  ObjectiveConfig objective;
  OptimiserConfig optimiser;
  EstimatorConfig estimator;
  // The plant's setpoint before the first decision (inside the envelope): where the first rate
  // limit is centred and what a first failure falls back to.
  double initial_delay_s = 0.03;
  double initial_pressure_pa = 5.0e5;
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class Loop {
 public:
  // The model must outlive the loop. tray_point: the tray's operating point (sources, layer);
  // its delay, pressure and energy are the controller's. Measures the time per prediction on
  // `clock` for the evaluation cap (optimiser.hpp). Throws std::invalid_argument.
  Loop(const reduced::Model& model, const reduced::Operating& tray_point,
       const ControllerConfig& config, Clock clock);

  Decision step(const std::optional<Measurement>& m) noexcept;

  void set_mode(Mode m) noexcept { objective_.set_mode(m); }
  void set_target(double rate_kg_per_s_per_m) { objective_.set_target(rate_kg_per_s_per_m); }
  const Plan& plan() const { return plan_; }
  const Estimator& estimator() const { return estimator_; }
  const Optimiser& optimiser() const { return optimiser_; }
  Optimiser& optimiser() { return optimiser_; }
  Update last_update() const { return last_update_; }

 private:
  ControllerConfig config_;
  Clock clock_;
  ModelObjective objective_;
  Estimator estimator_;
  Optimiser optimiser_;
  Plan plan_;
  Update last_update_ = Update::used;
};

}  // namespace pinblast::controller
