// Scenes of the gas verification problems, built in code so each test states its whole setup and
// does not depend on scene files or their parser.
#pragma once

#include <vector>

#include "sim/core/scene.hpp"

namespace pinblast::verification {

// A state given by density and pressure. The scene's background default is given by temperature,
// and a state must carry exactly one of the two, so T_k is cleared explicitly.
inline GasStateSpec gas_rho_p(double rho, double p, double u = 0.0, double v = 0.0) {
  GasStateSpec s;
  s.T_k.reset();
  s.rho_kg_m3 = rho;
  s.p_pa = p;
  s.u_m_s = u;
  s.v_m_s = v;
  return s;
}

inline Region region(double x0, double y0, double x1, double y1, const GasStateSpec& gas) {
  Region r;
  r.box_m = {x0, y0, x1, y1};
  r.gas = gas;
  return r;
}

inline Boundaries all_walls() {
  Boundaries b;
  b.left.kind = b.right.kind = b.bottom.kind = b.top.kind = BoundaryKind::wall;
  return b;
}

// Common to every problem here: a pure ideal gas, gamma 1.4, unit thickness so that per-area and
// per-volume numbers coincide, no files written.
inline Scene gas_scene() {
  Scene s;
  s.model = Model::gas;
  s.gas.gamma = 1.4;
  s.domain.thickness_m = 1.0;
  s.output.fields = false;
  s.numerics = Numerics{};
  return s;
}

enum class Axis { x, y };

constexpr double kSodEnd = 0.2;

// Sod's shock tube on [0, 1] along the chosen axis, one cell across: rho 1, p 1 below 0.5 and
// rho 0.125, p 0.1 above, at rest. The ends are open (zero-gradient), the long sides walls, so
// nothing but the 1-D problem can happen. The cross-section is one square cell, so dx = dy and
// both runs take identical time steps. The numerical options are the caller's (default: the
// scene's defaults).
inline Scene sod_scene(int n, Axis axis, const Numerics& numerics = Numerics{}) {
  Scene s = gas_scene();
  const double across = 1.0 / n;
  s.time.end_s = kSodEnd;
  s.time.courant = 0.4;
  s.time.output_every_s = kSodEnd;
  s.numerics = numerics;
  s.initial.gas = gas_rho_p(1.0, 1.0);
  if (axis == Axis::x) {
    s.domain.length_m = 1.0;
    s.domain.height_m = across;
    s.grid = {n, 1};
    s.boundaries.left.kind = s.boundaries.right.kind = BoundaryKind::outflow;
    s.boundaries.bottom.kind = s.boundaries.top.kind = BoundaryKind::wall;
    s.initial.regions = {region(0.5, 0.0, 1.0, across, gas_rho_p(0.125, 0.1))};
  } else {
    s.domain.length_m = across;
    s.domain.height_m = 1.0;
    s.grid = {1, n};
    s.boundaries.bottom.kind = s.boundaries.top.kind = BoundaryKind::outflow;
    s.boundaries.left.kind = s.boundaries.right.kind = BoundaryKind::wall;
    s.initial.regions = {region(0.0, 0.5, across, 1.0, gas_rho_p(0.125, 0.1))};
  }
  return s;
}

// A closed unit box at rest, rho 1, p 0.1, with a square of gas at rho 1, p_blast over
// [x0, x1] x [y0, y1]. For the square to be exact on the grid its edges should lie on cell faces.
inline Scene blast_box_scene(int n, double x0, double y0, double x1, double y1, double p_blast) {
  Scene s = gas_scene();
  s.domain.length_m = 1.0;
  s.domain.height_m = 1.0;
  s.grid = {n, n};
  s.boundaries = all_walls();
  s.initial.gas = gas_rho_p(1.0, 0.1);
  s.initial.regions = {region(x0, y0, x1, y1, gas_rho_p(1.0, p_blast))};
  return s;
}

}  // namespace pinblast::verification
