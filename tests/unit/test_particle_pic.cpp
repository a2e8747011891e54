// Classic particle-in-cell (particles.representation: pic; sim/particles/remap.hpp NearestCell,
// sim/particles/packing.hpp): the nearest-grid-point deposit gives each particle's mass whole to
// the cell of its centre, so the domain's cells and the fictitious ones together hold the
// particles' mass to round-off at any number of particles a cell; the initial sub-lattice deposits
// the poured layer's field, uniform bit for bit; its particles touch without overlap; and the
// cellular representation stays the default of a scene and of the deposit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "sim/particles/collisions.hpp"
#include "sim/particles/packing.hpp"
#include "sim/particles/remap.hpp"

namespace pinblast {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kPerCell[] = {1, 4, 16, 64};

// The seed's tray at 80 x 50 (dx = 12.5 mm, dy = 10 mm, neither exact in binary), a 0.17 m layer.
Scene pic_scene(int per_cell) {
  Scene s;
  s.model = Model::particles;
  s.layer.height_m = 0.17;
  s.particles.representation = ParticleRepresentation::pic;
  s.particles.per_cell = per_cell;
  return s;
}

Grid grid_of(const Scene& s) {
  return Grid(s.grid.nx, s.grid.ny, s.domain.length_m, s.domain.height_m, s.domain.thickness_m);
}

ParticleBox open_box(const Grid& g) {
  return {g.nx * g.dx, g.ny * g.dy, BoxSide::open, BoxSide::open, BoxSide::open, BoxSide::open};
}

long double total(const Field& f) {
  long double s = 0.0L;
  for (Eigen::Index k = 0; k < f.size(); ++k) s += f.data()[k];
  return s;
}

TEST(ParticlePic, deposit_gives_each_particle_whole_to_the_cell_of_its_centre) {
  const Grid g = grid_of(pic_scene(1));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-0.5 * g.dx, (g.nx + 0.5) * g.dx);
  std::uniform_real_distribution<double> uy(-0.5 * g.dy, (g.ny + 0.5) * g.dy);
  for (int k = 0; k < 500; ++k) {
    Particles p;
    const double x = ux(rng), y = uy(rng), m = 1.0 / 3.0 + k;
    p.add(x, y, 0.0, 0.0, m, 0.0);
    ParticleDeposit d(g);
    deposit(g, open_box(g), p, d, ParticleRepresentation::pic);
    const int i = static_cast<int>(std::floor(x / g.dx)) + 1;
    const int j = static_cast<int>(std::floor(y / g.dy)) + 1;
    ASSERT_EQ(d.mass(i, j), m) << "particle at (" << x << ", " << y << ")";
    EXPECT_EQ((d.mass != 0.0).count(), 1);
  }
}

TEST(ParticlePic, deposited_mass_equals_particle_mass_to_round_off) {
  for (const int n2 : kPerCell) {
    const Scene s = pic_scene(n2);
    const Grid g = grid_of(s);
    // The initial lattice, every particle then moved by up to a cell in each direction (into the
    // fictitious cells too), as a blast would scatter them.
    Particles p = initial_particles(s, g);
    std::mt19937 rng(11 + n2);
    std::uniform_real_distribution<double> shift(-1.0, 1.0);
    long double particles = 0.0L;
    for (std::size_t k = 0; k < p.size(); ++k) {
      p.x[k] = std::clamp(p.x[k] + shift(rng) * g.dx, -0.5 * g.dx, (g.nx + 0.5) * g.dx);
      p.y[k] = std::clamp(p.y[k] + shift(rng) * g.dy, -0.5 * g.dy, (g.ny + 0.5) * g.dy);
      particles += p.mass[k];
    }
    ParticleDeposit d(g);
    deposit(g, open_box(g), p, d, ParticleRepresentation::pic);
    // A cell's k additions round k times, each by at most half an ulp of the cell's sum: over the
    // cells at most k_max eps / 2 of the total, k_max the most particles any cell holds.
    Particles ones = p;
    std::fill(ones.mass.begin(), ones.mass.end(), 1.0);
    ParticleDeposit count(g);
    deposit(g, open_box(g), ones, count, ParticleRepresentation::pic);
    const long double err = std::abs(total(d.mass) - particles);
    EXPECT_LE(err, 0.5 * kEps * count.mass.maxCoeff() * particles)
        << n2 << " particles a cell: " << static_cast<double>(err);
    EXPECT_EQ(total(count.mass), static_cast<long double>(p.size()));
    EXPECT_EQ(p.size(), static_cast<std::size_t>(g.nx) * 17 * n2);
  }
}

