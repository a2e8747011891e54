// Whole-run checks of the particle model (model: particles): a lone particle falls at the drag
// law's terminal velocity, the poured layer rests on the tray bottom with its weight, a closed box
// keeps its solid and gas, no particle passes a wall below the layer's surface, and on the seed's
// tray of Figs 2-3 two sources move the sand against the firing, the reverse order mirrors it and
// a shorter delay moves less.
//
// The paper runs are shared within the test program, made once on first need and concurrently
// (each run is single-threaded and owns its state), as in the continuum's transport test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "sim/particles/forces.hpp"
#include "sim/particles/packing.hpp"
#include "sim/run.hpp"
#include "tests/particle_lump.hpp"
#include "tests/verification/continuum_scenes.hpp"
#include "tests/verification/shared_runs.hpp"

namespace pinblast::verification {
namespace {

Scene particle_tray_scene() {
  Scene s = seed_tray_scene();
  s.model = Model::particles;
  return s;
}

// Per frame: the particles' extreme excursions from where they started, and their mass.
struct ParticleWatch {
  std::map<long, std::pair<double, double>> start;  // id -> (x, y) at t = 0
  double max_displacement = 0.0, max_speed = 0.0;
  double max_speed_late = 0.0;  // over the frames at or after `late`
  double late = 0.0;
  // Walls below the layer's surface (left, right, bottom): the largest distance by which a disc
  // reached past one; and the particles' radius of the first frame.
  double wall_excess = 0.0;
  double layer_top = 0.0, length = 0.0;
  long frames = 0;
  double mass_first = 0.0, mass_last = 0.0;

