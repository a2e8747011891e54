// Initial packing of the particle model from the layer's porosity (the seed's section 2 and its
// reference [7]: equal spheres in contact, arranged in a regular order, porosity 0.26 to 0.48).
//
// The four regular packings of equal spheres (Graton and Fraser; Deresiewicz) and their porosities:
//   cubic                    1 - pi/6          = 0.4764   square layers stacked directly
//   orthorhombic             1 - pi/(3 sqrt 3) = 0.3954   rhombic layers stacked directly
//   tetragonal-sphenoidal    1 - 2 pi/9        = 0.3019   rhombic layers, each in the pockets below
//   rhombohedral             1 - pi/(3 sqrt 2) = 0.2595   layers in the pockets of the one below
// A scene's porosity maps to the packing of nearest porosity. In the vertical plane of the tray the
// first two stack each particle directly on the one below ("aligned" rows), the last two put each
// row in the pockets of the row below, shifted by half a spacing ("staggered" rows).
//
// The grid fixes the number density, about one particle per cell of grains as the seed has it;
// the packing fixes the arrangement: rows a spacing s apart along x and h apart in y, each particle
// touching its neighbours: h = s sqrt(3)/2 for staggered rows (six neighbours, the plane's densest
// arrangement), h = s for aligned rows (four). s is the nearest to s h = dx dy that puts a whole
// number of particles in a row of the box, and the rows are the whole number nearest to the box's
// height over h. A box (the layer, or an initial region with grains) holds exactly its solid mass,
// shared equally: each row carries the mass of its columns' full particles, so a particle's mass is
// the seed's M = V_calc (1 - alpha1) rho2^0 times dx dy / (s h) times the box's height over the
// rows' (within a few per cent of M). A staggered row is closed at each end by a half particle
// (radius s/4) touching the end and resting in the pocket of the row below; it carries M/4, its
// disc's share of a full disc's grains, and the row's full particles the rest of the row's mass
// (with M/2 it held twice a full particle's grains per area and, 1.9 mm below its row, put them in
// the cell below: cells beside the walls at 0.788, above the densest packing 0.7405). The bottom row
// rests on the box's floor. Each row's particles are numbered from the box's centre outward, the
// left one of each mirrored pair first: the collision stage resolves contacts in the particles'
// order, and a numbering from one wall to the other carries its impulses toward one side (the
// paper scene fired forward and in reverse then differed by 4.7-5.0 %).
//
// The contact radius is half the distance between nearest neighbours, so the poured layer is a
// network of touching discs with no overlap: R = s/2 = 6.0 mm on the paper's 80 x 50 grid
// (s = 12.05 mm, h = 10.43 mm, 16 rows for the 0.17 m layer). The seed's R = [3 V_calc (1 - alpha1)/(4 pi)]^(1/3), the sphere holding the cell's
// grain volume (7.5 mm there), exceeds half the spacing: spheres of that radius one per cell would
// overlap their neighbours by a quarter of their diameter, and the collision stage would blow the
// poured layer apart. The drag never sees either radius: it acts on the lump's grains (forces.hpp).
#pragma once

#include <string_view>

#include "sim/core/grid.hpp"
#include "sim/core/scene.hpp"
#include "sim/particles/particles.hpp"

namespace pinblast {

enum class RegularPacking { cubic, orthorhombic, tetragonal_sphenoidal, rhombohedral };

struct PackingInfo {
  RegularPacking kind;
  std::string_view name;
  double porosity;  // of the packing of equal spheres
  bool staggered;   // rows in the pockets of the row below
};

// The regular packing whose porosity is nearest to `porosity`.
PackingInfo packing_for_porosity(double porosity);

// The seed's lump radius R = [3 V_calc alpha2 / (4 pi)]^(1/3) for a cell of volume v_calc.
double seed_lump_radius(double v_calc, double alpha2);

// The arrangement of a box [x0, x1] x [y0, y1] on grid g (see the top).
struct PackedBox {
  int columns = 1, rows = 1;  // full particles per row, rows
  double spacing = 0.0;       // s, along x
  double row_height = 0.0;    // h
  double radius = 0.0;        // of a full particle
  double half_radius = 0.0;   // of a half particle closing a staggered row
};
PackedBox pack_box(const PackingInfo& packing, const Grid& g, double x0, double y0, double x1,
                   double y1);

// Particle-in-cell (particles.representation: pic, per_cell = n^2): every cell the continuum
// paints with grains (the layer where the cell's centre is below layer.height_m, then each
// solid region over the cells whose centre it holds) gets n x n particles at the centres of its
// n x n sub-cells, ((i - 1 + (a + 1/2)/n) dx, (j - 1 + (b + 1/2)/n) dy), each of the cell's mass
// over n^2: the deposit is then the poured layer's field as the continuum paints it (before it
// compacts it under gravity), uniform in the layer bit for bit.
// A particle's contact radius follows its mass as a disc's area does, R = (min(dx, dy)/2)
// sqrt(m / M_cell) = min(dx, dy) / (2n): a particle holding a whole cell's grains (n = 1) is the
// disc touching its neighbours one cell away along the shorter side, and the sub-lattice starts
// touching along that side without overlap at any n (the cellular lumps' R = s/2, above, is the
// same rule for their spacing s). Sub-lattice rows are added bottom to top, each from the centre
// outward like the lumps' rows.
//
// n of per_cell = n^2.
int lattice_side(int per_cell);
// The contact radius min(dx, dy) / (2n) of particle-in-cell's particles.
double pic_radius(const Grid& g, int n);

// The initial particles of a scene: the layer (y < layer.height_m) and every initial region with
// packed grains, on the grid's cells; at rest. Cellular lumps as above, or particle-in-cell's
// sub-lattice (particles.representation).
Particles initial_particles(const Scene& scene, const Grid& g);

}  // namespace pinblast