TEST(ParticlePic, uniform_lattice_deposits_a_uniform_field_exactly) {
  for (const int n2 : kPerCell) {
    const Scene s = pic_scene(n2);
    const Grid g = grid_of(s);
    const Particles p = initial_particles(s, g);
    ParticleDeposit d(g);
    deposit(g, particle_box(s), p, d, ParticleRepresentation::pic);
    Field alpha = g.make_field(), u = g.make_field(), v = g.make_field();
    cell_solid(g, d, s.layer.grain_density_kg_m3, alpha, u, v);
    // Every layer cell gets the same particles' masses in the same order: bit-equal cells, equal
    // to the poured solid fraction to the round-off of n^2 additions; nothing above the layer.
    const double first = alpha(1, 1);
    EXPECT_NEAR(first, 1.0 - s.layer.porosity, n2 * kEps) << n2 << " particles a cell";
    for (int j = 1; j <= g.ny; ++j) {
      for (int i = 1; i <= g.nx; ++i) {
        ASSERT_EQ(alpha(i, j), g.yc(j) < s.layer.height_m ? first : 0.0)
            << "cell " << i << ", " << j << " at " << n2 << " particles a cell";
      }
    }
  }
}

TEST(ParticlePic, lattice_particles_touch_without_overlap) {
  for (const int n2 : kPerCell) {
    const Scene s = pic_scene(n2);
    const Grid g = grid_of(s);
    const Particles p = initial_particles(s, g);
    const double r = std::min(g.dx, g.dy) / (2.0 * std::sqrt(n2));
    // The particles of one column of cells, bottom to top: neighbours along y one sub-spacing
    // apart (dy < dx here), 2R: touching.
    double closest = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < p.size(); ++a) {
      ASSERT_DOUBLE_EQ(p.radius[a], r);
      if (p.x[a] > 2.0 * g.dx) continue;
      for (std::size_t b = a + 1; b < p.size(); ++b) {
        if (p.x[b] > 2.0 * g.dx) continue;
        closest = std::min(closest, std::hypot(p.x[b] - p.x[a], p.y[b] - p.y[a]));
      }
    }
    EXPECT_NEAR(closest, 2.0 * r, 1e-12) << n2 << " particles a cell";
    // No overlap beyond the rounding of the coordinates (up to the layer's 0.17 m).
    EXPECT_GE(closest, 2.0 * r - 4.0 * kEps * s.layer.height_m);
  }
}

TEST(ParticlePic, cellular_is_the_default_representation) {
  const Scene s;
  EXPECT_EQ(s.particles.representation, ParticleRepresentation::cellular);
  EXPECT_EQ(s.particles.per_cell, 1);
  // The deposit without a representation is the cellular one: a particle off its cell's centre
  // spreads over four cells, not one.
  const Grid g = grid_of(s);
  Particles p;
  p.add(g.xc(10) + 0.3 * g.dx, g.yc(10) + 0.2 * g.dy, 0.0, 0.0, 1.0, 0.0);
  ParticleDeposit d(g);
  deposit(g, open_box(g), p, d);
  EXPECT_EQ((d.mass != 0.0).count(), 4);
  deposit(g, open_box(g), p, d, ParticleRepresentation::pic);
  EXPECT_EQ((d.mass != 0.0).count(), 1);
}

}  // namespace
}  // namespace pinblast
