// Whole-run checks on the seed's tray of Figs 2-3 (two sources 0.15 m apart, 5e5 Pa, 40 J each):
// the travelling blast moves sand against the direction of firing, the reverse order is its mirror
// image, a shorter delay moves less, the sand packs around a charge outside its cavity, and only a
// few percent of the sand leaves the tray.
//
// The runs are shared: the suite runs, once and concurrently,
//   forward  the paper's scene to 0.15 s                              (transport, packing, losses)
//   reverse  the same with the reverse firing order, to 0.10 s        (mirror of forward)
//   delay20  forward with a 0.02 s delay, to 0.09 s                   (delay comparison)
// and every test reads them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <memory>

#include "sim/continuum/two_fluid.hpp"
#include "sim/run.hpp"
#include "tests/verification/continuum_scenes.hpp"

namespace pinblast::verification {
namespace {

constexpr double kForwardEnd = 0.15;   // the paper's
constexpr double kReverseEnd = 0.10;   // compared with forward at this time
constexpr double kAfterSecond = 0.07;  // delays are compared this long after the second firing
constexpr double kShortDelay = 0.02;
constexpr double kPackingAt = 0.005;   // after the first firing (t = 0)

struct PaperRun {
  Scene scene;
  RunSummary sum;
  std::unique_ptr<FrameCapture> cap;
};

PaperRun run_paper(Scene scene, std::vector<double> snapshots) {
  PaperRun r;
  r.scene = scene;
  r.cap = std::make_unique<FrameCapture>(std::move(snapshots));
  r.sum = run_scene(r.scene, *r.cap);
  return r;
}

class ContinuumPaperTransport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Scene fwd = seed_tray_scene();
    fwd.time.end_s = kForwardEnd;
    Scene rev = seed_tray_scene();
    rev.sources.order = FiringOrder::reverse;
    rev.time.end_s = kReverseEnd;
    Scene d20 = seed_tray_scene();
    d20.sources.delay_s = kShortDelay;
    d20.time.end_s = kShortDelay + kAfterSecond;
    // Two at a time on separate threads (each run is single-threaded and owns all its state).
    auto f = std::async(std::launch::async, run_paper, fwd, std::vector<double>{0.0, kPackingAt, kReverseEnd});
    auto r = std::async(std::launch::async, [&] {
      PaperRun a = run_paper(rev, {kReverseEnd});
      PaperRun b = run_paper(d20, {});
      return std::make_pair(std::move(a), std::move(b));
    });
    forward_ = new PaperRun(f.get());
    auto rb = r.get();
    reverse_ = new PaperRun(std::move(rb.first));
    delay20_ = new PaperRun(std::move(rb.second));
    for (const PaperRun* x : {forward_, reverse_, delay20_}) {
      std::printf("[paper runs] order %s, delay %.3f s: t = %.3f s, %ld steps, %.2f s wall%s\n",
                  x->scene.sources.order == FiringOrder::forward ? "forward" : "reverse",
                  x->scene.sources.delay_s, x->sum.t, x->sum.steps, x->sum.wall_s,
                  x->sum.ok ? "" : "  NUMERICAL FAILURE");
    }
  }
  static void TearDownTestSuite() {
    delete forward_;
    delete reverse_;
    delete delay20_;
    forward_ = reverse_ = delay20_ = nullptr;
  }
  void SetUp() override {
    for (const PaperRun* x : {forward_, reverse_, delay20_}) {
      ASSERT_TRUE(x->sum.ok) << "a paper run stopped at t = " << x->sum.t;
    }
  }

  static PaperRun* forward_;
  static PaperRun* reverse_;
  static PaperRun* delay20_;
};

PaperRun* ContinuumPaperTransport::forward_ = nullptr;
PaperRun* ContinuumPaperTransport::reverse_ = nullptr;
PaperRun* ContinuumPaperTransport::delay20_ = nullptr;

TEST_F(ContinuumPaperTransport, two_sources_move_mass_against_firing_and_reverse_mirrors) {
  const FrameCapture& F = *forward_->cap;
  const FrameCapture& R = *reverse_->cap;
  const double f10 = F.at(kReverseEnd).scalar("transported_mass_kg_per_m");
  const double f15 = F.last().scalar("transported_mass_kg_per_m");
  const double r10 = R.last().scalar("transported_mass_kg_per_m");
  const double x0f = F.row_scalar(0, "x_cm_solid"), x0r = R.row_scalar(0, "x_cm_solid");
  const double sf10 = F.at(kReverseEnd).scalar("x_cm_solid") - x0f;
  const double sf15 = F.last().scalar("x_cm_solid") - x0f;
  const double sr10 = R.last().scalar("x_cm_solid") - x0r;
  const double mismatch = std::abs(f10 - r10) / std::abs(f10);
  const double shift_mismatch = std::abs(sf10 + sr10) / std::abs(sf10);
  std::printf(
      "[transport] forward: transported %.4f kg/m at 0.10 s, %.4f kg/m at 0.15 s; x_cm shift %+.3e m "
      "at 0.10 s, %+.3e m at 0.15 s | reverse: transported %.4f kg/m at 0.10 s, x_cm shift %+.3e m | "
      "|F - R| / |F| = %.2e (limit 1e-2), |shift_F + shift_R| / |shift_F| = %.2e (not asserted)\n",
      f10, f15, sf10, sf15, r10, sr10, mismatch, shift_mismatch);
  EXPECT_GT(f10, 0.0);
  EXPECT_GT(f15, 0.0);
  EXPECT_LT(sf10, 0.0) << "forward firing should move the sand toward -x";
  EXPECT_LT(sf15, 0.0) << "forward firing should move the sand toward -x";
  EXPECT_GT(r10, 0.0);
  EXPECT_LE(mismatch, 0.01);
  // The shifts must be opposite; how nearly equal their sizes are is printed, not asserted.
  EXPECT_LT(sf10 * sr10, 0.0) << "the two orders should shift the sand in opposite directions";
}

