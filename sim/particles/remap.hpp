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
// Ghost cells collect the part of a box that lies outside the domain, so the deposit conserves
// mass for every particle inside the domain and the ghost layer reports what straddles a side.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>

#include "sim/core/grid.hpp"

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

// Precondition (checked by deposit_mass): the box lies inside the domain and its ghost layer,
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

// Cell field at a particle's position: bilinear between the cell centres, the deposit's weights.
// Near a side the ghost cell takes part, so the field's boundary fill (a wall's mirrored normal
// velocity, say) is what the particle sees there.
inline double gather(const Field& f, const CellWeights& w) {
  const auto row = [&](int j) { return w.x.w_own * f(w.x.own, j) + w.x.w_next * f(w.x.next, j); };
  return w.y.w_own * row(w.y.own) + w.y.w_next * row(w.y.next);
}

// Gradient of the same bilinear interpolant (exact for a linear field). Across a column of centres
// the interpolant's slope jumps; exactly at a centre (w_next = 0) the mean of the two sides, the
// central difference, is taken so that mirroring the field negates the gradient bit for bit.
inline double gather_ddx(const Field& f, const CellWeights& w, double dx) {
  const auto slope = [&](int j) {
    if (w.x.w_next == 0.0) return (f(w.x.own + 1, j) - f(w.x.own - 1, j)) * (0.5 / dx);
    const double s = w.x.next > w.x.own ? 1.0 : -1.0;
    return s * (f(w.x.next, j) - f(w.x.own, j)) / dx;
  };
  return w.y.w_own * slope(w.y.own) + w.y.w_next * slope(w.y.next);
}

inline double gather_ddy(const Field& f, const CellWeights& w, double dy) {
  const auto slope = [&](int i) {
    if (w.y.w_next == 0.0) return (f(i, w.y.own + 1) - f(i, w.y.own - 1)) * (0.5 / dy);
    const double s = w.y.next > w.y.own ? 1.0 : -1.0;
    return s * (f(i, w.y.next) - f(i, w.y.own)) / dy;
  };
  return w.x.w_own * slope(w.x.own) + w.x.w_next * slope(w.x.next);
}

// Solid mass per cell (kg), ghost cells included. x, y, mass: one entry per particle. Throws
// std::invalid_argument if the spans differ in length and std::out_of_range for a particle whose
// box leaves the ghost layer (or whose position is not finite): it should have been removed as
// escaped before the deposit.
Field deposit_mass(const Grid& g, std::span<const double> x, std::span<const double> y,
                   std::span<const double> mass);

// alpha1 = 1 - M_cell / (rho2^0 V_calc) on every cell. Not clamped: alpha1 < 0 means more grains in
// a cell than its volume holds, which the collision stage must prevent (the gas solver's state
// check stops the run if it happens).
Field porosity(const Grid& g, const Field& solid_mass, double rho_grain);

// rho1 = rho1^0 alpha1: the gas mass per unit volume of the mixture from its material density.
inline Field gas_bulk_density(const Field& alpha1, const Field& rho_gas_material) {
  return alpha1 * rho_gas_material;
}

}  // namespace pinblast
