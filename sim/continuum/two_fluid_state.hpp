// State and scratch of the two-fluid continuum model (two_fluid.hpp), alpha1 + alpha2 = 1: the
// gas of the mixture is a GasState whose rho is the bulk density alpha1 rho1^0 (1.1); the solid
// carries alpha2 (1.2), V2, the skeleton displacement h2 of (1.23) and the grain temperature T2.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "sim/core/grid.hpp"
#include "sim/gas/gas_state.hpp"

namespace pinblast {

// Gas of the mixture: GasState with rho the bulk density alpha1 rho1^0; the solid alongside.
struct SolidState {
  Field alpha;   // alpha2
  Field u, v;    // V2
  Field hx, hy;  // skeleton displacement h2
  Field T;       // grain temperature T2
  explicit SolidState(const Grid& g)
      : alpha(g.make_field()),
        u(g.make_field()),
        v(g.make_field()),
        hx(g.make_field()),
        hy(g.make_field()),
        T(g.make_field()) {}
};

struct TwoFluidState {
  GasState gas;
  SolidState solid;
  explicit TwoFluidState(const Grid& g) : gas(g), solid(g) {}
};

struct TwoFluidWork {
  Field u1, v1, E1;      // gas Eulerian-stage values
  Field u2, v2, hx, hy;  // solid Eulerian-stage values
  Field src;             // gas energy source of the velocity stage, J/m3 over dt
  Field d1, gpx, gpy;    // gas velocity response to a pressure gradient (s m3/kg), central grad P
  Field d2, s2;          // solid velocity response to a stress gradient; cell mean stress
  Field a2s;             // packing the stress reads: alpha2, continued linearly into walls
  Field uf2, vf2;        // solid face velocities (x faces, y faces) of the Lagrangian stage
  Field pfx, pfy;        // gas pressure on x faces and y faces
  Field uf1, vf1;        // gas face fluxes as superficial velocities alpha1 V1 (x faces, y faces)
  Field ui1, vi1;        // the same over the donor cell's porosity: the transport's velocity
  Field cb;              // cbrt(alpha2^2) of the cells the dilute drag law reads
  std::vector<unsigned char> grain_rows;  // per row j: 1 where a cell of it holds grains
  std::vector<unsigned char> row_bad;     // per row j: 1 where the final stage found a bad cell
  std::vector<double> row_speed;          // per row j: the fastest signal of the new state
  Field sxx_x, sxy_x;                     // effective stress on x faces (face i+1/2 at cell i)
  Field rep;                              // cell stress beyond the densest packing
  Field sxy_y, syy_y;                     // effective stress on y faces
  Field fa_x, fa_y;                       // solid volume fluxes
  std::array<Field, 5> fs_x, fs_y;        // solid carried fluxes: u2, v2, hx, hy, T2
  Field fm_x, fm_y;                       // gas mass fluxes
  std::array<Field, 3> fg_x, fg_y;        // gas carried fluxes: u1, v1, E1
  explicit TwoFluidWork(const Grid& g);
};

// Below this solid fraction a cell holds no grains: its solid velocity follows the gas.
inline constexpr double kNoGrains = 1e-9;

// |(x, y)| without std::hypot's overflow guard, which costs more than the rest of a drag law.
inline double norm(double x, double y) { return std::sqrt(x * x + y * y); }

}  // namespace pinblast
