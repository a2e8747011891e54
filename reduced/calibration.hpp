// A calibration: the reduced model's coefficients, the settings they were fitted with, where they
// come from and how well they do. Read and written as YAML (calibration_file.cpp); made by
// `pinblast calibrate` (calibrate.cpp).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "reduced/predictor.hpp"

namespace pinblast::reduced {

// Errors of the settled (or read) transported mass against a full model, kg/m.
struct Errors {
  int points = 0;
  double median_relative = 0.0;  // |predicted - full| / max(|full|, kRelativeFloor max |full|)
  double max_relative = 0.0;
  double rmse_kg_per_m = 0.0;
  double max_abs_kg_per_m = 0.0;
};

// A relative error is taken against a tenth of the set's largest |full| where the full value is
// smaller: near a transport of zero (a charge that cannot lift its crater) it would be unbounded.
inline constexpr double kRelativeFloor = 0.1;

// The box of operating parameters the calibration's runs span.
struct Box {
  double delay_s[2] = {0, 0};
  double pressure_pa[2] = {0, 0};
  double energy_j[2] = {0, 0};
  double layer_height_m[2] = {0, 0};
  double spacing_m[2] = {0, 0};  // between the first two sources to fire
};

// What a fit minimises over the training runs: the root mean square of the relative error (as
// `score` defines it, the targets' measure) or of the error in kg/m. Its name in calibration
// files and on the command line ("relative", "absolute"), and back: false for any other name.
enum class Objective { relative, absolute };
std::string_view objective_name(Objective o);
bool objective_named(std::string_view name, Objective& out);

struct Calibration {
  int model_version = kModelVersion;
  std::string code_version;
  std::string source_model;  // continuum | particles
  std::string campaign_hash;  // the design hashes of the campaigns it was fitted on
  std::string target;         // what was fitted: "settled" or "read 0.12 s after the last firing"
  Objective objective = Objective::absolute;  // what the fit minimised (a file without it: kg/m)
  double plausibility_weight = 0.0;  // the fit's penalty above the layer (FitOptions); 0: none
  Tray tray;
  Settings settings;
  Coefficients coefficients;
  Box box;
  Errors training, cross_validation, holdout;
  int folds = 0;
};

// How far outside its box a prediction is still given: each parameter may lie up to this
// fraction of its box's width beyond it (docs/reduced-model.md "Outside the box"); one the
// calibration held fixed only at that value.
inline constexpr double kBoxMargin = 0.5;
// Empty when op lies within the box's margin, else which parameter lies how far out.
std::string outside_box(const Box& box, const Operating& op);
// Within the box itself (to a millionth of each bound).
bool inside_box(const Box& box, const Operating& op);

// The plausibility bound of a pair's transport: the mass of the poured layer between the first
// two sources, kg per metre of width (no more can cross the plane between them).
inline double layer_between_sources_kg_per_m(const Tray& tray, const Operating& op) {
  const double spacing = op.x_m[1] > op.x_m[0] ? op.x_m[1] - op.x_m[0] : op.x_m[0] - op.x_m[1];
  return tray.grain_density_kg_m3 * (1.0 - tray.porosity) * op.layer_height_m * spacing;
}

}  // namespace pinblast::reduced
