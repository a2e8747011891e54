// Properties of the particle model's collision stage (sim/particles/collisions.hpp): each pair
// collision conserves momentum and loses exactly the energy restitution takes, leaves the pair
// touching with its centre of mass in place; the cell list finds exactly the seed's exhaustive
// pairs; walls hold every particle below the layer's surface and open sides let them go; and a
// step allocates nothing once its buffers are sized. Rough contacts (Walton's friction with
// rotation) conserve linear momentum and angular momentum about the contact, never gain energy,
// stick with the tangential restitution or slide at Coulomb's bound, and with zero friction are
// the smooth collision bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <numbers>
#include <random>
#include <vector>

#include "sim/particles/collisions.hpp"
#include "sim/particles/particle_model.hpp"
#include "tests/count_allocations.hpp"  // every allocation of the program, counted
#include "tests/particle_packing.hpp"

namespace pinblast {
namespace {

using Vec = std::array<double, 2>;

ParticleBox open_box(double length, double height) {
  ParticleBox b;
  b.length = length;
  b.height = height;
  b.left = b.right = b.bottom = b.top = BoxSide::open;
  return b;
}

CollisionStage pair_stage(double e) {
  CollisionOptions o;
  o.restitution = o.wall_restitution = e;
  return CollisionStage(open_box(10.0, 10.0), o);
}

double kinetic_energy(const Particles& p) {
  double ke = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    ke += 0.5 * p.mass[k] * (p.u[k] * p.u[k] + p.v[k] * p.v[k]);
  }
  return ke;
}

Vec momentum(const Particles& p) {
  Vec m{0.0, 0.0};
  for (std::size_t k = 0; k < p.size(); ++k) {
    m[0] += p.mass[k] * p.u[k];
    m[1] += p.mass[k] * p.v[k];
  }
  return m;
}

// The scale of momentum round-off: sum of m |V|.
double momentum_scale(const Particles& p) {
  double s = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) s += p.mass[k] * std::hypot(p.u[k], p.v[k]);
  return s;
}

// Two overlapping discs at 5 + (0, 0) and 5 + offset; collides them once and checks momentum,
// the energy lost, the normal relative velocity after, and the tangential velocities.
void expect_pair_collision(double m1, double m2, double e, Vec offset, Vec v1, Vec v2) {
  Particles p;
  p.add(5.0, 5.0, v1[0], v1[1], m1, 0.4);
  p.add(5.0 + offset[0], 5.0 + offset[1], v2[0], v2[1], m2, 0.6);
  const double d = std::hypot(offset[0], offset[1]);
  ASSERT_LT(d, 1.0);
  const Vec n{offset[0] / d, offset[1] / d}, t{-n[1], n[0]};
  auto dot = [](Vec a, Vec b) { return a[0] * b[0] + a[1] * b[1]; };
  const double wn = dot({v2[0] - v1[0], v2[1] - v1[1]}, n);
  ASSERT_LT(wn, 0.0);
  const double mu = m1 * m2 / (m1 + m2);
  const double expected_loss = 0.5 * (1.0 - e * e) * mu * wn * wn;
  const double ke = kinetic_energy(p), scale = momentum_scale(p);
  const Vec mom = momentum(p);

  const CollisionCounts c = pair_stage(e).apply(p);
  EXPECT_EQ(c.collisions, 1);

  const Vec mom2 = momentum(p);
  EXPECT_LE(std::abs(mom2[0] - mom[0]), 1e-14 * scale);
  EXPECT_LE(std::abs(mom2[1] - mom[1]), 1e-14 * scale);
  // Relative to the loss; for e = 1 (no loss) relative to the energy.
  const double loss = ke - kinetic_energy(p);
  EXPECT_LE(std::abs(loss - expected_loss), 1e-12 * (expected_loss > 0.0 ? expected_loss : ke))
      << "m " << m1 << ", " << m2 << " e " << e;
  const Vec w1{p.u[0], p.v[0]}, w2{p.u[1], p.v[1]};
  EXPECT_NEAR(dot({w2[0] - w1[0], w2[1] - w1[1]}, n), -e * wn, 1e-14 * std::abs(wn));
  // Round-off relative to the pair's velocities (one of them may be at rest).
  const double speed = std::max(std::hypot(v1[0], v1[1]), std::hypot(v2[0], v2[1]));
  EXPECT_NEAR(dot(w1, t), dot(v1, t), 1e-14 * speed);
  EXPECT_NEAR(dot(w2, t), dot(v2, t), 1e-14 * speed);
}

constexpr std::array<std::array<double, 2>, 3> kMasses{{{1.0, 1.0}, {1.0, 3.0}, {2.5, 0.4}}};
constexpr std::array<double, 3> kRestitutions{0.0, 0.6, 1.0};

TEST(ParticleCollisions, head_on_collision_conserves_momentum_and_loses_energy_by_restitution) {
  // Velocities along the line of centres, which is not a grid axis.
  const Vec n{0.6, 0.8};
  for (const auto& m : kMasses) {
    for (double e : kRestitutions) {
      expect_pair_collision(m[0], m[1], e, {0.9 * n[0], 0.9 * n[1]}, {2.0 * n[0], 2.0 * n[1]},
                            {-1.0 * n[0], -1.0 * n[1]});
      // The lighter or heavier one at rest.
      expect_pair_collision(m[0], m[1], e, {0.9 * n[0], 0.9 * n[1]}, {3.0 * n[0], 3.0 * n[1]},
                            {0.0, 0.0});
    }
  }
}

