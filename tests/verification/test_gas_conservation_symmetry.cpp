// Properties the discrete gas solver must have exactly, whatever its accuracy: symmetries of the
// problem survive, a closed box neither gains nor loses mass or energy, and a step far beyond the
// stability limit ends the run with a diagnosis instead of garbage.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>

#include "sim/run.hpp"
#include "tests/verification/gas_scenes.hpp"
#include "tests/verification/run_capture.hpp"

namespace pinblast::verification {
namespace {

// Largest |a(i, j) - sign * b(map(i, j))| over the interior, relative to the largest |a|.
double max_rel_mismatch(const Field& a, const Field& b, int nx, int ny, double sign,
                        const std::function<std::pair<int, int>(int, int)>& map) {
  double diff = 0.0, scale = 0.0;
  for (int j = 1; j <= ny; ++j) {
    for (int i = 1; i <= nx; ++i) {
      const auto [mi, mj] = map(i, j);
      diff = std::max(diff, std::abs(a(i, j) - sign * b(mi, mj)));
      scale = std::max(scale, std::abs(a(i, j)));
    }
  }
  return scale > 0.0 ? diff / scale : diff;
}

void expect_blast_symmetric(FaceInterpolation interpolation, double viscosity_quadratic,
                            double viscosity_linear) {
  // Regions are boxes, so a square charge stands in for the cylinder: it has the symmetries that
  // matter here as long as it is aligned with the faces. 80 cells put 0.4 and 0.6 on faces
  // (cells 33..48), so the square is exactly centred and invariant under both mirrors and the
  // diagonal swap.
  constexpr int n = 80;
  Scene scene = blast_box_scene(n, 0.4, 0.4, 0.6, 0.6, 1.0);
  scene.time.end_s = 0.6;
  scene.time.output_every_s = scene.time.end_s;
  scene.numerics.face_interpolation = interpolation;
  scene.numerics.viscosity_quadratic = viscosity_quadratic;
  scene.numerics.viscosity_linear = viscosity_linear;
  RunCapture capture;
  const RunSummary summary = run_scene(scene, capture);
  ASSERT_TRUE(summary.ok);
  std::printf("blast in a closed box, %dx%d, t = %.3g after %ld steps\n", n, n, summary.t,
              summary.steps);

  const Field& rho = capture.field("rho_gas_kg_m3");
  const Field& p = capture.field("p_gas_pa");
  const Field& u = capture.field("u_gas_m_s");
  const Field& v = capture.field("v_gas_m_s");
  auto swap_xy = [](int i, int j) { return std::pair{j, i}; };
  auto mirror_x = [](int i, int j) { return std::pair{n + 1 - i, j}; };
  auto mirror_y = [](int i, int j) { return std::pair{i, n + 1 - j}; };
  constexpr double tol = 1e-12;

  // The flow must actually have gone somewhere, or the symmetry is trivial; by the end the blast
  // has reached the walls, so the wall treatment is under test too.
  ASSERT_GT(u.abs().maxCoeff(), 0.1);
  EXPECT_GT(std::abs(rho(1, n / 2) - 1.0), 1e-3) << "the blast has not reached the wall";

  struct Check {
    const char* what;
    const Field& a;
    const Field& b;
    double sign;
    std::function<std::pair<int, int>(int, int)> map;
  };
  const Check checks[] = {
      {"rho(i,j) = rho(j,i)", rho, rho, 1.0, swap_xy},
      {"p(i,j) = p(j,i)", p, p, 1.0, swap_xy},
      {"u(i,j) = v(j,i)", u, v, 1.0, swap_xy},
      {"rho under x mirror", rho, rho, 1.0, mirror_x},
      {"p under x mirror", p, p, 1.0, mirror_x},
      {"u odd under x mirror", u, u, -1.0, mirror_x},
      {"v even under x mirror", v, v, 1.0, mirror_x},
      {"rho under y mirror", rho, rho, 1.0, mirror_y},
      {"p under y mirror", p, p, 1.0, mirror_y},
      {"u even under y mirror", u, u, 1.0, mirror_y},
      {"v odd under y mirror", v, v, -1.0, mirror_y},
  };
  double worst = 0.0;
  for (const Check& c : checks) {
    const double m = max_rel_mismatch(c.a, c.b, n, n, c.sign, c.map);
    worst = std::max(worst, m);
    EXPECT_LE(m, tol) << c.what;
  }
  std::printf("  largest relative symmetry mismatch: %.3e (limit %.0e)\n", worst, tol);
}

// Every numerical option is formed per direction and must keep the symmetries, so each is run.
struct OptionCase {
  const char* name;
  FaceInterpolation interpolation;
  double viscosity_quadratic;
  double viscosity_linear;
};
const OptionCase kOptions[] = {
    {"donor, no viscosity", FaceInterpolation::donor, 0.0, 0.0},
    {"donor, quadratic + linear viscosity", FaceInterpolation::donor, 1.0, 0.3},
    {"minmod, no viscosity", FaceInterpolation::minmod, 0.0, 0.0},
    {"minmod, quadratic + linear viscosity", FaceInterpolation::minmod, 1.0, 0.3},
};

TEST(GasSymmetry, cylindrical_blast_stays_symmetric) {
  for (const OptionCase& o : kOptions) {
    SCOPED_TRACE(o.name);
    std::printf("%s:\n", o.name);
    expect_blast_symmetric(o.interpolation, o.viscosity_quadratic, o.viscosity_linear);
  }
}

void expect_closed_box_conserves(const OptionCase& o) {
  // Off-centre, so no symmetry helps the fluxes cancel; 1000 steps so that round-off has time
  // to accumulate if a face flux is not shared exactly by its two cells or a wall leaks.
  const int n = 50;
  Scene scene = blast_box_scene(n, 0.2, 0.5, 0.4, 0.7, 1.0);
  scene.time.end_s = 1.0e3;
  scene.time.output_every_s = scene.time.end_s;
  scene.time.max_steps = 1000;
  scene.numerics.face_interpolation = o.interpolation;
  scene.numerics.viscosity_quadratic = o.viscosity_quadratic;
  scene.numerics.viscosity_linear = o.viscosity_linear;
  RunCapture capture;
  const RunSummary summary = run_scene(scene, capture);
  ASSERT_TRUE(summary.ok) << "failed at step " << summary.failure->step << " in "
                          << summary.failure->field;
  EXPECT_EQ(summary.steps, 1000);
  ASSERT_GE(capture.rows().size(), 2u);

  const double m0 = capture.first_scalar("mass_gas_kg"), m1 = capture.last_scalar("mass_gas_kg");
  const double e0 = capture.first_scalar("energy_gas_j"), e1 = capture.last_scalar("energy_gas_j");
  std::printf("%s: %ld steps to t = %.4g: mass %.17g -> %.17g, energy %.17g -> %.17g\n", o.name,
              summary.steps, summary.t, m0, m1, e0, e1);
  // Initial totals from the setup itself (unit thickness: kg and J per m^2 of the box).
  const double blast_area = 0.2 * 0.2;
  EXPECT_NEAR(m0, 1.0, 1e-12);
  EXPECT_NEAR(e0, (0.1 * (1.0 - blast_area) + 1.0 * blast_area) / 0.4, 1e-12);
  EXPECT_LE(std::abs(m1 - m0), 1e-12 * std::abs(m0));
  EXPECT_LE(std::abs(e1 - e0), 1e-12 * std::abs(e0));
}

TEST(GasConservation, closed_box_conserves_mass_and_energy) {
  for (const OptionCase& o : kOptions) {
    SCOPED_TRACE(o.name);
    expect_closed_box_conserves(o);
  }
}

// The last frame of a failed run must be a state a writer can print and a user can restart
// from: finite everywhere, positive density, pressure and temperature.
void expect_last_frame_is_good(const RunCapture& capture, const Grid& g) {
  EXPECT_TRUE(capture.last());
  EXPECT_EQ(capture.frames_marked_last(), 1);
  for (const auto& [name, data] : capture.fields()) {
    const auto interior = data.block(1, 1, g.nx, g.ny);
    EXPECT_TRUE(interior.allFinite()) << name;
  }
  for (const char* positive : {"rho_gas_kg_m3", "p_gas_pa", "T_gas_k"}) {
    EXPECT_GT(capture.field(positive).block(1, 1, g.nx, g.ny).minCoeff(), 0.0) << positive;
  }
}

void expect_clean_failure(const Scene& scene) {
  RunCapture capture;
  const RunSummary summary = run_scene(scene, capture);
  ASSERT_FALSE(summary.ok);
  ASSERT_TRUE(summary.failure.has_value());
  const NumericalFailure& f = *summary.failure;
  std::printf("courant %.1f: failed at step %ld, t = %.4g, cell (%d, %d), %s = %g\n",
              scene.time.courant, f.step, f.t, f.i, f.j, f.field.c_str(), f.value);
  EXPECT_FALSE(f.field.empty());
  EXPECT_GE(f.i, 0);
  EXPECT_LT(f.i, scene.grid.nx);
  EXPECT_GE(f.j, 0);
  EXPECT_LT(f.j, scene.grid.ny);
  EXPECT_GT(f.step, 0);
  EXPECT_EQ(f.step, summary.steps + 1) << "the failed step follows the last accepted one";
  EXPECT_GT(f.t, summary.t);
  if (f.field == "rho_gas" || f.field == "p_gas") {
    EXPECT_FALSE(std::isfinite(f.value) && f.value > 0.0) << "the reported value is not bad";
  }
  EXPECT_EQ(capture.t(), summary.t) << "the last frame is the last good state";
  expect_last_frame_is_good(capture, capture.grid());
}

TEST(GasFailure, courant_far_past_limit_fails_cleanly) {
  {
    SCOPED_TRACE("Sod, courant 5");
    Scene sod = sod_scene(100, Axis::x);
    sod.time.courant = 5.0;
    expect_clean_failure(sod);
  }
  {
    SCOPED_TRACE("blast in a box, courant 8");
    Scene blast = blast_box_scene(40, 0.4, 0.4, 0.6, 0.6, 1.0);
    blast.time.end_s = 1.0;
    // No output time before the end, so no step is shortened to land on one and the Courant
    // number is the one asked for.
    blast.time.output_every_s = blast.time.end_s;
    blast.time.courant = 8.0;
    expect_clean_failure(blast);
  }
}

}  // namespace
}  // namespace pinblast::verification