  void see(const Frame& f) {
    if (!f.particles) return;
    const ParticleColumns& p = *f.particles;
    double m = 0.0;
    for (std::size_t k = 0; k < p.id.size(); ++k) {
      m += p.mass[k];
      if (frames == 0) start[p.id[k]] = {p.x[k], p.y[k]};
      const auto [x0, y0] = start.at(p.id[k]);
      max_displacement = std::max(max_displacement, std::hypot(p.x[k] - x0, p.y[k] - y0));
      const double speed = std::hypot(p.u[k], p.v[k]);
      max_speed = std::max(max_speed, speed);
      if (f.t >= late) max_speed_late = std::max(max_speed_late, speed);
      wall_excess = std::max(wall_excess, p.radius[k] - p.y[k]);
      if (p.y[k] < layer_top) {
        wall_excess = std::max(wall_excess, p.radius[k] - p.x[k]);
        wall_excess = std::max(wall_excess, p.x[k] + p.radius[k] - length);
      }
    }
    if (frames == 0) mass_first = m;
    mass_last = m;
    ++frames;
  }
};

// The slip at which the drag of a lone lump balances its weight: beta(s) s = rho2^0 g (the gas at
// rest carries no pressure gradient here: the mixture's gas has no weight).
double terminal_velocity(const Scene& s) {
  const ParticleForceConstants c = particle_force_constants(s);
  double lo = 0.0, hi = 100.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double f = testing::drag_rate<DragLaw::seed>(
                         c, 0.0, ideal_gas_density(s, s.initial.gas.p_pa, 293.0), mid) *
                     mid;
    (f < c.rho_grain * s.physics.gravity_m_s2 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(ParticleModel, lone_particle_in_still_gas_reaches_the_terminal_velocity_of_the_drag_law) {
  // A column of still air 14 m tall, one cell wide; one lump of solid fraction 1e-7 (its grains'
  // drag on the gas is 1e-4 of the gas's inertia: the gas stays still) released at rest 13.4 m
  // up. After 2.2 s (3.3 relaxation times v_t / g) it falls within 1 % of v_t.
  Scene s;
  s.model = Model::particles;
  s.domain = {0.05, 14.0, 0.02};
  s.grid = {1, 280};
  s.time.end_s = 2.2;
  s.time.courant = 0.4;
  s.time.output_every_s = 0.1;
  s.boundaries.left = s.boundaries.right =
      s.boundaries.bottom = {BoundaryKind::wall, std::nullopt, 293.0};
  s.boundaries.top = {BoundaryKind::outflow, std::nullopt, 293.0};
  s.initial.gas = GasStateSpec{293.0, std::nullopt, 1.0e5, 0.0, 0.0};
  s.layer.height_m = 0.0;
  s.initial.regions.push_back(Region{{0.0, 13.4, 0.05, 13.45}, std::nullopt, SolidStateSpec{1e-7}});
  s.sources.x_m = {};
  s.output.fields = false;
  const double vt = terminal_velocity(s);
  std::vector<double> times;
  for (int k = 0; k <= 22; ++k) times.push_back(0.1 * k);
  double v_end = 0.0, y_end = 0.0;
  long n_end = 0;
  FrameCapture F(times);
  F.hook = [&](const Frame& f) {
    if (!f.particles || !f.last) return;
    n_end = static_cast<long>(f.particles->id.size());
    if (n_end == 1) {
      v_end = f.particles->v[0];
      y_end = f.particles->y[0];
    }
  };
  const RunSummary sum = run_scene(s, F);
  ASSERT_TRUE(sum.ok);
  ASSERT_EQ(n_end, 1);
  const double rel = -v_end / vt - 1.0;
  // Free fall in the quadratic regime would be v_t tanh(g t / v_t): 0.5 % short of v_t at 2.2 s;
  // the Stokes and intermediate terms of the law bring it closer.
  std::printf(
      "[terminal] drag law's v_t %.5f m/s (root of beta(s) s = rho2 g) | particle at t = %.2f s: "
      "v = %.5f m/s, y = %.3f m, %ld steps | v / v_t - 1 = %+.3e (limit 1 %%)\n",
      vt, sum.t, v_end, y_end, sum.steps, rel);
  EXPECT_LT(std::abs(rel), 0.01);
}

TEST(ParticleModel, layer_at_rest_stays_at_rest_on_its_weight) {
  // The paper's layer without sources: the packing's discs touch (no overlap, no gap), so
  // nothing should move; the tray bottom carries the layer's weight through the contacts.
  Scene s = particle_tray_scene();
  s.sources.x_m = {};
  s.time.end_s = 0.1;
  ParticleWatch w;
  w.layer_top = s.layer.height_m;
  w.length = s.domain.length_m;
  w.late = 0.05;
  std::vector<double> stress_late;
  // The virial of the weights at the last frame: the cells' contact stress sigma_yy times their
  // volume, summed, against -g sum m y of the particles.
  double virial_stress = 0.0, virial_weights = 0.0;
  FrameCapture F({}, true);
  F.hook = [&](const Frame& f) {
    w.see(f);
    if (f.last && f.particles) {
      const double vc = f.grid->cell_volume();
      for (const NamedField& nf : f.fields) {
        if (nf.name == "sigma_yy_pa")
          virial_stress = nf.data->block(1, 1, f.grid->nx, f.grid->ny).sum() * vc;
      }
      virial_weights = 0.0;
      for (std::size_t k = 0; k < f.particles->id.size(); ++k) {
        virial_weights -= s.physics.gravity_m_s2 * f.particles->mass[k] * f.particles->y[k];
      }
    }
    if (f.t >= 0.05 - 1e-12) {
      for (const NamedScalar& q : f.scalars) {
        if (q.name == "bottom_stress_pa") stress_late.push_back(q.value.value());
      }
    }
  };
  const RunSummary sum = run_scene(s, F);
  ASSERT_TRUE(sum.ok);
  const Grid g(s.grid.nx, s.grid.ny, s.domain.length_m, s.domain.height_m, s.domain.thickness_m);
  const PackedBox box =
      pack_box(packing_for_porosity(s.layer.porosity), g, 0.0, 0.0, 1.0, s.layer.height_m);
  double stress = 0.0;
  for (const double q : stress_late) stress += q / static_cast<double>(stress_late.size());
  const double weight = buoyant_weight_pa(s);
  const double rel = stress / weight - 1.0;
  const double virial_rel = virial_stress / virial_weights - 1.0;
  std::printf(
      "[rest] contact stress: sum of sigma_yy V over the cells %.5f N m vs -g sum m y %.5f N m: "
      "%+.3f %% (limit 1 %%)\n",
      virial_stress, virial_weights, 100.0 * virial_rel);
  EXPECT_LT(std::abs(virial_rel), 0.01);
  std::printf(
      "[rest] %ld steps to %.2f s, %.2f s wall | max displacement %.3e m = %.2e R (limit 1e-3 R), "
      "max "
      "speed %.3e m/s over the run, %.3e m/s over the last 50 ms (limit 1e-2 m/s) | bottom contact "
      "stress over the last 50 ms %.2f Pa vs buoyant weight %.2f Pa: %+.3f %% (limit 1 %%) | mass "
      "%.15g -> %.15g kg\n",
      sum.steps, sum.t, sum.wall_s, w.max_displacement, w.max_displacement / box.radius,
      w.max_speed, w.max_speed_late, stress, weight, 100.0 * rel, w.mass_first, w.mass_last);
  EXPECT_LT(w.max_displacement, 1e-3 * box.radius);
  EXPECT_LT(w.max_speed_late, 1e-2);
  EXPECT_LT(std::abs(rel), 0.01);
  EXPECT_EQ(w.mass_first, w.mass_last);
}

TEST(ParticleModel, closed_box_keeps_solid_and_gas_less_injected) {
  // The paper tray with walls all round and one source fired at the centre: no particle leaves,
  // the deposit holds every particle's mass, and the gas gains only what the charge injects.
  Scene s = particle_tray_scene();
  s.boundaries.left.kind = s.boundaries.right.kind = BoundaryKind::wall;
  s.boundaries.top.kind = s.boundaries.bottom.kind = BoundaryKind::wall;
  s.sources.x_m = {0.5};
  s.time.end_s = 0.02;
  s.time.output_every_s = 0.002;
  ParticleWatch w;
  double worst_deposit = 0.0, worst_gas = 0.0, gas0 = 0.0;
  bool first = true;
  const double grains = s.layer.grain_density_kg_m3 * (s.domain.length_m / s.grid.nx) *
                        (s.domain.height_m / s.grid.ny) * s.domain.thickness_m;
  FrameCapture F({}, true);
  F.hook = [&](const Frame& f) {
    w.see(f);
    double mg = 0.0, inj = 0.0, ms = 0.0;
    for (const NamedScalar& q : f.scalars) {
      if (q.name == "mass_gas_kg") mg = q.value.value();
      if (q.name == "mass_gas_injected_kg") inj = q.value.value();
      if (q.name == "mass_solid_kg") ms = q.value.value();
    }
    double deposited = 0.0;
    for (const NamedField& nf : f.fields) {
      if (nf.name != "alpha_solid") continue;
      deposited = nf.data->block(1, 1, f.grid->nx, f.grid->ny).sum() * grains;
    }
    if (first) gas0 = mg - inj;
    first = false;
    worst_deposit = std::max(worst_deposit, std::abs(deposited / ms - 1.0));
    worst_gas = std::max(worst_gas, std::abs((mg - inj) / gas0 - 1.0));
  };
  const RunSummary sum = run_scene(s, F);
  ASSERT_TRUE(sum.ok);
  std::printf(
      "[closed] %ld steps to %.3f s | particle mass %.15g -> %.15g kg | deposit vs particles "
      "%.2e (limit 1e-12) | gas less injected %.2e (limit 1e-10)\n",
      sum.steps, sum.t, w.mass_first, w.mass_last, worst_deposit, worst_gas);
  EXPECT_EQ(w.mass_first, w.mass_last);
  EXPECT_LT(worst_deposit, 1e-12);
  EXPECT_LT(worst_gas, 1e-10);
}

constexpr double kForwardEnd = 0.15;
constexpr double kAfterSecond = 0.07;
constexpr double kShortDelay = 0.02;

struct PaperRun {
  Scene scene;
  RunSummary sum;
  std::unique_ptr<FrameCapture> cap;
  ParticleWatch watch;
};

enum class Which { forward, reverse, delay20, forward_up, reverse_up, forward_down, reverse_down };

// The charge's energy of the nudged runs, relative: a change far below any physical meaning, which
// the particles' chaotic contacts nevertheless grow to a percent of the transported mass.
constexpr double kNudge = 2.5e-9;

PaperRun make_run(Which w) {
  PaperRun r;
  r.scene = particle_tray_scene();
  r.scene.time.end_s = kForwardEnd;
  if (w == Which::reverse || w == Which::reverse_up || w == Which::reverse_down) {
    r.scene.sources.order = FiringOrder::reverse;
  }
  if (w == Which::forward_up || w == Which::reverse_up) r.scene.sources.energy_j *= 1.0 + kNudge;
  if (w == Which::forward_down || w == Which::reverse_down) {
    r.scene.sources.energy_j *= 1.0 - kNudge;
  }
  if (w == Which::delay20) {
    r.scene.sources.delay_s = kShortDelay;
    r.scene.time.end_s = kShortDelay + kAfterSecond;
  }
  r.watch.layer_top = r.scene.layer.height_m;
  r.watch.length = r.scene.domain.length_m;
  r.cap = std::make_unique<FrameCapture>(std::vector<double>{}, true);
  r.cap->hook = [&r](const Frame& f) { r.watch.see(f); };
  r.sum = run_scene(r.scene, *r.cap);
  r.cap->hook = nullptr;
  return r;
}

SharedRuns<Which, PaperRun>& runs() {
  static SharedRuns<Which, PaperRun> shared(make_run, "paper particles");
  return shared;
}

bool ensure(std::initializer_list<Which> needed) { return runs().ensure(needed); }
const PaperRun& paper(Which w) { return runs().at(w); }

TEST(ParticleModel, no_particle_crosses_a_wall_below_the_layer_surface) {
  ASSERT_TRUE(ensure({Which::forward})) << "the paper run stopped early";
  const ParticleWatch& w = paper(Which::forward).watch;
  std::printf(
      "[walls] %ld frames of the forward paper run: largest reach of a disc past the bottom or "
      "a side wall below the layer's surface %.3e m (limit 1e-12 m)\n",
      w.frames, w.wall_excess);
  EXPECT_LT(w.wall_excess, 1e-12);
}

TEST(ParticleModel, two_sources_move_mass_against_firing_and_reverse_mirrors) {
  ASSERT_TRUE(ensure({Which::forward, Which::reverse, Which::forward_up, Which::reverse_up,
                      Which::forward_down, Which::reverse_down}))
      << "a paper run stopped early";
  const FrameCapture& F = *paper(Which::forward).cap;
  const FrameCapture& R = *paper(Which::reverse).cap;
  const double f = F.last().scalar("transported_mass_kg_per_m");
  const double r = R.last().scalar("transported_mass_kg_per_m");
  const double sf = F.last().scalar("x_cm_solid_m") - F.row_scalar(0, "x_cm_solid_m");
  const double sr = R.last().scalar("x_cm_solid_m") - R.row_scalar(0, "x_cm_solid_m");
  // The mirror property is that of the means over the nudged runs: a single pair differs by the
  // chaotic scatter of its runs as well (measured 0.1 % to 2.3 %).
  double mf = 0.0, mr = 0.0;
  for (const auto& [fw, rv] :
       {std::pair{Which::forward, Which::reverse}, std::pair{Which::forward_up, Which::reverse_up},
        std::pair{Which::forward_down, Which::reverse_down}}) {
    const double a = paper(fw).cap->last().scalar("transported_mass_kg_per_m");
    const double b = paper(rv).cap->last().scalar("transported_mass_kg_per_m");
    std::printf(
        "[transport particles] pair: forward %.4f kg/m, reverse %.4f kg/m, |F - R| / |F| = "
        "%.2e\n",
        a, b, std::abs(a - b) / std::abs(a));
    mf += a / 3.0;
    mr += b / 3.0;
  }
  const double mismatch = std::abs(mf - mr) / std::abs(mf);
  std::printf(
      "[transport particles] at %.2f s: forward %.4f kg/m, x_cm shift %+.3e m | reverse %.4f "
      "kg/m, x_cm shift %+.3e m | means over the charge's energy nudged by 0, +-%.1e: forward "
      "%.4f, reverse %.4f kg/m, |F - R| / |F| = %.2e (limit 2e-2) | |shift_F + shift_R| / "
      "|shift_F| = %.2e (not asserted) | lost %.4f / %.4f kg\n",
      kForwardEnd, f, sf, r, sr, kNudge, mf, mr, mismatch, std::abs(sf + sr) / std::abs(sf),
      F.last().scalar("mass_solid_out_kg"), R.last().scalar("mass_solid_out_kg"));
  EXPECT_GT(f, 0.0);
  EXPECT_GT(r, 0.0);
  EXPECT_LT(sf, 0.0) << "forward firing should move the sand toward -x";
  EXPECT_GT(sr, 0.0) << "reverse firing should move the sand toward +x";
  EXPECT_LE(mismatch, 0.02);
}

TEST(ParticleModel, shorter_delay_transports_less) {
  ASSERT_TRUE(ensure({Which::forward, Which::delay20})) << "a paper run stopped early";
  const PaperRun& fwd = paper(Which::forward);
  const PaperRun& d20 = paper(Which::delay20);
  const double t30 = fwd.scene.sources.delay_s + kAfterSecond;
  double m30 = 0.0;
  for (std::size_t k = 0; k < fwd.cap->rows().size(); ++k) {
    if (std::abs(fwd.cap->row_scalar(k, "t_s") - t30) < 1e-9)
      m30 = fwd.cap->row_scalar(k, "transported_mass_kg_per_m");
  }
  const double m20 = d20.cap->last().scalar("transported_mass_kg_per_m");
  std::printf(
      "[delay particles] transported %.3f s after the second firing: delay 0.02 s %.4f kg/m, "
      "delay 0.03 s %.4f kg/m (t = %.3f s); ratio %.3f (must be < 1)\n",
      kAfterSecond, m20, m30, t30, m20 / m30);
  EXPECT_GT(m30, 0.0);
  EXPECT_LT(m20, m30);
}

}  // namespace
}  // namespace pinblast::verification
