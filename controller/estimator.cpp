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

Estimator::Estimator(const EstimatorConfig& c, double rate_scale_kg_per_s_per_m)
    : c_(c), s_(rate_scale_kg_per_s_per_m) {
  c_.validate();
  if (!(std::isfinite(s_) && s_ > 0.0))
    throw std::invalid_argument("objective.rate_scale_kg_per_s_per_m: must be finite and > 0");
  reset();
}

void Estimator::reset() noexcept {
  theta_ = Correction{c_.initial_gain, 0.0};
  p_[0][0] = c_.initial_covariance;
  p_[1][1] = c_.estimate_bias ? c_.initial_covariance : 0.0;
  p_[0][1] = p_[1][0] = 0.0;
  used_ = ignored_ = 0;
}

Update Estimator::update(const Measurement& m, double model_rate) noexcept {
  Update why = Update::used;
  if (!c_.enabled)
    why = Update::disabled;
  else if (!std::isfinite(m.rate_kg_per_s_per_m) || !std::isfinite(m.quality) ||
           !std::isfinite(model_rate))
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
  const double phi[2] = {model_rate / s_, c_.estimate_bias ? 1.0 : 0.0};
  const double y = m.rate_kg_per_s_per_m / s_;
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
  ++used_;
  return why;
}

}  // namespace pinblast::controller