TEST(ParticleCollisions, oblique_collision_keeps_tangential_velocity) {
  for (const auto& m : kMasses) {
    for (double e : kRestitutions) {
      expect_pair_collision(m[0], m[1], e, {0.45, 0.7}, {1.5, -0.3}, {-0.7, -0.4});
      expect_pair_collision(m[0], m[1], e, {-0.8, 0.1}, {0.2, 2.0}, {1.1, -1.3});
    }
  }
}

TEST(ParticleCollisions, separated_pair_just_touches_and_centre_of_mass_stays) {
  for (const auto& m : kMasses) {
    for (double e : kRestitutions) {
      Particles p;
      p.add(5.0, 5.0, 1.0, 0.5, m[0], 0.3);
      p.add(5.35, 5.4, -0.5, -0.2, m[1], 0.6);
      const double cx = (m[0] * p.x[0] + m[1] * p.x[1]) / (m[0] + m[1]);
      const double cy = (m[0] * p.y[0] + m[1] * p.y[1]) / (m[0] + m[1]);
      const Vec x1{p.x[0], p.y[0]}, x2{p.x[1], p.y[1]};
      ASSERT_EQ(pair_stage(e).apply(p).collisions, 1);
      EXPECT_NEAR(std::hypot(p.x[1] - p.x[0], p.y[1] - p.y[0]), 0.9, 1e-14 * 5.0);
      EXPECT_NEAR((m[0] * p.x[0] + m[1] * p.x[1]) / (m[0] + m[1]), cx, 1e-15 * 5.0);
      EXPECT_NEAR((m[0] * p.y[0] + m[1] * p.y[1]) / (m[0] + m[1]), cy, 1e-15 * 5.0);
      // Moved inversely to mass, along the line of centres (which stays where it was).
      const double s1 = std::hypot(p.x[0] - x1[0], p.y[0] - x1[1]);
      const double s2 = std::hypot(p.x[1] - x2[0], p.y[1] - x2[1]);
      EXPECT_NEAR(m[0] * s1, m[1] * s2, 1e-12 * m[0] * s1);
      const double cross =
          (x2[0] - x1[0]) * (p.y[1] - p.y[0]) - (x2[1] - x1[1]) * (p.x[1] - p.x[0]);
      EXPECT_NEAR(cross, 0.0, 1e-14);
    }
  }
}

TEST(ParticleCollisions, receding_pair_is_not_collided) {
  // Overlapping and separating; and overlapping and sliding (w.n = 0 exactly).
  for (const Vec& v2 : {Vec{1.5, 0.3}, Vec{1.0, -3.0}}) {
    Particles p;
    p.add(5.0, 5.0, 1.0, 2.0, 1.0, 0.5);
    p.add(5.8, 5.0, v2[0], v2[1], 2.0, 0.5);
    const Particles before = p;
    const CollisionCounts c = pair_stage(0.6).apply(p);
    EXPECT_EQ(c.pairs, 1);
    EXPECT_EQ(c.collisions, 0);
    EXPECT_EQ(p.x, before.x);
    EXPECT_EQ(p.y, before.y);
    EXPECT_EQ(p.u, before.u);
    EXPECT_EQ(p.v, before.v);
  }
}

using pinblast::testing::random_particles;

TEST(ParticleCollisions, cell_list_finds_the_same_pairs_as_exhaustive_search) {
  for (int n : {1000, 2500, 5000}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      ParticleBox box = open_box(1.0, 1.0);
      // Radii over a factor of five, dense enough for about one overlap per particle.
      Particles p = random_particles(n, 2e-4, 1e-3, 0.5, 0.0, seed + 17u * n, box);
      CellList cells;
      std::vector<ParticlePair> found, reference;
      cells.find_pairs(p, box, found);
      // A tenth of the particles each onto cell edges, cell corners, the domain's edges and
      // corners, and just outside it (leaving through an open side); the largest radius and so
      // the cells stay as they were.
      const double wx = box.length / cells.nx(), wy = box.height / cells.ny();
      std::mt19937 rng(seed);
      std::uniform_int_distribution<int> ix(0, cells.nx()), iy(0, cells.ny());
      const double length = box.length, height = box.height;
      for (int k = 0; k < n; ++k) {
        const bool low = k % 20 < 10;
        double& x = p.x[k];
        double& y = p.y[k];
        switch (k % 10) {
          case 0:
            x = ix(rng) * wx;
            break;
          case 1:
            y = iy(rng) * wy;
            break;
          case 2:
            x = ix(rng) * wx;
            y = iy(rng) * wy;
            break;
          case 3:
            x = low ? 0.0 : length;
            break;
          case 4:
            y = low ? 0.0 : height;
            break;
          case 5:
            x = low ? 0.0 : length;
            y = k % 40 < 20 ? 0.0 : height;
            break;
          case 6:
            x = low ? -0.7 * p.radius[k] : length + 0.7 * p.radius[k];
            break;
          case 7:
            y = height + 0.5 * p.radius[k];
            break;
          default:
            break;
        }
      }
      cells.find_pairs(p, box, found);
      find_pairs_exhaustive(p, reference);
      ASSERT_GT(reference.size(), static_cast<std::size_t>(n / 2));
      std::sort(found.begin(), found.end());
      std::sort(reference.begin(), reference.end());
      EXPECT_EQ(found, reference) << n << " particles, seed " << seed;
      EXPECT_TRUE(
          std::all_of(found.begin(), found.end(), [](const ParticlePair& q) { return q.i < q.j; }));
      std::printf("%d particles, seed %u: %zu pairs, %d x %d cells\n", n, seed, found.size(),
                  cells.nx(), cells.ny());
    }
  }
}

