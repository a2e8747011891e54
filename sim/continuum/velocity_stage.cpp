#include "sim/continuum/velocity_stage.hpp"

#include <cmath>

#include "sim/continuum/drag.hpp"
#include "sim/continuum/wall_friction.hpp"
#include "sim/core/row_loops.hpp"

namespace pinblast {

namespace {

template <DragLaw Law, bool WallFriction>
void velocity_stage_impl(const Grid& g, const VelocityParams& vp, const GasState& gs,
                         const SolidState& ss, TwoFluidWork& w, int threads) {
  const int sy = g.nx + 2;
  const double dt = vp.dt, idx = 1.0 / g.dx, idy = 1.0 / g.dy;
  const double *r1p = gs.rho.data(), *u1 = gs.u.data(), *v1 = gs.v.data();
  const double *a2p = ss.alpha.data(), *u2 = ss.u.data(), *v2 = ss.v.data();
  const double *hx = ss.hx.data(), *hy = ss.hy.data();
  const double *sxx_x = w.sxx_x.data(), *sxy_x = w.sxy_x.data();
  const double *sxy_y = w.sxy_y.data(), *syy_y = w.syy_y.data();
  double *u1t = w.u1.data(), *v1t = w.v1.data(), *u2t = w.u2.data(), *v2t = w.v2.data();
  double *hxt = w.hx.data(), *hyt = w.hy.data(), *src = w.src.data();
  double *d1p = w.d1.data(), *gpxp = w.gpx.data(), *gpyp = w.gpy.data(), *d2p = w.d2.data();
  const double *pfx = w.pfx.data(), *pfy = w.pfy.data();
  double* cbp = w.cb.data();
  const double* s2 = w.s2.data();
  const double wall = vp.wall_friction;
  const unsigned char* grains = w.grain_rows.data();
  for_each_row_balanced(
      1, g.ny, threads, [grains](int j) { return grains[j] != 0; },
      [&](int j) {
        const int row = j * sy;
        if (!grains[j]) {  // a row without grains: the gas alone, the solid velocity following it
#pragma omp simd
          for (int k = row + 1; k <= row + g.nx; ++k) {
            const double a2 = a2p[k], a1 = 1.0 - a2;
            const double r1 = r1p[k];
            const double gpx = (pfx[k] - pfx[k - 1]) * idx;
            const double gpy = (pfy[k] - pfy[k - sy]) * idy;
            gpxp[k] = gpx;
            gpyp[k] = gpy;
            const double u_gas = u1[k] - dt * a1 * gpx / r1;
            const double v_gas = v1[k] - dt * a1 * gpy / r1;
            d1p[k] = dt * a1 / r1;
            d2p[k] = 0.0;
            u1t[k] = u_gas;
            v1t[k] = v_gas;
            u2t[k] = u_gas;
            v2t[k] = v_gas;
            hxt[k] = hx[k];
            hyt[k] = hy[k];
            src[k] = 0.0;
          }
          return;
        }
        const double* fn = vp.floor_normal;
        // The cube roots of the dilute drag law first, only where it is read, so that the cell loop
        // below has no calls and runs on vectors.
        if constexpr (Law != DragLaw::ergun) {
          for (int k = row + 1; k <= row + g.nx; ++k) {
            const double a2 = a2p[k];
            cbp[k] = a2 >= kNoGrains && drag_needs_dilute<Law>(a2) ? std::cbrt(a2 * a2) : 0.0;
          }
        }
        // Every cell forms both branches (no grains: the gas alone, the solid velocity following
        // the gas; grains: the coupled solve) and keeps its own. Floor: the row on the floor, whose
        // cells the floor's friction brakes (a loop of its own, so that the other rows keep theirs
        // lean).
        auto cells = [&]<bool Floor>() {
#pragma omp simd
          for (int k = row + 1; k <= row + g.nx; ++k) {
            const double a2 = a2p[k], a1 = 1.0 - a2;
            const double r1 = r1p[k], r2 = a2 * vp.rho_grain;
            const double gpx = (pfx[k] - pfx[k - 1]) * idx;
            const double gpy = (pfy[k] - pfy[k - sy]) * idy;
            gpxp[k] = gpx;
            gpyp[k] = gpy;
            const bool empty = a2 < kNoGrains;
            const double d1_gas = dt * a1 / r1;
            const double u_gas = u1[k] - dt * a1 * gpx / r1;
            const double v_gas = v1[k] - dt * a1 * gpy / r1;

            const double dsx = (sxx_x[k] - sxx_x[k - 1]) * idx + (sxy_y[k] - sxy_y[k - sy]) * idy;
            const double dsy = (sxy_x[k] - sxy_x[k - 1]) * idx + (syy_y[k] - syy_y[k - sy]) * idy;
            const double wx = u1[k] - u2[k], wy = v1[k] - v2[k];
            const double cb = Law == DragLaw::ergun ? 0.0 : cbp[k];
            const double K =
                drag_coefficient_select<Law>({a2, r1 / a1, norm(wx, wy), vp.mu_gas, vp.d}, cb);
            const double m = vp.chi * a2 * r1;
            const double M = m + dt * K;
            const double det = r1 * r2 + M * (r1 + r2);
            const double r1x = -dt * (a1 * gpx + K * wx), r1y = -dt * (a1 * gpy + K * wy);
            const double r2x = dt * (-a2 * gpx + dsx + K * wx);
            const double r2y = dt * (-a2 * gpy + dsy + K * wy - r2 * vp.gravity);
            double d1x = ((r2 + M) * r1x + M * r2x) / det, d1y = ((r2 + M) * r1y + M * r2y) / det;
            double d2x = (M * r1x + (r1 + M) * r2x) / det, d2y = (M * r1y + (r1 + M) * r2y) / det;
            if constexpr (WallFriction) {
              // The side walls' impulse on the solid, shared with the gas as any force on the solid
              // is.
              double ix, iy;
              wall_friction_impulse(dt * wall * std::max(0.0, -s2[k]), (r1 + M) / det, u2[k] + d2x,
                                    v2[k] + d2y, ix, iy);
              d1x += M * ix / det;
              d1y += M * iy / det;
              d2x += (r1 + M) * ix / det;
              d2y += (r1 + M) * iy / det;
            }
            if constexpr (Floor) {
              // The floor's, along it.
              double fx, fy;
              wall_friction_impulse(dt * vp.floor_friction * fn[k - row], (r1 + M) / det,
                                    u2[k] + d2x, 0.0, fx, fy);
              d1x += M * fx / det;
              d2x += (r1 + M) * fx / det;
            }
            // The gas velocity's response to a unit pressure gradient acting on both phases.
            const double d1 = dt * ((r2 + M) * a1 + M * a2) / det;
            const double U1 = u1[k] + d1x, V1 = v1[k] + d1y, U2 = u2[k] + d2x, V2 = v2[k] + d2y;
            // Gas energy over dt from drag (-F.V2) and added mass (-Fm.V1), with midpoint
            // velocities; the gas then gains exactly the dissipation F.w as internal energy.
            const double Fx = K * (U1 - U2), Fy = K * (V1 - V2);
            const double Fmx = m * (d1x - d2x), Fmy = m * (d1y - d2y);  // Fm dt
            const double q = -dt * 0.5 * (Fx * (u2[k] + U2) + Fy * (v2[k] + V2)) -
                             0.5 * (Fmx * (u1[k] + U1) + Fmy * (v1[k] + V1));
            d1p[k] = empty ? d1_gas : d1;
            d2p[k] = empty ? 0.0 : dt * (r1 + M) / det;
            u1t[k] = empty ? u_gas : U1;
            v1t[k] = empty ? v_gas : V1;
            u2t[k] = empty ? u_gas : U2;
            v2t[k] = empty ? v_gas : V2;
            hxt[k] = empty ? hx[k] : hx[k] + dt * U2;
            hyt[k] = empty ? hy[k] : hy[k] + dt * V2;
            src[k] = empty ? 0.0 : q;
          }
        };
        if (j == 1 && fn) {
          cells.template operator()<true>();
        } else {
          cells.template operator()<false>();
        }
      });
}

}  // namespace

void velocity_stage(const Grid& g, const VelocityParams& vp, DragLaw law, const GasState& gs,
                    const SolidState& ss, TwoFluidWork& w, int threads) {
  auto run = [&]<DragLaw Law>() {
    if (vp.wall_friction > 0.0) {
      velocity_stage_impl<Law, true>(g, vp, gs, ss, w, threads);
    } else {
      velocity_stage_impl<Law, false>(g, vp, gs, ss, w, threads);
    }
  };
  if (law == DragLaw::ergun) {
    run.template operator()<DragLaw::ergun>();
  } else {
    run.template operator()<DragLaw::seed>();
  }
}

}  // namespace pinblast
