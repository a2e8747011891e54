// The final stage of the two-fluid model: the new values of both phases in every cell from the
// frozen ones and the Lagrangian stage's face fluxes, (1.1), (1.2) and the momenta of (1.3),
// (1.4), the energy of (1.16), the pressure from the equation of state (1.15) in the pore fraction
// alpha1, and the state checked (cell_check.hpp). Two forms:
//   final_stage      the continuum's, with the heat exchange (1.17)-(1.22) and the new state's
//                    fastest signal in the same loop over rows (two named row kernels)
//   gas_final_stage  the gas alone in the pore volume a moved solid (the particles) leaves
#pragma once

#include <array>

#include "sim/continuum/heat_exchange.hpp"
#include "sim/continuum/lagrange_stage.hpp"
#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/kernels.hpp"

namespace pinblast {

// The gas of cell k at the end of a step: the cell's bulk density, momentum and total energy plus
// the net inflow of the Lagrangian stage's fluxes, its velocity and specific total energy, and the
// pressure (1.15) in the pore fraction a1. Both final stages (continuum and moved solid) use it.
struct GasCellEnd {
  double r1, U1, V1, E1, P;
};

// The arrays it reads, as plain pointers: a vector loop that reached them through the containers
// would load each pointer again in every lane. A loop takes a local copy.
struct GasEndInputs {
  const double *rho, *u, *v, *E, *fm_x, *fm_y;
  std::array<const double*, 3> fg_x, fg_y;
};

inline GasEndInputs gas_end_inputs(const GasState& gs, const TwoFluidWork& w) {
  return {gs.rho.data(),
          w.u1.data(),
          w.v1.data(),
          w.E1.data(),
          w.fm_x.data(),
          w.fm_y.data(),
          {w.fg_x[0].data(), w.fg_x[1].data(), w.fg_x[2].data()},
          {w.fg_y[0].data(), w.fg_y[1].data(), w.fg_y[2].data()}};
}

inline GasCellEnd gas_cell_end(const GasEndInputs& in, int k, int sy, double gm1, double a1) {
  const double r1o = in.rho[k];
  const double r1 = r1o + net_inflow(in.fm_x, in.fm_y, k, sy);
  const double m1u = r1o * in.u[k] + net_inflow(in.fg_x[0], in.fg_y[0], k, sy);
  const double m1v = r1o * in.v[k] + net_inflow(in.fg_x[1], in.fg_y[1], k, sy);
  const double m1e = r1o * in.E[k] + net_inflow(in.fg_x[2], in.fg_y[2], k, sy);
  const double U1 = m1u / r1, V1 = m1v / r1;
  return {r1, U1, V1, m1e / r1, gm1 * (m1e - 0.5 * (m1u * U1 + m1v * V1)) / a1};
}

// The continuum's final stage in the cells first..last of one row (stride sy): writes the new
// state and returns 1 if a cell of the row is bad. A cell without grains keeps its displacement
// (strains formed across a free surface see no jump) and the reference temperature T0; the solid
// carries h2 only with track_h and T2 only with track_T (the slot layout of lagrange_stage.hpp).
struct MixtureEndParm {
  double gm1;  // gamma - 1
  double T0;   // K
  bool track_h, track_T;
};

int mixture_end_row(const MixtureEndParm& mp, const TwoFluidState& s, const TwoFluidWork& w,
                    const GasEndInputs& gas_in, int first, int last, int sy, TwoFluidState& next);

// The continuum's final stage, then in each cell the heat exchange over dt (heat: its constants;
// null: none), and each row's fastest signal into w.row_speed (gamma, cs: signal_speed). Returns
// false if a cell is bad (then next is garbage and s untouched).
bool final_stage(const Grid& g, const MixtureEndParm& mp, const HeatParm* heat, double dt,
                 double gamma, double cs, const TwoFluidState& s, TwoFluidWork& w,
                 TwoFluidState& next, int threads);

// The gas's final stage in the pore volume 1 - next.solid.alpha of a solid already moved (its
// velocity in next.solid checked with it). Returns false if a cell is bad.
bool gas_final_stage(const Grid& g, double gm1, const TwoFluidState& s, TwoFluidWork& w,
                     TwoFluidState& next, int threads);

}  // namespace pinblast