TEST(ParticleCollisions, cell_list_and_exhaustive_search_step_identically) {
  ParticleBox box;
  Particles a = random_particles(2000, 5e-4, 1e-3, 0.5, 2.0, 7u, box);
  box.top = BoxSide::wall;
  Particles b = a;
  CollisionOptions o;
  o.sweeps = 3;
  CollisionStage cell_list(box, o);
  o.search = PairSearch::exhaustive;
  CollisionStage exhaustive(box, o);
  const CollisionCounts ca = cell_list.apply(a), cb = exhaustive.apply(b);
  EXPECT_GT(ca.collisions, 100);
  EXPECT_EQ(ca.pairs, cb.pairs);
  EXPECT_EQ(ca.collisions, cb.collisions);
  EXPECT_EQ(ca.wall_hits, cb.wall_hits);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
}

TEST(ParticleCollisions, many_contacts_conserve_momentum_and_never_gain_energy) {
  ParticleBox box;
  Particles p = random_particles(3000, 5e-4, 1e-3, 0.5, 2.0, 11u, box);
  box.left = box.right = box.bottom = box.top = BoxSide::open;  // walls would take momentum
  const Vec mom = momentum(p);
  const double ke = kinetic_energy(p), scale = momentum_scale(p);
  CollisionOptions o;
  o.sweeps = 4;
  const CollisionCounts c = CollisionStage(box, o).apply(p);
  EXPECT_GT(c.collisions, 1000);
  const Vec mom2 = momentum(p);
  EXPECT_LE(std::abs(mom2[0] - mom[0]), 1e-14 * scale);
  EXPECT_LE(std::abs(mom2[1] - mom[1]), 1e-14 * scale);
  EXPECT_LT(kinetic_energy(p), ke);
  std::printf("%ld collisions, kinetic energy %.4g -> %.4g\n", c.collisions, ke, kinetic_energy(p));
}

TEST(ParticleCollisions, wall_reflects_normal_velocity_and_keeps_particle_inside) {
  ParticleBox box;
  box.length = 2.0;
  box.height = 1.0;
  box.left = box.right = box.bottom = box.top = BoxSide::wall;
  const double e = 0.6, r = 0.1;
  Particles p;
  p.add(0.05, 0.5, -3.0, 0.7, 1.0, r);   // into the left wall
  p.add(1.97, 0.5, 3.0, -0.2, 1.0, r);   // right
  p.add(1.0, -0.02, 0.4, -2.0, 1.0, r);  // bottom, centre already beyond
  p.add(1.0, 0.95, -0.1, 1.5, 1.0, r);   // top
  p.add(0.02, 0.2, 0.5, 0.0, 1.0, r);    // in the left wall but leaving it: put back only
  CollisionOptions o;
  o.restitution = o.wall_restitution = e;
  const CollisionCounts c = CollisionStage(box, o).apply(p);
  EXPECT_EQ(c.wall_hits, 5);
  EXPECT_EQ(p.x[0], r);
  EXPECT_EQ(p.u[0], 3.0 * e);
  EXPECT_EQ(p.v[0], 0.7);
  EXPECT_DOUBLE_EQ(p.x[1], 2.0 - r);
  EXPECT_EQ(p.u[1], -3.0 * e);
  EXPECT_EQ(p.v[1], -0.2);
  EXPECT_EQ(p.y[2], r);
  EXPECT_EQ(p.v[2], 2.0 * e);
  EXPECT_EQ(p.u[2], 0.4);
  EXPECT_DOUBLE_EQ(p.y[3], 1.0 - r);
  EXPECT_EQ(p.v[3], -1.5 * e);
  EXPECT_EQ(p.x[4], r);
  EXPECT_EQ(p.u[4], 0.5);
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_GE(p.x[k] - r, 0.0);
    EXPECT_LE(p.x[k] + r, 2.0 + 1e-15);
    EXPECT_GE(p.y[k] - r, 0.0);
    EXPECT_LE(p.y[k] + r, 1.0 + 1e-15);
  }
}

TEST(ParticleCollisions, no_particle_crosses_a_wall_below_the_layer_surface) {
  // The tray: bottom wall, side walls up to the layer's surface, open above and at the top.
  // Grains thrown in every direction at up to 5 diameters per step, under gravity.
  ParticleBox box;
  Particles p = random_particles(3000, 1e-3, 2e-3, 0.3, 20.0, 5u, box);
  box.left = box.right = box.bottom = BoxSide::wall;
  box.top = BoxSide::open;
  box.left_wall_top = box.right_wall_top = 0.4 * box.height;
  CollisionStage stage(box, CollisionOptions{});
  const double dt = 5e-4, g = 9.81;
  long wall_hits = 0, left_sides = 0, fell_outside = 0;
  double mass_out = 0.0;
  for (int step = 0; step < 400; ++step) {
    for (std::size_t k = 0; k < p.size(); ++k) {
      p.v[k] -= g * dt;
      p.x[k] += p.u[k] * dt;
      p.y[k] += p.v[k] * dt;
    }
    wall_hits += stage.apply(p, nullptr, dt).wall_hits;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double r = p.radius[k];
      ASSERT_GE(p.y[k] - r, 0.0) << "step " << step;
      if (p.y[k] < box.left_wall_top) {
        // Below the walls' top a disc is on one side of each: inside the tray, or outside it
        // having gone over the top (held off the outer face), never across the plate.
        const bool out = p.x[k] < 0.0 || p.x[k] > box.length;
        if (out) {
          ASSERT_TRUE(p.x[k] + r <= 0.0 || p.x[k] - r >= box.length) << "step " << step;
          ++fell_outside;
        } else {
          ASSERT_GE(p.x[k] - r, 0.0) << "step " << step;
          ASSERT_LE(p.x[k] + r, box.length + 1e-15) << "step " << step;
        }
      } else {
        left_sides += p.x[k] < 0.0 || p.x[k] > box.length;
      }
    }
    mass_out += remove_escaped(p, box);
  }
  EXPECT_GT(wall_hits, 1000);
  EXPECT_GT(left_sides, 10);  // the sides are open above the surface
  EXPECT_GT(fell_outside, 0);  // and a disc gone over a wall can fall past its top outside
  std::printf(
      "%ld wall contacts, %ld left by the sides above the surface, %ld fell past a wall's top "
      "outside it, %zu remain\n",
      wall_hits, left_sides, fell_outside, p.size());
  EXPECT_GT(mass_out, 0.0);
}

