// Whole-run checks of the two-fluid model on a bed at rest and under stationary blowing: the poured
// layer keeps still and carries its weight on the tray bottom; gas blown through a fixed bed loses
// Ergun's pressure drop; the bed lifts where that drop reaches its weight; and grains dropped on a
// bed land on its surface and stay there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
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

void check_layer_stays_at_rest(Friction friction) {
  SCOPED_TRACE(friction_name(friction));
  Scene scene = seed_tray_scene();
  scene.physics.friction = friction;
  scene.sources.x_m.clear();
  scene.time.end_s = 0.1;
  scene.time.output_every_s = 0.005;
  FrameCapture cap;
  double max_speed = 0.0;
  cap.hook = [&](const Frame& f) { max_speed = std::max(max_speed, frame_max_solid_speed(f)); };
  const RunSummary sum = run_scene(scene, cap);
  ASSERT_TRUE(sum.ok);
  const auto& end = cap.last();
  const Grid& g = cap.grid();

  const double weight = buoyant_weight_pa(scene);
  // The series scalar bottom_stress_pa where the build reports it; otherwise -sigma_yy
  // extrapolated linearly to the wall from the centres of the two bottom rows (row means).
  const Field& syy = end.field("sigma_yy_pa");
  const double extrapolated = -(1.5 * row_mean(syy, g, 1) - 0.5 * row_mean(syy, g, 2));
  const bool reported = end.has_scalar("bottom_stress_pa");
  const double stress = reported ? end.scalar("bottom_stress_pa") : extrapolated;
  const char* source = reported ? "series scalar bottom_stress_pa"
                                : "-sigma_yy extrapolated to the wall from rows 1, 2";
  const double rel = stress / weight - 1.0;
  std::printf(
      "[layer at rest, %s] t = %.3f s, %ld steps, %.2f s wall | max solid speed over all frames "
      "%.3e m/s (limit 1e-4) | bottom effective stress %.2f Pa (%s; extrapolated -sigma_yy "
      "%.2f Pa) vs buoyant weight %.2f Pa: %+.3f %% (limit 1 %%)\n",
      friction_name(friction), sum.t, sum.steps, sum.wall_s, max_speed, stress, source,
      extrapolated, weight, 100.0 * rel);
  EXPECT_LT(max_speed, 1e-4);
  EXPECT_LE(std::abs(rel), 0.01);
}

TEST(ContinuumBedStatics, layer_without_sources_stays_at_rest) {
  for (const Friction f : kBothFrictions) check_layer_stays_at_rest(f);
}

// ---------------------------------------------------------------------------------------------

// Pressure of the bottom rows and of the first rows above the layer, all row means.
struct ColumnPressure {
  double t, bottom, above;
  double bottom2, above2;  // rows 2 and j_above + 1
  // The drop over the bed, from the tray bottom (rows 1 and 2 continued linearly to it: the centre
  // of row 1 lies half a cell above the bottom, and the drop below it is part of the bed's) to the
  // free gas of the first row above the surface, where the pressure no longer falls.
  double dp() const { return (1.5 * bottom - 0.5 * bottom2) - above; }
  // For information: between the centres of rows 1 and j_above (half a cell short of the bed).
  double dp_rows() const { return bottom - above; }
};

struct ColumnRun {
  RunSummary sum;
  std::vector<ColumnPressure> p;
  std::vector<double> t, ycm, vmean, vmax, vbed;  // per output frame
  int j_above = 0;
  double bottom_stress = 0.0;  // series scalar bottom_stress_pa of the last frame (0 if absent)
  std::vector<Field> alpha;    // alpha_solid of every frame from `window_s` before the end on
  Grid grid;                   // the run's
};

