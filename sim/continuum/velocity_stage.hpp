// The Eulerian stage of both phases' velocities, (1.3)-(1.5): mass frozen, each phase's velocity
// advanced over dt by the pressure force -alpha grad P, the solid's by the skeleton stress
// div sigma_f (1.23)-(1.26) and gravity, and both by the drag F = K (V1 - V2) (1.6)-(1.9) and the
// added mass Fm = chi alpha2 rho1 (dV1/dt - dV2/dt) (1.5), the exchange implicit; the skeleton's
// displacement h2 advanced with V2; the gas energy source of the exchange for (1.16).
#pragma once

#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

struct VelocityParams {
  double dt;         // s
  double gravity;    // m/s2, acting along -y
  double chi;        // added-mass coefficient of (1.5); 0: none
  double mu_gas;     // Pa s, the gas's viscosity (drag law)
  double d;          // m, grain diameter
  double rho_grain;  // kg/m3, rho2^0
  // 1/m: the side walls' Coulomb friction per unit of mean compressive stress (wall_friction.hpp);
  // 0: none. Reads the cells' mean stress w.s2.
  double wall_friction;
  // 1/m: the floor's Coulomb friction tan(phi_b) / dy on the bottom row's cells, and per column
  // i the normal stress the floor carries there (Pa); 0 / null: none.
  double floor_friction = 0.0;
  const double* floor_normal = nullptr;
};

// Eulerian stage of both phases in one cell loop. With r the explicit impulses over dt (pressure,
// stress, gravity), m = chi alpha2 rho1 the added mass and M = m + dt K (drag implicit):
//   (rho1 + M) d1 - M d2 = r1 - dt K w,   -M d1 + (rho2 + M) d2 = r2 + dt K w,
// solved exactly; rho1 d1 + rho2 d2 = r1 + r2, so the exchange conserves momentum to round-off.
// With wall friction the solid's new velocity is then braked by the walls' bounded impulse, which
// the gas shares through the same solve (wall_friction.hpp). Reads the face pressures w.pfx, w.pfy
// and the face stresses, w.grain_rows; writes w.u1, w.v1, w.u2, w.v2, w.hx, w.hy, w.src, the
// response coefficients w.d1, w.d2 and the gradients w.gpx, w.gpy (and w.cb).
void velocity_stage(const Grid& g, const VelocityParams& vp, DragLaw law, const GasState& gs,
                    const SolidState& ss, TwoFluidWork& w, int threads);

}  // namespace pinblast
