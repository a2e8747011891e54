// Regression tier: each shipped scene, shortened and coarsened by --set overrides so it runs in
// well under a second, reproduces its stored answer (stored_answer.hpp: the tolerance, and how to
// refresh): the last series row, each cell field's mean over the interior and five of its cells
// along the diagonal, and (particle model) the particles' count and mean position and velocity.
// The run is read in-process through run_scene's observer, so the answers name the frame's own
// scalars and fields.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "interfaces/scene/scene_yaml.hpp"
#include "sim/run.hpp"
#include "tests/regression/stored_answer.hpp"

namespace fs = std::filesystem;
using namespace pinblast;

namespace {

const fs::path kSource = PINBLAST_SOURCE_DIR;
using regression::Entry;
using regression::kAnswers;

// Builds the answer from the last frame, while its fields are alive.
class AnswerRecorder : public RunObserver {
 public:
  void on_frame(const Frame& f) override {
    if (!f.last) return;
    entries.clear();
    // A scalar without a meaning yet (an empty CSV cell) is stored as such: it must stay empty.
    for (const NamedScalar& s : f.scalars)
      entries.push_back(
          {s.name, "scalar " + s.name + (s.value ? "" : " (empty)"), s.value.value_or(0.0)});
    const Grid& g = *f.grid;
    const int samples = 4;  // cells at 0, 1/4, ..., 4/4 of the way along the diagonal
    for (const NamedField& nf : f.fields) {
      const Field& a = *nf.data;
      // A serial sum: Eigen's mean() would sum in an order that depends on the SIMD width.
      double sum = 0.0;
      for (int j = 1; j <= g.ny; ++j)
        for (int i = 1; i <= g.nx; ++i) sum += a(i, j);
      entries.push_back({nf.name, "mean " + nf.name, sum / (static_cast<double>(g.nx) * g.ny)});
      for (int q = 0; q <= samples; ++q) {
        const int i = q * (g.nx - 1) / samples;
        const int j = q * (g.ny - 1) / samples;
        entries.push_back({nf.name,
                           "cell " + nf.name + " " + std::to_string(i) + " " + std::to_string(j),
                           a(i + 1, j + 1)});
      }
    }
    if (f.particles) {
      const ParticleColumns& p = *f.particles;
      const auto mean = [](std::span<const double> xs) {
        double sum = 0.0;
        for (const double x : xs) sum += x;
        return xs.empty() ? 0.0 : sum / static_cast<double>(xs.size());
      };
      entries.push_back({"particles", "particles count", static_cast<double>(p.x.size())});
      entries.push_back({"particle_x", "particles mean_x", mean(p.x)});
      entries.push_back({"particle_y", "particles mean_y", mean(p.y)});
      entries.push_back({"particle_u", "particles mean_u", mean(p.u)});
      entries.push_back({"particle_v", "particles mean_v", mean(p.v)});
    }
  }
  std::vector<Entry> entries;
};

std::string command_of(const std::string& scene, const std::vector<std::string>& overrides) {
  std::string cmd = "pinblast run scenes/" + scene + ".yaml";
  for (const std::string& o : overrides) cmd += " --set " + o;
  return cmd;
}

// Runs scenes/NAME.yaml with the overrides and compares its answer with the stored one (or, with
// PINBLAST_REFRESH_ANSWERS=1 in the environment, stores it).
void expect_stored_answer(const std::string& name, const std::vector<std::string>& overrides) {
  const Scene scene = load_scene((kSource / "scenes" / (name + ".yaml")).string(), overrides);
  AnswerRecorder answer;
  const RunSummary sum = run_scene(scene, answer);
  ASSERT_TRUE(sum.ok) << "the shortened run failed";
  regression::expect_stored_answer(
      name,
      "(tests/regression/test_shipped_scenes.cpp): the\n# last frame of\n#   " +
          command_of(name, overrides),
      answer.entries);
}

// The tray scenes: half the cells each way, the first 10 ms (the first charge fires at 0).
const std::vector<std::string> kTray = {"grid.nx=40", "grid.ny=25", "time.end_s=0.01",
                                        "time.output_every_s=0.01"};

}  // namespace

TEST(ShippedScenes, sod_final_state_matches_stored_answer) {
  expect_stored_answer("sod", {"grid.nx=100", "time.end_s=0.1", "time.output_every_s=0.1"});
}

TEST(ShippedScenes, blast2d_final_state_matches_stored_answer) {
  expect_stored_answer("blast2d",
                       {"grid.nx=80", "grid.ny=40", "time.end_s=1e-3", "time.output_every_s=1e-3"});
}

TEST(ShippedScenes, paper_fig2_final_state_matches_stored_answer) {
  expect_stored_answer("paper-fig2", kTray);
}

TEST(ShippedScenes, paper_fig5_final_state_matches_stored_answer) {
  expect_stored_answer("paper-fig5", kTray);
}

TEST(ShippedScenes, paper_fig5_particles_final_state_matches_stored_answer) {
  expect_stored_answer("paper-fig5-particles", kTray);
}

// The 2 m tray: half the cells each way, the first 10 ms (its first source fires at 0).
TEST(ShippedScenes, tray_wave_final_state_matches_stored_answer) {
  expect_stored_answer("tray-wave",
                       {"grid.nx=80", "grid.ny=25", "time.end_s=0.01", "time.output_every_s=0.01"});
}

TEST(ShippedScenes, every_shipped_scene_has_a_stored_answer) {
  int scenes = 0;
  for (const auto& e : fs::directory_iterator(kSource / "scenes")) {
    if (e.path().extension() != ".yaml") continue;
    // The controller and valves' configuration, read and run by the hil tests.
    if (e.path().filename() == "hil.yaml") continue;
    ++scenes;
    EXPECT_TRUE(fs::exists(kAnswers / (e.path().stem().string() + ".txt")))
        << e.path().filename().string() << " has no stored answer: add a test above and refresh";
  }
  std::printf("[regression] %d shipped scenes\n", scenes);
  EXPECT_GE(scenes, 5);
}