TEST(ParticleCollisions, open_side_lets_particles_leave) {
  ParticleBox box;
  box.length = 2.0;
  box.height = 1.0;
  box.left = BoxSide::open;
  box.right = BoxSide::wall;
  box.right_wall_top = 0.5;
  box.top = BoxSide::open;
  const double r = 0.05, dt = 0.02;  // the step's move that brought them here: x - u dt before
  Particles p;
  p.add(-0.01, 0.2, -1.0, 0.0, 1.0, r);  // through the open left side
  p.add(2.01, 0.7, 1.0, 0.3, 2.0, r);    // right, above the wall's top
  p.add(2.01, 0.3, 1.0, 0.3, 4.0, r);    // right, from 1.99: through the wall below its top
  p.add(1.0, 1.02, 0.0, 2.0, 8.0, r);    // through the open top
  p.add(2.03, 0.1, 0.5, 0.0, 16.0, r);   // right, outside the wall below its top, from outside
  p.add(2.01, 0.48, 1.0, -3.0, 32.0, r);  // from (1.99, 0.54): over the top at 0.51, then below
  const Particles before = p;
  const CollisionCounts c = CollisionStage(box, CollisionOptions{}).apply(p, nullptr, dt);
  EXPECT_EQ(c.wall_hits, 3);
  for (int k : {0, 1, 3}) {
    EXPECT_EQ(p.x[k], before.x[k]);
    EXPECT_EQ(p.y[k], before.y[k]);
    EXPECT_EQ(p.u[k], before.u[k]);
    EXPECT_EQ(p.v[k], before.v[k]);
  }
  EXPECT_DOUBLE_EQ(p.x[2], 2.0 - r);  // put back inside
  EXPECT_DOUBLE_EQ(p.x[4], 2.0 + r);  // held off the outer face
  EXPECT_DOUBLE_EQ(p.x[5], 2.0 + r);
  EXPECT_EQ(p.u[4], 0.5);  // moving away from the face: not reflected
  EXPECT_EQ(remove_escaped(p, box), 1.0 + 2.0 + 8.0 + 16.0 + 32.0);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.mass[0], 4.0);
}

TEST(ParticleCollisions, scene_sides_hold_the_layer_like_the_continuum_model) {
  Scene scene;  // outflow sides and top, wall bottom
  scene.layer.height_m = 0.15;
  scene.layer.restitution = 0.35;
  scene.boundaries.right.kind = BoundaryKind::wall;
  const ParticleBox box = particle_box(scene);
  EXPECT_EQ(box.length, scene.domain.length_m);
  EXPECT_EQ(box.height, scene.domain.height_m);
  EXPECT_EQ(box.left, BoxSide::wall);
  EXPECT_EQ(box.left_wall_top, 0.15);
  EXPECT_EQ(box.right, BoxSide::wall);
  EXPECT_EQ(box.right_wall_top, std::numeric_limits<double>::infinity());
  EXPECT_EQ(box.bottom, BoxSide::wall);
  EXPECT_EQ(box.top, BoxSide::open);
  const CollisionOptions o = collision_options(scene.layer);
  EXPECT_EQ(o.restitution, 0.35);
  EXPECT_EQ(o.wall_restitution, 0.35);
}

TEST(ParticleCollisions, step_does_not_allocate_after_the_first) {
  ParticleBox box;
  Particles p = random_particles(4000, 5e-4, 1e-3, 0.4, 2.0, 3u, box);
  CollisionOptions o;
  o.sweeps = 2;
  CollisionStage stage(box, o);
  stage.apply(p);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> jitter(0.0, 2e-4);
  for (int step = 0; step < 5; ++step) {
    for (std::size_t k = 0; k < p.size(); ++k) p.x[k] += jitter(rng), p.y[k] += jitter(rng);
    const long before = g_allocations;
    const CollisionCounts c = stage.apply(p);
    EXPECT_EQ(g_allocations - before, 0) << "step " << step;
    EXPECT_GT(c.pairs, 0);
  }
}

// ---- Rough contacts (Walton's model, collisions.hpp) ----

// Translational and rotational kinetic energy (spheres: I = 2/5 m R^2).
double total_kinetic_energy(const Particles& p) {
  double ke = kinetic_energy(p);
  for (std::size_t k = 0; k < p.size(); ++k) {
    ke += 0.5 * kSphereInertia * p.mass[k] * p.radius[k] * p.radius[k] * p.omega[k] * p.omega[k];
  }
  return ke;
}

