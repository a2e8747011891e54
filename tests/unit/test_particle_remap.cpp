// Cellular-continuous representation (sim/particles/remap.hpp), the deposit and gather the particle
// model runs: the deposit conserves mass in every direction of displacement, reproduces the overlap
// areas of the seed's Fig. 4, is mirror symmetric, keeps a box beyond a wall in the cell inside it,
// and the gather with the same weights is exact for linear fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "sim/particles/remap.hpp"
#include "tests/particle_lump.hpp"

namespace pinblast {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The seed's tray at 80 x 50: dx = 12.5 mm, dy = 10 mm, neither exact in binary.
Grid seed_grid() { return Grid(80, 50, 1.0, 0.5, 0.02); }

// Every side open: the ghost cells collect the part of a box outside the domain.
ParticleBox open_box(const Grid& g) {
  return {g.nx * g.dx, g.ny * g.dy, BoxSide::open, BoxSide::open, BoxSide::open, BoxSide::open};
}

// The seed's tray: walls left, right and at the bottom, open at the top.
ParticleBox tray_box(const Grid& g) { return {g.nx * g.dx, g.ny * g.dy}; }

// Particles at rest (the mass deposit is the same at any velocity); m lists their masses.
struct Cloud {
  Particles p;
  std::vector<double> m;
  void add(double xi, double yi, double mi, double ui = 0.0, double vi = 0.0) {
    p.add(xi, yi, ui, vi, mi, 0.0);
    m.push_back(mi);
  }
};

ParticleDeposit deposit_all(const Grid& g, const Cloud& c, const ParticleBox& box) {
  ParticleDeposit d(g);
  deposit(g, box, c.p, d);
  return d;
}

Field deposit(const Grid& g, const Cloud& c) { return deposit_all(g, c, open_box(g)).mass; }

// Sums in long double, so the comparison measures the deposit, not the test's own summation.
long double total(const Field& f) {
  long double s = 0.0L;
  for (Eigen::Index k = 0; k < f.size(); ++k) s += f.data()[k];
  return s;
}
long double total(const std::vector<double>& v) {
  long double s = 0.0L;
  for (double q : v) s += q;
  return s;
}

int nonzero_cells(const Field& f) { return static_cast<int>((f != 0.0).count()); }

TEST(ParticleRemap, deposit_conserves_mass_to_round_off_in_every_direction) {
  const Grid g = seed_grid();
  constexpr std::array<std::array<int, 2>, 8> dirs{
      {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}}};
  const double mass = 0.7 * 2650.0 * g.cell_volume();
  // One particle at a time: each lands in the 2 or 4 cells of its displacement and loses nothing
  // but the rounding of its four products.
  double worst_single = 0.0;
  for (const auto& d : dirs) {
    for (double f : {0.1, 0.37, 0.4999999, 0.5}) {
      for (int i : {1, 17, 80}) {
        for (int j : {1, 23, 50}) {
          Cloud c;
          c.add(g.xc(i) + d[0] * f * g.dx, g.yc(j) + d[1] * f * g.dy, mass);
          const Field m = deposit(g, c);
          EXPECT_EQ(nonzero_cells(m), (d[0] != 0 && d[1] != 0) ? 4 : 2);
          const double rel = static_cast<double>(std::abs(total(m) - mass) / mass);
          worst_single = std::max(worst_single, rel);
          EXPECT_LE(rel, 4 * kEps);
        }
      }
    }
  }
  // Many particles at once: every cell centre displaced in each of the 8 directions, and random
  // positions over the whole domain (boxes straddling the sides go partly into the ghosts).
  Cloud c;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const auto& d = dirs[(i + 3 * j) % 8];
      c.add(g.xc(i) + d[0] * 0.5 * unit(rng) * g.dx, g.yc(j) + d[1] * 0.5 * unit(rng) * g.dy,
            mass * (0.5 + unit(rng)));
    }
  }
  for (int k = 0; k < 5000; ++k) c.add(unit(rng) * 1.0, unit(rng) * 0.5, mass * unit(rng));
  const Field m = deposit(g, c);
  const double rel = static_cast<double>(std::abs(total(m) - total(c.m)) / total(c.m));
  std::printf("mass error: single particle worst %.2e, %zu particles %.2e (relative)\n",
              worst_single, c.m.size(), rel);
  EXPECT_LE(rel, 1e-15);
}

