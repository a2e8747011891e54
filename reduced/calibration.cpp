#include "reduced/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pinblast::reduced {

namespace {

double spacing_of(const Operating& op) {
  if (op.sources < 2) return 0.0;
  std::array<double, kMaxSources> xs{};
  std::copy(op.x_m.begin(), op.x_m.begin() + op.sources, xs.begin());
  std::sort(xs.begin(), xs.begin() + op.sources);
  return xs[1] - xs[0];
}

}  // namespace

std::string_view objective_name(Objective o) {
  return o == Objective::relative ? "relative" : "absolute";
}

bool objective_named(std::string_view name, Objective& out) {
  for (Objective o : {Objective::relative, Objective::absolute}) {
    if (name == objective_name(o)) {
      out = o;
      return true;
    }
  }
  return false;
}

bool inside_box(const Box& box, const Operating& op) {
  const auto in = [](const double (&r)[2], double v) {
    const double tol = 1e-6 * std::max(std::abs(r[0]), std::abs(r[1]));
    return v >= r[0] - tol && v <= r[1] + tol;
  };
  return in(box.delay_s, op.delay_s) && in(box.pressure_pa, op.pressure_pa) &&
         in(box.energy_j, op.energy_j) && in(box.layer_height_m, op.layer_height_m) &&
         (op.sources < 2 || in(box.spacing_m, spacing_of(op)));
}

std::string outside_box(const Box& box, const Operating& op) {
  std::ostringstream why;
  const auto test = [&](const char* name, const double (&range)[2], double v) {
    // A parameter the calibration held fixed is taken at that value (to a millionth of it).
    const double margin = std::max(kBoxMargin * (range[1] - range[0]),
                                   1e-6 * std::max(std::abs(range[0]), std::abs(range[1])));
    if (v < range[0] - margin || v > range[1] + margin) {
      if (why.tellp() > 0) why << "; ";
      why << name << " = " << v << " lies outside [" << range[0] - margin << ", "
          << range[1] + margin << "] (the calibration's [" << range[0] << ", " << range[1]
          << "] widened by " << kBoxMargin << " of its width on either side)";
    }
  };
  test("delay_s", box.delay_s, op.delay_s);
  test("pressure_pa", box.pressure_pa, op.pressure_pa);
  test("energy_j", box.energy_j, op.energy_j);
  test("layer_height_m", box.layer_height_m, op.layer_height_m);
  if (op.sources >= 2) test("spacing_m", box.spacing_m, spacing_of(op));
  return why.str();
}

}  // namespace pinblast::reduced
