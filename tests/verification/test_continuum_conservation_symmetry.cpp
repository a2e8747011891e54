// Whole-run properties the discrete two-fluid model must have exactly, whatever its accuracy: a
// closed tray neither gains nor loses grains or gas (beyond what a source injects), and a single
// source in the middle of the tray gives a flow that is its own mirror image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/run.hpp"
#include "tests/verification/continuum_scenes.hpp"

namespace pinblast::verification {
namespace {

// A closed box with one source at its centre, to end_s: checks that the solid mass and the gas mass
// less the injected gas stay what they were, and that the blast moved the solid.
void expect_closed_box_conserves_mass(double pressure_pa, double energy_j, double end_s,
                                      Friction friction) {
  SCOPED_TRACE(friction_name(friction));
  Scene scene = closed_tray_scene();
  scene.physics.friction = friction;
  scene.sources.x_m = {0.5};
  scene.sources.pressure_pa = pressure_pa;
  scene.sources.energy_j = energy_j;
  scene.time.end_s = end_s;
  scene.time.output_every_s = 0.001;
  FrameCapture cap;
  const RunSummary sum = run_scene(scene, cap);
  ASSERT_TRUE(sum.ok) << "stopped at t = " << (sum.failure ? sum.failure->t : 0.0) << " s, step "
                      << (sum.failure ? sum.failure->step : 0);
  const auto& rows = cap.rows();
  ASSERT_GE(rows.size(), 20u);
  const double m_solid0 = cap.row_scalar(0, "mass_solid_kg");
  const double m_gas0 =
      cap.row_scalar(0, "mass_gas_kg") - cap.row_scalar(0, "mass_gas_injected_kg");
  double dev_solid = 0.0, dev_gas = 0.0, out = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    dev_solid = std::max(dev_solid, std::abs(cap.row_scalar(k, "mass_solid_kg") / m_solid0 - 1.0));
    const double g = cap.row_scalar(k, "mass_gas_kg") - cap.row_scalar(k, "mass_gas_injected_kg");
    dev_gas = std::max(dev_gas, std::abs(g / m_gas0 - 1.0));
    out = std::max(out, std::abs(cap.row_scalar(k, "mass_solid_out_kg")));
  }
  const auto& end = cap.last();
  const double speed = max_solid_speed(end.field("alpha_solid"), end.field("u_solid_m_s"),
                                       end.field("v_solid_m_s"), cap.grid());
  std::printf(
      "[closed box, %s] one source of %.1e Pa, %.0f J at x = 0.5, t = %.3f s, %ld steps, %.2f s "
      "wall, "
      "%zu rows | max |mass_solid / m0 - 1| %.2e (limit 1e-10) | max |(mass_gas - injected) / m0 - "
      "1| %.2e (limit 1e-10) | injected %.4e kg of %.4e kg | mass_solid_out %.1e kg | max solid "
      "speed at end %.2f m/s\n",
      friction_name(friction), pressure_pa, energy_j, sum.t, sum.steps, sum.wall_s, rows.size(),
      dev_solid, dev_gas, cap.row_scalar(rows.size() - 1, "mass_gas_injected_kg"), m_gas0, out,
      speed);
  EXPECT_GT(cap.row_scalar(0, "mass_gas_injected_kg"), 0.0) << "the source did not fire";
  EXPECT_GT(speed, 1.0) << "the blast moved nothing: conservation would be trivial";
  EXPECT_LE(dev_solid, 1e-10);
  EXPECT_LE(dev_gas, 1e-10);
  EXPECT_EQ(out, 0.0) << "solid left a closed box";
}

TEST(ContinuumConservationSymmetry, closed_box_conserves_solid_and_gas_mass) {
  for (const Friction f : kBothFrictions) expect_closed_box_conserves_mass(5.0e5, 40.0, 0.02, f);
}

// Ten times the paper's charge: released next to ambient air its gas accelerates faster than the
// acoustic step estimate allows for, and the step must follow (pressure_step_limit).
TEST(ContinuumConservationSymmetry, strong_source_runs_through_its_release_and_conserves_mass) {
  for (const Friction f : kBothFrictions) expect_closed_box_conserves_mass(5.0e6, 400.0, 0.02, f);
}

// Largest |a(i, j) - sign * a(nx + 1 - i, j)| over the interior, relative to the largest |a|.
double mirror_mismatch(const Field& a, const Grid& g, double sign, double& scale) {
  double diff = 0.0;
  scale = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      diff = std::max(diff, std::abs(a(i, j) - sign * a(g.nx + 1 - i, j)));
      scale = std::max(scale, std::abs(a(i, j)));
    }
  }
  return scale > 0.0 ? diff / scale : diff;
}

void expect_mirror_symmetric(Friction friction) {
  SCOPED_TRACE(friction_name(friction));
  Scene scene = seed_tray_scene();  // open sides and top
  scene.physics.friction = friction;
  scene.sources.x_m = {0.5};
  scene.time.end_s = 0.02;
  scene.time.output_every_s = 0.005;
  FrameCapture cap({0.005, 0.02});
  const RunSummary sum = run_scene(scene, cap);
  ASSERT_TRUE(sum.ok);
  const Grid& g = cap.grid();
  struct Check {
    const char* field;
    double sign;
  };
  const Check checks[] = {{"rho_gas_kg_m3", 1.0}, {"p_gas_pa", 1.0},    {"alpha_solid", 1.0},
                          {"v_gas_m_s", 1.0},     {"v_solid_m_s", 1.0}, {"u_gas_m_s", -1.0},
                          {"u_solid_m_s", -1.0}};
  for (const double t : {0.005, 0.02}) {
    const auto& snap = cap.at(t);
    std::string line;
    double worst = 0.0;
    for (const Check& c : checks) {
      double scale = 0.0;
      const double m = mirror_mismatch(snap.field(c.field), g, c.sign, scale);
      worst = std::max(worst, m);
      char buf[96];
      std::snprintf(buf, sizeof buf, " %s %.1e (max %.3g)", c.field, m, scale);
      line += buf;
      EXPECT_LE(m, 1e-9) << c.field << " at t = " << t;
    }
    std::printf(
        "[mirror symmetry, %s] t = %.3f s (run %ld steps, %.2f s wall) | worst %.2e "
        "(limit 1e-9) |%s\n",
        friction_name(friction), t, sum.steps, sum.wall_s, worst, line.c_str());
    // Not trivially symmetric: the blast has set the grains moving sideways.
    EXPECT_GT(snap.field("u_solid_m_s").abs().maxCoeff(), 0.1) << "t = " << t;
  }
}

TEST(ContinuumConservationSymmetry, single_central_source_is_mirror_symmetric) {
  for (const Friction f : kBothFrictions) expect_mirror_symmetric(f);
}

}  // namespace
}  // namespace pinblast::verification
