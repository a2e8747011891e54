// Calibration files: the reduced model's coefficients with their provenance, as YAML.
#pragma once

#include <stdexcept>
#include <string>

#include "reduced/calibration.hpp"

namespace pinblast::reduced {

// A calibration file that cannot be used: FILE:LINE:COL: key: why (exit 2).
class CalibrationFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string emit_calibration(const Calibration& c);
// Every key known and in range, the model version this pinblast's; throws CalibrationFileError.
Calibration parse_calibration(const std::string& text, const std::string& file);
Calibration load_calibration(const std::string& path);

}  // namespace pinblast::reduced
