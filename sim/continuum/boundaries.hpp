// Boundaries of the two-fluid model: one layer of fictitious cells per side and phase. A wall
// mirrors a phase's normal velocity (and the skeleton's normal displacement h2, (1.23)); scalars
// copy. The solid sees the tray's side walls below the layer's surface even where the gas's side is
// open. Two sides are more than a fill:
//   outlet       an open side is a far-field pressure outlet at the ambient state (open_to_ambient)
//   distributor  gas blown in through the bottom at a given superficial velocity and temperature,
//                rising over a ramp from 0, while the solid sees a wall
// The stress stage reads the packing continued linearly behind walls (stress_packing), so that a
// layer in equilibrium with gravity, (1.4) with div sigma_f = rho2 g, is so in its wall cells too.
#pragma once

#include <optional>
#include <vector>

#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

// Boundary behaviour of each side per phase, resolved once from the scene: for the solid the
// left and right sides are impenetrable below the layer's surface and open above it.
struct TwoFluidBoundaries {
  Boundaries gas;
  std::optional<double> inflow_superficial;  // bottom distributor
  double inflow_ramp = 0.0;                  // s: the distributor's rise from 0
  double inflow_T = 293.0;
  std::vector<double> gas_left_sign, gas_right_sign;      // per row j: -1 wall, +1 open
  std::vector<double> solid_left_sign, solid_right_sign;  // per row j: -1 wall, +1 open
  double solid_bottom_sign = -1.0, solid_top_sign = 1.0;
};

TwoFluidBoundaries two_fluid_boundaries(const Grid& g, const Scene& scene);

// The distributor's superficial velocity at time t (its ramp, then the scene's); b has one.
double distributor_inflow(const TwoFluidBoundaries& b, double t);

// Zero-gradient fill of a scalar on every side.
void fill_scalar(const Grid& g, Field& f);
// The gas's velocity pair; with a distributor its fictitious bottom cells take the interstitial
// inflow velocity `inflow` / alpha1 of the bottom cell (alpha2: the solid fraction).
void fill_gas_velocity(const Grid& g, const TwoFluidBoundaries& b, const Field& alpha2,
                       double inflow, Field& u, Field& v);
// The solid's velocity pair, or its displacement pair.
void fill_solid_velocity(const Grid& g, const TwoFluidBoundaries& b, Field& u, Field& v);
// The solid fraction: copied behind walls, none beyond an open side.
void fill_solid_volume(const Grid& g, const TwoFluidBoundaries& b, Field& alpha);
// The packing the stress stage reads: alpha, continued linearly behind walls where packed.
// limited (physics.friction): the continuation's step inner - next is at most next - packed, so
// that it fades out continuously as the next cell loosens to `packed` (unlimited, a thin sheet
// of 0.61 on 0.352 continues to 0.87 behind the wall, beyond the densest packing, and the wall
// face pushes the sheet off at MPa).
void stress_packing(const Grid& g, const TwoFluidBoundaries& b, double packed, const Field& alpha,
                    Field& a2s, bool limited = false);
// Open sides at the ambient pressure p_ref (and density rho_ambient where gas enters).
void open_to_ambient(const Grid& g, const TwoFluidBoundaries& b, double gamma, double p_ref,
                     double rho_ambient, TwoFluidState& s);
// Every fictitious cell of the state; `inflow` the distributor's superficial velocity now.
void apply_two_fluid_boundaries(const Grid& g, const TwoFluidBoundaries& b,
                                const GasProperties& gas, double p_ref, double rho_ambient,
                                double inflow, TwoFluidState& s);

}  // namespace pinblast
