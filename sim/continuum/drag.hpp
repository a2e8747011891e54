// Interphase friction (the seed's (1.6)-(1.10)), as the coefficient K of F = K (V1 - V2), the force
// per unit volume of the mixture that the gas exerts on the grains.
//
// Per particle (1.10): F_p = C pi a^2 rho1^0 w^2 / 2; n = alpha2 / (4/3 pi a^3) particles per unit
// volume give n F_p = (3 alpha2 / (4 d)) C rho1^0 |w| w, d = 2a, w the interstitial slip.
// With the dense law (1.8) this is exactly Ergun's pressure gradient (docs/model-continuum.md): the
// whole force of the stream on the grains per unit volume, buoyancy included. The two-fluid
// momentum equations carry the buoyancy -alpha2 grad P separately, so the friction is
// F = alpha1 n F_p; then a fixed bed gives grad P = Ergun exactly.
//   dense (1.8), Re:            K = 150 alpha2^2 mu / (alpha1 d^2) + 1.75 alpha2 rho1^0 |w| / d
//   dilute (1.6), Re* of (1.9): K = alpha1 (3 alpha2 / (4 d)) rho1^0 |w| C1(Re*)
//   blend (1.7) in 0.08 < alpha2 < 0.45, linear in alpha2.
// Written so that |w| -> 0 is regular (Stokes limit) and alpha2 -> 0 gives K -> 0.
#pragma once

#include <algorithm>
#include <cmath>

#include "sim/core/scene.hpp"

namespace pinblast {

struct DragInputs {
  double alpha2;
  double rho_gas;  // rho1^0, material density of the gas
  double slip;     // |w|
  double mu;       // gas viscosity
  double d;        // grain diameter
};

// Dense regime (1.8) with Re (not Re*: Ergun's law already holds the concentration dependence).
inline double drag_dense(const DragInputs& in) {
  const double a1 = 1.0 - in.alpha2;
  return 150.0 * in.alpha2 * in.alpha2 * in.mu / (a1 * in.d * in.d) +
         1.75 * in.alpha2 * in.rho_gas * in.slip / in.d;
}

// Dilute regime (1.6) with the restricted-motion Reynolds number Re* = alpha1 Re / (1 - b
// alpha2^(2/3)), given cb = cbrt(alpha2^2).
inline double drag_dilute(const DragInputs& in, double cb) {
  constexpr double b = 1.16;
  const double a1 = 1.0 - in.alpha2;
  const double f = a1 / (1.0 - b * cb);  // Re* / Re
  // C1 |w| rho d / mu expanded so that no term divides by |w|.
  const double nu_eff = in.mu / (in.d * in.rho_gas * f);  // |w| / Re*
  const double c_w = 24.0 * nu_eff + 4.4 * std::sqrt(nu_eff * in.slip) + 0.42 * in.slip;  // C1 |w|
  return a1 * 0.75 * in.alpha2 / in.d * in.rho_gas * c_w;
}
inline double drag_dilute(const DragInputs& in) {
  return drag_dilute(in, std::cbrt(in.alpha2 * in.alpha2));
}

// Whether the law reads the dilute regime, and so cbrt(alpha2^2), at this alpha2.
template <DragLaw Law>
inline bool drag_needs_dilute(double alpha2) {
  return Law != DragLaw::ergun && alpha2 < 0.45;
}

template <DragLaw Law>
inline double drag_coefficient(const DragInputs& in) {
  if constexpr (Law == DragLaw::ergun) {
    return drag_dense(in);
  } else {
    if (in.alpha2 >= 0.45) return drag_dense(in);
    if (in.alpha2 <= 0.08) return drag_dilute(in);
    return ((in.alpha2 - 0.08) * drag_dense(in) + (0.45 - in.alpha2) * drag_dilute(in)) / 0.37;
  }
}

// The same coefficient without branches, for loops over many cells: both regimes are formed and
// the law's one selected, cb = cbrt(alpha2^2) where drag_needs_dilute (any value elsewhere).
template <DragLaw Law>
inline double drag_coefficient_select(const DragInputs& in, double cb) {
  const double dense = drag_dense(in);
  if constexpr (Law == DragLaw::ergun) {
    return dense;
  } else {
    const double dilute = drag_dilute(in, cb);
    const double blend = ((in.alpha2 - 0.08) * dense + (0.45 - in.alpha2) * dilute) / 0.37;
    return in.alpha2 >= 0.45 ? dense : in.alpha2 <= 0.08 ? dilute : blend;
  }
}

}  // namespace pinblast
