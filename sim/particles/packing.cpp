#include "sim/particles/packing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace pinblast {

PackingInfo packing_for_porosity(double porosity) {
  const double pi = std::numbers::pi;
  const std::array<PackingInfo, 4> all{{
      {RegularPacking::cubic, "cubic", 1.0 - pi / 6.0, false},
      {RegularPacking::orthorhombic, "orthorhombic", 1.0 - pi / (3.0 * std::sqrt(3.0)), false},
      {RegularPacking::tetragonal_sphenoidal, "tetragonal-sphenoidal", 1.0 - 2.0 * pi / 9.0, true},
      {RegularPacking::rhombohedral, "rhombohedral", 1.0 - pi / (3.0 * std::sqrt(2.0)), true},
  }};
  PackingInfo best = all[0];
  for (const PackingInfo& p : all) {
    if (std::abs(p.porosity - porosity) < std::abs(best.porosity - porosity)) best = p;
  }
  return best;
}

double seed_lump_radius(double v_calc, double alpha2) {
  return std::cbrt(3.0 * v_calc * alpha2 / (4.0 * std::numbers::pi));
}

PackedBox pack_box(const PackingInfo& packing, const Grid& g, double x0, double y0, double x1,
                   double y1) {
  PackedBox b;
  const double w = x1 - x0, hgt = y1 - y0, area = g.dx * g.dy;
  // Touching neighbours: h = s sqrt(3)/2 (staggered) or h = s (aligned), R = s/2. A whole number of
  // particles fills a row, about one per cell (s h close to dx dy).
  const double ratio = packing.staggered ? 0.5 * std::sqrt(3.0) : 1.0;
  b.columns = std::max(1, static_cast<int>(std::lround(w / std::sqrt(area / ratio))));
  b.spacing = w / b.columns;
  b.row_height = ratio * b.spacing;
  b.rows = std::max(1, static_cast<int>(std::lround(hgt / b.row_height)));
  b.radius = 0.5 * b.spacing;
  b.half_radius = 0.25 * b.spacing;
  return b;
}

namespace {

struct Seat {
  double x, y, mass, r;
};

// Adds a row's seats (in increasing x) from the box's centre outward, the left one of each
// mirrored pair first: the collision stage resolves contacts in the order of the particles
// (collisions.hpp), and a numbering from one side to the other would carry its impulses toward
// that side. skip(x, y): a place another box owns.
template <class Skip>
void add_from_centre(Particles& p, const std::vector<Seat>& row, std::vector<int>& order,
                     Skip&& skip) {
  const int n = static_cast<int>(row.size());
  order.resize(n);
  for (int k = 0; k < n; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [n](int a, int c) {
    return std::abs(2 * a - (n - 1)) < std::abs(2 * c - (n - 1));
  });
  for (const int k : order) {
    const Seat& q = row[k];
    if (!skip(q.x, q.y)) p.add(q.x, q.y, 0.0, 0.0, q.mass, q.r);
  }
}

bool in_region(const Region& r, double x, double y) {
  return x >= r.box_m[0] && x < r.box_m[2] && y >= r.box_m[1] && y < r.box_m[3];
}

// Particle-in-cell: n x n particles on a sub-lattice of every cell with grains (see the header).
Particles lattice_particles(const Scene& scene, const Grid& g) {
  const int n = lattice_side(scene.particles.per_cell);
  const double a2_layer = 1.0 - scene.layer.porosity;
  const double cell_grains = scene.layer.grain_density_kg_m3 * g.cell_volume();
  const double radius = pic_radius(g, n);
  Particles p;
  p.reserve(static_cast<std::size_t>(g.nx) * g.ny * n * n);
  std::vector<Seat> row;
  std::vector<int> order;
  for (int j = 1; j <= g.ny; ++j) {
    for (int b = 0; b < n; ++b) {
      row.clear();
      for (int i = 1; i <= g.nx; ++i) {
        // The cell's solid fraction as the continuum paints it (initial_state.cpp): the layer, then
        // each region with grains over the cells whose centre it holds.
        double a2 = g.yc(j) < scene.layer.height_m ? a2_layer : 0.0;
        for (const Region& r : scene.initial.regions) {
          if (r.solid && in_region(r, g.xc(i), g.yc(j))) a2 = r.solid->alpha_solid;
        }
        if (!(a2 > 0.0)) continue;
        const double m = a2 * cell_grains / (n * n);
        const double y = (j - 1 + (b + 0.5) / n) * g.dy;
        for (int a = 0; a < n; ++a) row.push_back({(i - 1 + (a + 0.5) / n) * g.dx, y, m, radius});
      }
      add_from_centre(p, row, order, [](double, double) { return false; });
    }
  }
  return p;
}

}  // namespace

