// The sources of the continuum model: charges of compressed gas released in the layer's pores. A
// charge of pressure P and total energy E occupies the pocket volume of its gas's isentropic
// expansion to the ambient p0,
//   E = P V / (gamma - 1) [1 - (p0 / P)^((gamma - 1) / gamma)],
// in the pores of a footprint at the bottom of the layer, centred on the source: a square of side
// sqrt(V / (porosity thickness)) where it fits under the layer's surface, else as high as the
// layer and V / (porosity thickness height) wide. Firing it replaces the pore gas of exactly V of
// the cells' own pores (rows filled from the bottom, so its height follows the layer's compaction)
// by the charge's (at rest, momentum kept), so (1.1) and (1.16) hold across it and the firing adds
// (P / (R T) - p0 / (R T0)) V of gas and (P - p0) V / (gamma - 1) of energy whatever the layer.
#pragma once

#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

// The pocket volume of a charge of pressure P and total energy E (above).
double charge_volume(double energy, double pressure, double p0, double gamma);

// The rectangle at the bottom of the layer, centred on a source, whose pores (at the layer's
// porosity) hold a charge's volume: a square while it fits under the layer's surface, else as
// high as the layer and wider. The solver fills exactly the charge's volume of the cells' own
// pores, so the height it fills may differ from this by the layer's compaction.
struct ChargeFootprint {
  double width_m = 0.0, height_m = 0.0;
};
ChargeFootprint charge_footprint(const Scene& scene);

// A charge in the layer's pores: its gas volume, its footprint's width, its gas's material density
// rho1^0 and temperature.
struct Charge {
  double volume = 0.0;  // m3
  double width = 0.0;   // m
  double rho = 0.0;     // kg/m3
  double T = 0.0;       // K
};

// The scene's charge (none: volume 0).
Charge scene_charge(const Scene& scene);

// Replaces the pore gas of the charge's footprint centred at x = xc by the charge and adds the gas
// mass that adds to gas_injected, kg, cell by cell. The caller fills the fictitious cells. Throws
// std::invalid_argument for a footprint across a wall (the scene's validation refuses it).
void fire_charge(const Grid& g, const GasProperties& gas, const Charge& charge, double xc,
                 TwoFluidState& s, double& gas_injected);

}  // namespace pinblast