TEST(ParticleRemap, particle_at_cell_centre_deposits_into_its_cell_only) {
  const Grid g = seed_grid();
  const double mass = 0.7 * 2650.0 * g.cell_volume();
  for (int j : {1, 2, 25, 49, 50}) {
    for (int i : {1, 2, 40, 79, 80}) {
      Cloud c;
      c.add(g.xc(i), g.yc(j), mass);
      const Field m = deposit(g, c);
      EXPECT_EQ(m(i, j), mass) << i << ", " << j;  // exactly: the weights are 1 and 0
      EXPECT_EQ(nonzero_cells(m), 1) << i << ", " << j;
    }
  }
  // A layer poured one particle per cell: every interior cell holds exactly its particle, the
  // ghosts nothing.
  Cloud layer;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) layer.add(g.xc(i), g.yc(j), mass);
  }
  const Field m = deposit(g, layer);
  EXPECT_TRUE((m.block(1, 1, g.nx, g.ny) == mass).all());
  EXPECT_EQ(nonzero_cells(m), g.nx * g.ny);
}

TEST(ParticleRemap, deposit_matches_overlap_areas) {
  const Grid g = seed_grid();
  const double mass = 4.6e-3;
  const double rho_m = mass / (g.dx * g.dy);  // M / (dx dy): the seed's corrected factor
  // Fig. 4's case, moved left and up, in the seed's local coordinates from the cell's lower-left
  // corner: dxm = 0.2 dx, dym = 0.7 dy in cell (10, 7).
  {
    const double dxm = 0.2 * g.dx, dym = 0.7 * g.dy;
    Cloud c;
    c.add(9 * g.dx + dxm, 6 * g.dy + dym, mass);
    const Field m = deposit(g, c);
    const double tol = 4 * kEps * mass;
    EXPECT_NEAR(m(9, 7), (g.dx / 2 - dxm) * (g.dy - dym + g.dy / 2) * rho_m, tol);   // (a)
    EXPECT_NEAR(m(9, 8), (g.dx / 2 - dxm) * (dym - g.dy / 2) * rho_m, tol);          // (b)
    EXPECT_NEAR(m(10, 8), (g.dx / 2 + dxm) * (dym - g.dy / 2) * rho_m, tol);         // (c)
    EXPECT_NEAR(m(10, 7), (g.dx / 2 + dxm) * (g.dy - dym + g.dy / 2) * rho_m, tol);  // (d)
    // The same by hand: the box [x - dx/2, x + dx/2] spans 0.3 dx of column 9 and 0.7 dx of
    // column 10, 0.8 dy of row 7 and 0.2 dy of row 8.
    EXPECT_NEAR(m(9, 7), 0.3 * 0.8 * mass, tol);
    EXPECT_NEAR(m(9, 8), 0.3 * 0.2 * mass, tol);
    EXPECT_NEAR(m(10, 8), 0.7 * 0.2 * mass, tol);
    EXPECT_NEAR(m(10, 7), 0.7 * 0.8 * mass, tol);
    EXPECT_EQ(nonzero_cells(m), 4);
  }
  // Moved right and down by (0.45 dx, 0.1 dy) from the centre of cell (3, 2).
  {
    Cloud c;
    c.add(g.xc(3) + 0.45 * g.dx, g.yc(2) - 0.1 * g.dy, mass);
    const Field m = deposit(g, c);
    const double tol = 8 * kEps * mass;
    EXPECT_NEAR(m(3, 2), 0.55 * 0.9 * mass, tol);
    EXPECT_NEAR(m(4, 2), 0.45 * 0.9 * mass, tol);
    EXPECT_NEAR(m(3, 1), 0.55 * 0.1 * mass, tol);
    EXPECT_NEAR(m(4, 1), 0.45 * 0.1 * mass, tol);
    EXPECT_EQ(nonzero_cells(m), 4);
  }
  // On the bottom-left corner of the domain: a quarter in each of the corner's four cells, three
  // of them ghosts.
  {
    Cloud c;
    c.add(0.0, 0.0, mass);
    const Field m = deposit(g, c);
    for (int i : {0, 1}) {
      for (int j : {0, 1}) EXPECT_EQ(m(i, j), 0.25 * mass);
    }
  }
}