// Angular momentum about the point c: orbital sum m (x - c) x V and the spins I omega.
double angular_momentum(const Particles& p, const std::vector<double>& x,
                        const std::vector<double>& y, Vec c) {
  double l = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    l += p.mass[k] * ((x[k] - c[0]) * p.v[k] - (y[k] - c[1]) * p.u[k]);
    l += kSphereInertia * p.mass[k] * p.radius[k] * p.radius[k] * p.omega[k];
  }
  return l;
}

CollisionStage rough_pair_stage(double e, double mu, double beta0) {
  CollisionOptions o;
  o.restitution = o.wall_restitution = e;
  o.roughness = {mu, beta0};
  return CollisionStage(open_box(10.0, 10.0), o);
}

struct RoughCase {
  double m1, m2, r1, r2;
  Vec offset, v1, v2;
  double w1, w2;  // spins
};

// A spread of pairs: masses, radii, spins, glancing and head-on.
std::vector<RoughCase> rough_cases() {
  std::vector<RoughCase> cases;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.3, 3.0);
  for (int k = 0; k < 200; ++k) {
    RoughCase c{pos(rng), pos(rng), 0.2 + 0.2 * pos(rng), 0.2 + 0.2 * pos(rng), {}, {}, {}, 0, 0};
    const double a = std::numbers::pi * u(rng), d = 0.95 * (c.r1 + c.r2);
    c.offset = {d * std::cos(a), d * std::sin(a)};
    c.v1 = {2.0 * u(rng), 2.0 * u(rng)};
    c.v2 = {2.0 * u(rng), 2.0 * u(rng)};
    c.w1 = 10.0 * u(rng);
    c.w2 = 10.0 * u(rng);
    cases.push_back(c);
  }
  return cases;
}

Particles rough_pair(const RoughCase& c) {
  Particles p;
  p.add(5.0, 5.0, c.v1[0], c.v1[1], c.m1, c.r1);
  p.add(5.0 + c.offset[0], 5.0 + c.offset[1], c.v2[0], c.v2[1], c.m2, c.r2);
  p.omega = {c.w1, c.w2};
  return p;
}

// The pair's contact point, dividing the line of centres in the ratio of the radii, at the
// positions of the impulse.
Vec contact_point(const RoughCase& rc) {
  const double d = std::hypot(rc.offset[0], rc.offset[1]), lambda = d / (rc.r1 + rc.r2);
  return {5.0 + lambda * rc.r1 * rc.offset[0] / d, 5.0 + lambda * rc.r1 * rc.offset[1] / d};
}

// Sum of |m (x - c) x V| + |I omega| over the particles: the round-off scale of their angular
// momentum about c.
double angular_momentum_scale(const Particles& p, Vec c) {
  double scale = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    scale += p.mass[k] * std::hypot(p.x[k] - c[0], p.y[k] - c[1]) * std::hypot(p.u[k], p.v[k]) +
             kSphereInertia * p.mass[k] * p.radius[k] * p.radius[k] * std::abs(p.omega[k]);
  }
  return scale;
}

constexpr std::array<double, 3> kFrictions{0.05, 0.5, 5.0};
constexpr std::array<double, 4> kTangentialRestitutions{-1.0, 0.0, 0.35, 1.0};

TEST(ParticleCollisions, rough_collision_conserves_linear_momentum) {
  double worst = 0.0;
  long collided = 0;
  for (const RoughCase& rc : rough_cases()) {
    for (double mu : kFrictions) {
      Particles p = rough_pair(rc);
      const Vec mom = momentum(p);
      const double scale = momentum_scale(p);
      collided += rough_pair_stage(0.6, mu, 0.35).apply(p).collisions;
      const Vec mom2 = momentum(p);
      worst =
          std::max({worst, std::abs(mom2[0] - mom[0]) / scale, std::abs(mom2[1] - mom[1]) / scale});
    }
  }
  std::printf("[rough momentum] %ld collisions, largest |dP| / sum m|V| %.2e (limit 1e-14)\n",
              collided, worst);
  EXPECT_GT(collided, 100);
  EXPECT_LE(worst, 1e-14);
}

TEST(ParticleCollisions, rough_collision_conserves_angular_momentum_about_the_contact) {
  double worst = 0.0;
  long collided = 0;
  for (const RoughCase& rc : rough_cases()) {
    for (double mu : kFrictions) {
      for (double beta0 : kTangentialRestitutions) {
        Particles p = rough_pair(rc);
        const Vec c = contact_point(rc);
        const std::vector<double> x = p.x, y = p.y;
        const double l0 = angular_momentum(p, x, y, c);
        const double scale = angular_momentum_scale(p, c);
        if (rough_pair_stage(0.6, mu, beta0).apply(p).collisions == 0) continue;
        ++collided;
        worst = std::max(worst, std::abs(angular_momentum(p, x, y, c) - l0) / scale);
      }
    }
  }
  std::printf("[rough angular momentum] %ld collisions, largest |dL| / scale %.2e (limit 1e-14)\n",
              collided, worst);
  EXPECT_GT(collided, 100);
  EXPECT_LE(worst, 1e-14);
}

