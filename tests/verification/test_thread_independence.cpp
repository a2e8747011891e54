// The cell loops run on OpenMP threads; every reduction is a max or an exact flag and every sum a
// serial one, so a run's results must not depend on the thread count, bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "continuum_scenes.hpp"
#include "gas_scenes.hpp"
#include "sim/run.hpp"

using namespace pinblast;
using namespace pinblast::verification;

namespace {

// How two runs' values differ. Bit patterns are compared, so a NaN in either run counts (max()
// would drop it: every comparison with NaN is false) and so does -0.0 against 0.0.
struct Difference {
  long values = 0;       // values whose bits differ, or that one run has and the other not
  double largest = 0.0;  // the largest absolute difference among them; NaN once a NaN differs

  void add(double a, double b) {
    if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) return;
    ++values;
    const double gap = std::abs(a - b);
    if (std::isnan(gap) || !(gap <= largest)) largest = gap;
  }
};

// Runs the scene with 1 and 2 threads and compares every cell field of the last frame and every
// series scalar (wall time excluded: it is not in the frames).
Difference thread_difference(Scene s) {
  FrameCapture one, two;
  s.numerics.threads = 1;
  EXPECT_TRUE(run_scene(s, one).ok);
  s.numerics.threads = 2;
  EXPECT_TRUE(run_scene(s, two).ok);
  Difference d;
  const auto& fields_two = two.last().fields;
  d.values += static_cast<long>(one.last().fields.size() != fields_two.size());
  for (const auto& [name, field] : one.last().fields) {
    const auto other = fields_two.find(name);
    if (other == fields_two.end() || other->second.size() != field.size()) {
      ++d.values;
      continue;
    }
    for (Eigen::Index k = 0; k < field.size(); ++k) d.add(field.data()[k], other->second.data()[k]);
  }
  EXPECT_EQ(one.rows().size(), two.rows().size());
  for (std::size_t k = 0; k < std::min(one.rows().size(), two.rows().size()); ++k) {
    const auto& row_two = two.rows()[k];
    d.values += static_cast<long>(one.rows()[k].size() != row_two.size());
    for (const auto& [name, v] : one.rows()[k]) {
      const auto other = row_two.find(name);
      if (other == row_two.end())
        ++d.values;
      else
        d.add(v, other->second);
    }
  }
  return d;
}

void expect_identical(const char* model, const Difference& d) {
  std::printf("[threads] %s: %ld values differ between 1 and 2 threads, largest by %.3e\n", model,
              d.values, d.largest);
  EXPECT_EQ(d.values, 0);
}

}  // namespace

TEST(ThreadIndependence, gas_results_do_not_depend_on_thread_count) {
  Scene s = gas_scene();
  s.domain = {1.0, 1.0, 1.0};
  s.grid = {64, 64};
  s.time.end_s = 0.1;
  s.time.output_every_s = 0.05;
  s.boundaries = all_walls();
  s.initial.gas = gas_rho_p(1.0, 0.1);
  s.initial.regions.push_back(region(0.3, 0.4, 0.5, 0.6, gas_rho_p(1.0, 1.0)));
  expect_identical("gas", thread_difference(s));
}

TEST(ThreadIndependence, continuum_results_do_not_depend_on_thread_count) {
  Scene s = seed_tray_scene();
  s.time.end_s = 0.01;
  s.time.output_every_s = 0.005;
  expect_identical("continuum", thread_difference(s));
}

TEST(ThreadIndependence, particle_results_do_not_depend_on_thread_count) {
  Scene s = seed_tray_scene();
  s.model = Model::particles;
  s.time.end_s = 0.01;
  s.time.output_every_s = 0.005;
  expect_identical("particles", thread_difference(s));
}
