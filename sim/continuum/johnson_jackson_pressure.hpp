// The frictional pressure of touching grains looser than the poured packing: the Johnson-Jackson
// form (Johnson & Jackson 1987, J. Fluid Mech. 176, 67-93, eq. (2.16)), as Srivastava &
// Sundaresan (2003, Powder Technol. 129, 72-85) use it and OpenFOAM's twoPhaseEulerFoam ships it
// (frictionalStressModel JohnsonJacksonSchaeffer, frictionalPressure):
//   p_f(a) = Fr (a - a_min)^n / (a_max - a)^p     for a > a_min, 0 below,
// a_max the densest packing of spheres (kDensestPacking), n = 2, p = 5 (Johnson & Jackson). Fr is
// given as the pressure at the poured packing a_ref, p_f(a_ref) = p_poured:
//   Fr = p_poured (a_max - a_ref)^p / (a_ref - a_min)^n,
// and above a_ref p_f stays p_poured: there the seed's Hooke skeleton (1.23)-(1.26) is the stiff
// branch, and the mean compressive stress is the larger of the two (docs/model-continuum.md
// "Friction": why p_poured is of the order of one grain layer's weight, and not Johnson-Jackson's
// Fr = 0.05 Pa for glass beads, which would put 18 kPa on the poured layer).
#pragma once

#include <algorithm>
#include <cmath>

#include "sim/core/scene.hpp"

namespace pinblast {

struct FrictionalPressure {
  double a_min = 0.0;  // loosest touching packing
  double a_ref = 0.0;  // poured packing: p_f is constant above it
  double a_max = 0.0;  // densest packing, where the Johnson-Jackson form diverges
  double fr = 0.0;     // Pa
  double n = 2.0, p = 5.0;
};

inline FrictionalPressure make_frictional_pressure(const LayerSpec& l, double a_max) {
  FrictionalPressure c;
  c.a_min = l.frictional_packing_min;
  c.a_ref = 1.0 - l.porosity;
  c.a_max = a_max;
  c.n = l.frictional_exponent_n;
  c.p = l.frictional_exponent_p;
  c.fr =
      l.frictional_pressure_pa * std::pow(a_max - c.a_ref, c.p) / std::pow(c.a_ref - c.a_min, c.n);
  return c;
}

// Whether the exponents are Johnson & Jackson's n = 2, p = 5, which frictional_pressure<true>
// evaluates by multiplications (chosen once per run).
inline bool johnson_jackson_exponents(const FrictionalPressure& c) {
  return c.n == 2.0 && c.p == 5.0;
}

// p_f at solid fraction a, Pa (compressive positive). Integer: n = 2, p = 5
// (johnson_jackson_exponents), without pow.
template <bool Integer>
inline double frictional_pressure(const FrictionalPressure& c, double a) {
  const double x = std::min(a, c.a_ref);
  const double up = x - c.a_min, down = c.a_max - x;
  double f;
  if constexpr (Integer) {
    const double d2 = down * down;
    f = c.fr * (up * up) / (d2 * d2 * down);
  } else {
    f = c.fr * std::pow(up, c.n) / std::pow(down, c.p);
  }
  return x > c.a_min ? f : 0.0;
}

}  // namespace pinblast