TEST(ParticleCollisions, rough_collision_never_gains_energy_and_loses_what_walton_predicts) {
  // Delta KE = -(1 - e^2) mu w_n^2 / 2 - (1 - beta^2) m_t g_t^2 / 2, beta from g_t' = -beta g_t.
  double smallest_loss = std::numeric_limits<double>::infinity(), worst_formula = 0.0;
  long collided = 0, sliding = 0;
  for (const RoughCase& rc : rough_cases()) {
    for (double mu : kFrictions) {
      for (double beta0 : kTangentialRestitutions) {
        for (double e : kRestitutions) {
          Particles p = rough_pair(rc);
          const double d = std::hypot(rc.offset[0], rc.offset[1]), lambda = d / (rc.r1 + rc.r2);
          const Vec n{rc.offset[0] / d, rc.offset[1] / d}, t{-n[1], n[0]};
          auto contact = [&](const Particles& q) {
            const double wx = q.u[1] - q.u[0], wy = q.v[1] - q.v[0];
            return std::array<double, 2>{
                wx * n[0] + wy * n[1],
                wx * t[0] + wy * t[1] -
                    lambda * (q.radius[0] * q.omega[0] + q.radius[1] * q.omega[1])};
          };
          const auto [wn, gt] = contact(p);
          const double ke = total_kinetic_energy(p);
          if (rough_pair_stage(e, mu, beta0).apply(p).collisions == 0) continue;
          ++collided;
          const double loss = ke - total_kinetic_energy(p);
          smallest_loss = std::min(smallest_loss, loss / ke);
          const double gt2 = contact(p)[1];
          const double red = rc.m1 * rc.m2 / (rc.m1 + rc.m2);
          const double mt = red * kSphereInertia / (kSphereInertia + lambda * lambda);
          const double beta = -gt2 / gt;
          if (beta < beta0 - 1e-9) ++sliding;
          EXPECT_GE(beta, -1.0 - 1e-12);
          EXPECT_LE(beta, beta0 + 1e-12);
          const double expected =
              0.5 * (1.0 - e * e) * red * wn * wn + 0.5 * (1.0 - beta * beta) * mt * gt * gt;
          worst_formula = std::max(worst_formula, std::abs(loss - expected) / ke);
        }
      }
    }
  }
  std::printf(
      "[rough energy] %ld collisions (%ld sliding), smallest loss / KE %.3e (limit "
      ">= -1e-14), largest |loss - Walton| / KE %.2e (limit 1e-12)\n",
      collided, sliding, smallest_loss, worst_formula);
  EXPECT_GT(sliding, 100);
  EXPECT_GE(smallest_loss, -1e-14);
  EXPECT_LE(worst_formula, 1e-12);
}

TEST(ParticleCollisions,
     rough_contact_sticks_with_tangential_restitution_or_slides_at_coulomb_bound) {
  // Sticking: g_t' = -beta0 g_t; sliding: |J_t| = mu J_n, the tangential impulse opposing g_t.
  for (const auto& [mu, sticks] : {std::pair{5.0, true}, std::pair{0.1, false}}) {
    Particles p;
    p.add(5.0, 5.0, 1.0, 0.0, 1.0, 0.5);   // approaching along x, n = (1, 0), t = (0, 1)
    p.add(5.9, 5.0, -1.0, 0.3, 2.0, 0.5);  // sliding up past the first
    p.omega = {4.0, -1.0};
    const double lambda = 0.9;  // d / (R_1 + R_2): the arms are 0.9 R
    const double gt = 0.3 - lambda * (0.5 * 4.0 - 0.5 * 1.0), wn = -2.0;
    const double beta0 = 0.35, e = 0.6, red = 2.0 / 3.0;
    const double v1 = p.v[1];
    ASSERT_EQ(rough_pair_stage(e, mu, beta0).apply(p).collisions, 1);
    const double jt = 2.0 * (p.v[1] - v1), jn = (1.0 + e) * red * -wn;
    const double gt2 = p.v[1] - p.v[0] - lambda * (0.5 * p.omega[0] + 0.5 * p.omega[1]);
    std::printf("[rough %s] mu %.2f: g_t %.4f -> %.4f, J_t %.5f, mu J_n %.5f\n",
                sticks ? "stick" : "slide", mu, gt, gt2, jt, mu * jn);
    if (sticks) {
      EXPECT_NEAR(gt2, -beta0 * gt, 1e-14);
      EXPECT_LT(std::abs(jt), mu * jn);
    } else {
      EXPECT_NEAR(std::abs(jt), mu * jn, 1e-14);
      EXPECT_LT(jt * gt, 0.0);
      EXPECT_GT(gt2 / gt, -beta0);
    }
  }
}

TEST(ParticleCollisions, zero_friction_is_the_smooth_collision_bit_for_bit) {
  ParticleBox box;
  Particles p = random_particles(3000, 5e-4, 1e-3, 0.5, 2.0, 5u, box);
  box.left = box.right = box.bottom = box.top = BoxSide::wall;
  Particles q = p;
  for (std::size_t k = 0; k < q.size(); ++k) q.omega[k] = 0.1 * static_cast<double>(k % 7);
  const std::vector<double> spins = q.omega;
  CollisionOptions smooth, zero;
  smooth.sweeps = zero.sweeps = 2;
  zero.roughness = {0.0, 0.9};
  CollisionStage(box, smooth).apply(p);
  const CollisionCounts c = CollisionStage(box, zero).apply(q);
  EXPECT_GT(c.collisions, 1000);
  EXPECT_EQ(p.x, q.x);
  EXPECT_EQ(p.y, q.y);
  EXPECT_EQ(p.u, q.u);
  EXPECT_EQ(p.v, q.v);
  EXPECT_EQ(q.omega, spins);  // never read or written
}