ColumnRun run_column(double U, double end_s, double every_s, double window_s = 0.0,
                     double ramp_s = 0.0, bool wall_friction = true,
                     Friction friction = Friction::none) {
  Scene scene = blown_column_scene(U, end_s);
  scene.physics.wall_friction = wall_friction;
  scene.physics.friction = friction;
  scene.boundaries.bottom.inflow_ramp_s = ramp_s;
  scene.time.output_every_s = every_s;
  ColumnRun r;
  FrameCapture cap({}, false);
  cap.hook = [&](const Frame& f) {
    const Field *a = nullptr, *p = nullptr, *u = nullptr, *v = nullptr;
    for (const NamedField& nf : f.fields) {
      if (nf.name == "alpha_solid") a = nf.data;
      if (nf.name == "p_gas_pa") p = nf.data;
      if (nf.name == "u_solid_m_s") u = nf.data;
      if (nf.name == "v_solid_m_s") v = nf.data;
    }
    if (!a || !p || !u || !v) throw std::logic_error("column run: a frame lacks a field");
    const Grid& g = *f.grid;
    r.j_above = first_row_above_layer(scene, g);
    r.p.push_back({f.t, row_mean(*p, g, 1), row_mean(*p, g, r.j_above), row_mean(*p, g, 2),
                   row_mean(*p, g, r.j_above + 1)});
    r.t.push_back(f.t);
    r.ycm.push_back(y_cm(*a, g));
    r.vmean.push_back(mean_solid_velocity(*a, *v, g));
    r.vmax.push_back(max_solid_speed(*a, *u, *v, g));
    r.vbed.push_back(max_solid_speed(*a, *u, *v, g, 0.1));
    if (window_s > 0.0 && f.t >= end_s - window_s - 1e-12) r.alpha.push_back(*a);
  };
  r.sum = run_scene(scene, cap);
  r.grid = cap.grid();
  if (cap.has_scalar("bottom_stress_pa"))
    r.bottom_stress = cap.row_scalar(cap.rows().size() - 1, "bottom_stress_pa");
  return r;
}

// The blown bed rings elastically (period ~10 ms, weakly damped): it is steady to 0.1 % only after
// about 0.2 s, so the run lasts 0.3 s.
void check_ergun(Friction friction) {
  SCOPED_TRACE(friction_name(friction));
  constexpr double U = 0.1, end = 0.3, every = 0.001;
  const ColumnRun r = run_column(U, end, every, 0.0, 0.0, true, friction);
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
      "[Ergun, fixed bed, %s] U = %.3f m/s, t = %.3f s, %ld steps, %.2f s wall | dp(tray bottom - "
      "row "
      "%d) = %.2f Pa vs Ergun %.2f Pa (rho %.4f kg/m3 at %.1f Pa): %+.3f %% (limit 2 %%) | drift "
      "over last 10 ms %.2e (limit 1e-3) | for information: p(row 1) - p(row %d) %.2f Pa (half a "
      "cell of bed short: Ergun over 16.5 of 17 cells %.2f Pa), p(row %d) - p(row %d) = %.2f Pa\n",
      friction_name(friction), U, r.sum.t, r.sum.steps, r.sum.wall_s, r.j_above, last.dp(),
      expected, rho, p_mean, 100.0 * rel, drift, r.j_above, last.dp_rows(),
      expected * (scene.layer.height_m - 0.5 * scene.domain.height_m / scene.grid.ny) /
          scene.layer.height_m,
      r.j_above + 1, r.j_above, last.above2 - last.above);
  EXPECT_LT(drift, 1e-3);
  EXPECT_LE(std::abs(rel), 0.02);
}

TEST(ContinuumBedStatics, fixed_bed_pressure_drop_matches_ergun) {
  for (const Friction f : kBothFrictions) check_ergun(f);
}

