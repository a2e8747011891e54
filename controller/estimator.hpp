// Online correction of the reduced model from measured transport rates (docs/controller.md).
// Two kinds, chosen once by `kind`:
//
// gain. The plant's rate is modelled as y = g r + b, r the model's rate at the plan in effect when y was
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
//
// modifier (modifier adaptation, Marchetti, Chachuat & Bonvin 2009): the model's error
// e(u) = y - g0 r(u) (g0 = initial_gain) is corrected to first order about the plan u_k of the
// latest measurement, so the corrected model meets the plant there in value and, as far as the
// plans visited tell, in slope; a gain alone cannot follow a model whose slope has the other sign
// (the continuum's calibration falls with the pressure where the particles' rises):
//   r_c(u) = g0 r(u) + e_k + lambda . (z(u) - z_k),   z = (delay / span_delay, P / span_P)
//   lambda <- lambda + (de - lambda . dz) dz / |dz|^2     (Broyden's secant update)
// with dz = z_k - z_b, de = (e_k - e_b) / s from the base b, the plan of the last update (or the
// first measurement), applied once |dz| >= slope_min_step: a smaller difference leaves the noise
// to speak, and small steps add up until they span it. Each component of lambda is clipped to
// +-slope_max rate scales per span, e_k to +-bias_max_kg_per_s_per_m. The same measurements are
// ignored as for the gain.
#pragma once

#include <cstdint>
#include <string_view>

#include "controller/objective.hpp"

namespace pinblast::controller {

enum class EstimatorKind { gain, modifier };

struct EstimatorConfig {
  bool enabled = true;
  EstimatorKind kind = EstimatorKind::modifier;
  double forgetting = 0.7;  // lambda in (0, 1]
  double initial_gain = 1.0;
  double gain_min = 0.2;
  double gain_max = 5.0;
  bool estimate_bias = false;
  double bias_max_kg_per_s_per_m = 1000.0;
  double initial_covariance = 100.0;  // of the scaled parameters
  double max_covariance = 1.0e4;
  double min_quality = 0.5;  // measurements below are ignored
  bool zero_is_dropout = true;
  double min_regressor = 1.0e-3;  // |r| / s below: no information
  double slope_min_step = 0.02;   // modifier: |dz| below, in spans, no slope update
  double slope_max = 20.0;        // modifier: |lambda| per component, rate scales per span
  void validate() const;          // std::invalid_argument naming the field
};

struct Measurement {
  std::int64_t time_ns = 0;  // plant clock
  double rate_kg_per_s_per_m = 0.0;
  double quality = 1.0;  // 0 (useless) .. 1
  // The pulses measured, as the plant fired them (a regulator still settling delivers another
  // pressure than the plan's); 0: not known, the plan in effect is taken.
  double delay_s = 0.0;
  double pressure_pa = 0.0;
};

enum class Update { used, disabled, not_finite, low_quality, zero, no_information };
std::string_view update_text(Update u);

class Estimator {
 public:
  // rate_scale: s above (the objective's rate scale); the envelope's spans scale the plans.
  Estimator(const EstimatorConfig& c, double rate_scale_kg_per_s_per_m, const Envelope& envelope);
  // model_rate: the model's (uncorrected) rate at the plan (delay, pressure) that produced the
  // measurement.
  Update update(const Measurement& m, double model_rate_kg_per_s_per_m, double delay_s,
                double pressure_pa) noexcept;
  Correction correction() const noexcept { return theta_; }
  void reset() noexcept;
  long used() const { return used_; }
  long ignored() const { return ignored_; }

 private:
  void update_gain(double model_rate, double y) noexcept;
  void update_modifier(double model_rate, double y, double delay_s, double pressure_pa) noexcept;

  EstimatorConfig c_;
  double s_;
  double span_delay_s_, span_pressure_pa_;
  Correction theta_;
  // modifier: the base's scaled plan and error (where the slopes were last updated), lambda.
  bool have_previous_ = false;
  double z_base_[2] = {0, 0};
  double e_base_ = 0.0;
  double lambda_[2] = {0, 0};
  double p_[2][2] = {{0, 0}, {0, 0}};
  long used_ = 0, ignored_ = 0;
};

}  // namespace pinblast::controller
