// The configuration checks every controller struct's validate() shares.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

namespace pinblast::controller::detail {

// Throws std::invalid_argument("FIELD: WHY") unless ok; builds no string when ok.
inline void require(bool ok, std::string_view field, std::string_view why) {
  if (!ok) throw std::invalid_argument(std::string(field) + ": " + std::string(why));
}

inline bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace pinblast::controller::detail