// Below U* the bed rests on the tray: it does not rise, no grain moves from cell to cell, no cell
// moves, and the tray carries the weight the stream does not. Above U* nothing is left on the tray
// and the bed expands. The distributor opens over 50 ms, as a fluidisation experiment raises its
// flow: switched on at once, the unloading throws a few grains of the surface up
// (docs/validation.md).
void check_bed_lift(Friction friction) {
  SCOPED_TRACE(friction_name(friction));
  // U*: Ergun's drop over the layer equals its buoyant weight per unit area (rho at the bed's
  // mean pressure, p0 + W/2). Below it the skeleton carries what the stream does not and nothing
  // moves; above it no compression is left and the bed expands until the drop through the looser
  // packing equals the weight again: homogeneously, to the porosity at which Ergun's gradient at U
  // is the buoyant weight per unit volume, which raises the centre of mass by half the growth of
  // the bed's height (0.7 mm at 1.05 U*: a fraction of a cell, but measurable).
  constexpr double end = 0.25, every = 0.005, window = 0.05, ramp = 0.05;
  const Scene ref = blown_column_scene(0.0, end);
  const double weight = buoyant_weight_pa(ref);
  const double rho = ideal_gas_density(ref, ref.initial.gas.p_pa + 0.5 * weight, 293.0);
  const double U_star = ergun(ref).velocity_for(weight, rho);
  const double dy = ref.domain.height_m / ref.grid.ny;
  std::printf("[bed lift] buoyant weight %.2f Pa; Ergun reaches it at U* = %.4f m/s (rho %.4f)\n",
              weight, U_star, rho);
  for (const double factor : {0.95, 1.05}) {
    const double U = factor * U_star;
    // Without the side walls' friction: a bed held by its walls does not hand its weight back to
    // the tray as the stream unloads it (Janssen; docs/model-continuum.md "Side-wall friction",
    // Srivastava & Sundaresan 2002), which is what this balance of drag and weight checks.
    const ColumnRun r = run_column(U, end, every, window, ramp, false, friction);
    ASSERT_TRUE(r.sum.ok) << factor;
    ASSERT_GE(r.alpha.size(), 2u);
    const Grid& g = r.grid;
    const double rise = r.ycm.back() - r.ycm.front();
    const double eps = expanded_porosity(ref, U, rho);
    const double rise_expected =
        factor > 1.0 ? 0.5 * ref.layer.height_m * ((1.0 - ref.layer.porosity) / (1.0 - eps) - 1.0)
                     : 0.0;
    // Over the last 50 ms: the largest change of the packing of a bed cell (alpha_solid > 0.1),
    // the fastest bed cell, and for information the largest magnitude of the solid's mass-mean
    // vertical velocity. Over the run: the largest mass-mean upward velocity.
    double dalpha = 0.0;
    const Field& a0 = r.alpha.front();
    const Field& a1 = r.alpha.back();
    for (int j = 1; j <= g.ny; ++j) {
      for (int i = 1; i <= g.nx; ++i) {
        if (a1(i, j) > 0.1 || a0(i, j) > 0.1)
          dalpha = std::max(dalpha, std::abs(a1(i, j) - a0(i, j)));
      }
    }
    double vbed = 0.0, vmean = 0.0, vup = 0.0;
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      vup = std::max(vup, r.vmean[k]);
      if (r.t[k] < end - window - 1e-12) continue;
      vbed = std::max(vbed, r.vbed[k]);
      vmean = std::max(vmean, std::abs(r.vmean[k]));
    }
    const double dp = r.p.back().dp();
    const double carried = weight - dp;  // what the tray must carry, from the measured drop
    std::printf(
        "[bed lift, %s] U = %.2f U* = %.4f m/s, t = %.3f s, %ld steps, %.2f s wall | rise of the "
        "solid's centre of mass %.3e m = %.4f dy (homogeneous expansion to porosity %.4f: %.3e m) "
        "| over the last 50 ms: largest packing change of a bed cell %.2e, largest |mass-mean "
        "v_solid| %.2e m/s, fastest bed cell %.2e m/s | largest mass-mean v_solid of the run "
        "%+.3e m/s | dp(tray bottom - row %d) %.1f Pa, weight - dp %.1f Pa, bottom effective "
        "stress %.1f Pa at end\n",
        friction_name(friction), factor, U, r.sum.t, r.sum.steps, r.sum.wall_s, rise, rise / dy,
        eps, rise_expected, dalpha, vmean, vbed, vup, r.j_above, dp, carried, r.bottom_stress);
    if (factor < 1.0) {
      // Stays: limits 0.02 dy for the rise; 1e-4 for a cell's packing change, below the bed's own
      // compaction by its weight (1.3e-4 from top to bottom); 1 mm/s for the fastest bed cell; the
      // tray carries weight - dp within 10 % of it.
      EXPECT_LT(std::abs(rise), 0.02 * dy) << "the bed below U* moved";
      EXPECT_LT(dalpha, 1e-4) << "grains of the bed below U* move between cells";
      EXPECT_LT(vbed, 1e-3) << "a cell of the bed below U* moves";
      EXPECT_GT(carried, 0.0);
      EXPECT_NEAR(r.bottom_stress, carried, 0.1 * carried) << "the tray does not carry the rest";
    } else {
      // Lifts: limits half the homogeneous expansion's rise, 1 mm/s for the mass-mean upward
      // velocity while it expands, and nothing left on the tray (1 % of the weight).
      EXPECT_GT(rise, 0.5 * rise_expected) << "the bed above U* did not rise";
      EXPECT_GT(vup, 1e-3) << "the bed above U* never moved up";
      EXPECT_LT(r.bottom_stress, 0.01 * weight) << "the tray still carries the bed above U*";
    }
  }
}