TEST(ParticleCollisions,
     rough_walls_conserve_angular_momentum_about_the_contact_and_never_gain_energy) {
  // One grain into each wall with spin and a tangential velocity: the wall's impulse acts at the
  // contact point, so the grain's angular momentum about that point stays; a rough wall takes
  // energy, and a grain sliding along the bottom starts to roll (beta0 = 0: g_t' = 0).
  ParticleBox box;
  box.length = 2.0;
  box.height = 1.0;
  box.left = box.right = box.bottom = box.top = BoxSide::wall;
  const double r = 0.1;
  struct Hit {
    Vec x, v;
    double omega;
    Vec contact_dir;  // from the centre to the contact, after the grain is put back
  };
  const std::array<Hit, 4> hits{{{{0.05, 0.5}, {-3.0, 0.7}, 5.0, {-1, 0}},
                                 {{1.97, 0.5}, {3.0, -0.2}, -2.0, {1, 0}},
                                 {{1.0, 0.05}, {0.4, -2.0}, 1.0, {0, -1}},
                                 {{1.0, 0.95}, {-0.1, 1.5}, -7.0, {0, 1}}}};
  for (double mu : kFrictions) {
    for (double beta0 : kTangentialRestitutions) {
      for (const Hit& h : hits) {
        Particles p;
        p.add(h.x[0], h.x[1], h.v[0], h.v[1], 1.3, r);
        p.omega[0] = h.omega;
        CollisionOptions o;
        o.restitution = o.wall_restitution = 0.6;
        o.roughness = {mu, beta0};
        const double ke = total_kinetic_energy(p);
        const Particles before = p;
        ASSERT_EQ(CollisionStage(box, o).apply(p).wall_hits, 1);
        // The contact on the wall; the impulse acts there at the corrected position.
        const Vec c{p.x[0] + r * h.contact_dir[0], p.y[0] + r * h.contact_dir[1]};
        const double l0 = angular_momentum(before, p.x, p.y, c);
        const double l1 = angular_momentum(p, p.x, p.y, c);
        // The wall's normal impulse has no arm about its own contact point: only the tangential
        // one, which the spin balances.
        EXPECT_NEAR(l1, l0, 1e-14 * 1.3 * 4.0) << "mu " << mu << " beta0 " << beta0;
        EXPECT_LE(total_kinetic_energy(p), ke * (1.0 + 1e-15));
      }
    }
  }
  Particles p;
  p.add(1.0, 0.05, 2.0, -0.5, 1.0, r);  // sliding to +x into the bottom, no spin
  CollisionOptions o;
  o.roughness = {5.0, 0.0};
  CollisionStage(box, o).apply(p);
  std::printf("[rough bottom] u %.4f m/s, -omega R %.4f m/s (rolling: equal), 5/7 of 2: %.4f\n",
              p.u[0], -p.omega[0] * r, 2.0 * 5.0 / 7.0);
  EXPECT_NEAR(p.u[0], -p.omega[0] * r, 1e-14);
  EXPECT_NEAR(p.u[0], 2.0 * 5.0 / 7.0, 1e-14);
}

// ---- Rolling resistance (the constant-torque couple, collisions.hpp) ----

constexpr std::array<double, 3> kRollingFrictions{0.02, 0.3, 1.0};

TEST(ParticleCollisions,
     rolling_resistance_only_slows_the_relative_rotation_and_keeps_both_momenta) {
  // The couple acts after Walton's impulse on the same state: the velocities are Walton's bit
  // for bit, the relative rotation omega_i - omega_j lies between Walton's and zero, the energy
  // is at most Walton's, and the angular momentum about the contact is kept.
  double worst_l = 0.0, worst_gain = -std::numeric_limits<double>::infinity();
  long collided = 0, slowed = 0, stopped = 0;
  for (const RoughCase& rc : rough_cases()) {
    for (double mu : kFrictions) {
      for (double mu_r : kRollingFrictions) {
        Particles walton = rough_pair(rc), p = rough_pair(rc);
        const Vec c = contact_point(rc);
        const std::vector<double> x = p.x, y = p.y;
        const double l0 = angular_momentum(p, x, y, c);
        const double scale = angular_momentum_scale(p, c);
        if (rough_pair_stage(0.6, mu, 0.35).apply(walton).collisions == 0) continue;
        CollisionOptions o;
        o.restitution = o.wall_restitution = 0.6;
        o.roughness = {mu, 0.35, mu_r};
        ASSERT_EQ(CollisionStage(open_box(10.0, 10.0), o).apply(p).collisions, 1);
        ++collided;
        EXPECT_EQ(p.u, walton.u);
        EXPECT_EQ(p.v, walton.v);
        EXPECT_EQ(p.x, walton.x);
        EXPECT_EQ(p.y, walton.y);
        const double rw = walton.omega[0] - walton.omega[1], rr = p.omega[0] - p.omega[1];
        EXPECT_GE(rr * rw, -1e-14 * rw * rw);  // never reversed (a stopped one: round-off)
        EXPECT_LE(std::abs(rr), std::abs(rw) * (1 + 1e-15));  // only slowed
        if (std::abs(rr) < std::abs(rw) * (1 - 1e-12)) ++slowed;
        if (std::abs(rr) <= 1e-12 * std::abs(rw)) ++stopped;
        worst_gain = std::max(worst_gain, (total_kinetic_energy(p) - total_kinetic_energy(walton)) /
                                              total_kinetic_energy(walton));
        worst_l = std::max(worst_l, std::abs(angular_momentum(p, x, y, c) - l0) / scale);
      }
    }
  }
  std::printf(
      "[rolling] %ld collisions (%ld slowed, %ld stopped): largest energy above Walton's / KE "
      "%.2e (limit <= 1e-15), |dL| / scale %.2e (limit 1e-14)\n",
      collided, slowed, stopped, worst_gain, worst_l);
  EXPECT_GT(slowed, 500);
  EXPECT_GT(stopped, 50);
  EXPECT_LE(worst_gain, 1e-15);
  EXPECT_LE(worst_l, 1e-14);
}

