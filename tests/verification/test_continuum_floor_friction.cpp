// The tray floor's Coulomb friction on the continuum's grains (physics.friction: mohr_coulomb,
// layer.floor_friction_angle_deg; docs/model-continuum.md "Friction"): a layer one cell deep,
// sliding along the floor, decelerates at tan(phi_b) g and stops without reversing; a floor
// friction angle of zero takes the friction away; loose grains lying on the floor stay at rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/continuum/initial_state.hpp"
#include "sim/continuum/material.hpp"
#include "sim/continuum/two_fluid.hpp"
#include "sim/run.hpp"
#include "tests/verification/continuum_scenes.hpp"

namespace pinblast::verification {
namespace {

// A closed box 0.4 x 0.04 m, 80 x 8 cells, holding a slab of the seed's sand 0.2 m long and one
// cell (5 mm) deep in its middle, set sliding to the right at u0 (it stops long before it reaches
// a wall); the gas at rest.
struct Slide {
  std::vector<double> t, u;  // mean solid velocity of the middle half of the layer, m/s
};

Slide slide(double floor_angle_deg, double u0, double end_s) {
  Scene s = closed_tray_scene();
  s.domain = {0.4, 0.04, 0.02};
  s.grid = {80, 8};
  place_sand_alone(s, {0.1, 0.0, 0.3, 0.005});
  s.physics.wall_friction = false;
  s.layer.floor_friction_angle_deg = floor_angle_deg;
  const Grid g(s.grid.nx, s.grid.ny, s.domain.length_m, s.domain.height_m, s.domain.thickness_m);
  TwoFluidState initial = initial_two_fluid_state(s, g, make_material(s.layer));
  for (int j = 0; j <= g.ny + 1; ++j)
    for (int i = 0; i <= g.nx + 1; ++i)
      if (initial.solid.alpha(i, j) > 0.0) initial.solid.u(i, j) = u0;
  TwoFluidSolver solver(g, s, std::move(initial));
  Slide r;
  auto record = [&](double t) {
    const TwoFluidState& st = solver.state();
    double m = 0.0, mu = 0.0;
    for (int i = g.nx / 4 + 1; i <= 3 * g.nx / 4; ++i) {
      m += st.solid.alpha(i, 1);
      mu += st.solid.alpha(i, 1) * st.solid.u(i, 1);
    }
    r.t.push_back(t);
    r.u.push_back(mu / m);
  };
  double t = 0.0;
  record(t);
  while (t < end_s) {
    const double dt = std::min(solver.stable_dt(), end_s - t);
    if (solver.step(dt)) ADD_FAILURE() << "numerical failure at t = " << t;
    t += dt;
    record(t);
  }
  return r;
}

TEST(ContinuumFloorFriction, sliding_layer_decelerates_at_tan_phi_g_and_stops_without_reversing) {
  const double u0 = 0.1, phi = 22.0, g = 9.81;
  const double decel = std::tan(phi * kPi / 180.0) * g, t_stop = u0 / decel;
  const Slide r = slide(phi, u0, 2.0 * t_stop);
  // The deceleration over the first half of the slide, from a straight line through it.
  double n = 0, st = 0, su = 0, stt = 0, stu = 0;
  for (size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] > 0.5 * t_stop) break;
    n += 1;
    st += r.t[k];
    su += r.u[k];
    stt += r.t[k] * r.t[k];
    stu += r.t[k] * r.u[k];
  }
  const double measured = -(n * stu - st * su) / (n * stt - st * st);
  double after = 0.0;  // the largest speed from 1.2 t_stop on
  for (size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= 1.2 * t_stop) after = std::max(after, std::abs(r.u[k]));
  std::printf(
      "[floor friction] u0 = %.2f m/s, phi_b = %.0f deg: deceleration %.4f m/s2 against tan(phi_b) "
      "g = %.4f (%+.2f %%) | largest |u| after 1.2 x the stopping time %.3g s: %.2e m/s\n",
      u0, phi, measured, decel, 100.0 * (measured / decel - 1.0), t_stop, after);
  EXPECT_NEAR(measured / decel, 1.0, 0.02);
  EXPECT_LT(after, 1e-3 * u0);
}

TEST(ContinuumFloorFriction, zero_floor_friction_angle_lets_the_layer_slide_on) {
  const double u0 = 0.1;
  const Slide r = slide(0.0, u0, 0.03);
  std::printf("[floor friction] phi_b = 0: mean velocity %.5f m/s after %.3f s from %.2f m/s\n",
              r.u.back(), r.t.back(), u0);
  EXPECT_GT(r.u.back(), 0.99 * u0);
}

// A dusting of grains on the floor, solid fraction 0.1 in the bottom row (below the skeleton's
// `packed`, so no stress holds them): the floor stops them as the skeleton stops grains landing on
// it. Without that (physics.friction: none, the seed's) the face velocity keeps their volume in the
// cell while nothing stops their velocity, which grows as g t.
TEST(ContinuumFloorFriction, loose_grains_on_the_floor_stay_at_rest) {
  auto fastest = [](Friction friction) {
    Scene s = closed_tray_scene();
    s.domain = {0.4, 0.04, 0.02};
    s.grid = {80, 8};
    s.time.end_s = 0.2;
    s.time.output_every_s = 0.05;
    place_sand_alone(s, {0.1, 0.0, 0.3, 0.005}, 0.1);
    s.physics.friction = friction;
    double v = 0.0;
    FrameCapture cap({0.0}, true);
    cap.hook = [&](const Frame& f) { v = std::max(v, frame_max_solid_speed(f, 0.01)); };
    EXPECT_TRUE(run_scene(s, cap).ok);
    // The loose grains keep the packing they were given (the initial state compacts only the
    // skeleton, from the floor up to its first loose cell).
    EXPECT_DOUBLE_EQ(cap.at(0.0).field("alpha_solid")(40, 1), 0.1);
    return v;
  };
  const double with = fastest(Friction::mohr_coulomb), seed = fastest(Friction::none);
  std::printf(
      "[floor landing] grains at 0.1 on the floor, fastest over 0.2 s: %.2e m/s with friction, "
      "%.3f m/s without (g t = %.3f m/s)\n",
      with, seed, 9.81 * 0.2);
  EXPECT_LT(with, 1e-3);
}

}  // namespace
}  // namespace pinblast::verification
