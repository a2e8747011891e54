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

namespace {

using pinblast::ParticleBox;
using pinblast::Particles;

Particles packing(int n, bool ordered, ParticleBox& box) {
  constexpr double fraction = 0.3, r_min = 4e-4, r_max = 6e-4;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> r(n);
  double area = 0.0;
  for (double& q : r) {
    q = r_min + (r_max - r_min) * unit(rng);
    area += std::numbers::pi * q * q;
  }
  box.length = std::sqrt(2.0 * area / fraction);
  box.height = 0.5 * box.length;
  box.left = box.right = box.bottom = pinblast::BoxSide::wall;
  box.top = pinblast::BoxSide::open;
  std::vector<std::array<double, 4>> q(n);
  for (int k = 0; k < n; ++k) {
    q[k] = {box.length * unit(rng), box.height * unit(rng), 2.0 * unit(rng) - 1.0,
            2.0 * unit(rng) - 1.0};
  }
  if (ordered) {
    const double row = 2.0 * r_max;
    std::sort(q.begin(), q.end(), [row](const auto& a, const auto& b) {
      const double ra = std::floor(a[1] / row), rb = std::floor(b[1] / row);
      return ra != rb ? ra < rb : a[0] < b[0];
    });
  }
  Particles p;
  p.reserve(n);
  for (int k = 0; k < n; ++k) {
    p.add(q[k][0], q[k][1], q[k][2], q[k][3], pinblast::sphere_mass(r[k], 2650.0), r[k]);
  }
  return p;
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
