#include "sim/continuum/time_step.hpp"

#include <limits>
#include <vector>

#include "sim/core/row_loops.hpp"

namespace pinblast {

double signal_speed_max(const Grid& g, double gamma, double cs, const TwoFluidState& s,
                        int threads) {
  const GasState& gs = s.gas;
  const SolidState& ss = s.solid;
  // Each row's fastest signal, then theirs: max is exact in any order.
  std::vector<double> row_max(g.ny + 1, 0.0);
  for_rows(g, threads, [&](int j) {
    double m = 0.0;
    for (int i = 1; i <= g.nx; ++i) {
      m = std::max(m, signal_speed(gamma, cs, ss.alpha(i, j), gs.p(i, j), gs.rho(i, j), gs.u(i, j),
                                   gs.v(i, j), ss.u(i, j), ss.v(i, j)));
    }
    row_max[j] = m;
  });
  return *std::max_element(row_max.begin(), row_max.end());
}

double pressure_step_limit(const Grid& g, const TwoFluidState& state, double h, int threads) {
  // Where a charge has just been released the Eulerian stage accelerates the gas beside it by
  // dt alpha1 |grad P| / rho1 within one step, far beyond the sound speed the Courant number
  // bounds (a charge of 5e6 Pa next to ambient air: 1.6e8 m/s^2, about 1800 m/s in a step of the
  // acoustic estimate), and the Lagrangian stage would move more gas out of a cell than it holds.
  // The step is kept so that the face velocity the stage can produce, |u| + dt A with A that
  // acceleration (the gas's alone: drag and added mass only lower it), crosses at most half a
  // cell: dt (|u| + dt A) <= h / 2, solved per cell.
  const GasState& gs = state.gas;
  const SolidState& ss = state.solid;
  const double c = 0.5 * h;
  std::vector<double> row_min(g.ny + 1, std::numeric_limits<double>::infinity());
  for_rows(g, threads, [&](int j) {
    double m = std::numeric_limits<double>::infinity();
    for (int i = 1; i <= g.nx; ++i) {
      const double gx = (gs.p(i + 1, j) - gs.p(i - 1, j)) / (2.0 * g.dx);
      const double gy = (gs.p(i, j + 1) - gs.p(i, j - 1)) / (2.0 * g.dy);
      const double A =
          (1.0 - ss.alpha(i, j)) * norm(g.nx > 1 ? gx : 0.0, g.ny > 1 ? gy : 0.0) / gs.rho(i, j);
      const double s = norm(gs.u(i, j), gs.v(i, j));
      m = std::min(m, 2.0 * c / (s + std::sqrt(s * s + 4.0 * A * c)));
    }
    row_min[j] = m;
  });
  return *std::min_element(row_min.begin(), row_min.end());
}

}  // namespace pinblast