TEST(ParticleRemap, deposit_is_mirror_symmetric) {
  // Dyadic grid and positions: every coordinate and its mirror image are exact, so mirroring must
  // map the deposit onto itself bit for bit.
  {
    const Grid g(16, 16, 2.0, 2.0, 0.02);  // dx = dy = 1/8
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<int> pos(-(1 << 16), (2 << 20) + (1 << 16));  // units of 2^-20
    std::uniform_real_distribution<double> unit(0.1, 1.0);
    Cloud c, mx, my, tr;
    auto add = [&](double x, double y, double m) {
      c.add(x, y, m);
      mx.add(2.0 - x, y, m);
      my.add(x, 2.0 - y, m);
      tr.add(y, x, m);
    };
    for (int k = 0; k < 4000; ++k)
      add(std::ldexp(pos(rng), -20), std::ldexp(pos(rng), -20), unit(rng));
    // Exactly at centres and on faces too.
    for (int i = 1; i <= g.nx; ++i) {
      add(g.xc(i), g.yc(i), 1.0);
      add((i - 1) * g.dx, g.yc(17 - i), 0.5);
    }
    const Field f = deposit(g, c), fx = deposit(g, mx), fy = deposit(g, my), ft = deposit(g, tr);
    EXPECT_TRUE((f == fx.colwise().reverse()).all());
    EXPECT_TRUE((f == fy.rowwise().reverse()).all());
    EXPECT_TRUE((f == ft.transpose()).all());
  }
  // The seed's grid, arbitrary positions: symmetric to round-off.
  {
    const Grid g = seed_grid();
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Cloud c, mx;
    for (int k = 0; k < 4000; ++k) {
      const double x = unit(rng), y = 0.5 * unit(rng), m = unit(rng);
      c.add(x, y, m);
      mx.add(1.0 - x, y, m);
    }
    const Field f = deposit(g, c), fx = deposit(g, mx);
    const double diff = (f - fx.colwise().reverse()).abs().maxCoeff();
    std::printf(
        "mirror x, 80 x 50, arbitrary positions: max cell difference %.2e of max cell %.2e\n", diff,
        f.maxCoeff());
    EXPECT_LE(diff, 1e-13 * f.maxCoeff());
  }
}

TEST(ParticleRemap, gather_of_a_linear_field_is_exact) {
  const Grid g = seed_grid();
  const double a = 3.0, bx = 2.0, by = -5.0;
  Field f = g.make_field();
  for (int j = 0; j <= g.ny + 1; ++j) {
    for (int i = 0; i <= g.nx + 1; ++i) f(i, j) = a + bx * g.xc(i) + by * g.yc(j);
  }
  // Inside the centres of the outer cells no part reaches beyond a side: the walls fold nothing.
  const ParticleBox box = tray_box(g);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(g.xc(1), g.xc(g.nx)), uy(g.yc(1), g.yc(g.ny));
  double worst = 0.0, worst_grad = 0.0;
  auto check = [&](double x, double y) {
    worst = std::max(worst,
                     std::abs(gather(f, part_weights(g, box, x, y, 0.0)) - (a + bx * x + by * y)));
    const CellWeights w = cell_weights(g, x, y);
    worst_grad = std::max(worst_grad, std::abs(testing::gather_ddx(f, w, g.dx) - bx));
    worst_grad = std::max(worst_grad, std::abs(testing::gather_ddy(f, w, g.dy) - by));
  };
  for (int k = 0; k < 10000; ++k) check(ux(rng), uy(rng));
  for (int i = 1; i <= g.nx; ++i) check(g.xc(i), g.yc(1 + i % g.ny));  // centres: central slopes
  std::printf("gather of a linear field: value error %.2e, gradient error %.2e\n", worst,
              worst_grad);
  EXPECT_LE(worst, 1e-14);       // field values up to ~6
  EXPECT_LE(worst_grad, 1e-12);  // differences of O(1) values over 1e-2 m cells
}

