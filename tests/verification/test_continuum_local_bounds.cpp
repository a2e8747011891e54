// Local properties of the continuum on the seed's tray that no cell may break by itself: a cell of
// the skeleton carries no stress and moves at no speed out of all proportion to its neighbours'
// (a single-cell spike is a defect of a discretisation, not a state of sand).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <utility>

#include "sim/continuum/material.hpp"
#include "sim/continuum/skeleton_stress.hpp"
#include "sim/continuum/two_fluid.hpp"
#include "sim/run.hpp"
#include "tests/verification/continuum_scenes.hpp"

namespace pinblast::verification {
namespace {

const Field& frame_field(const Frame& f, std::string_view name) {
  for (const NamedField& nf : f.fields) {
    if (nf.name == name) return *nf.data;
  }
  throw std::out_of_range("no field " + std::string(name));
}

// The largest ratio, over the cells of the skeleton (solid fraction at least half the poured one),
// of a cell's value to the larger of what accounts for it, plus a floor below which no value
// counts as a spike: the largest of its four neighbours' values (those holding grains) and its
// own allowance (own(i, j)); and where it is.
struct Spike {
  double ratio = 0.0, value = 0.0, own = 0.0, alpha = 0.0, t = 0.0;
  int i = 0, j = 0;
};

template <class Value, class Own>
void worst_spike(const Field& alpha, const Grid& g, double packed, double floor, double t,
                 Value&& value, Own&& own, Spike& worst) {
  auto inside = [&](int i, int j) {
    return i >= 1 && i <= g.nx && j >= 1 && j <= g.ny && !(alpha(i, j) < kNoGrains);
  };
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      if (alpha(i, j) < packed) continue;
      double around = 0.0;
      bool any = false;
      for (const auto& [di, dj] :
           {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
        if (!inside(i + di, j + dj)) continue;
        any = true;
        around = std::max(around, value(i + di, j + dj));
      }
      if (!any) continue;
      const double mine = own(i, j);
      const double r = value(i, j) / (std::max(around, mine) + floor);
      if (r > worst.ratio) worst = {r, value(i, j), mine, alpha(i, j), t, i, j};
    }
  }
}

// The compressive mean stress, Pa, that Hooke's law of the skeleton (skeleton_stress.hpp, its
// volumetric part with the densest-packing repulsion, at the ambient gas and temperature) gives a
// cell at packing a: zero below the poured packing, where the grains touch without stress.
double own_packing_stress(const Material& m, double a) {
  const double kvol = m.lambda_f + m.mu_f;
  const double rep = a > kDensestPacking ? a * kvol * (a / kDensestPacking - 1.0) : 0.0;
  return std::max(0.0, -a * kvol * (m.alpha_ref / a - 1.0)) + rep;
}

// The paper's scene through its end (frames every 5 ms). A cell's largest compressive normal
// stress is compared with the larger of its neighbours' and the stress of its own packing
// (own_packing_stress), plus the layer's buoyant weight per area (3.1 kPa: the largest stress of
// the layer at rest); its solid speed with its neighbours' plus 1 m/s (the layer's throw speed is
// a few m/s). A spike is a cell that carries a stress neither its neighbours nor its own packing
// account for: before the wall face's packing was continued only across cells in contact, the
// bottom cell at x = 0.356 m carried 1.70 MPa at packing 0.655 (below the poured 0.70: no stress
// of its own) and moved up at 28 m/s at 0.09 s beside neighbours near zero and under 1 m/s
// (ratios 550 and 10). A cell compacted above the poured packing beside looser cells carries its
// own Hooke stress, which the face averages give its neighbours only in part: the bottom cell at
// x = 0.656 m at 0.08 s (packing 0.703 under a loose cell) carries 9.7 kPa, 3.15 times the
// floor beside neighbours at zero, and is no spike (its own packing's stress is larger).
TEST(ContinuumLocalBounds, paper_scene_has_no_single_cell_stress_or_speed_spike) {
  Scene scene = seed_tray_scene();
  const double weight = buoyant_weight_pa(scene);
  const Material mat = make_material(scene.layer);
  Spike stress, speed;
  FrameCapture cap({}, false);
  cap.hook = [&](const Frame& f) {
    const Grid& g = *f.grid;
    const Field& a = frame_field(f, "alpha_solid");
    const Field &sxx = frame_field(f, "sigma_xx_pa"), &syy = frame_field(f, "sigma_yy_pa");
    const Field &u = frame_field(f, "u_solid_m_s"), &v = frame_field(f, "v_solid_m_s");
    worst_spike(
        a, g, mat.packed, weight, f.t,
        [&](int i, int j) {
          return std::max({0.0, -sxx(i, j), -syy(i, j)});
        },
        [&](int i, int j) { return own_packing_stress(mat, a(i, j)); }, stress);
    worst_spike(
        a, g, mat.packed, 1.0, f.t, [&](int i, int j) { return std::hypot(u(i, j), v(i, j)); },
        [](int, int) { return 0.0; }, speed);
  };
  const RunSummary sum = run_scene(scene, cap);
  ASSERT_TRUE(sum.ok) << "stopped at t = " << (sum.failure ? sum.failure->t : 0.0) << " s";
  std::printf(
      "[single-cell spikes] paper scene to %.3f s, %ld steps | stress: cell / (max(neighbours, own "
      "packing's) + %.0f Pa) %.2f (limit 3) at cell (%d, %d), t = %.3f s, %.0f Pa at packing "
      "%.4f (own %.0f Pa) | speed: cell / (neighbours + 1 m/s) %.2f (limit 3) at cell (%d, %d), "
      "t = %.3f s, %.2f m/s\n",
      sum.t, sum.steps, weight, stress.ratio, stress.i, stress.j, stress.t, stress.value,
      stress.alpha, stress.own, speed.ratio, speed.i, speed.j, speed.t, speed.value);
  EXPECT_LE(stress.ratio, 3.0);
  EXPECT_LE(speed.ratio, 3.0);
}

}  // namespace
}  // namespace pinblast::verification