int lattice_side(int per_cell) {
  return static_cast<int>(std::lround(std::sqrt(static_cast<double>(per_cell))));
}

double pic_radius(const Grid& g, int n) { return 0.5 * std::min(g.dx, g.dy) / n; }

Particles initial_particles(const Scene& scene, const Grid& g) {
  if (scene.particles.representation == ParticleRepresentation::pic) {
    return lattice_particles(scene, g);
  }
  const PackingInfo packing = packing_for_porosity(scene.layer.porosity);
  const double rho = scene.layer.grain_density_kg_m3, t = g.thickness;
  Particles p;
  // Packs the box [x0, x1] x [y0, y1] with solid fraction a2; skip(x, y): a place another box owns.
  auto pack = [&](double x0, double y0, double x1, double y1, double a2, auto&& skip) {
    const PackedBox b = pack_box(packing, g, x0, y0, x1, y1);
    // Every row holds the mass of `columns` full particles, so the box holds its solid exactly.
    const double m = rho * a2 * t * (x1 - x0) * (y1 - y0) / (b.columns * b.rows);
    const double rr = b.radius + b.half_radius;
    const double half_rise = std::sqrt(rr * rr - b.half_radius * b.half_radius);
    // A row's particles in increasing x, then added from the box's centre outward.
    std::vector<Seat> row;
    std::vector<int> order;
    for (int j = 0; j < b.rows; ++j) {
      // The bottom row rests on the box's floor; the rows are row_height apart.
      const double y = y0 + b.radius + j * b.row_height;
      row.clear();
      if (!(packing.staggered && j % 2 == 1)) {
        for (int k = 0; k < b.columns; ++k)
          row.push_back({x0 + (k + 0.5) * b.spacing, y, m, b.radius});
      } else {
        // A row in the pockets, closed at each end by a half particle touching the end and
        // resting on the particle below it. A disc of radius s/4 holds a quarter of a full
        // disc's grains (the mass follows the disc's area, as for the full ones); the row's
        // other half particle of mass goes to its full particles.
        const double yh = y - b.row_height + half_rise;
        const double end = 0.25 * m, full = m * (b.columns - 2.0 * 0.25) / (b.columns - 1);
        row.push_back({x0 + b.half_radius, yh, end, b.half_radius});
        for (int k = 1; k < b.columns; ++k) row.push_back({x0 + k * b.spacing, y, full, b.radius});
        row.push_back({x1 - b.half_radius, yh, end, b.half_radius});
      }
      add_from_centre(p, row, order, skip);
    }
  };
  if (scene.layer.height_m > 0.0) {
    pack(0.0, 0.0, g.nx * g.dx, scene.layer.height_m, 1.0 - scene.layer.porosity,
         [&](double x, double y) {
           for (const Region& r : scene.initial.regions) {
             if (r.solid && in_region(r, x, y)) return true;
           }
           return false;
         });
  }
  for (const Region& r : scene.initial.regions) {
    if (!r.solid || !(r.solid->alpha_solid > 0.0)) continue;
    pack(r.box_m[0], r.box_m[1], r.box_m[2], r.box_m[3], r.solid->alpha_solid,
         [](double, double) { return false; });
  }
  return p;
}

}  // namespace pinblast
