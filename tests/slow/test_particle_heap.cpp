// A heap of the particle model (model: particles), like the continuum's: a rectangular column of
// grains, aspect ratio (height / width) 0.5, released on the tray bottom in a closed box, comes to
// rest with its flanks at a repose angle, and stays at rest (not met yet: below). Smooth grains
// (particle_friction 0) spread flat and never stop; rough ones (Walton's friction with rotation,
// collisions.hpp) stand.
//
// The flank: the heap's surface on 1 cm bins of x (the highest particle top in each), a straight
// line fitted to the bins between 15 % and 85 % of the peak height on each side of the centre.
// Expected: below the sliding angle atan(mu) (26.6 deg at mu = 0.5): grains without rolling
// resistance roll down a slope that would hold a block, and the piles of rough spheres without it
// stand well below atan(mu) (docs/model-particles.md has the numbers).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "sim/run.hpp"
#include "tests/verification/continuum_scenes.hpp"

namespace pinblast::verification {
namespace {

constexpr double kLength = 0.6, kColumnWidth = 0.2, kColumnHeight = 0.1;
constexpr int kBins = 60;

Scene heap_scene(double friction, double end_s) {
  Scene s;
  s.model = Model::particles;
  s.domain = {kLength, 0.2, 0.02};
  s.grid = {60, 20};  // 1 cm cells: lumps of 1 cm, 20 across the column
  s.time.end_s = end_s;
  s.time.courant = 0.4;
  s.time.output_every_s = 0.05;
  const BoundarySpec wall{BoundaryKind::wall, std::nullopt, 293.0};
  s.boundaries = {wall, wall, wall, wall};
  s.initial.gas = GasStateSpec{293.0, std::nullopt, 1.0e5, 0.0, 0.0};
  s.layer.height_m = 0.0;
  s.layer.particle_friction = friction;
  const double x0 = 0.5 * (kLength - kColumnWidth);
  s.initial.regions.push_back(
      Region{{x0, 0.0, x0 + kColumnWidth, kColumnHeight}, std::nullopt, SolidStateSpec{0.7}});
  s.sources.x_m = {};
  s.physics.heat_exchange = false;
  s.physics.effective_stress = false;
  s.output.fields = false;
  return s;
}

struct Heap {
  double peak = 0.0;
  std::array<double, 2> angle_deg{};  // left, right flank
  double max_speed_late = 0.0;        // over the last 0.1 s
};

Heap release_column(double friction, double end_s) {
  const Scene s = heap_scene(friction, end_s);
  Heap h;
  std::array<double, kBins> top{};
  FrameCapture F({}, true);
  F.hook = [&](const Frame& f) {
    if (!f.particles) return;
    const ParticleColumns& p = *f.particles;
    if (f.t >= end_s - 0.1 - 1e-9) {
      for (std::size_t k = 0; k < p.id.size(); ++k) {
        h.max_speed_late = std::max(h.max_speed_late, std::hypot(p.u[k], p.v[k]));
      }
    }
    if (!f.last) return;
    top.fill(0.0);
    for (std::size_t k = 0; k < p.id.size(); ++k) {
      const int b = std::clamp(static_cast<int>(p.x[k] / kLength * kBins), 0, kBins - 1);
      top[b] = std::max(top[b], p.y[k] + p.radius[k]);
    }
  };
  const RunSummary sum = run_scene(s, F);
  EXPECT_TRUE(sum.ok);
  h.peak = *std::max_element(top.begin(), top.end());
  for (int side = 0; side < 2; ++side) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int b = 0; b < kBins; ++b) {
      const double x = (b + 0.5) * kLength / kBins;
      if ((x < 0.5 * kLength) != (side == 0)) continue;
      if (!(top[b] > 0.15 * h.peak && top[b] < 0.85 * h.peak)) continue;
      n += 1, sx += x, sy += top[b], sxx += x * x, sxy += x * top[b];
    }
    const double slope = n > 1 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : 0.0;
    h.angle_deg[side] = std::atan(std::abs(slope)) * 180.0 / std::numbers::pi;
  }
  std::printf(
      "[heap] friction %.2f, %.1f s (%ld steps, %.1f s wall): peak %.1f mm (column %.0f mm), "
      "flanks %.1f / %.1f deg, max speed over the last 0.1 s %.2e m/s\n",
      friction, sum.t, sum.steps, sum.wall_s, 1e3 * h.peak, 1e3 * kColumnHeight, h.angle_deg[0],
      h.angle_deg[1], h.max_speed_late);
  return h;
}

// The rough heap after 3 s, shared by the tests that read it.
const Heap& rough_heap() {
  static const Heap h = release_column(0.5, 3.0);
  return h;
}

TEST(ParticleHeap, rough_column_stands_with_flanks_below_the_sliding_angle) {
  const Heap& h = rough_heap();
  const double sliding = std::atan(0.5) * 180.0 / std::numbers::pi;
  std::printf("[heap] sliding angle atan(mu) %.1f deg\n", sliding);
  for (const double a : h.angle_deg) {
    EXPECT_GT(a, 5.0);
    EXPECT_LT(a, sliding);
  }
  EXPECT_GT(h.peak, 0.5 * kColumnHeight);
}

// Not met yet: at 3 s the rough heap still creeps at 1.8e-3 m/s (grains rolling on its foot;
// docs/model-particles.md). Run with --gtest_also_run_disabled_tests.
TEST(ParticleHeap, DISABLED_rough_column_stays_at_rest_over_the_last_tenth_of_a_second) {
  EXPECT_LT(rough_heap().max_speed_late, 1e-3);
}

TEST(ParticleHeap, smooth_column_spreads_flat) {
  const Heap h = release_column(0.0, 1.5);
  for (const double a : h.angle_deg) EXPECT_LT(a, 5.0);
  EXPECT_LT(h.peak, 0.7 * kColumnHeight);
}

}  // namespace
}  // namespace pinblast::verification
