// Regression tier: each shipped calibration (reduced/calibration/*.yaml) gives its stored answers
// (stored_answer.hpp: the tolerance, and how to refresh) at fixed operating points spread over its
// box: two sources at 48 points, five sources fired three times at 8 more. A calibration is
// reproducible only while the predictor gives the answers it was fitted with: a change that moves
// them asks for the calibrations to be fitted again (docs/reduced-model.md "Reproduce").
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "interfaces/reduced/calibration_file.hpp"
#include "reduced/predictor.hpp"
#include "tests/regression/stored_answer.hpp"

using namespace pinblast::reduced;
using pinblast::regression::Entry;

namespace {

// The operating points, from a fixed sequence: each parameter uniform over the box's range (a
// range the calibration held fixed gives its value); the first two sources about the tray's middle
// at the drawn spacing, five sources from 0.15 m on at it.
std::vector<Operating> points(const Box& box) {
  std::uint64_t state = 20261224;
  auto uniform = [&state](const double(&r)[2]) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(state >> 11) * 0x1.0p-53;
    return r[0] + (r[1] - r[0]) * u;
  };
  std::vector<Operating> ops;
  for (int k = 0; k < 56; ++k) {
    Operating op;
    op.delay_s = uniform(box.delay_s);
    op.pressure_pa = uniform(box.pressure_pa);
    op.energy_j = uniform(box.energy_j);
    op.layer_height_m = uniform(box.layer_height_m);
    const double spacing = uniform(box.spacing_m);
    op.reverse = k % 3 == 0;
    if (k < 48) {
      op.sources = 2;
      op.x_m[0] = 0.5 - 0.5 * spacing;
      op.x_m[1] = 0.5 + 0.5 * spacing;
    } else {
      op.sources = 5;
      op.cycles = 3;
      for (int s = 0; s < 5; ++s) op.x_m[s] = 0.15 + s * spacing;
    }
    ops.push_back(op);
  }
  return ops;
}

void expect_stored_predictions(const std::string& name) {
  const std::string file = "reduced/calibration/" + name + ".yaml";
  const Calibration cal = load_calibration(std::string(PINBLAST_SOURCE_DIR) + "/" + file);
  const Model model(cal.tray, cal.coefficients, cal.settings);
  Workspace ws(cal.settings.cells);
  std::vector<Entry> entries;
  int k = 0;
  for (const Operating& op : points(cal.box)) {
    Prediction p;
    const Status st = model.predict(op, ws, p);
    // A value the prediction leaves undefined (NaN) is stored as such: it must stay undefined.
    auto add = [&](const char* quantity, double v) {
      const bool none = std::isnan(v);
      char key[64];
      std::snprintf(key, sizeof key, "%s %d%s", quantity, k, none ? " (none)" : "");
      entries.push_back({quantity, key, none ? 0.0 : v});
    };
    add("status", static_cast<double>(st));
    add("transported_mass", p.transported_mass_kg_per_m);
    add("transport_rate", p.transport_rate_kg_per_s_per_m);
    add("steady_rate", p.steady_rate_kg_per_s_per_m);
    add("ejection_height", p.ejection_height_m);
    add("lost", p.lost_kg_per_m);
    add("layer", p.layer_kg_per_m);
    add("airborne", p.airborne_kg_per_m);
    add("end", p.end_s);
    add("steps", static_cast<double>(p.steps));
    ++k;
  }
  pinblast::regression::expect_stored_answer(
      "calibration-" + name,
      "(tests/regression/test_shipped_calibrations.cpp): the\n# predictions of " + file +
          " at 56 fixed points of its box",
      entries);
}

}  // namespace

TEST(ShippedCalibrations, continuum_predictions_match_stored_answer) {
  expect_stored_predictions("continuum");
}

TEST(ShippedCalibrations, particles_predictions_match_stored_answer) {
  expect_stored_predictions("particles");
}

TEST(ShippedCalibrations, every_shipped_calibration_has_a_stored_answer) {
  namespace fs = std::filesystem;
  int files = 0;
  for (const auto& e :
       fs::directory_iterator(fs::path(PINBLAST_SOURCE_DIR) / "reduced" / "calibration")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_TRUE(fs::exists(pinblast::regression::kAnswers /
                           ("calibration-" + e.path().stem().string() + ".txt")))
        << e.path().filename().string() << " has no stored answer: add a test above and refresh";
  }
  std::printf("[regression] %d shipped calibrations\n", files);
  EXPECT_GE(files, 2);
}
