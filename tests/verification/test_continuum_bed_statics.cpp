// Whole-run checks of the two-fluid model on a bed at rest and under stationary blowing: the poured
// layer keeps still and carries its weight on the tray bottom; gas blown through a fixed bed loses
// Ergun's pressure drop; and the bed lifts where that drop reaches its weight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/run.hpp"
#include "tests/verification/continuum_scenes.hpp"

namespace pinblast::verification {
namespace {

// The first row of cells whose centre lies above the layer's surface.
int first_row_above_layer(const Scene& s, const Grid& g) {
  int j = 1;
  while (j <= g.ny && g.yc(j) < s.layer.height_m) ++j;
  return j;
}

// ---------------------------------------------------------------------------------------------

TEST(ContinuumBedStatics, layer_without_sources_stays_at_rest) {
  Scene scene = seed_tray_scene();
  scene.sources.x_m.clear();
  scene.time.end_s = 0.1;
  scene.time.output_every_s = 0.005;
  FrameCapture cap;
  double max_speed = 0.0;
  cap.hook = [&](const Frame& f) {
    const Field *a = nullptr, *u = nullptr, *v = nullptr;
    for (const NamedField& nf : f.fields) {
      if (nf.name == "alpha_solid") a = nf.data;
      if (nf.name == "u_solid") u = nf.data;
      if (nf.name == "v_solid") v = nf.data;
    }
    ASSERT_TRUE(a && u && v);
    max_speed = std::max(max_speed, max_solid_speed(*a, *u, *v, *f.grid));
  };
  const RunSummary sum = run_scene(scene, cap);
  ASSERT_TRUE(sum.ok);
  const auto& end = cap.last();
  const Grid& g = cap.grid();

  const double weight = buoyant_weight_pa(scene);
  // The series scalar bottom_stress_pa where the build reports it; otherwise -sigma_yy
  // extrapolated linearly to the wall from the centres of the two bottom rows (row means).
  const Field& syy = end.field("sigma_yy");
  const double extrapolated = -(1.5 * row_mean(syy, g, 1) - 0.5 * row_mean(syy, g, 2));
  const bool reported = end.has_scalar("bottom_stress_pa");
  const double stress = reported ? end.scalar("bottom_stress_pa") : extrapolated;
  const char* source = reported ? "series scalar bottom_stress_pa"
                                : "-sigma_yy extrapolated to the wall from rows 1, 2";
  const double rel = stress / weight - 1.0;
  std::printf(
      "[layer at rest] t = %.3f s, %ld steps, %.2f s wall | max solid speed over all frames %.3e m/s "
      "(limit 1e-4) | bottom effective stress %.2f Pa (%s; extrapolated -sigma_yy %.2f Pa) vs "
      "buoyant weight %.2f Pa: %+.3f %% (limit 1 %%)\n",
      sum.t, sum.steps, sum.wall_s, max_speed, stress, source, extrapolated, weight, 100.0 * rel);
  EXPECT_LT(max_speed, 1e-4);
  EXPECT_LE(std::abs(rel), 0.01);
}

// ---------------------------------------------------------------------------------------------

// Pressure of the bottom row and of the first row above the layer, both row means.
struct ColumnPressure {
  double t, bottom, above;
  double dp() const { return bottom - above; }
};

struct ColumnRun {
  RunSummary sum;
  std::vector<ColumnPressure> p;
  std::vector<double> t, ycm, vmean, vmax;  // per output frame
  int j_above = 0;
};

ColumnRun run_column(double U, double end_s, double every_s) {
  Scene scene = blown_column_scene(U, end_s);
  scene.time.output_every_s = every_s;
  ColumnRun r;
  FrameCapture cap({}, false);
  cap.hook = [&](const Frame& f) {
    const Field *a = nullptr, *p = nullptr, *u = nullptr, *v = nullptr;
    for (const NamedField& nf : f.fields) {
      if (nf.name == "alpha_solid") a = nf.data;
      if (nf.name == "p_gas") p = nf.data;
      if (nf.name == "u_solid") u = nf.data;
      if (nf.name == "v_solid") v = nf.data;
    }
    const Grid& g = *f.grid;
    r.j_above = first_row_above_layer(scene, g);
    r.p.push_back({f.t, row_mean(*p, g, 1), row_mean(*p, g, r.j_above)});
    r.t.push_back(f.t);
    r.ycm.push_back(y_cm(*a, g));
    r.vmean.push_back(mean_solid_velocity(*a, *v, g));
    r.vmax.push_back(max_solid_speed(*a, *u, *v, g));
  };
  r.sum = run_scene(scene, cap);
  return r;
}

TEST(ContinuumBedStatics, fixed_bed_pressure_drop_matches_ergun) {
  constexpr double U = 0.1, end = 0.1, every = 0.001;
  const ColumnRun r = run_column(U, end, every);
  ASSERT_TRUE(r.sum.ok);
  const Scene scene = blown_column_scene(U, end);
  // Steady: over the last 10 ms the drop moves by less than 0.1 %.
  const ColumnPressure& last = r.p.back();
  double lo = last.dp(), hi = last.dp();
  for (const ColumnPressure& c : r.p) {
    if (c.t >= last.t - 0.010 - 1e-12) {
      lo = std::min(lo, c.dp());
      hi = std::max(hi, c.dp());
    }
  }
  const double drift = (hi - lo) / std::abs(last.dp());
  const double p_mean = 0.5 * (last.bottom + last.above);
  const double rho = ideal_gas_density(scene, p_mean, 293.0);
  const double expected = ergun(scene).dp(U, rho);
  const double rel = last.dp() / expected - 1.0;
  std::printf(
      "[Ergun, fixed bed] U = %.3f m/s, t = %.3f s, %ld steps, %.2f s wall | dp(row 1 - row %d) = "
      "%.2f Pa vs Ergun %.2f Pa (rho %.4f kg/m3 at %.1f Pa): %+.3f %% (limit 2 %%) | drift over "
      "last 10 ms %.2e (limit 1e-3)\n",
      U, r.sum.t, r.sum.steps, r.sum.wall_s, r.j_above, last.dp(), expected, rho, p_mean,
      100.0 * rel, drift);
  EXPECT_LT(drift, 1e-3);
  EXPECT_LE(std::abs(rel), 0.02);
}

TEST(ContinuumBedStatics, bed_lifts_where_pressure_drop_equals_weight) {
  // U*: Ergun's drop over the layer equals its buoyant weight per unit area (rho at the bed's
  // mean pressure, p0 + W/2). Below it the skeleton carries what the stream does not; above it
  // no compression is left and the bed rises as a plug at about U - U* (the stream through the
  // plug relative to it stays at U*).
  constexpr double end = 0.25, every = 0.005;
  const Scene ref = blown_column_scene(0.0, end);
  const double weight = buoyant_weight_pa(ref);
  const double rho = ideal_gas_density(ref, ref.initial.gas.p_pa + 0.5 * weight, 293.0);
  const double U_star = ergun(ref).velocity_for(weight, rho);
  const double dy = ref.domain.height_m / ref.grid.ny;
  std::printf("[bed lift] buoyant weight %.2f Pa; Ergun reaches it at U* = %.4f m/s (rho %.4f)\n",
              weight, U_star, rho);
  for (const double factor : {0.95, 1.05}) {
    const double U = factor * U_star;
    const ColumnRun r = run_column(U, end, every);
    ASSERT_TRUE(r.sum.ok) << factor;
    const double rise = r.ycm.back() - r.ycm.front();
    double vmax_late = 0.0;
    for (std::size_t k = 0; k < r.t.size(); ++k)
      if (r.t[k] >= end - 0.05 - 1e-12) vmax_late = std::max(vmax_late, r.vmax[k]);
    const double v_end = r.vmean.back();
    std::printf(
        "[bed lift] U = %.2f U* = %.4f m/s, t = %.3f s, %ld steps, %.2f s wall | rise of the solid's "
        "centre of mass %.3e m = %.3f dy | mass-mean v_solid at end %+.3e m/s (plug estimate U - U* "
        "= %+.3e) | max solid speed over the last 50 ms %.3e m/s | dp(row 1 - row %d) %.1f Pa\n",
        factor, U, r.sum.t, r.sum.steps, r.sum.wall_s, rise, rise / dy, v_end, U - U_star,
        vmax_late, r.j_above, r.p.back().dp());
    if (factor < 1.0) {
      // Stays: limits 0.05 dy for the rise, 1 mm/s for any grain-holding cell's speed.
      EXPECT_LT(std::abs(rise), 0.05 * dy) << "the bed below U* moved";
      EXPECT_LT(vmax_late, 1e-3) << "the bed below U* is not at rest";
    } else {
      // Lifts: limits 0.1 dy for the rise, 0.1 (U - U*) for the mean upward velocity.
      EXPECT_GT(rise, 0.1 * dy) << "the bed above U* did not rise";
      EXPECT_GT(v_end, 0.1 * (U - U_star)) << "the bed above U* is not moving up";
    }
  }
}

}  // namespace
}  // namespace pinblast::verification
