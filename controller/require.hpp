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

// The field checks the envelope, the estimator, the objective and the optimiser share.
inline void require_positive(double v, std::string_view field) {
  require(positive(v), field, "must be finite and > 0");
}
inline void require_non_negative(double v, std::string_view field) {
  require(std::isfinite(v) && v >= 0.0, field, "must be finite and >= 0");
}
// v in [lo, hi], or (lo, hi] with lo_open: "must lie in (0, 1]".
inline void require_in(double v, double lo, double hi, bool lo_open, std::string_view field) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    auto text = [](double x) {
      std::string t = std::to_string(x);
      t.erase(t.find_last_not_of('0') + 1);
      if (t.back() == '.') t.pop_back();
      return t;
    };
    require(false, field,
            "must lie in " + std::string(lo_open ? "(" : "[") + text(lo) + ", " + text(hi) + "]");
  }
}

}  // namespace pinblast::controller::detail
