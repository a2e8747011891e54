// The Lagrangian stage of both phases, (1.1) and (1.2): the amount of each phase crossing every
// face in dt from the donor cell (optionally with its minmod-limited slope, kernels.hpp), carrying
// the donor's Eulerian-stage values:
//   solid_fluxes  alpha2 on the solid's face velocities, carrying V2 and, where the physics that
//                 reads them is on, h2 (1.23) and T2 (1.17)
//   gas_fluxes    rho1 on the gas's interstitial face velocities, carrying V1 and E1
#pragma once

#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

// The slots of the solid's carried fluxes w.fs_x, w.fs_y: 0-1 V2, then h2 (track_h), then T2.
inline int solid_temperature_slot(bool track_h) { return track_h ? 4 : 2; }

// Writes w.fa_x, w.fa_y and the carried fluxes w.fs_x, w.fs_y.
void solid_fluxes(const Grid& g, const SolidState& ss, double dt, FaceInterpolation interp,
                  bool track_h, bool track_T, TwoFluidWork& w, int threads);

// Writes w.fm_x, w.fm_y and the carried fluxes w.fg_x, w.fg_y.
void gas_fluxes(const Grid& g, const GasState& gs, double dt, FaceInterpolation interp,
                TwoFluidWork& w, int threads);

}  // namespace pinblast