// A grain rolling on the floor under gravity, stepped as the particle model steps it (gravity,
// move, collide): the couple mu_r R m g against its spin takes angular momentum about the contact
// at that rate, so the rolling grain (u = omega R, L = (1 + q) m R u) decelerates at
// mu_r g / (1 + q), stops in u0 (1 + q) / (mu_r g) and stays stopped; without the couple it rolls
// on.
struct Rolled {
  double deceleration = 0.0;  // fitted over [0.1, 0.9] of the predicted stopping time
  double speed_after = 0.0;   // largest |u| over [1.2, 2] stopping times
};

Rolled roll_on_the_floor(double mu_r, double beta0) {
  ParticleBox box;
  box.length = 2.0;
  box.height = 1.0;
  box.left = box.right = box.bottom = box.top = BoxSide::wall;
  const double r = 0.005, g = 9.81, u0 = 0.1, dt = 1e-5;
  constexpr double q = kSphereInertia;
  Particles p;
  p.add(0.5, r, u0, 0.0, 1e-3, r);
  p.omega[0] = -u0 / r;  // rolling to +x: the contact point (u + omega R) at rest
  CollisionOptions o;
  o.roughness = {0.5, beta0, mu_r};
  CollisionStage stage(box, o);
  const double t_stop = mu_r > 0.0 ? u0 * (1.0 + q) / (mu_r * g) : 0.15;
  double n = 0, st = 0, su = 0, stt = 0, stu = 0;
  Rolled out;
  for (long k = 1; k * dt <= 2.0 * t_stop; ++k) {
    const double t = k * dt;
    p.v[0] -= g * dt;
    p.x[0] += p.u[0] * dt;
    p.y[0] += p.v[0] * dt;
    stage.apply(p, nullptr, dt);
    if (t > 0.1 * t_stop && t < 0.9 * t_stop) {
      n += 1, st += t, su += p.u[0], stt += t * t, stu += t * p.u[0];
    }
    if (t > 1.2 * t_stop) out.speed_after = std::max(out.speed_after, std::abs(p.u[0]));
  }
  out.deceleration = -(n * stu - st * su) / (n * stt - st * st);
  return out;
}

TEST(ParticleCollisions, rolling_grain_on_the_floor_decelerates_at_mu_r_g_over_one_plus_q) {
  for (const double beta0 : {0.0, 0.35}) {
    for (const double mu_r : {0.05, 0.2}) {
      const Rolled r = roll_on_the_floor(mu_r, beta0);
      const double expected = mu_r * 9.81 / (1.0 + kSphereInertia);
      std::printf(
          "[rolling floor] beta0 %.2f, mu_r %.2f: deceleration %.5f m/s^2 (mu_r g / (1 + q) "
          "%.5f, %+.4f %%), speed after stopping %.2e m/s\n",
          beta0, mu_r, r.deceleration, expected, 100.0 * (r.deceleration / expected - 1.0),
          r.speed_after);
      EXPECT_NEAR(r.deceleration / expected, 1.0, 1e-3);
      EXPECT_LT(r.speed_after, 1e-6);
    }
  }
  const Rolled free = roll_on_the_floor(0.0, 0.35);
  std::printf("[rolling floor] mu_r 0: deceleration %.2e m/s^2\n", free.deceleration);
  EXPECT_LT(std::abs(free.deceleration), 1e-3);
}

TEST(ParticleCollisions, scene_keys_reach_the_particle_model_s_contact_stage) {
  Scene scene;
  scene.model = Model::particles;
  scene.layer.height_m = 0.05;
  const Grid g(20, 10, scene.domain.length_m, scene.domain.height_m, scene.domain.thickness_m);
  const CollisionOptions plain = ParticleSolver(g, scene).contact_options();
  EXPECT_EQ(plain.sweeps, 2);
  EXPECT_EQ(plain.roughness.rolling, 0.0);
  scene.layer.particle_friction = 0.5;
  scene.layer.particle_rolling_friction = 0.2;
  scene.particles.collision_sweeps = 4;
  const CollisionOptions given = ParticleSolver(g, scene).contact_options();
  EXPECT_EQ(given.sweeps, 4);
  EXPECT_EQ(given.roughness.friction, 0.5);
  EXPECT_EQ(given.roughness.rolling, 0.2);
}

TEST(ParticleCollisions, layer_keys_give_the_roughness) {
  Scene scene;
  scene.layer.particle_friction = 0.4;
  scene.layer.particle_tangential_restitution = -0.2;
  const CollisionOptions o = collision_options(scene.layer);
  EXPECT_EQ(o.roughness.friction, 0.4);
  EXPECT_EQ(o.roughness.tangential_restitution, -0.2);
  CollisionOptions bad;
  bad.roughness = {-0.1, 0.35};
  EXPECT_THROW(CollisionStage(ParticleBox{}, bad), std::invalid_argument);
  bad.roughness = {0.5, 1.5};
  EXPECT_THROW(CollisionStage(ParticleBox{}, bad), std::invalid_argument);
  bad.roughness = {0.5, 0.35, -0.1};
  EXPECT_THROW(CollisionStage(ParticleBox{}, bad), std::invalid_argument);
  bad.roughness = {0.0, 0.35, 0.1};  // smooth grains never turn
  EXPECT_THROW(CollisionStage(ParticleBox{}, bad), std::invalid_argument);
  scene.layer.particle_rolling_friction = 0.25;
  EXPECT_EQ(collision_options(scene.layer).roughness.rolling, 0.25);
}

}  // namespace
}  // namespace pinblast