TEST(ParticleRemap, porosity_follows_deposited_mass) {
  const Grid g = seed_grid();
  const double rho_grain = 2650.0, alpha = 0.3;
  const double lump = (1.0 - alpha) * rho_grain * g.cell_volume();  // the seed's M
  Cloud c;
  c.add(g.xc(5), g.yc(5), lump, 2.0, -1.0);     // at rest: its cell at the poured porosity
  c.add(g.xc(20) + 0.5 * g.dx, g.yc(5), lump);  // on a face: half in each of two cells
  c.add(g.xc(40), g.yc(30), lump, 3.0, 1.0);    // two lumps in one cell: alpha2 = 1.4
  c.add(g.xc(40), g.yc(30), lump, -1.0, 2.0);
  const ParticleDeposit d = deposit_all(g, c, tray_box(g));
  Field a2 = g.make_field(), u2 = g.make_field(), v2 = g.make_field();
  cell_solid(g, d, rho_grain, a2, u2, v2);
  const Field a1 = 1.0 - a2;
  EXPECT_NEAR(a1(5, 5), alpha, 4 * kEps);
  // Placed on the face by arithmetic: its offset from the centre carries the rounding of x
  // (ulp(0.25 m) / dx = 4e-15 of a cell).
  EXPECT_NEAR(a1(20, 5), 1.0 - 0.5 * (1.0 - alpha), 1e-13);
  EXPECT_NEAR(a1(21, 5), 1.0 - 0.5 * (1.0 - alpha), 1e-13);
  EXPECT_NEAR(a1(40, 30), 1.0 - 2.0 * (1.0 - alpha), 4 * kEps);  // overpacked, not clamped
  EXPECT_EQ(a1(60, 40), 1.0);                                    // no grains
  // Solid volume is conserved: sum (1 - alpha1) V_calc = sum M / rho2^0.
  const double solid = ((1.0 - a1) * g.cell_volume()).sum();
  EXPECT_NEAR(solid, 4 * lump / rho_grain, 1e-14 * solid);
  // The cell's solid velocity is its particles' mass-mean velocity; 0 where there are none.
  EXPECT_EQ(u2(5, 5), 2.0);
  EXPECT_EQ(v2(5, 5), -1.0);
  EXPECT_NEAR(u2(40, 30), 1.0, 4 * kEps);
  EXPECT_NEAR(v2(40, 30), 1.5, 4 * kEps);
  EXPECT_EQ(u2(60, 40), 0.0);
  // Twice the kinetic energy: sum of m |V|^2 of the cell's particles.
  EXPECT_NEAR(d.ke(40, 30), lump * (10.0 + 5.0), 4 * kEps * lump * 15.0);
}

TEST(ParticleRemap, deposit_keeps_a_box_beyond_a_wall_in_the_cell_inside) {
  const Grid g = seed_grid();
  const double mass = 4.6e-3;
  const double x = 0.2 * g.dx, y = g.yc(7) + 0.1 * g.dy;  // 0.3 of the box beyond the left side
  Cloud c;
  c.add(x, y, mass);
  // A wall: the whole mass in the domain's cells, the part beyond counted in column 1.
  {
    const Field m = deposit_all(g, c, tray_box(g)).mass;
    EXPECT_EQ(m.row(0).abs().sum(), 0.0);
    EXPECT_NEAR(m(1, 7) + m(1, 8), mass, 4 * kEps * mass);
    EXPECT_NEAR(m(1, 8), 0.1 * mass, 4 * kEps * mass);
  }
  // An open side: the part beyond lies in the fictitious cells.
  {
    const Field m = deposit_all(g, c, open_box(g)).mass;
    EXPECT_NEAR(m(0, 7) + m(0, 8), 0.3 * mass, 4 * kEps * mass);
    EXPECT_NEAR(m(1, 7) + m(1, 8), 0.7 * mass, 4 * kEps * mass);
  }
  // A wall below a height, open above: the folded fraction goes from 1 to 0 over the cell height
  // around the wall's top, continuously (half at the top itself).
  ParticleBox partial = tray_box(g);
  partial.left_wall_top = y;
  double last = 1.0, worst_jump = 0.0;
  for (int k = -6; k <= 6; ++k) {
    Cloud ck;
    ck.add(x, y + k * 0.1 * g.dy, mass);
    const Field m = deposit_all(g, ck, partial).mass;
    const double fold = 1.0 - m.row(0).sum() / (0.3 * mass);
    const double expected = std::clamp(0.5 - k * 0.1, 0.0, 1.0);
    EXPECT_NEAR(fold, expected, 1e-13) << k;
    EXPECT_NEAR(m.sum(), mass, 4 * kEps * mass) << k;
    worst_jump = std::max(worst_jump, std::abs(fold - last));
    last = fold;
  }
  std::printf("fold of a box at a wall's top: largest change %.3f per tenth of a cell\n",
              worst_jump);
  EXPECT_LE(worst_jump, 0.1 + 1e-12);
}

