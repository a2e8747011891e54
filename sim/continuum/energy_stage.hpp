// The Eulerian stage of the gas energy (1.16): mass frozen, rho1 E1 advanced over dt by the
// pressure work -div(alpha1 P V1) on the gas's face fluxes, the pore-volume work -P d(alpha1)/dt,
// and the source of the velocity stage (-F.V2 - Fm.V1: drag and added mass).
#pragma once

#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/row_loops.hpp"

namespace pinblast {

// Eulerian stage of the gas energy: rho1 E1~ = rho1 E1 - dt div(alpha1 P V1~) + P dAlpha2 + src,
// dAlpha2 = inflow(k) the solid volume fraction the step moves into cell k (-P d(alpha1)/dt dt):
// the continuum's Lagrangian fluxes, or the particles' new deposit less the old.
template <class PoreInflow>
void gas_energy_stage(const Grid& g, const GasState& gs, double dt, TwoFluidWork& w,
                      PoreInflow&& inflow, int threads) {
  const int sy = g.nx + 2;
  const double cx = dt / g.dx, cy = dt / g.dy;
  const double *P = gs.p.data(), *r1 = gs.rho.data(), *E = gs.E.data();
  const double *uf = w.uf1.data(), *vf = w.vf1.data(), *src = w.src.data();
  const double *pfx = w.pfx.data(), *pfy = w.pfy.data();
  double* Et = w.E1.data();
  for_rows(g, threads, [&](int j) {
#pragma omp simd
    for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) {
      const double wr = pfx[k] * uf[k];
      const double wl = pfx[k - 1] * uf[k - 1];
      const double wt = pfy[k] * vf[k];
      const double wb = pfy[k - sy] * vf[k - sy];
      const double work = -(cx * (wr - wl) + cy * (wt - wb)) + P[k] * inflow(k);
      Et[k] = E[k] + (work + src[k]) / r1[k];
    }
  });
}

}  // namespace pinblast