TEST_F(ContinuumPaperTransport, shorter_delay_transports_less) {
  const double t30 = forward_->scene.sources.delay_s + kAfterSecond;
  const double m30 = forward_->cap->at(t30).scalar("transported_mass_kg_per_m");
  const double m20 = delay20_->cap->last().scalar("transported_mass_kg_per_m");
  std::printf(
      "[delay] transported %.3f s after the second firing: delay 0.02 s %.4f kg/m (t = %.3f s), "
      "delay 0.03 s %.4f kg/m (t = %.3f s); ratio %.3f (must be < 1)\n",
      kAfterSecond, m20, delay20_->sum.t, m30, t30, m20 / m30);
  EXPECT_LT(m20, m30);
}

TEST_F(ContinuumPaperTransport, packing_increases_near_source_outside_cavity) {
  const Scene& s = forward_->scene;
  const FrameCapture& F = *forward_->cap;
  const Grid& g = F.grid();
  const Field& a0 = F.at(0.0).field("alpha_solid");
  const Field& a = F.at(kPackingAt).field("alpha_solid");
  // The first source fires at t = 0: the one at the smaller x in forward order. Its charge fills
  // the pores of a square footprint at the bottom of the layer; distances from that square's centre.
  const double xs = *std::min_element(s.sources.x_m.begin(), s.sources.x_m.end());
  const double V = charge_volume(s.sources.energy_j, s.sources.pressure_pa, s.initial.gas.p_pa,
                                 s.gas.gamma);
  const double side = std::sqrt(V / (s.layer.porosity * s.domain.thickness_m));
  const double yc = 0.5 * side;
  constexpr double radius = 0.1;
  double best = -1.0, bx = 0.0, by = 0.0;
  int cells = 0, cavity = 0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      if (a0(i, j) <= 0.0 || std::hypot(g.xc(i) - xs, g.yc(j) - yc) > radius) continue;
      if (a(i, j) <= 0.5 * a0(i, j)) {
        ++cavity;
        continue;
      }
      ++cells;
      const double inc = a(i, j) / a0(i, j) - 1.0;
      if (inc > best) {
        best = inc;
        bx = g.xc(i);
        by = g.yc(j);
      }
    }
  }
  std::printf(
      "[packing] %.3f s after the source at x = %.3f fired (charge square %.3f m): max "
      "alpha_solid / initial - 1 = %.2f %% at (%.4f, %.4f) over %d layer cells within %.2f m of "
      "(%.3f, %.3f) outside the cavity (%d cavity cells) | limits 0.5 %% .. 20 %%\n",
      kPackingAt, xs, side, 100.0 * best, bx, by, cells, radius, xs, yc, cavity);
  ASSERT_GT(cells, 0);
  EXPECT_GT(best, 0.005);
  EXPECT_LT(best, 0.20);
}

TEST_F(ContinuumPaperTransport, solid_lost_through_boundaries_is_a_few_percent) {
  const FrameCapture& F = *forward_->cap;
  const double m0 = F.row_scalar(0, "mass_solid");
  double worst = 0.0;
  for (std::size_t k = 0; k < F.rows().size(); ++k) {
    const double m = F.row_scalar(k, "mass_solid") + F.row_scalar(k, "mass_solid_out");
    worst = std::max(worst, std::abs(m / m0 - 1.0));
  }
  const double lost = F.last().scalar("mass_solid_out") / m0;
  std::printf(
      "[losses] paper scene at t = %.3f s: mass_solid_out / initial mass_solid = %.2f %% (%.4f of "
      "%.4f kg; limits 1 %% .. 6 %%) | max |(mass_solid + mass_solid_out) / m0 - 1| over %zu rows "
      "%.2e (limit 1e-10)\n",
      forward_->sum.t, 100.0 * lost, F.last().scalar("mass_solid_out"), m0, F.rows().size(), worst);
  EXPECT_GE(lost, 0.01);
  EXPECT_LE(lost, 0.06);
  EXPECT_LE(worst, 1e-10);
}

}  // namespace
}  // namespace pinblast::verification
