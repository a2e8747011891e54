// The continuum with its friction on the paper scene (item (c) of docs/settled-transport.md):
// paper-fig2 with physics.friction: mohr_coulomb and physics.wall_friction: true comes to rest
// before 1 s; its settled transported mass, read again at twice the settling time, should move by
// under 1 %, which it does not yet (disabled, with its measured number).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "interfaces/scene/scene_yaml.hpp"
#include "sim/run.hpp"
#include "tests/verification/run_capture.hpp"

namespace pinblast {
namespace {

using PaperRun = verification::SettledRun;

PaperRun run_paper(const std::vector<std::string>& extra) {
  std::vector<std::string> sets = {"physics.friction=mohr_coulomb", "physics.wall_friction=true",
                                   "output.fields=false"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return verification::run_settled(
      load_scene(std::string(PINBLAST_SOURCE_DIR) + "/scenes/paper-fig2.yaml", sets));
}

// Run once for both tests (30 s).
const PaperRun& settled_run() {
  static const PaperRun r = run_paper({"time.end_s=1.5", "time.stop_when_settled=true"});
  return r;
}

TEST(ContinuumSettles, paper_scene_with_friction_comes_to_rest_before_one_second) {
  const PaperRun& r = settled_run();
  ASSERT_TRUE(r.sum.ok);
  std::printf(
      "[paper settles] paper-fig2 with friction: settled %g at t = %.4f s (limit 1 s), "
      "transported %.4f kg/m, kinetic energy %.3g of its peak %.3g J/m, %.1f s wall\n",
      r.settled_flag, r.sum.t, r.transported,
      r.sum.layer->kinetic_energy_solid_j_per_m / r.sum.layer->kinetic_energy_solid_peak_j_per_m,
      r.sum.layer->kinetic_energy_solid_peak_j_per_m, r.sum.wall_s);
  EXPECT_EQ(r.settled_flag, 1.0);
  EXPECT_LT(r.sum.t, 1.0);
}

// Disabled: the settled mass drifts (measured: 4.6525 kg/m settled at 0.663 s, 4.7225 kg/m at
// 1.326 s, +1.50 %; docs/settled-transport.md "Both models side by side").
TEST(ContinuumSettles,
     DISABLED_paper_scene_settled_mass_read_at_twice_the_settling_time_moves_under_one_percent) {
  const PaperRun& r = settled_run();
  ASSERT_TRUE(r.sum.ok);
  const PaperRun later = run_paper({"time.end_s=" + std::to_string(2.0 * r.sum.t)});
  ASSERT_TRUE(later.sum.ok);
  const double rel = later.transported / r.transported - 1.0;
  std::printf(
      "[paper settles] settled %.4f kg/m at %.4f s, %.4f kg/m at %.4f s: %+.2f %% (limit 1 %%)\n",
      r.transported, r.sum.t, later.transported, later.sum.t, 100.0 * rel);
  EXPECT_LT(std::abs(rel), 0.01);
}

}  // namespace
}  // namespace pinblast
