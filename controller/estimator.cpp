#include "controller/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "controller/require.hpp"

namespace pinblast::controller {

using detail::require;
using detail::require_in;
using detail::require_non_negative;
using detail::require_positive;

void EstimatorConfig::validate() const {
  require_in(forgetting, 0.0, 1.0, true, "estimator.forgetting");
  require_positive(gain_min, "estimator.gain_min");
  require(std::isfinite(gain_max) && gain_max > gain_min, "estimator.gain_max",
          "must be finite and exceed gain_min (bounds inverted or empty)");
  require(std::isfinite(initial_gain) && initial_gain >= gain_min && initial_gain <= gain_max,
          "estimator.initial_gain", "must lie in [gain_min, gain_max]");
  require_non_negative(bias_max_kg_per_s_per_m, "estimator.bias_max_kg_per_s_per_m");
  require_positive(initial_covariance, "estimator.initial_covariance");
  require(std::isfinite(max_covariance) && max_covariance >= initial_covariance,
          "estimator.max_covariance", "must be finite and >= initial_covariance");
  require_in(min_quality, 0.0, 1.0, false, "estimator.min_quality");
  require_non_negative(min_regressor, "estimator.min_regressor");
  require_positive(slope_min_step, "estimator.slope_min_step");
  require_non_negative(slope_max, "estimator.slope_max");
}

std::string_view update_text(Update u) {
  switch (u) {
    case Update::used:
      return "used";
    case Update::disabled:
      return "estimator disabled";
    case Update::not_finite:
      return "measurement or prediction not finite";
    case Update::low_quality:
      return "quality below min_quality";
    case Update::zero:
      return "zero rate read as a dropout";
    case Update::no_information:
      return "model predicts no transport there";
  }
  return "unknown";
}

Estimator::Estimator(const EstimatorConfig& c, double rate_scale_kg_per_s_per_m,
                     const Envelope& envelope)
    : c_(c),
      s_(rate_scale_kg_per_s_per_m),
      span_delay_s_(envelope.delay_max_s - envelope.delay_min_s),
      span_pressure_pa_(envelope.pressure_max_pa - envelope.pressure_min_pa) {
  c_.validate();
  envelope.validate();
  if (!(std::isfinite(s_) && s_ > 0.0))
    throw std::invalid_argument("objective.rate_scale_kg_per_s_per_m: must be finite and > 0");
  reset();
}

void Estimator::reset() noexcept {
  theta_ = Correction{};
  theta_.gain = c_.initial_gain;
  p_[0][0] = c_.initial_covariance;
  p_[1][1] = c_.estimate_bias ? c_.initial_covariance : 0.0;
  p_[0][1] = p_[1][0] = 0.0;
  used_ = ignored_ = 0;
  have_previous_ = false;
  lambda_[0] = lambda_[1] = 0.0;
}

Update Estimator::update(const Measurement& m, double model_rate, double delay_s,
                         double pressure_pa) noexcept {
  Update why = Update::used;
  if (!c_.enabled)
    why = Update::disabled;
  else if (!std::isfinite(m.rate_kg_per_s_per_m) || !std::isfinite(m.quality) ||
           !std::isfinite(model_rate) || !std::isfinite(delay_s) || !std::isfinite(pressure_pa))
    why = Update::not_finite;
  else if (m.quality < c_.min_quality)
    why = Update::low_quality;
  else if (c_.zero_is_dropout && m.rate_kg_per_s_per_m == 0.0)
    why = Update::zero;
  else if (std::abs(model_rate) / s_ < c_.min_regressor)
    why = Update::no_information;
  if (why != Update::used) {
    ++ignored_;
    return why;
  }
  if (c_.kind == EstimatorKind::gain)
    update_gain(model_rate, m.rate_kg_per_s_per_m);
  else
    update_modifier(model_rate, m.rate_kg_per_s_per_m, delay_s, pressure_pa);
  ++used_;
  return why;
}

void Estimator::update_gain(double model_rate, double rate) noexcept {
  const double phi[2] = {model_rate / s_, c_.estimate_bias ? 1.0 : 0.0};
  const double y = rate / s_;
  double th[2] = {theta_.gain, theta_.bias_kg_per_s_per_m / s_};
  for (auto& row : p_)
    for (double& v : row) v /= c_.forgetting;
  const double pphi[2] = {p_[0][0] * phi[0] + p_[0][1] * phi[1],
                          p_[1][0] * phi[0] + p_[1][1] * phi[1]};
  const double denom = 1.0 + phi[0] * pphi[0] + phi[1] * pphi[1];
  const double k[2] = {pphi[0] / denom, pphi[1] / denom};
  const double innovation = y - (phi[0] * th[0] + phi[1] * th[1]);
  th[0] += k[0] * innovation;
  th[1] += k[1] * innovation;
  // P <- P - k (phi' P), phi' P = pphi' since P is symmetric.
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) p_[i][j] -= k[i] * pphi[j];
  const double trace = p_[0][0] + p_[1][1];
  if (trace > c_.max_covariance)
    for (auto& row : p_)
      for (double& v : row) v *= c_.max_covariance / trace;
  const double b_max = c_.estimate_bias ? c_.bias_max_kg_per_s_per_m / s_ : 0.0;
  theta_.gain = std::clamp(th[0], c_.gain_min, c_.gain_max);
  theta_.bias_kg_per_s_per_m = s_ * std::clamp(th[1], -b_max, b_max);
}

void Estimator::update_modifier(double model_rate, double rate, double delay_s,
                                double pressure_pa) noexcept {
  const double b_max = c_.bias_max_kg_per_s_per_m / s_;
  const double e = std::clamp((rate - c_.initial_gain * model_rate) / s_, -b_max, b_max);
  const double z[2] = {delay_s / span_delay_s_, pressure_pa / span_pressure_pa_};
  // The secant from the base, the plan of the last slope update (or the first measurement):
  // small steps add up until they span slope_min_step.
  const double db[2] = {z[0] - z_base_[0], z[1] - z_base_[1]};
  const double db2 = db[0] * db[0] + db[1] * db[1];
  if (!have_previous_ || db2 >= c_.slope_min_step * c_.slope_min_step) {
    if (have_previous_) {
      const double miss = (e - e_base_) - (lambda_[0] * db[0] + lambda_[1] * db[1]);
      for (int i = 0; i < 2; ++i)
        lambda_[i] = std::clamp(lambda_[i] + miss * db[i] / db2, -c_.slope_max, c_.slope_max);
    }
    z_base_[0] = z[0];
    z_base_[1] = z[1];
    e_base_ = e;
  }
  have_previous_ = true;
  theta_.gain = c_.initial_gain;
  theta_.bias_kg_per_s_per_m = s_ * e;
  theta_.slope_delay = s_ * lambda_[0] / span_delay_s_;
  theta_.slope_pressure = s_ * lambda_[1] / span_pressure_pa_;
  theta_.anchor_delay_s = delay_s;
  theta_.anchor_pressure_pa = pressure_pa;
}

}  // namespace pinblast::controller
