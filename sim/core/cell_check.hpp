// The stability guard of every solver: which values of a new state are usable. NaN fails every
// comparison, so the same tests catch non-finite values. The final stages evaluate the predicate
// branch-free in their cell loops; the failure report classifies the first bad cell with the same
// tests, so the two never disagree.
#pragma once

#include <cmath>

namespace pinblast {

inline constexpr double kHuge = 1e300;  // beyond it a value counts as overflowed

inline bool positive_finite(double x) { return x > 0.0 && x < kHuge; }
inline bool finite_velocity(double u, double v) { return std::abs(u) + std::abs(v) < kHuge; }
// A solid volume fraction in [0, 1), allowing the round-off of a cell emptied by its fluxes.
inline bool solid_fraction_ok(double alpha2) { return alpha2 > -1e-12 && alpha2 < 1.0; }

// A gas cell: bulk density and pressure positive and finite, velocity finite.
inline bool gas_cell_ok(double rho, double u, double v, double p) {
  return positive_finite(rho) && positive_finite(p) && finite_velocity(u, v);
}

// A cell of a mixture: its gas, its solid fraction and the solid's velocity.
inline bool mixture_cell_ok(double alpha2, double rho1, double u1, double v1, double p, double u2,
                            double v2) {
  return gas_cell_ok(rho1, u1, v1, p) && solid_fraction_ok(alpha2) && finite_velocity(u2, v2);
}

// The first of the gas's tests a cell fails: the field's name and its value (false: none fails).
inline bool gas_cell_fault(double rho, double u, double v, double p, const char*& field,
                           double& value) {
  if (!positive_finite(rho)) {
    field = "rho_gas";
    value = rho;
  } else if (!finite_velocity(u, v)) {
    const bool u_bad = !(std::abs(u) < kHuge);
    field = u_bad ? "u_gas" : "v_gas";
    value = u_bad ? u : v;
  } else if (!positive_finite(p)) {
    field = "p_gas";  // P <= 0 with rho > 0 is a negative internal energy
    value = p;
  }
  return field != nullptr;
}

// The first of a mixture cell's tests it fails, the solid fraction first (a bad fraction makes the
// gas's material density meaningless); rho_gas reports the material density rho1 / alpha1.
inline bool mixture_cell_fault(double alpha2, double rho1, double u1, double v1, double p,
                               double u2, double v2, const char*& field, double& value) {
  if (!solid_fraction_ok(alpha2)) {
    field = "alpha_solid";
    value = alpha2;
  } else if (!positive_finite(rho1)) {
    field = "rho_gas";
    value = rho1 / (1.0 - alpha2);
  } else if (!finite_velocity(u1, v1)) {
    field = "u_gas";
    value = u1;
  } else if (!finite_velocity(u2, v2)) {
    field = "u_solid";
    value = u2;
  } else if (!positive_finite(p)) {
    field = "p_gas";
    value = p;
  }
  return field != nullptr;
}

}  // namespace pinblast
