// The reduced model's prediction time on one core: single calls at random operating points inside
// the calibration box (p50, p99 and max over the calls, as counters), the C++ API's and the C
// ABI's, and a whole 51 x 31 sweep.
//   ./build/tests/bench/bench_reduced [CALIBRATION.yaml] --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "pinblast_predict.h"
#include "reduced/from_scene.hpp"
#include "reduced/predictor.hpp"

namespace {

using pinblast::load_scene;
using namespace pinblast::reduced;

std::string g_calibration = PINBLAST_SOURCE_DIR "/reduced/calibration/continuum.yaml";

struct Setup {
  Calibration cal;
  Operating base;
  Setup() : cal(load_calibration(g_calibration)) {
    base = operating_of(load_scene(PINBLAST_SOURCE_DIR "/scenes/paper-fig2.yaml"));
  }
};

// One call per iteration at a random point inside the box (delay, pressure, energy; the layer
// and sources the paper scene's), each call timed; p50, p99 and max over the calls as counters,
// and the most slump steps a call took (the work bound, independent of the machine's load).
template <class Predict>
void time_random_points(benchmark::State& state, const Setup& s, Predict&& predict) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Box& b = s.cal.box;
  std::vector<double> times;
  times.reserve(1 << 20);
  long most_steps = 0;
  for (auto _ : state) {
    Operating op = s.base;
    op.delay_s = b.delay_s[0] + u(rng) * (b.delay_s[1] - b.delay_s[0]);
    op.pressure_pa = b.pressure_pa[0] + u(rng) * (b.pressure_pa[1] - b.pressure_pa[0]);
    op.energy_j = b.energy_j[0] + u(rng) * (b.energy_j[1] - b.energy_j[0]);
    const auto t0 = std::chrono::steady_clock::now();
    const long steps = predict(op);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    most_steps = std::max(most_steps, steps);
  }
  std::sort(times.begin(), times.end());
  const auto at = [&](double q) { return times[static_cast<std::size_t>(q * (times.size() - 1))]; };
  state.counters["p50_us"] = 1e6 * at(0.5);
  state.counters["p99_us"] = 1e6 * at(0.99);
  state.counters["max_us"] = 1e6 * times.back();
  state.counters["max_steps"] = static_cast<double>(most_steps);
}

void BM_predict_random_points(benchmark::State& state) {
  const Setup s;
  const pinblast::reduced::Model model(s.cal.tray, s.cal.coefficients, s.cal.settings);
  Workspace ws(s.cal.settings.cells);
  Prediction p;
  time_random_points(state, s, [&](const Operating& op) {
    model.predict(op, ws, p);
    benchmark::DoNotOptimize(p);
    return p.steps;
  });
}
BENCHMARK(BM_predict_random_points)->Iterations(10000);

// The same through the C ABI (pinblast_predict.h): its checks (the box's margin) and copies.
void BM_c_api_predict_random_points(benchmark::State& state) {
  const Setup s;
  pinblast_predictor* model = nullptr;
  pinblast_workspace* ws = nullptr;
  if (pinblast_predictor_from_file(g_calibration.c_str(), &model) != PINBLAST_OK ||
      pinblast_workspace_create(model, &ws) != PINBLAST_OK) {
    state.SkipWithError("the calibration does not load through the C ABI");
    return;
  }
  pinblast_prediction p;
  time_random_points(state, s, [&](const Operating& op) {
    const pinblast_operating c{op.delay_s,         op.pressure_pa, op.energy_j,
                               op.layer_height_m,  op.x_m.data(),  op.sources,
                               op.reverse ? 1 : 0, op.cycles,      op.first_fire_s};
    pinblast_predict(model, ws, &c, &p);
    benchmark::DoNotOptimize(p);
    return p.steps;
  });
  pinblast_workspace_destroy(ws);
  pinblast_predictor_destroy(model);
}
BENCHMARK(BM_c_api_predict_random_points)->Iterations(10000);

void BM_sweep_51x31(benchmark::State& state) {
  const Setup s;
  const pinblast::reduced::Model model(s.cal.tray, s.cal.coefficients, s.cal.settings);
  Workspace ws(s.cal.settings.cells);
  Prediction p;
  for (auto _ : state) {
    for (int i = 0; i < 51; ++i)
      for (int j = 0; j < 31; ++j) {
        Operating op = s.base;
        op.delay_s = 0.01 + 0.05 * i / 50.0;
        op.pressure_pa = 2e5 + 6e5 * j / 30.0;
        model.predict(op, ws, p);
        benchmark::DoNotOptimize(p);
      }
  }
}
BENCHMARK(BM_sweep_51x31)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && argv[1][0] != '-') {
    g_calibration = argv[1];
    for (int k = 1; k + 1 < argc + 1; ++k) argv[k] = argv[k + 1];
    --argc;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
