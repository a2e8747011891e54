#include "controller/objective.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "controller/require.hpp"
#include "sim/core/scene.hpp"

namespace pinblast::controller {

using detail::positive;
using detail::require;
using detail::require_non_negative;
using detail::require_positive;

void Charge::validate() const {
  require_positive(chamber_volume_m3, "charge.chamber_volume_m3");
  require_positive(gas_constant_j_per_kg_k, "charge.gas_constant_j_per_kg_k");
  require_positive(temperature_k, "charge.temperature_k");
}

void ObjectiveConfig::validate() const {
  require_positive(target_rate_kg_per_s_per_m, "objective.target_rate_kg_per_s_per_m");
  require_positive(rate_scale_kg_per_s_per_m, "objective.rate_scale_kg_per_s_per_m");
  require_non_negative(gas_weight, "objective.gas_weight");
  require_positive(penalty_weight, "objective.penalty_weight");
  require_non_negative(move_weight, "objective.move_weight");
}

double charge_energy_j(const Charge& c, double pressure_pa, double ambient_pa, double gamma) {
  return chamber_energy_j(c.chamber_volume_m3, pressure_pa, ambient_pa, gamma);
}

double charge_mass_kg(const Charge& c, double pressure_pa) {
  return pressure_pa * c.chamber_volume_m3 / (c.gas_constant_j_per_kg_k * c.temperature_k);
}

double gas_use_kg_per_s(const Charge& c, double delay_s, double pressure_pa) {
  return charge_mass_kg(c, pressure_pa) / delay_s;
}

void validate_gas_limit(const Envelope& e, const Charge& c) {
  require(e.gas_use_max_kg_per_s == 0.0 ||
              gas_use_kg_per_s(c, e.delay_max_s, e.pressure_min_pa) <= e.gas_use_max_kg_per_s,
          "envelope.gas_use_max_kg_per_s",
          "below the gas use at pressure_min_pa and delay_max_s: no plan is allowed");
}

double reference_gas_use(const ObjectiveInputs& in) {
  if (in.envelope.gas_use_max_kg_per_s > 0.0) return in.envelope.gas_use_max_kg_per_s;
  return gas_use_kg_per_s(in.charge, in.envelope.delay_min_s, in.envelope.pressure_max_pa);
}

Evaluation evaluate(const ObjectiveInputs& in, double delay_s, double pressure_pa,
                    reduced::Operating& op, reduced::Workspace& ws) noexcept {
  Evaluation e;
  const reduced::Tray& tray = in.model->tray();
  op.delay_s = delay_s;
  op.pressure_pa = pressure_pa;
  e.energy_j = charge_energy_j(in.charge, pressure_pa, tray.ambient_pa, tray.gamma);
  op.energy_j = e.energy_j;
  reduced::Prediction p;
  e.status = in.model->predict(op, ws, p);
  e.gas_use_kg_per_s = gas_use_kg_per_s(in.charge, delay_s, pressure_pa);
  if (e.status != reduced::Status::ok && e.status != reduced::Status::not_settled) {
    e.cost = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  e.model_rate_kg_per_s_per_m = p.transport_rate_kg_per_s_per_m;
  const Correction& k = in.correction;
  e.rate_kg_per_s_per_m = k.gain * e.model_rate_kg_per_s_per_m + k.bias_kg_per_s_per_m +
                          k.slope_delay * (delay_s - k.anchor_delay_s) +
                          k.slope_pressure * (pressure_pa - k.anchor_pressure_pa);
  const ObjectiveConfig& c = in.config;
  const double g_max = in.envelope.gas_use_max_kg_per_s;
  const double penalty =
      g_max > 0.0 ? c.penalty_weight * std::max(0.0, e.gas_use_kg_per_s / g_max - 1.0) : 0.0;
  if (c.mode == Mode::maximise_rate) {
    e.cost = -e.rate_kg_per_s_per_m / c.rate_scale_kg_per_s_per_m + penalty;
  } else {
    const double err =
        (e.rate_kg_per_s_per_m - c.target_rate_kg_per_s_per_m) / c.target_rate_kg_per_s_per_m;
    e.cost = err * err + c.gas_weight * e.gas_use_kg_per_s / reference_gas_use(in) + penalty;
  }
  if (c.move_weight > 0.0) {
    const double dd =
        (delay_s - in.reference_delay_s) / (in.envelope.delay_max_s - in.envelope.delay_min_s);
    const double dp = (pressure_pa - in.reference_pressure_pa) /
                      (in.envelope.pressure_max_pa - in.envelope.pressure_min_pa);
    e.cost += c.move_weight * (dd * dd + dp * dp);
  }
  return e;
}

ModelObjective::ModelObjective(const ObjectiveInputs& in)
    : in_(in), op_(in.tray_point), ws_(in.model ? in.model->settings().cells : 1) {
  require(in.model != nullptr, "objective", "no reduced model");
  in.charge.validate();
  in.envelope.validate();
  in.config.validate();
  require(in.tray_point.sources >= 2 && in.tray_point.sources <= reduced::kMaxSources,
          "tray.sources",
          "the transport rate needs 2 to " + std::to_string(reduced::kMaxSources) +
              " sources, got " + std::to_string(in.tray_point.sources));
  require(in.tray_point.cycles == 1, "tray.cycles",
          "the transport rate is defined for one pulse sequence (cycles 1)");
  for (int s = 0; s < in.tray_point.sources; ++s)
    require(check_source(in.envelope, s) == Violation::none, "envelope.valid_sources",
            "the tray fires source " + std::to_string(s) + ", which is not listed");
}

Evaluation ModelObjective::evaluate(double delay_s, double pressure_pa) {
  return controller::evaluate(in_, delay_s, pressure_pa, op_, ws_);
}

void ModelObjective::set_target(double rate_kg_per_s_per_m) {
  if (!positive(rate_kg_per_s_per_m))
    throw std::invalid_argument("objective.target_rate_kg_per_s_per_m: must be finite and > 0");
  in_.config.target_rate_kg_per_s_per_m = rate_kg_per_s_per_m;
}

}  // namespace pinblast::controller