TEST(ContinuumBedStatics, bed_lifts_where_pressure_drop_equals_weight) {
  check_bed_lift(Friction::none);
}

// With the skeleton's friction the cap's overburden is the weight less the gas's pressure drop
// from face to face (skeleton_stress.cpp). Counted from cell centre to cell centre it missed half
// of the top cell's drop and half of the bottom cell's: below U* the largest packing change of a
// bed cell was 1.21e-4 (limit 1e-4), above U* the tray still carried 59 Pa (limit 31 Pa).
TEST(ContinuumBedStatics, bed_lifts_where_pressure_drop_equals_weight_with_friction) {
  check_bed_lift(Friction::mohr_coulomb);
}

// ---------------------------------------------------------------------------------------------

// Grains in flight land on the skeleton and stay there: a loose cloud (solid fraction 0.1 over two
// rows) released 0.13 m above the resting layer of a closed column falls, lands and comes to rest
// on the surface, without entering the packed layer or setting it moving.
TEST(ContinuumBedStatics, grains_dropped_on_a_bed_come_to_rest_on_its_surface) {
  constexpr double end = 0.4, cloud_alpha = 0.1;
  Scene scene = blown_column_scene(0.0, end);
  scene.boundaries.bottom = {BoundaryKind::wall, std::nullopt, 293.0};
  scene.boundaries.top.kind = BoundaryKind::wall;
  scene.time.output_every_s = 0.01;
  Region cloud;
  cloud.box_m = {0.0, 0.30, scene.domain.length_m, 0.32};
  cloud.solid = SolidStateSpec{cloud_alpha};
  scene.initial.regions.push_back(cloud);
  FrameCapture cap({0.0}, true);
  const RunSummary sum = run_scene(scene, cap);
  ASSERT_TRUE(sum.ok);
  const Grid& g = cap.grid();
  const double H = scene.layer.height_m;
  const Field& a0 = cap.at(0.0).field("alpha_solid");
  const auto& end_snap = cap.last();
  const Field& a = end_snap.field("alpha_solid");
  const Field& v = end_snap.field("v_solid_m_s");
  // Solid volume per unit of the column's cross-section: of the cloud at the start; above the
  // layer's surface and beyond the first row above it at the end; the cloud's mass-mean velocity.
  double cloud0 = 0.0, above = 0.0, beyond = 0.0, m = 0.0, mv = 0.0, dalpha = 0.0;
  double total0 = 0.0, total = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      total0 += a0(i, j);
      total += a(i, j);
      if (g.yc(j) > H) {
        cloud0 += a0(i, j);
        above += a(i, j);
        m += a(i, j);
        mv += a(i, j) * v(i, j);
        if (g.yc(j) > H + g.dy) beyond += a(i, j);
      } else {
        dalpha = std::max(dalpha, std::abs(a(i, j) - a0(i, j)));
      }
    }
  }
  const double landed = above / cloud0, v_cloud = mv / m;
  std::printf(
      "[landing] t = %.2f s, %ld steps, %.2f s wall | solid above the surface %.5f of the cloud, "
      "beyond its first row %.2e | the landed grains' mean velocity %+.2e m/s | largest packing "
      "change in the layer %.2e | solid mass %+.1e relative\n",
      sum.t, sum.steps, sum.wall_s, landed, beyond / cloud0, v_cloud, dalpha, total / total0 - 1.0);
  EXPECT_NEAR(total / total0, 1.0, 1e-12) << "solid mass";
  EXPECT_GT(landed, 0.99) << "the landing grains entered the layer";
  EXPECT_LT(beyond / cloud0, 1e-6) << "grains are still above the surface's first row";
  EXPECT_LT(std::abs(v_cloud), 1e-3) << "the landed grains are not at rest";
  EXPECT_LT(dalpha, 1e-3) << "the landing disturbed the layer";
}

}  // namespace
}  // namespace pinblast::verification
