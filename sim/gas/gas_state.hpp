// State of the carrier gas on the grid and the ideal-gas closure.
//
//   P = (gamma - 1) rho (E - |V|^2 / 2),   a = sqrt(gamma P / rho),   T = P / (rho R)
//
// (seed: the equation of state below the Euler equations of section 2, and (1.15)). E is the specific
// total energy; rho is the density of the gas per unit volume of the cell (for a pure gas the
// material density; alpha_gas = 1).
#pragma once

#include <cmath>

#include "sim/core/grid.hpp"

namespace pinblast {

struct GasState {
  Field rho;  // kg/m3
  Field u;    // m/s, x
  Field v;    // m/s, y
  Field E;    // J/kg, specific total energy
  Field p;    // Pa, derived from the others after every step

  explicit GasState(const Grid& g)
      : rho(g.make_field()), u(g.make_field()), v(g.make_field()), E(g.make_field()),
        p(g.make_field()) {}
};

inline double ideal_gas_pressure(double gamma, double rho, double E, double u, double v) {
  return (gamma - 1.0) * rho * (E - 0.5 * (u * u + v * v));
}

inline double ideal_gas_total_energy(double gamma, double rho, double p, double u, double v) {
  return p / ((gamma - 1.0) * rho) + 0.5 * (u * u + v * v);
}

inline double sound_speed(double gamma, double rho, double p) { return std::sqrt(gamma * p / rho); }

}  // namespace pinblast
