// Online correction of the reduced model from measured transport rates (docs/controller.md).
//
// The plant's rate is modelled as y = g r + b, r the model's rate at the plan in effect when y was
// measured. theta = (g, b) (b only with estimate_bias) is fitted by recursive least squares with
// exponential forgetting lambda, on rates divided by the rate scale s (phi = (r / s, 1),
// y' = y / s):
//   P <- P / lambda;   k = P phi / (1 + phi' P phi);   theta <- theta + k (y' - phi' theta);
//   P <- (I - k phi') P
// then g is clipped to [gain_min, gain_max], b to [-bias_max, bias_max], and trace(P) to
// max_covariance (no wind-up while the regressor carries no information). A measurement is
// ignored (and counted) when it is not finite, of quality below min_quality, exactly zero with
// zero_is_dropout (a sensor that lost the flow reads 0), or when |r| / s < min_regressor (a model
// that predicts no transport says nothing about the gain).
#pragma once

#include <cstdint>
#include <string_view>

#include "controller/objective.hpp"

namespace pinblast::controller {

struct EstimatorConfig {
  bool enabled = true;
  double forgetting = 0.7;  // lambda in (0, 1]
  double initial_gain = 1.0;
  double gain_min = 0.2;
  double gain_max = 5.0;
  bool estimate_bias = false;
  double bias_max_kg_per_s_per_m = 50.0;
  double initial_covariance = 100.0;  // of the scaled parameters
  double max_covariance = 1.0e4;
  double min_quality = 0.5;  // measurements below are ignored
  bool zero_is_dropout = true;
  double min_regressor = 1.0e-3;  // |r| / s below: no information
  void validate() const;          // std::invalid_argument naming the field
};

struct Measurement {
  std::int64_t time_ns = 0;  // plant clock
  double rate_kg_per_s_per_m = 0.0;
  double quality = 1.0;  // 0 (useless) .. 1
};

enum class Update { used, disabled, not_finite, low_quality, zero, no_information };
std::string_view update_text(Update u);

class Estimator {
 public:
  // rate_scale: s above (the objective's rate scale).
  Estimator(const EstimatorConfig& c, double rate_scale_kg_per_s_per_m);
  // model_rate: the model's (uncorrected) rate at the plan that produced the measurement.
  Update update(const Measurement& m, double model_rate_kg_per_s_per_m) noexcept;
  Correction correction() const noexcept { return theta_; }
  void reset() noexcept;
  long used() const { return used_; }
  long ignored() const { return ignored_; }

 private:
  EstimatorConfig c_;
  double s_;
  Correction theta_;
  double p_[2][2] = {{0, 0}, {0, 0}};
  long used_ = 0, ignored_ = 0;
};

}  // namespace pinblast::controller
