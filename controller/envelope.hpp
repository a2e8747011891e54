// The operating envelope: what a setpoint may ask of the plant. Checked by the controller before a
// plan leaves it and again at the valve; a plan outside it is never returned (docs/controller.md).
//
//   pressure_min_pa <= P <= pressure_max_pa
//   delay_min_s     <= delay <= delay_max_s
//   gas use  G = m_c / delay <= gas_use_max_kg_per_s   (0: no limit), one firing per delay,
//            m_c = P V / (R T) the charge's mass at its pressure (charge.hpp)
//   every source fired is one of valid_sources
#pragma once

#include <string_view>
#include <vector>

namespace pinblast::controller {

struct Envelope {
  double pressure_min_pa = 2.0e5;
  double pressure_max_pa = 8.0e5;
  double delay_min_s = 0.01;
  double delay_max_s = 0.06;
  double gas_use_max_kg_per_s = 0.0;  // 0: no limit
  std::vector<int> valid_sources = {0, 1};

  // Throws std::invalid_argument naming the field: a bound not finite, inverted or empty, a
  // negative gas limit, a source index outside [0, reduced::kMaxSources).
  void validate() const;
};

enum class Violation {
  none,
  not_finite,
  pressure_below_min,
  pressure_above_max,
  delay_below_min,
  delay_above_max,
  gas_use_above_max,
  invalid_source,
};
std::string_view violation_text(Violation v);

// Allocation-free checks (the envelope validated). gas_use_kg_per_s as the plan predicts it.
Violation check_plan(const Envelope& e, double delay_s, double pressure_pa,
                     double gas_use_kg_per_s) noexcept;
Violation check_source(const Envelope& e, int source) noexcept;

}  // namespace pinblast::controller
