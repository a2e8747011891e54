// Coulomb friction of the tray's front and back walls on the grains (physics.wall_friction;
// docs/model-continuum.md "Side-wall friction"), Janssen's (1895) wall shear averaged over the
// tray's thickness b: each wall carries tau_w = tan(phi_w) sigma_n against the solid's motion, so
// the solid feels the body force
//   f_w = -(2 tan(phi_w) sigma_n / b) V2 / |V2|,   sigma_n = K p,  p = -sigma_mean, K = 1,
// sigma_mean the in-plane mean effective stress of the cell (w.s2). As Coulomb friction it may stop
// the solid within a step but never reverse it: in the velocity stage's implicit solve the
// friction impulse over dt is the smaller of dt |f_w| and the impulse that brings the solid's new
// velocity to rest, along the new velocity. It vanishes as 1 / b.
#pragma once

#include <algorithm>
#include <cmath>

#include "sim/core/scene.hpp"

namespace pinblast {

// 2 tan(phi_w) K / b, 1/m: the wall shear per unit of the grains' mean compressive stress and of
// volume; 0 without wall friction.
inline double wall_friction_per_stress(const Scene& s) {
  constexpr double kWallPressureRatio = 1.0;  // K: sigma_n / p (docs/model-continuum.md)
  if (!s.physics.wall_friction) return 0.0;
  const double phi = s.layer.wall_friction_angle_deg * 3.14159265358979323846 / 180.0;
  return 2.0 * std::tan(phi) * kWallPressureRatio / s.domain.thickness_m;
}

// The friction impulse (ix, iy) on the solid over the step, per unit volume: limit = dt |f_w|,
// (u, v) the solid's new velocity without it and c its velocity change per unit impulse.
inline void wall_friction_impulse(double limit, double c, double u, double v, double& ix,
                                  double& iy) {
  const double speed = std::sqrt(u * u + v * v);
  const double stop = speed / c;
  const double f = speed > 0.0 ? std::min(limit, stop) / speed : 0.0;
  ix = -f * u;
  iy = -f * v;
}

}  // namespace pinblast