// A grain thrown over an end wall that stands below the layer's surface: outside the wall and
// below its top it adds nothing to the cells inside (the outer face holds it a radius from the
// plane), and passing over the top its mass moves between the domain and the fictitious cells
// without a jump.
TEST(ParticleRemap, grain_over_a_wall_s_top_moves_its_mass_continuously_and_outside_adds_none) {
  const Grid g = seed_grid();
  const double mass = 4.6e-3, r = 0.48 * g.dx, top = g.yc(7);
  ParticleBox partial = tray_box(g);
  partial.left_wall_top = partial.right_wall_top = top;
  const auto inside = [&](double x, double y) {
    Particles p;
    p.add(x, y, 0.0, 0.0, mass, r);
    ParticleDeposit d(g);
    deposit(g, partial, p, d);
    double m = 0.0;
    for (int j = 1; j <= g.ny; ++j)
      for (int i = 1; i <= g.nx; ++i) m += d.mass(i, j);
    return m / mass;
  };
  const double below = top - 0.7 * g.dy, far = g.nx * g.dx;
  for (const auto& [x, expected] :
       {std::pair{-r, 0.0}, std::pair{r, 1.0}, std::pair{far + r, 0.0}, std::pair{far - r, 1.0}}) {
    EXPECT_NEAR(inside(x, below), expected, 1e-15) << x;
  }
  // Across the left wall's plane, from half a cell inside to half a cell outside, at heights over
  // the band where the fold fades, in steps of a thousandth of a cell: the inside fraction changes
  // by at most the box's own motion (1e-3) plus what the fold's ramp over a radius adds (f 1e-3 dx
  // / r).
  double worst = 0.0;
  for (double h : {0.0, 0.1, 0.25, 0.4, 0.49}) {
    const double y = top + h * g.dy;
    double last = inside(0.5 * g.dx, y);
    for (int k = 1; k <= 1000; ++k) {
      const double x = (0.5 - k * 1e-3) * g.dx;
      const double now = inside(x, y);
      worst = std::max(worst, std::abs(now - last));
      last = now;
    }
  }
  std::printf("grain over a wall's top: largest change of its inside fraction %.2e per 1e-3 dx\n",
              worst);
  EXPECT_LE(worst, 1e-3 * (1.0 + 0.5 / 0.48) + 1e-12);
}

TEST(ParticleRemap, gather_reads_the_cells_a_particle_gives_its_mass_to) {
  // The gather's weights are the deposit's: a particle gathering a field that is 1 in one cell and
  // 0 elsewhere reads the fraction of its mass it gave that cell, walls' folds included.
  const Grid g = seed_grid();
  const ParticleBox box = tray_box(g);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-0.5 * g.dx, (g.nx + 0.5) * g.dx);
  std::uniform_real_distribution<double> uy(-0.5 * g.dy, (g.ny + 0.5) * g.dy);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    Cloud c;
    c.add(ux(rng), uy(rng), 1.0);
    const Field m = deposit_all(g, c, box).mass;
    const PartWeights p = part_weights(g, box, c.p.x[0], c.p.y[0], c.p.radius[0]);
    for (int j = 0; j <= g.ny + 1; ++j) {
      for (int i = 0; i <= g.nx + 1; ++i) {
        const double q = gather(p, [&](int ii, int jj) { return ii == i && jj == j ? 1.0 : 0.0; });
        worst = std::max(worst, std::abs(q - m(i, j)));
      }
    }
  }
  std::printf("gather of a cell's indicator against the deposit: max difference %.2e\n", worst);
  EXPECT_EQ(worst, 0.0);
}

TEST(ParticleRemap, deposit_refuses_particles_outside_the_ghost_layer) {
  const Grid g = seed_grid();
  for (double bad : {-0.51 * g.dx, 1.0 + 0.51 * g.dx, std::nan("")}) {
    Cloud cx, cy;
    cx.add(bad, 0.25, 1.0);
    cy.add(0.5, bad, 1.0);
    EXPECT_THROW(deposit(g, cx), std::out_of_range);
    EXPECT_THROW(deposit(g, cy), std::out_of_range);
  }
  // The half cell outside each side is accepted: the box still lies in the ghost layer.
  Cloud edge;
  edge.add(-0.5 * g.dx, 0.25, 1.0);
  const Field f = deposit(g, edge);
  EXPECT_EQ(f(0, 25) + f(0, 26), 1.0);
  EXPECT_EQ((f.row(1) != 0.0).count(), 0);
}

}  // namespace
}  // namespace pinblast
