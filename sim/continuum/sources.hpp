// The sources of the continuum model: charges of compressed gas released in the layer's pores. A
// charge of pressure P and total energy E occupies the pocket volume of its gas's isentropic
// expansion to the ambient p0,
//   E = P V / (gamma - 1) [1 - (p0 / P)^((gamma - 1) / gamma)],
// in the pores of a square footprint at the bottom of the layer; firing it replaces the pore gas
// of the footprint by the charge's (at rest, momentum kept), so (1.1) and (1.16) hold across it.
#pragma once

#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

// The pocket volume of a charge of pressure P and total energy E (above).
double charge_volume(double energy, double pressure, double p0, double gamma);

// A charge in the layer's pores: its square footprint, its gas's material density rho1^0 and
// temperature.
struct Charge {
  double side = 0.0;  // m
  double rho = 0.0;   // kg/m3
  double T = 0.0;     // K
};

// The scene's charge (none: side 0), in the ambient pressure p0.
Charge scene_charge(const Scene& scene, const Grid& g, double p0);

// Replaces the pore gas of the charge's footprint centred at x = xc by the charge and adds the gas
// mass that adds to gas_injected, kg, cell by cell. The caller fills the fictitious cells.
void fire_charge(const Grid& g, const GasProperties& gas, const Charge& charge, double xc,
                 TwoFluidState& s, double& gas_injected);

}  // namespace pinblast
