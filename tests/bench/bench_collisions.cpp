// Cost of the particle model's collision detection per particle and step: the cell list (build by
// counting sort, pair tests, pairs sorted by (i, j)) from 4k to 256k particles at a fixed packing,
// which should cost the same per particle at every size, and the seed's exhaustive search at 4k.
// Random positions at packing fraction 0.3 (sum of pi R^2 over the area), radii 0.4-0.6 mm, in
// random memory order (the worst case for the cache: a run's particles drift out of order).
// `ordered` = 1 stores them along the cell rows instead, as a freshly poured layer would be.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sim/particles/collisions.hpp"
#include "tests/particle_packing.hpp"

namespace {

using pinblast::ParticleBox;
using pinblast::Particles;

Particles packing(int n, bool ordered, ParticleBox& box) {
  constexpr double r_max = 6e-4;
  Particles p = pinblast::testing::random_particles(n, 4e-4, r_max, 0.3, 1.0, 42u, box);
  box.left = box.right = box.bottom = pinblast::BoxSide::wall;
  box.top = pinblast::BoxSide::open;
  if (!ordered) return p;
  const double row = 2.0 * r_max;
  std::vector<int> order(n);
  for (int k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double ra = std::floor(p.y[a] / row), rb = std::floor(p.y[b] / row);
    return ra != rb ? ra < rb : p.x[a] < p.x[b];
  });
  Particles sorted;
  sorted.reserve(n);
  for (int k : order) sorted.add(p.x[k], p.y[k], p.u[k], p.v[k], p.mass[k], p.radius[k]);
  return sorted;
}

void report(benchmark::State& st, int n, std::size_t pairs) {
  st.counters["particles"] = n;
  st.counters["pairs_per_particle"] = static_cast<double>(pairs) / n;
  // Seconds per particle and step (printed with an SI prefix: "n" is ns).
  st.counters["per_particle"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Moves every particle by up to a tenth of the smallest radius, wrapped around the box, between
// the timed steps: a run's configuration changes every step, and one repeated unchanged ran 3x
// faster at 4k (12 against 39 ns per particle; the 4k run's branches are few enough to be learnt).
struct Jitter {
  std::mt19937_64 rng{7};
  std::uniform_real_distribution<double> step{-4e-5, 4e-5};
  void operator()(Particles& p, const ParticleBox& box) {
    for (std::size_t k = 0; k < p.size(); ++k) {
      p.x[k] = std::fmod(p.x[k] + step(rng) + box.length, box.length);
      p.y[k] = std::fmod(p.y[k] + step(rng) + box.height, box.height);
    }
  }
};

void BM_detect_cell_list(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  ParticleBox box;
  Particles p = packing(n, st.range(1) != 0, box);
  pinblast::CellList cells;
  std::vector<pinblast::ParticlePair> pairs;
  Jitter jitter;
  for (auto _ : st) {
    st.PauseTiming();
    jitter(p, box);
    st.ResumeTiming();
    cells.find_pairs(p, box, pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  report(st, n, pairs.size());
}

void BM_detect_exhaustive(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  ParticleBox box;
  const Particles p = packing(n, false, box);
  std::vector<pinblast::ParticlePair> pairs;
  for (auto _ : st) {
    pinblast::find_pairs_exhaustive(p, pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  report(st, n, pairs.size());
}

// The whole stage (detection, pairs, walls; one sweep), each iteration from the jittered packing
// (the stage itself would soon leave only receding overlaps).
void BM_collision_step(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  ParticleBox box;
  Particles initial = packing(n, st.range(1) != 0, box);
  Particles p = initial;
  pinblast::CollisionStage stage(box, pinblast::CollisionOptions{});
  Jitter jitter;
  long pairs = 0;
  for (auto _ : st) {
    st.PauseTiming();
    jitter(initial, box);
    p.x = initial.x, p.y = initial.y, p.u = initial.u, p.v = initial.v;
    st.ResumeTiming();
    pairs = stage.apply(p).pairs;
    benchmark::DoNotOptimize(p.x.data());
  }
  report(st, n, static_cast<std::size_t>(pairs));
}

}  // namespace

// Arguments: particles, ordered (0: random memory order, 1: along the cell rows).
BENCHMARK(BM_detect_cell_list)
    ->ArgsProduct({{4096, 16384, 65536, 262144}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_detect_exhaustive)->Args({4096})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_collision_step)->ArgsProduct({{4096, 262144}, {0}})->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
