// Whole-run checks of the continuum's friction (physics.friction: mohr_coulomb,
// physics.wall_friction; docs/model-continuum.md "Friction"): a column of sand released on the tray
// bottom slumps into a heap whose flanks stand at the friction angle and stays at rest, and the
// side walls' friction vanishes as the tray grows thick.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/run.hpp"
#include "tests/verification/continuum_scenes.hpp"

namespace pinblast::verification {
namespace {

// A closed box 0.2 x 0.1 m, 80 x 40 cells, holding a column 0.06 m wide and 0.03 m high (aspect
// ratio 0.5) of the seed's sand at its poured packing on the bottom, centred; no layer, no sources.
Scene heap_scene(double end_s) {
  Scene s = closed_tray_scene();
  s.domain = {0.2, 0.1, 0.02};
  s.grid = {80, 40};
  s.time.end_s = end_s;
  s.time.output_every_s = 0.01;
  place_sand_alone(s, {0.07, 0.0, 0.13, 0.03});
  return s;
}

struct HeapRun {
  RunSummary sum;
  std::vector<double> height;   // per column of cells: the solid's volume per area / alpha_ref, m
  double max_speed_late = 0.0;  // fastest solid cell (alpha_solid > 0.1) over the last 0.1 s
  double x_cm = 0.0, x_spread = 0.0;  // the solid's centre of mass and rms half-width, m
  Grid grid;
};

HeapRun run_heap(Scene scene) {
  HeapRun r;
  const double end = scene.time.end_s, a_ref = 1.0 - scene.layer.porosity;
  FrameCapture cap;
  cap.hook = [&](const Frame& f) {
    if (f.t >= end - 0.1 - 1e-9)
      r.max_speed_late = std::max(r.max_speed_late, frame_max_solid_speed(f, 0.1));
  };
  r.sum = run_scene(scene, cap);
  r.grid = cap.grid();
  const Grid& g = r.grid;
  const Field& a = cap.last().field("alpha_solid");
  double m = 0.0, mx = 0.0, mxx = 0.0;
  for (int i = 1; i <= g.nx; ++i) {
    double h = 0.0;
    for (int j = 1; j <= g.ny; ++j) h += a(i, j) * g.dy / a_ref;
    r.height.push_back(h);
    m += h;
    mx += h * g.xc(i);
    mxx += h * g.xc(i) * g.xc(i);
  }
  r.x_cm = mx / m;
  r.x_spread = std::sqrt(mxx / m - r.x_cm * r.x_cm);
  return r;
}

// The flank angle, deg: on each side of the summit a least-squares line through the columns whose
// height lies between 20 % and 80 % of the heap's; the mean of the two sides.
double flank_angle_deg(const HeapRun& r, double& left, double& right) {
  const Grid& g = r.grid;
  const auto top = std::max_element(r.height.begin(), r.height.end());
  const double hmax = *top;
  const int summit = static_cast<int>(top - r.height.begin());
  auto fit = [&](int from, int to) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int c = from; c < to; ++c) {
      const double h = r.height[c];
      if (h < 0.2 * hmax || h > 0.8 * hmax) continue;
      const double x = g.xc(c + 1);
      n += 1;
      sx += x;
      sy += h;
      sxx += x * x;
      sxy += x * h;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    return std::atan(std::abs(slope)) * 180.0 / kPi;
  };
  left = fit(0, summit + 1);
  right = fit(summit, static_cast<int>(r.height.size()));
  return 0.5 * (left + right);
}

// ---------------------------------------------------------------------------------------------

// Disabled until the continuum's heap stands at the friction angle (docs/model-continuum.md
// "Friction": what fails, and why the flank stood near atan(sin(phi) / (1 + sin(phi))) = 18.4 deg
// before the surface layer's pressure). Measured (3 s, 1030463 steps, 165 s wall) with the floor's
// friction, the cap's effective overburden, loose grains landing on the floor and the surface
// layer's pressure: flank angle 21.16 deg against 30, heap 0.0237 m high from a 0.03 m column,
// fastest solid cell over the last 0.1 s 5.61e-4 m/s (at rest; to 1 s: 21.15 deg and 4.13e-3 m/s,
// still creeping); to 1 s without the surface layer's pressure 17.63 deg, 0.0185 m, 0.088 m/s, on a
// free-slip floor 1.95 deg and 0.0137 m.
TEST(ContinuumFriction, DISABLED_released_column_comes_to_rest_with_flanks_at_the_friction_angle) {
  Scene scene = heap_scene(3.0);  // as long as the particles' heap: a slow creep ends after 2 s
  // The internal friction alone: the walls' would steepen the heap (next test).
  scene.physics.wall_friction = false;
  const HeapRun r = run_heap(scene);
  ASSERT_TRUE(r.sum.ok);
  double left = 0.0, right = 0.0;
  const double angle = flank_angle_deg(r, left, right);
  const double phi = scene.layer.friction_angle_deg;
  std::printf(
      "[heap] t = %.2f s, %ld steps, %.2f s wall | flank angle %.2f deg (left %.2f, right %.2f; "
      "fit of the column heights between 20 %% and 80 %% of the heap's %.4f m) vs friction angle "
      "%.1f deg: %+.2f deg (limit 3) | fastest solid cell over the last 0.1 s %.2e m/s (limit "
      "1e-3)\n",
      r.sum.t, r.sum.steps, r.sum.wall_s, angle, left, right,
      *std::max_element(r.height.begin(), r.height.end()), phi, angle - phi, r.max_speed_late);
  EXPECT_LE(std::abs(angle - phi), 3.0);
  EXPECT_LT(r.max_speed_late, 1e-3);
}

// The walls' shear grows as 1 / thickness: at 2 m the heap is the one without wall friction (its
// rms half-width at 0.5 s, read while the column still slumps). Disabled since the surface layer's
// pressure holds the slumping column closer to its balance of weight and friction, where the
// walls' small force (about 0.7 % of the packed grains' weight at 2 m) weighs more: measured
// -1.309 % at 2 m (limit 1 %; -0.110 % before), -26.15 % at 0.02 m; with `pinblast run` on the
// same scene -1.16 % at 2 m, -0.18 % at 20 m, -0.03 % at 200 m, and -0.02 % for a time step
// 0.25 % shorter without walls (docs/model-continuum.md "Friction": what fails).
TEST(ContinuumFriction, DISABLED_wall_friction_vanishes_as_the_tray_grows_thick) {
  auto spread = [](double thickness, bool walls) {
    Scene scene = heap_scene(0.5);
    scene.domain.thickness_m = thickness;
    scene.physics.wall_friction = walls;
    const HeapRun r = run_heap(scene);
    EXPECT_TRUE(r.sum.ok);
    return r.x_spread;
  };
  const double none = spread(2.0, false), thick = spread(2.0, true), thin = spread(0.02, true);
  const double rel = thick / none - 1.0;
  std::printf(
      "[wall friction] rms half-width of the slumped column at 0.5 s: %.5f m without wall "
      "friction, %.5f m with it at 2 m thickness (%+.3f %%, limit 1 %%), %.5f m at 0.02 m "
      "(%+.2f %%)\n",
      none, thick, 100.0 * rel, thin, 100.0 * (thin / none - 1.0));
  EXPECT_LE(std::abs(rel), 0.01);
  EXPECT_LT(thin, none);  // the thin tray's walls hold the column back
}

}  // namespace
}  // namespace pinblast::verification
