// The reduced model's prediction time on one core: single calls at random operating points inside
// the calibration box (p50, p99 and max over the calls, as counters), and a whole 51 x 31 sweep.
//   ./build/tests/bench/bench_reduced [CALIBRATION.yaml] --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/scene/scene_yaml.hpp"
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

void BM_predict_random_points(benchmark::State& state) {
  const Setup s;
  const pinblast::reduced::Model model(s.cal.tray, s.cal.coefficients, s.cal.settings);
  Workspace ws(s.cal.settings.cells);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Box& b = s.cal.box;
  std::vector<double> times;
  times.reserve(1 << 20);
  Prediction p;
  for (auto _ : state) {
    Operating op = s.base;
    op.delay_s = b.delay_s[0] + u(rng) * (b.delay_s[1] - b.delay_s[0]);
    op.pressure_pa = b.pressure_pa[0] + u(rng) * (b.pressure_pa[1] - b.pressure_pa[0]);
    op.energy_j = b.energy_j[0] + u(rng) * (b.energy_j[1] - b.energy_j[0]);
    const auto t0 = std::chrono::steady_clock::now();
    model.predict(op, ws, p);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(p);
  }
  std::sort(times.begin(), times.end());
  const auto at = [&](double q) { return times[static_cast<std::size_t>(q * (times.size() - 1))]; };
  state.counters["p50_us"] = 1e6 * at(0.5);
  state.counters["p99_us"] = 1e6 * at(0.99);
  state.counters["max_us"] = 1e6 * times.back();
}
BENCHMARK(BM_predict_random_points)->Iterations(10000);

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
