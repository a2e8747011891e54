// The controller's decision time on one core: Loop::step on the continuum calibration in closed
// loop with the particle-calibrated plant, the default configuration (15 ms budget) and others;
// p50, p99 and max of the decision time, the mean evaluations and the fallbacks, as counters.
//   ./build/tests/bench/bench_controller --benchmark_repetitions=1
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "controller/loop.hpp"
#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "reduced/from_scene.hpp"

namespace {

using namespace pinblast::controller;
namespace reduced = pinblast::reduced;

reduced::Model model_of(const std::string& name) {
  const reduced::Calibration c =
      reduced::load_calibration(PINBLAST_SOURCE_DIR "/reduced/calibration/" + name + ".yaml");
  return reduced::Model(c.tray, c.coefficients, c.settings);
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// state.range(0): 0 the defaults (GN_DIRECT_L + LN_BOBYQA), 1 GN_CRS2_LM + LN_SBPLX, 2 the local
// stage alone (LN_BOBYQA); range(1): 0 track_target, 1 maximise_rate.
void BM_decision(benchmark::State& state) {
  const reduced::Model model = model_of("continuum"), plant_model = model_of("particles");
  const reduced::Operating tray =
      reduced::operating_of(pinblast::load_scene(PINBLAST_SOURCE_DIR "/scenes/paper-fig2.yaml"));
  ControllerConfig c;
  c.initial_pressure_pa = 3.0e5;
  if (state.range(0) == 1) {
    c.optimiser.global_algorithm = "GN_CRS2_LM";
    c.optimiser.local_algorithm = "LN_SBPLX";
  } else if (state.range(0) == 2) {
    c.optimiser.global_algorithm = "none";
  }
  c.objective.mode = state.range(1) ? Mode::maximise_rate : Mode::track_target;
  Loop loop(model, tray, c, wall_ns);
  ObjectiveInputs pin;
  pin.model = &plant_model;
  pin.tray_point = tray;
  ModelObjective plant(pin);
  std::vector<double> times;
  times.reserve(1 << 16);
  long evaluations = 0, fallbacks = 0, k = 0;
  std::optional<Measurement> m;
  for (auto _ : state) {
    if (++k % 20 == 0) loop.set_target(k % 40 ? 150.0 : 250.0);  // a step in the target
    const auto t0 = std::chrono::steady_clock::now();
    const Decision d = loop.step(m);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    evaluations += d.evaluations;
    fallbacks += d.fallback;
    m = Measurement{k, plant.evaluate(d.plan.delay_s, d.plan.pressure_pa).model_rate_kg_per_s_per_m,
                    1.0};
  }
  std::sort(times.begin(), times.end());
  const auto at = [&](double q) { return times[static_cast<std::size_t>(q * (times.size() - 1))]; };
  state.counters["p50_ms"] = 1e3 * at(0.5);
  state.counters["p99_ms"] = 1e3 * at(0.99);
  state.counters["max_ms"] = 1e3 * times.back();
  state.counters["evals"] = static_cast<double>(evaluations) / times.size();
  state.counters["eval_cap"] = loop.optimiser().config().budget_fraction *
                               loop.optimiser().config().time_budget_s /
                               loop.optimiser().seconds_per_evaluation();
  state.counters["fallbacks"] = static_cast<double>(fallbacks);
}
BENCHMARK(BM_decision)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Iterations(400)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
