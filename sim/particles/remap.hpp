// Cellular-continuous representation of the discrete particles (the seed's section 2, Fig. 4):
// how the particles' mass reaches the grid and the grid's fields reach the particles. A particle
// of mass M is a lump of grains spread uniformly over a box of the cell's size dx x dy centred on
// the particle; at rest in its cell's centre the box is the cell. Its mass goes to the cells the
// box overlaps, in proportion to the overlap areas:
//
//   M_(k,l) += M A_(k,l) / (dx dy)                         deposit, up to 4 cells
//   alpha1 = 1 - M_cell / (rho2^0 V_calc),  V_calc = dx dy thickness     porosity
//   rho1 = rho1^0 alpha1                                   gas (bulk) density
//   q(x, y) = sum over the same cells of A_(k,l) / (dx dy) q_(k,l)        gather
//
// The overlap, derived for every direction of displacement: with (i, j) the cell the particle
// is in and r = (x - xc(i))/dx in [-1/2, 1/2] its displacement from that cell's centre in cells
// (s = (y - yc(j))/dy likewise), the box covers the fraction 1 - |r| of column i and |r| of the
// neighbouring column on the side of the displacement, i + sign(r); the four overlap areas are
// the products of these 1-D fractions, e.g. A_(i-1,j+1) = |r| dx |s| dy for r < 0 < s. These are
// the bilinear (cloud-in-cell) weights between the particle's own cell centre and the three
// nearest others, which is why the gather with the same weights is exact for a linear field.
//
// The seed's Fig. 4 formulas (a)-(d) are the case r < 0 < s (moved left and up). Its local
// coordinates start at the cell's lower-left corner (the centre O is at 0.5dx, 0.5dy), so
// dxm = (1/2 + r) dx and dym = (1/2 + s) dy, and its rectangle sides are these overlaps:
// dx/2 - dxm = |r| dx (column i-1), dx/2 + dxm = (1 - |r|) dx (column i), dy - dym + dy/2 =
// (1 - |s|) dy (row j), dym - dy/2 = |s| dy (row j+1). The sides are right. The trailing factor
// "dx rho2 (1 - alpha1)" is not: an area times dx is not the volume of the overlap, and the
// four parts would add up to dx^2 dy rho2 (1 - alpha1), not to M = V_calc (1 - alpha1) rho2^0.
// The factor must be thickness rho2^0 (1 - alpha1) = M / (dx dy), with rho2^0 the grains' true
// density and alpha1 the porosity the particle was formed with (not the cell's current one). In
// general it is M / (dx dy), for a particle of any mass. "The same principle" for the other
// directions is the neighbour on the side of the displacement, the sign of r (and of s).
//
// The sides. The part of a particle's box beyond a wall is counted in the cell inside it: the
// deposit then keeps a particle touching a wall whole in the domain's cells, and the gather reads
// the cells it lies in, not the wall's fictitious values. Beyond an open side the part lies in the
// fictitious cell, outside the domain: a particle leaving through it takes its mass out of the
// domain's cells continuously, and is removed once its whole box has left (its centre half a cell
// beyond). A side that is a wall below the layer's surface and open above folds the part by a
// fraction f that goes from 1 to 0 over the cell height around the wall's top, so that a particle
// crossing that height does not move mass between cells in a jump. Such a wall also holds grains
// outside it (collisions.hpp: a grain thrown over it that falls past its top outside): for a
// centre outside, the fold is the mirror one, f of the part of the box inside the domain counted
// in the fictitious cell beyond. Above the wall's top both folds grow from 0 at the wall's plane
// to f at a radius from it, so that a grain passing over the top moves its mass continuously;
// below it a grain is a radius or more from the plane (touching a face at most) and folds by f.
// Deposit and gather go through the same parts (for_parts), so what a particle gives a cell and
// what it reads there agree.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>

#include "sim/core/grid.hpp"
#include "sim/core/scene.hpp"
#include "sim/particles/particles.hpp"

