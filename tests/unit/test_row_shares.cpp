// The threads' shares of a row loop (sim/core/row_loops.hpp: RowShares): the runs they give cover
// every row once, and the shares settle where each thread's part takes the same time, whatever the
// threads' speeds.
#include <gtest/gtest.h>

#include <vector>

#include "sim/core/row_loops.hpp"

namespace pinblast {
namespace {

// A loop's time per share when thread t needs cost[t] seconds for the whole loop alone.
std::vector<double> times_for(const RowShares& sh, const std::vector<double>& cost) {
  std::vector<double> s(cost.size());
  for (std::size_t t = 0; t < cost.size(); ++t) s[t] = sh.share(static_cast<int>(t)) * cost[t];
  return s;
}

TEST(RowShares, runs_cover_every_row_once_for_any_shares) {
  RowShares sh;
  sh.use(3);
  const std::vector<double> cost{1e-3, 2.5e-3, 0.7e-3};
  for (int round = 0; round < 50; ++round) {
    for (int n : {0, 1, 2, 3, 7, 50, 201}) {
      std::vector<int> seen(n, 0);
      for (int t = 0; t < 3; ++t) {
        EXPECT_LE(sh.bound(t, n), sh.bound(t + 1, n));
        for (int j = sh.bound(t, n); j < sh.bound(t + 1, n); ++j) ++seen[j];
      }
      EXPECT_EQ(sh.bound(0, n), 0);
      EXPECT_EQ(sh.bound(3, n), n);
      for (int j = 0; j < n; ++j) EXPECT_EQ(seen[j], 1) << "row " << j << " of " << n;
    }
    sh.learn(times_for(sh, cost).data());
  }
}

TEST(RowShares, shares_settle_where_each_thread_takes_the_same_time) {
  // Thread 0 twice as slow as thread 1: it should end with a third of the rows.
  RowShares sh;
  sh.use(2);
  EXPECT_DOUBLE_EQ(sh.share(0), 0.5);
  const std::vector<double> cost{4e-3, 2e-3};
  for (int k = 0; k < 200; ++k) sh.learn(times_for(sh, cost).data());
  EXPECT_NEAR(sh.share(0), 1.0 / 3.0, 1e-6);
  EXPECT_NEAR(sh.share(1), 2.0 / 3.0, 1e-6);
  const std::vector<double> s = times_for(sh, cost);
  EXPECT_NEAR(s[0] / s[1], 1.0, 1e-5);
  // The speeds swap: the shares follow.
  const std::vector<double> swapped{2e-3, 4e-3};
  for (int k = 0; k < 200; ++k) sh.learn(times_for(sh, swapped).data());
  EXPECT_NEAR(sh.share(0), 2.0 / 3.0, 1e-6);
}

TEST(RowShares, loops_too_short_to_time_leave_the_shares) {
  RowShares sh;
  sh.use(2);
  const double quick[2] = {0.5 * RowShares::kTimed, 3.0 * RowShares::kTimed};
  for (int k = 0; k < 100; ++k) sh.learn(quick);
  EXPECT_DOUBLE_EQ(sh.share(0), 0.5);
}

TEST(RowShares, a_stalled_thread_keeps_its_least_share) {
  // A thread that takes very long (descheduled) still gets a tenth of its equal share, so a
  // stall does not starve it of rows for good.
  RowShares sh;
  sh.use(2);
  const std::vector<double> cost{10.0, 1e-3};
  for (int k = 0; k < 500; ++k) sh.learn(times_for(sh, cost).data());
  EXPECT_NEAR(sh.share(0), RowShares::kLeast / 2, 1e-12);
  EXPECT_EQ(sh.bound(1, 100), 5);
}

TEST(RowShares, a_new_team_size_starts_from_equal_shares) {
  RowShares sh;
  sh.use(2);
  const std::vector<double> cost{4e-3, 2e-3};
  for (int k = 0; k < 50; ++k) sh.learn(times_for(sh, cost).data());
  sh.use(4);
  for (int t = 0; t < 4; ++t) EXPECT_DOUBLE_EQ(sh.share(t), 0.25);
  EXPECT_EQ(sh.bound(2, 100), 50);
}

TEST(RowShares, row_loops_on_threads_visit_every_row_once_while_the_shares_move) {
  // The real loops on two OpenMP threads, with the caller's shares skewed first: every row is
  // visited exactly once, by either loop.
  RowShares& sh = row_shares();
  sh.use(2);
  const double skew[2] = {9e-3, 1e-3};
  for (int k = 0; k < 30; ++k) sh.learn(skew);
  ASSERT_LT(sh.share(0), 0.3);
  for (int n : {1, 2, 5, 64, 203}) {
    std::vector<int> plain(n, 0), balanced(n, 0);
    for_each_row(0, n - 1, 2, [&](int j) { ++plain[j]; });
    for_each_row_balanced(
        0, n - 1, 2, [](int j) { return j % 3 == 0; }, [&](int j) { ++balanced[j]; });
    for (int j = 0; j < n; ++j) {
      EXPECT_EQ(plain[j], 1) << "row " << j << " of " << n;
      EXPECT_EQ(balanced[j], 1) << "row " << j << " of " << n;
    }
  }
}

}  // namespace
}  // namespace pinblast
