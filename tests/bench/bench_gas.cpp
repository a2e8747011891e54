// Cell updates per second of the gas solver (method of large particles): a blast in a closed box,
// so the state stays busy and bounded however many steps the benchmark takes.
#include <benchmark/benchmark.h>

#include "sim/gas/initial.hpp"
#include "sim/gas/large_particles.hpp"

namespace {

pinblast::Scene blast_scene(int nx, int ny, int threads, double viscosity) {
  pinblast::Scene s;
  s.domain = {1.0, 1.0 * ny / nx, 0.02};
  s.grid = {nx, ny};
  s.boundaries.left.kind = s.boundaries.right.kind = pinblast::BoundaryKind::wall;
  s.boundaries.top.kind = s.boundaries.bottom.kind = pinblast::BoundaryKind::wall;
  pinblast::Region r;
  r.box_m = {0.4, 0.4 * ny / nx, 0.6, 0.6 * ny / nx};
  r.gas = pinblast::GasStateSpec{293.0, std::nullopt, 5.0e5, 0.0, 0.0};
  s.initial.regions.push_back(r);
  s.numerics.threads = threads;
  s.numerics.viscosity_quadratic = viscosity;
  return s;
}

void BM_gas_step(benchmark::State& st) {
  const int nx = static_cast<int>(st.range(0)), ny = static_cast<int>(st.range(1));
  const int threads = static_cast<int>(st.range(2));
  const double viscosity = static_cast<double>(st.range(3));
  const pinblast::Scene scene = blast_scene(nx, ny, threads, viscosity);
  const pinblast::Grid g(nx, ny, scene.domain.length_m, scene.domain.height_m,
                         scene.domain.thickness_m);
  pinblast::GasSolver solver(g, scene, pinblast::initial_gas_state(scene, g));
  for (auto _ : st) {
    const double dt = solver.stable_dt();
    auto failure = solver.step(dt);
    if (failure) {
      st.SkipWithError("numerical failure");
      break;
    }
    benchmark::DoNotOptimize(solver.state().rho.data());
  }
  st.SetItemsProcessed(st.iterations() * g.cells());
  st.counters["cells"] = static_cast<double>(g.cells());
}

}  // namespace

// Arguments: nx, ny, threads, quadratic viscosity coefficient.
BENCHMARK(BM_gas_step)
    ->Args({80, 50, 1, 0})
    ->Args({320, 200, 1, 0})
    ->Args({320, 200, 2, 0})
    ->Args({320, 200, 1, 1})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

BENCHMARK_MAIN();
