// The controller's objective: a pure function of the decision (delay, pressure) given the reduced
// model, the tray's operating point, the charge chamber, the envelope, the mode and the online
// correction. docs/controller.md derives it.
//
// The chamber's volume V is fixed, so the charge's energy follows its pressure (the gas expanding
// adiabatically from P to the ambient p0, sim/core/scene.hpp):
//   E(P) = P V / (gamma - 1) [1 - (p0 / P)^((gamma - 1) / gamma)]
// Its mass, an ideal gas at the chamber's temperature T, and the gas used per second with one
// firing every delay (the cadence the transport rate r = mass per pulse pair / delay assumes):
//   m_c(P) = P V / (R T),      G(delay, P) = m_c(P) / delay
// The corrected rate is r_c = gain r_model + bias (+ the modifier's slopes, estimator.hpp). The cost, minimised:
//   (a) maximise_rate:  J = -r_c / s + w_p max(0, G / G_max - 1)
//   (b) track_target:   J = ((r_c - r*) / r*)^2 + w_g G / G_ref + w_p max(0, G / G_max - 1)
// both plus a move term w_m [((delay - delay_0) / span_delay)^2 + ((P - P_0) / span_P)^2] from
// the plan in effect (delay_0, P_0) over the envelope's spans: among the plans that meet the
// target it picks the nearest, where the correction was measured (0 in steady state).
// with s the rate scale, r* the target, G_ref = G_max or, without a gas limit, the envelope's
// largest gas use G(delay_min, P_max); the penalty term is absent without a gas limit. Pressure
// and delay limits are the optimiser's bounds; the gas limit is this exact (linear) penalty and a
// repair of the final plan (optimiser.hpp), since BOBYQA takes no nonlinear constraints.
#pragma once

#include "controller/envelope.hpp"
#include "reduced/predictor.hpp"

namespace pinblast::controller {

// The charge chamber: what fixes the energy and the gas of a firing at a pressure.
struct Charge {
  double chamber_volume_m3 = 8.7e-5;  // the paper's 40 J at 5 bar
  double gas_constant_j_per_kg_k = 287.0;
  double temperature_k = 293.0;
  void validate() const;  // std::invalid_argument naming the field
};

double charge_energy_j(const Charge& c, double pressure_pa, double ambient_pa, double gamma);
double charge_mass_kg(const Charge& c, double pressure_pa);
double gas_use_kg_per_s(const Charge& c, double delay_s, double pressure_pa);
// Throws std::invalid_argument (envelope.gas_use_max_kg_per_s) when the gas limit admits no plan:
// not even the envelope's least gas use, G(delay_max, P_min).
void validate_gas_limit(const Envelope& e, const Charge& c);

enum class Mode { maximise_rate, track_target };

struct ObjectiveConfig {
  Mode mode = Mode::track_target;
  double target_rate_kg_per_s_per_m = 100.0;  // r*, track_target only; > 0
  double rate_scale_kg_per_s_per_m = 100.0;   // s
  double gas_weight = 1.0e-3;                 // w_g
  double penalty_weight = 100.0;              // w_p
  double move_weight = 1.0;                   // w_m
  void validate() const;
};

// The online correction of the model (estimator.hpp): r_c = gain r + bias
//   + slope_delay (delay - anchor_delay_s) + slope_pressure (P - anchor_pressure_pa).
// The slopes are zero unless the estimator is a modifier (estimator.hpp).
struct Correction {
  double gain = 1.0;
  double bias_kg_per_s_per_m = 0.0;
  double slope_delay = 0.0;     // kg/s/m per s
  double slope_pressure = 0.0;  // kg/s/m per Pa
  double anchor_delay_s = 0.0;
  double anchor_pressure_pa = 0.0;
};

struct Evaluation {
  double cost = 0.0;
  double rate_kg_per_s_per_m = 0.0;        // corrected
  double model_rate_kg_per_s_per_m = 0.0;  // as the model predicts it
  double gas_use_kg_per_s = 0.0;
  double energy_j = 0.0;
  reduced::Status status = reduced::Status::ok;
};

// Everything the cost depends on besides the decision.
struct ObjectiveInputs {
  const reduced::Model* model = nullptr;
  reduced::Operating tray_point;  // sources, layer, cycles; delay, pressure, energy overwritten
  Charge charge;
  Envelope envelope;
  ObjectiveConfig config;
  Correction correction;
  double reference_delay_s = 0.03;  // the plan in effect, for the move term
  double reference_pressure_pa = 5.0e5;
};

// The largest gas use the envelope allows, G(delay_min, P_max), or G_max where it is set.
double reference_gas_use(const ObjectiveInputs& in);

// The cost at (delay, pressure); NaN cost where the model cannot predict (status not ok or
// not_settled). `op` is scratch (a copy of in.tray_point), `ws` the model's workspace. No
// allocation, no exception.
Evaluation evaluate(const ObjectiveInputs& in, double delay_s, double pressure_pa,
                    reduced::Operating& op, reduced::Workspace& ws) noexcept;

// What the optimiser minimises: the objective above, or in tests one that fails.
class Problem {
 public:
  virtual ~Problem() = default;
  virtual Evaluation evaluate(double delay_s, double pressure_pa) = 0;
};

// The objective over one model, with its own scratch: one per thread.
class ModelObjective final : public Problem {
 public:
  // Throws std::invalid_argument: no model, fewer than two sources, cycles != 1 (the rate is
  // defined for one pulse sequence), a source outside the envelope's valid_sources, bad fields.
  explicit ModelObjective(const ObjectiveInputs& in);
  Evaluation evaluate(double delay_s, double pressure_pa) override;
  void set_correction(const Correction& c) { in_.correction = c; }
  void set_mode(Mode m) { in_.config.mode = m; }
  void set_target(double rate_kg_per_s_per_m);  // throws std::invalid_argument unless > 0
  void set_reference(double delay_s, double pressure_pa) {
    in_.reference_delay_s = delay_s;
    in_.reference_pressure_pa = pressure_pa;
  }
  const ObjectiveInputs& inputs() const { return in_; }

 private:
  ObjectiveInputs in_;
  reduced::Operating op_;
  reduced::Workspace ws_;
};

}  // namespace pinblast::controller
