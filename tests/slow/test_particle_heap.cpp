// A heap of the particle model (model: particles), like the continuum's: a rectangular column of
// grains, aspect ratio (height / width) 0.5, released on the tray bottom in a closed box, comes to
// rest with its flanks at a repose angle, and stays at rest. Smooth grains (particle_friction 0)
// spread flat and never stop; rough ones (Walton's friction with rotation, collisions.hpp) stand,
// below the sliding angle atan(mu) (26.6 deg at mu = 0.5): without rolling resistance a sphere
// rolls down a slope that would hold a block. With the grains' rolling resistance
// (particle_rolling_friction, the constant-torque couple) the pile stands at the sand's repose
// angle and comes to rest.
//
// The flank: the heap's surface on 1 cm bins of x (the highest particle top in each), a straight
// line fitted to the bins between 15 % and 85 % of the peak height on each side of the centre.
// At rest: the fastest grain at the frames (every 0.05 s) of the last 0.1 s, and the largest
// displacement over it divided by 0.1 s. docs/model-particles.md has the numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <vector>

#include "sim/run.hpp"
#include "tests/verification/continuum_scenes.hpp"

namespace pinblast::verification {
namespace {

constexpr double kLength = 0.6, kColumnWidth = 0.2, kColumnHeight = 0.1;
constexpr int kBins = 60;

struct Column {
  double friction = 0.5;  // layer.particle_friction
  double rolling = 0.0;   // layer.particle_rolling_friction
  int cells_per_cm = 1;   // lumps of 1 cm / cells_per_cm (one a cell)
  int sweeps = 2;         // particles.collision_sweeps
  double end_s = 3.0;
};

Scene heap_scene(const Column& c) {
  Scene s;
  s.model = Model::particles;
  s.domain = {kLength, 0.2, 0.02};
  s.grid = {60 * c.cells_per_cm, 20 * c.cells_per_cm};  // lumps of one cell, 20 n across
  s.time.end_s = c.end_s;
  s.time.courant = 0.4;
  s.time.output_every_s = 0.05;
  const BoundarySpec wall{BoundaryKind::wall, std::nullopt, 293.0};
  s.boundaries = {wall, wall, wall, wall};
  s.initial.gas = GasStateSpec{293.0, std::nullopt, 1.0e5, 0.0, 0.0};
  s.layer.height_m = 0.0;
  s.layer.particle_friction = c.friction;
  if (c.rolling > 0.0) s.layer.particle_rolling_friction = c.rolling;
  if (c.sweeps != 2) s.particles.collision_sweeps = c.sweeps;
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
  double max_drift_late = 0.0;        // largest displacement over the last 0.1 s, / 0.1 s
  std::array<double, 2> fastest{};    // where the fastest grain of the last 0.1 s was
};

Heap release_column(const Column& c) {
  const Scene s = heap_scene(c);
  const double end_s = c.end_s;
  Heap h;
  std::array<double, kBins> top{};
  std::map<long, std::array<double, 2>> start;  // positions 0.1 s before the end, by id
  FrameCapture F({}, true);
  F.hook = [&](const Frame& f) {
    if (!f.particles) return;
    const ParticleColumns& p = *f.particles;
    if (f.t >= end_s - 0.1 - 1e-9) {
      if (start.empty()) {
        for (std::size_t k = 0; k < p.id.size(); ++k) start[p.id[k]] = {p.x[k], p.y[k]};
      }
      for (std::size_t k = 0; k < p.id.size(); ++k) {
        const double speed = std::hypot(p.u[k], p.v[k]);
        if (speed > h.max_speed_late) h.max_speed_late = speed, h.fastest = {p.x[k], p.y[k]};
        const auto at = start.find(p.id[k]);
        if (at != start.end()) {
          h.max_drift_late = std::max(
              h.max_drift_late, std::hypot(p.x[k] - at->second[0], p.y[k] - at->second[1]) / 0.1);
        }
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
      "[heap] friction %.2f, rolling %.2f, %d sweeps, lumps %.1f cm, %.1f s (%ld steps, %.1f s "
      "wall): peak %.1f mm (column "
      "%.0f mm), "
      "flanks %.1f / %.1f deg, max speed over the last 0.1 s %.2e m/s (at %.3f, %.3f m), "
      "largest displacement over it / 0.1 s %.2e m/s\n",
      c.friction, c.rolling, c.sweeps, 1.0 / c.cells_per_cm, sum.t, sum.steps, sum.wall_s,
      1e3 * h.peak, 1e3 * kColumnHeight, h.angle_deg[0], h.angle_deg[1], h.max_speed_late,
      h.fastest[0], h.fastest[1], h.max_drift_late);
  return h;
}

TEST(ParticleHeap, rough_column_stands_with_flanks_below_the_sliding_angle) {
  const Heap h = release_column({.friction = 0.5});
  const double sliding = std::atan(0.5) * 180.0 / std::numbers::pi;
  std::printf("[heap] sliding angle atan(mu) %.1f deg\n", sliding);
  for (const double a : h.angle_deg) {
    EXPECT_GT(a, 5.0);
    EXPECT_LT(a, sliding);
  }
  EXPECT_GT(h.peak, 0.5 * kColumnHeight);
}

TEST(ParticleHeap, smooth_column_spreads_flat) {
  const Heap h = release_column({.friction = 0.0, .end_s = 1.5});
  for (const double a : h.angle_deg) EXPECT_LT(a, 5.0);
  EXPECT_LT(h.peak, 0.7 * kColumnHeight);
}

// Rolling resistance mu_r = 0.2 is the value at which this pile of 0.5 cm lumps stands at the
// sand's repose angle (the scan in docs/model-particles.md: 24.4, 28.8 and 33.8 deg at 0.15, 0.2
// and 0.3): the repose angle sets it, as DEM calibrations set a rolling friction. Four sweeps of
// the contacts a step carry the pile's weight to the floor; with two, its grains still jitter at
// 1.8e-3 m/s after 3 s.
TEST(ParticleHeap, rolling_resistance_stands_the_column_at_the_repose_angle_and_at_rest) {
  const double repose = Scene{}.layer.friction_angle_deg;
  const Heap h = release_column({.rolling = 0.2, .cells_per_cm = 2, .sweeps = 4});
  std::printf("[heap] repose angle %.1f deg (layer.friction_angle_deg), limit 3 deg\n", repose);
  for (const double a : h.angle_deg) EXPECT_NEAR(a, repose, 3.0);
  EXPECT_LT(h.max_speed_late, 1e-3);
  EXPECT_LT(h.max_drift_late, 1e-3);
}

}  // namespace
}  // namespace pinblast::verification
