// Random packings of discs for the collision tests and benchmark.
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sim/particles/collisions.hpp"

namespace pinblast::testing {

// n particles with radii in [r_min, r_max] at random positions in a 2:1 box sized for the given
// packing fraction (sum of pi R^2 over the area), velocities uniform in [-speed, speed]. Only the
// box's extent is set; its sides are the caller's.
inline Particles random_particles(int n, double r_min, double r_max, double packing, double speed,
                                  unsigned seed, ParticleBox& box) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> r(n);
  double area = 0.0;
  for (double& q : r) {
    q = r_min + (r_max - r_min) * unit(rng);
    area += std::numbers::pi * q * q;
  }
  box.length = std::sqrt(2.0 * area / packing);
  box.height = 0.5 * box.length;
  Particles p;
  for (int k = 0; k < n; ++k) {
    p.add(box.length * unit(rng), box.height * unit(rng), speed * (2.0 * unit(rng) - 1.0),
          speed * (2.0 * unit(rng) - 1.0), sphere_mass(r[k], 2650.0), r[k]);
  }
  return p;
}

}  // namespace pinblast::testing
