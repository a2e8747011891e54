// Cell updates per second of the two-fluid continuum model: the seed's tray with its layer and one
// source fired, stepped from the blast onward, so the drag, stress and heat exchange all work.
#include <benchmark/benchmark.h>

#include "sim/continuum/two_fluid.hpp"

namespace {

void BM_continuum_step(benchmark::State& st) {
  const int nx = static_cast<int>(st.range(0)), ny = static_cast<int>(st.range(1));
  pinblast::Scene s;
  s.model = pinblast::Model::continuum;
  s.grid = {nx, ny};
  s.layer.height_m = 0.17;
  s.sources.x_m = {0.5};
  s.numerics.threads = static_cast<int>(st.range(2));
  const pinblast::Grid g(nx, ny, s.domain.length_m, s.domain.height_m, s.domain.thickness_m);
  pinblast::TwoFluidSolver solver(
      g, s, pinblast::initial_two_fluid_state(s, g, pinblast::make_material(s.layer)));
  solver.fire_source(0.5);
  for (auto _ : st) {
    if (solver.step(solver.stable_dt())) {
      st.SkipWithError("numerical failure");
      break;
    }
    benchmark::DoNotOptimize(solver.state().solid.alpha.data());
  }
  st.SetItemsProcessed(st.iterations() * g.cells());
}

}  // namespace

// Arguments: nx, ny, threads. The 320 x 200 cases take the same 150 steps from the blast, so that
// one and two threads time the same states (the cavity grows, and with it the work per step).
BENCHMARK(BM_continuum_step)->Args({80, 50, 1})->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_continuum_step)
    ->Args({320, 200, 1})
    ->Args({320, 200, 2})
    ->Iterations(150)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

BENCHMARK_MAIN();