namespace pinblast {

// One direction of a particle's box: its own column (or row) and the neighbour the box reaches
// into, with the two overlap fractions.
struct AxisWeights {
  int own;
  int next;
  double w_own;
  double w_next;
};

// The cell containing coordinate x in a direction of n cells of size h, kept in 1..n so that a
// particle on the domain's edge (or in the half cell outside it) is still displaced from an
// interior centre and reaches at most one ghost. Clamped in double before the cast, so that no
// position (NaN included) can index outside the array.
inline int own_cell(double x, double h, int n) {
  return static_cast<int>(
      std::fmin(std::fmax(std::floor(x / h) + 1.0, 1.0), static_cast<double>(n)));
}

// r: displacement from the own centre in cells. w_own = 1 - w_next makes the pair add up to
// exactly 1 in floating point (for a in [0, 1], fl(fl(1 - a) + a) = 1), so the four products of
// two such pairs split a particle's mass into parts whose exact sum is M: the deposit's only
// error is the rounding of each product, unbiased, never a systematic gain or loss as four
// independently rounded rectangle areas would give. r = 0 exactly (a particle placed at a centre
// by Grid::xc) puts nothing in the neighbour.
inline AxisWeights split(double r, int own) {
  const double a = std::min(std::abs(r), 1.0);
  return {own, r < 0.0 ? own - 1 : own + 1, 1.0 - a, a};
}

struct CellWeights {
  AxisWeights x;
  AxisWeights y;
};

// Precondition (checked by deposit): the box lies inside the domain and its ghost layer,
// -dx/2 <= x <= (nx + 1/2) dx, likewise y.
inline CellWeights cell_weights(const Grid& g, double x, double y) {
  const int i = own_cell(x, g.dx, g.nx);
  const int j = own_cell(y, g.dy, g.ny);
  return {split((x - g.xc(i)) / g.dx, i), split((y - g.yc(j)) / g.dy, j)};
}

// Whether a particle's box lies inside the domain and its ghost layer.
inline bool inside_ghost_layer(const Grid& g, double x, double y) {
  return x >= -0.5 * g.dx && x <= (g.nx + 0.5) * g.dx && y >= -0.5 * g.dy &&
         y <= (g.ny + 0.5) * g.dy;
}

// A particle's box with the folds of the sides it reaches beyond (see the top).
struct PartWeights {
  CellWeights w;
  // > 0: the fraction of the part beyond the left or right side counted in the cell inside (a
  // centre inside the domain); < 0: minus the fraction of the part inside counted beyond (a
  // centre outside it).
  double fold_x = 0.0;
  double fold_y = 0.0;  // the fraction of the part beyond the bottom or top counted inside
};

inline double side_fold(BoxSide side, double wall_top, double y, double dy) {
  if (side != BoxSide::wall) return 0.0;
  return std::clamp((wall_top - y) / dy + 0.5, 0.0, 1.0);
}

// The fold of a left or right side for a centre at signed distance d from its plane (> 0 inside
// the domain) of a grain of radius r. Below the wall's top the collision stage keeps every centre
// a radius or more from the plane: the ramp acts above it, where a grain passes over the wall.
inline double side_fold_x(BoxSide side, double wall_top, double y, double dy, double d, double r) {
  const double f = side_fold(side, wall_top, y, dy);
  if (f == 0.0) return 0.0;
  const double ramp = y < wall_top || std::abs(d) >= r ? 1.0 : std::abs(d) / r;
  return d >= 0.0 ? f * ramp : -f * ramp;
}

inline PartWeights part_weights(const Grid& g, const ParticleBox& box, double x, double y,
                                double radius) {
  PartWeights p{cell_weights(g, x, y)};
  if (p.w.x.next == 0) p.fold_x = side_fold_x(box.left, box.left_wall_top, y, g.dy, x, radius);
  if (p.w.x.next == g.nx + 1)
    p.fold_x = side_fold_x(box.right, box.right_wall_top, y, g.dy, box.length - x, radius);
  if (p.w.y.next == 0) p.fold_y = box.bottom == BoxSide::wall ? 1.0 : 0.0;
  if (p.w.y.next == g.ny + 1) p.fold_y = box.top == BoxSide::wall ? 1.0 : 0.0;
  return p;
}

// Calls f(i, j, weight) for the parts of a particle's box: the (up to) four overlapped cells, a
// part beyond a side split between the fictitious cell and the interior one by the fold. The
// weights add up to 1 (to round-off).
template <class F>
inline void for_parts(const PartWeights& p, F&& f) {
  const CellWeights& w = p.w;
  auto column = [&](int i, int j, double weight) {
    if (p.fold_x == 0.0) {
      f(i, j, weight);
    } else if (p.fold_x > 0.0) {  // the part beyond, into the cell inside
      if (i == w.x.own) {
        f(i, j, weight);
      } else {
        f(w.x.own, j, weight * p.fold_x);
        if (p.fold_x < 1.0) f(i, j, weight * (1.0 - p.fold_x));
      }
    } else {  // the part inside, into the fictitious cell beyond
      if (i != w.x.own) {
        f(i, j, weight);
      } else {
        f(w.x.next, j, -weight * p.fold_x);
        if (p.fold_x > -1.0) f(i, j, weight * (1.0 + p.fold_x));
      }
    }
  };
  auto row = [&](int j, double weight) {
    auto both = [&](int jj, double ww) {
      column(w.x.own, jj, ww * w.x.w_own);
      column(w.x.next, jj, ww * w.x.w_next);
    };
    if (j == w.y.own || p.fold_y == 0.0) {
      both(j, weight);
    } else {
      both(w.y.own, weight * p.fold_y);
      if (p.fold_y < 1.0) both(j, weight * (1.0 - p.fold_y));
    }
  };
  row(w.y.own, w.y.w_own);
  row(w.y.next, w.y.w_next);
}

// Classic particle-in-cell (particles.representation: pic): a particle is a point whose whole
// mass belongs to the cell its centre lies in, and which reads that cell's fields,
//
//   M_(i,j) += M   for the cell (i, j) containing (x, y)     deposit (NGP)
//   q(x, y) = q_(i,j)                                          gather
//
// the nearest-grid-point weighting of the first particle-in-cell codes (Harlow's PIC for fluids,
// 1955-64; Hockney and Eastwood, "Computer Simulation Using Particles", ch. 5: NGP is the
// zeroth-order assignment, cloud-in-cell the first). A particle's mass jumps whole from one cell
// to the next as its centre crosses a face: the jumps that the cellular-continuous box (above)
// smooths into a continuous transfer. The cell is the one of the centre, the domain's and the
// fictitious cells alike (a centre beyond an open side gives its mass to the fictitious cell,
// outside the domain; the walls keep the centres of the particles inside them).
struct NearestCell {
  int i;
  int j;
};

// The cell containing coordinate x, in 0..n+1 (the fictitious cells included), clamped in double
// before the cast like own_cell.
inline int nearest_cell(double x, double h, int n) {
  return static_cast<int>(
      std::fmin(std::fmax(std::floor(x / h) + 1.0, 0.0), static_cast<double>(n + 1)));
}

template <class F>
inline void for_parts(const NearestCell& c, F&& f) {
  f(c.i, c.j, 1.0);
}

// A particle's parts in a representation, chosen once per loop (the stages are templates on it).
template <ParticleRepresentation R>
inline auto particle_parts(const Grid& g, const ParticleBox& box, double x, double y,
                           double radius) {
  if constexpr (R == ParticleRepresentation::cellular) {
    return part_weights(g, box, x, y, radius);
  } else {
    return NearestCell{nearest_cell(x, g.dx, g.nx), nearest_cell(y, g.dy, g.ny)};
  }
}

// A cell quantity at a particle: sum over the parts of weight q(i, j), q a callable of the cell
// (it may depend on the particle too). Cellular: bilinear between the cell centres where no side
// folds, so exact for a linear field; pic: the value of the particle's cell.
template <class W, class Q>
  requires std::invocable<Q&, int, int>
inline double gather(const W& p, Q&& q) {
  double s = 0.0;
  for_parts(p, [&](int i, int j, double w) { s += w * q(i, j); });
  return s;
}

inline double gather(const Field& f, const PartWeights& p) {
  return gather(p, [&](int i, int j) { return f(i, j); });
}

// Per cell, ghost cells included: the particles' mass (kg), momentum (kg m/s) and twice their
// kinetic energy (sum of m |V|^2, J).
struct ParticleDeposit {
  Field mass, px, py, ke;
  explicit ParticleDeposit(const Grid& g)
      : mass(g.make_field()), px(g.make_field()), py(g.make_field()), ke(g.make_field()) {}
};

// Deposits the particles through their parts in representation rep. Throws std::out_of_range for
// a particle whose box leaves the ghost layer (or whose position is not finite): it should have
// been removed as escaped before the deposit.
void deposit(const Grid& g, const ParticleBox& box, const Particles& p, ParticleDeposit& d,
             ParticleRepresentation rep = ParticleRepresentation::cellular);

// On the interior cells: the solid fraction alpha2 = M_cell / (rho2^0 V_calc), so the porosity
// alpha1 = 1 - alpha2, and the solid's mass-mean velocity (px, py) / M_cell (0 in a cell without
// grains). Not clamped: alpha2 > 1 means more grains in a cell than its volume holds, which the
// collision stage must prevent (the gas solver's state check stops the run if it happens).
void cell_solid(const Grid& g, const ParticleDeposit& d, double rho_grain, Field& alpha2, Field& u2,
                Field& v2);

}  // namespace pinblast
