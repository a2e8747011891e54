// Thread scheduling of the cell loops: a loop over independent rows shared among OpenMP threads in
// contiguous runs sized by the threads' measured speeds. Rows are independent, so a split changes
// no number, only who computes it.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "sim/core/grid.hpp"

namespace pinblast {

// The threads' shares of a row loop, following their measured speeds. The cores of one machine
// need not run equally fast (on a virtual machine one core may lose a varying part of its time to
// the host; a processor may have fast and slow cores), and an equal split waits for the slowest.
// After each loop long enough to time, every share moves a tenth of the way toward its thread's
// speed (share over time) as a part of the team's. Rows are independent: a split changes no
// number, only who computes it. One set per calling thread, so solvers driven side by side from
// different threads keep their own.
class RowShares {
 public:
  // Share t of n items is [bound(t, n), bound(t + 1, n)): contiguous, disjoint, all n.
  [[nodiscard]] int bound(int t, int n) const {
    return t <= 0 ? 0 : t >= threads_ ? n : static_cast<int>(std::lround(cum_[t] * n));
  }
  // Equal shares whenever the team's size changes.
  void use(int threads) {
    if (threads == threads_) return;
    threads_ = threads;
    share_.assign(threads, 1.0 / threads);
    sum_up();
  }
  // What each share's loop took; shorter loops than kTimed are mostly the region's own cost.
  void learn(const double* seconds) {
    double total = 0.0;
    for (int t = 0; t < threads_; ++t) {
      if (!(seconds[t] >= kTimed)) return;
      total += share_[t] / seconds[t];
    }
    for (int t = 0; t < threads_; ++t) {
      const double target = share_[t] / seconds[t] / total;
      share_[t] = std::max(kLeast / threads_, share_[t] + kRate * (target - share_[t]));
    }
    sum_up();
  }
  [[nodiscard]] double share(int t) const { return share_[t]; }

  static constexpr double kTimed = 2e-5, kRate = 0.1, kLeast = 0.1;

 private:
  void sum_up() {
    double total = 0.0;
    for (double q : share_) total += q;
    cum_.assign(threads_ + 1, 0.0);
    for (int t = 0; t < threads_; ++t) cum_[t + 1] = cum_[t] + share_[t] / total;
    cum_[threads_] = 1.0;
  }
  int threads_ = 0;
  std::vector<double> share_, cum_;
};

inline RowShares& row_shares() {
  thread_local RowShares shares;
  return shares;
}

// Runs part(t) for t = 0..threads-1, one per thread, timing each, and lets the shares learn.
template <class Part>
inline void run_shares(int threads, Part&& part) {
  RowShares& sh = row_shares();
  sh.use(threads);
  thread_local std::vector<double> seconds;
  seconds.assign(threads, 0.0);
  double* took = seconds.data();  // the caller's: inside the region the name is each thread's own
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    const auto t0 = std::chrono::steady_clock::now();
    part(sh, t);
    took[t] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  sh.learn(took);
}

// Loop over rows j = first..last; body(j) handles one row. The rows are independent, so any split
// among the threads gives the same numbers. One thread runs the loop directly: entering an OpenMP
// region, even one an `if` clause disables, takes a lock (a system call) each time. Threads take
// contiguous runs of rows, sized by their shares.
template <class Body>
inline void for_each_row(int first, int last, int threads, Body&& body) {
  if (threads <= 1) {
    for (int j = first; j <= last; ++j) body(j);
    return;
  }
  const int n = last - first + 1;
  run_shares(threads, [&](const RowShares& sh, int t) {
    const int j0 = first + sh.bound(t, n), j1 = first + sh.bound(t + 1, n);
    for (int j = j0; j < j1; ++j) body(j);
  });
}

// The same loop for rows of two costs, heavy(j) telling the costly ones (a layer of grains in one
// band of the domain): each thread takes its share of either kind, as contiguous runs of rows
// (the rows' ends are not cache-line aligned: rows dealt out one by one would make the threads
// write into the same lines at every row's end).
template <class Heavy, class Body>
inline void for_each_row_balanced(int first, int last, int threads, Heavy&& heavy, Body&& body) {
  if (threads <= 1) {
    for (int j = first; j <= last; ++j) body(j);
    return;
  }
  int n_heavy = 0;
  for (int j = first; j <= last; ++j) n_heavy += heavy(j) ? 1 : 0;
  const int n_light = last - first + 1 - n_heavy;
  run_shares(threads, [&](const RowShares& sh, int t) {
    // This share: heavy rows of rank [h0, h1) and light rows of rank [l0, l1) in j order.
    const int h0 = sh.bound(t, n_heavy), h1 = sh.bound(t + 1, n_heavy);
    const int l0 = sh.bound(t, n_light), l1 = sh.bound(t + 1, n_light);
    int h = 0, l = 0;
    for (int j = first; j <= last; ++j) {
      const bool hv = heavy(j);
      const int rank = hv ? h++ : l++;
      if (hv ? rank >= h0 && rank < h1 : rank >= l0 && rank < l1) body(j);
    }
  });
}

// Interior loop over rows j = 1..ny; body(j) handles the contiguous run i = 1..nx.
template <class Body>
inline void for_rows(const Grid& g, int threads, Body&& body) {
  for_each_row(1, g.ny, threads, body);
}

}  // namespace pinblast
