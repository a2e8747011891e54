// A charge is its pressure and energy: the gas mass and energy its firing adds follow from
// sources.pressure_pa, energy_j and the expansion relation (charge_volume) alone, whatever the
// layer above it and wherever it sits; a charge whose footprint cannot lie inside the tray is
// refused when the scene is read.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "interfaces/scene/scene_yaml.hpp"
#include "sim/continuum/sources.hpp"
#include "sim/continuum/two_fluid.hpp"
#include "sim/core/grid.hpp"
#include "tests/verification/continuum_scenes.hpp"

namespace pinblast::verification {
namespace {

// The seed tray's charge (5e5 Pa, 40 J) under layers of 0.17 m (the paper's: the square footprint
// fits), 0.05 and 0.02 m (it does not: the footprint is as high as the layer and wider), at the
// tray's centre, off it by a part of a cell, and at the positions whose footprint touches the
// left or the right wall. The charge's gas volume V = charge_volume(E, P, p0); replacing the pore
// gas at the ambient state it adds (P / (R T) - p0 / (R T0)) V of gas and (P - p0) V / (gamma - 1)
// of energy (the pore gas is at rest). Before the footprint held exactly V of the cells' pores, the
// thin layers added 205 J and 256 J (the square reached into the free gas above them) and a
// source at x = 0.01 m 0.24 g instead of 0.41 g (the wall clipped it).
TEST(ContinuumCharge, firing_adds_the_charges_gas_mass_and_energy_whatever_the_layer_and_position) {
  double worst_m = 0.0, worst_e = 0.0;
  for (const double layer_h : {0.17, 0.05, 0.02}) {
    Scene s = seed_tray_scene();
    s.layer.height_m = layer_h;
    const ChargeFootprint fp = charge_footprint(s);
    for (const double x : {0.5, 0.5137, 0.5 * fp.width_m, s.domain.length_m - 0.5 * fp.width_m}) {
      s.sources.x_m = {x};
      const Grid g(s.grid.nx, s.grid.ny, s.domain.length_m, s.domain.height_m,
                   s.domain.thickness_m);
      TwoFluidSolver solver(g, s, initial_two_fluid_state(s, g, make_material(s.layer)));
      const double m0 = solver.mass_gas(), e0 = solver.energy_gas();
      solver.fire_source(x);
      const double dm = solver.mass_gas() - m0, de = solver.energy_gas() - e0;
      const double v =
          charge_volume(s.sources.energy_j, s.sources.pressure_pa, s.initial.gas.p_pa, s.gas.gamma);
      const double R = s.gas.R_j_per_kg_k, T0 = s.initial.gas.T_k.value_or(293.0);
      const double dm_want =
          (s.sources.pressure_pa / (R * s.sources.T_k) - s.initial.gas.p_pa / (R * T0)) * v;
      const double de_want = (s.sources.pressure_pa - s.initial.gas.p_pa) * v / (s.gas.gamma - 1.0);
      const double em = std::abs(dm / dm_want - 1.0), ee = std::abs(de / de_want - 1.0);
      worst_m = std::max(worst_m, em);
      worst_e = std::max(worst_e, ee);
      std::printf(
          "[charge] layer %.2f m, footprint %.4f x %.4f m, x = %.4f m | gas added %.5f g (want "
          "%.5f g, rel %.1e) | energy added %.3f J (want %.3f J, rel %.1e) | injected counted "
          "%.5f g\n",
          layer_h, fp.width_m, fp.height_m, x, dm * 1e3, dm_want * 1e3, em, de, de_want, ee,
          solver.totals().mass_gas_injected * 1e3);
      EXPECT_NEAR(solver.totals().mass_gas_injected, dm, 1e-12 * m0);
    }
  }
  std::printf("[charge] worst relative error: mass %.1e, energy %.1e (limit 1e-4 each)\n", worst_m,
              worst_e);
  EXPECT_LE(worst_m, 1e-4);
  EXPECT_LE(worst_e, 1e-4);
}

// A source whose footprint would cross a wall is a scene error at sources.x_m (exit 2 from the
// command line), with the positions that fit.
TEST(ContinuumCharge, source_whose_footprint_crosses_the_wall_is_refused) {
  const std::string scene =
      "model: continuum\n"
      "domain: {length_m: 1.0, height_m: 0.5, thickness_m: 0.02}\n"
      "grid: {nx: 80, ny: 50}\n"
      "layer: {height_m: 0.17, porosity: 0.3}\n"
      "sources: {x_m: [0.5, 0.01], pressure_pa: 5.0e5, energy_j: 40.0}\n";
  std::string error = "(parsed without error)";
  try {
    parse_scene(scene, "x.yaml");
  } catch (const SceneError& e) {
    error = e.what();
  }
  std::printf("[charge] x = 0.01 m: %s\n", error.c_str());
  EXPECT_NE(error.find("sources.x_m[1]"), std::string::npos) << error;
  EXPECT_NE(error.find("footprint"), std::string::npos) << error;
  EXPECT_NO_THROW(
      parse_scene("model: continuum\ndomain: {length_m: 1.0, height_m: 0.5, thickness_m: 0.02}\n"
                  "grid: {nx: 80, ny: 50}\nlayer: {height_m: 0.17, porosity: 0.3}\n"
                  "sources: {x_m: [0.07, 0.93], pressure_pa: 5.0e5, energy_j: 40.0}\n",
                  "x.yaml"));
}

// Where the solid lost at a strong charge goes: the seed's tray with both charges at 80 J (a
// footprint as high as the 0.17 m layer), stepped to 0.15 s with the second firing 0.03 s after
// the first. The solid that leaves the tray leaves through its open top (0.33 m above the layer's
// surface), thrown up by the gas venting through the cavity that opens at the surface at once; at
// 20 J it is a few grams over the sides. Measured: at 80 J 0.499 kg lost (7.9 % of the layer),
// 0.463 kg through the top and 0.035 kg through the sides.
TEST(ContinuumCharge, solid_lost_at_80_j_leaves_through_the_top) {
  for (const double energy : {20.0, 80.0}) {
    Scene s = seed_tray_scene();
    s.sources.energy_j = energy;
    const Grid g(s.grid.nx, s.grid.ny, s.domain.length_m, s.domain.height_m, s.domain.thickness_m);
    TwoFluidSolver solver(g, s, initial_two_fluid_state(s, g, make_material(s.layer)));
    const double m0 = solver.mass_solid();
    double t = 0.0;
    solver.fire_source(s.sources.x_m[0]);
    bool second = false;
    while (t < s.time.end_s) {
      if (!second && t >= s.sources.delay_s) {
        solver.fire_source(s.sources.x_m[1]);
        second = true;
      }
      const double dt = solver.stable_dt();
      ASSERT_FALSE(solver.step(dt)) << "at t = " << t << " s";
      t += dt;
    }
    const TwoFluidTotals& T = solver.totals();
    std::printf(
        "[solid lost] %.0f J at %.3f s: %.4f kg of %.4f kg (%.2f %%): top %.4f kg, sides "
        "%.4f kg\n",
        energy, t, T.mass_solid_out, m0, 100.0 * T.mass_solid_out / m0, T.mass_solid_out_top,
        T.mass_solid_out_sides);
    EXPECT_NEAR(T.mass_solid_out_top + T.mass_solid_out_sides, T.mass_solid_out,
                1e-9 * (m0 + T.mass_solid_out));
    if (energy > 40.0) {
      EXPECT_GT(T.mass_solid_out, 0.05 * m0);
      EXPECT_GT(T.mass_solid_out_top, 0.9 * T.mass_solid_out);
    } else {
      EXPECT_LT(T.mass_solid_out, 0.01 * m0);
    }
  }
}

}  // namespace
}  // namespace pinblast::verification
