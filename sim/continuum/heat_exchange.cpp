#include "sim/continuum/heat_exchange.hpp"

#include "sim/core/row_loops.hpp"

namespace pinblast {

void heat_exchange(const Grid& g, const HeatParm& hp, double dt, TwoFluidState& s, int threads) {
  GasState& gs = s.gas;
  SolidState& ss = s.solid;
  const HeatRow c{ss.alpha.data(), gs.rho.data(), gs.u.data(), gs.v.data(), ss.u.data(),
                  ss.v.data(),     gs.E.data(),   gs.p.data(), ss.T.data()};
  const int sy = g.nx + 2;
  for_rows(g, threads, [&](int j) { heat_exchange_row(hp, dt, c, 1 + j * sy, g.nx + j * sy); });
}

}  // namespace pinblast
