#include "controller/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "controller/require.hpp"
#include "reduced/predictor.hpp"

namespace pinblast::controller {

using detail::require;

namespace {

void require_range(double lo, double hi, const std::string& lo_name, const std::string& hi_name) {
  require(std::isfinite(lo), "envelope." + lo_name, "must be finite");
  require(std::isfinite(hi), "envelope." + hi_name, "must be finite");
  require(lo < hi, "envelope." + hi_name,
          "must exceed " + lo_name + " (" + std::to_string(hi) + " <= " + std::to_string(lo) +
              ": bounds inverted or empty)");
}

}  // namespace

void Envelope::validate() const {
  require_range(pressure_min_pa, pressure_max_pa, "pressure_min_pa", "pressure_max_pa");
  require(pressure_min_pa > 0.0, "envelope.pressure_min_pa", "must be positive");
  require_range(delay_min_s, delay_max_s, "delay_min_s", "delay_max_s");
  require(delay_min_s > 0.0, "envelope.delay_min_s", "must be positive");
  require(std::isfinite(gas_use_max_kg_per_s) && gas_use_max_kg_per_s >= 0.0,
          "envelope.gas_use_max_kg_per_s", "must be finite and >= 0 (0: no limit)");
  require(!valid_sources.empty(), "envelope.valid_sources", "must name at least one source");
  for (int s : valid_sources)
    require(s >= 0 && s < reduced::kMaxSources, "envelope.valid_sources",
            "source " + std::to_string(s) + " outside [0, " + std::to_string(reduced::kMaxSources) +
                ")");
}

std::string_view violation_text(Violation v) {
  switch (v) {
    case Violation::none:
      return "inside the envelope";
    case Violation::not_finite:
      return "a value is not finite";
    case Violation::pressure_below_min:
      return "pressure below pressure_min_pa";
    case Violation::pressure_above_max:
      return "pressure above pressure_max_pa";
    case Violation::delay_below_min:
      return "delay below delay_min_s";
    case Violation::delay_above_max:
      return "delay above delay_max_s";
    case Violation::gas_use_above_max:
      return "gas use above gas_use_max_kg_per_s";
    case Violation::invalid_source:
      return "source not in valid_sources";
  }
  return "unknown";
}

Violation check_plan(const Envelope& e, double delay_s, double pressure_pa,
                     double gas_use_kg_per_s) noexcept {
  if (!std::isfinite(delay_s) || !std::isfinite(pressure_pa) || !std::isfinite(gas_use_kg_per_s))
    return Violation::not_finite;
  if (pressure_pa < e.pressure_min_pa) return Violation::pressure_below_min;
  if (pressure_pa > e.pressure_max_pa) return Violation::pressure_above_max;
  if (delay_s < e.delay_min_s) return Violation::delay_below_min;
  if (delay_s > e.delay_max_s) return Violation::delay_above_max;
  if (e.gas_use_max_kg_per_s > 0.0 && gas_use_kg_per_s > e.gas_use_max_kg_per_s)
    return Violation::gas_use_above_max;
  return Violation::none;
}

Violation check_source(const Envelope& e, int source) noexcept {
  return std::find(e.valid_sources.begin(), e.valid_sources.end(), source) == e.valid_sources.end()
             ? Violation::invalid_source
             : Violation::none;
}

}  // namespace pinblast::controller
