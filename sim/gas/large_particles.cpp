#include "sim/gas/large_particles.hpp"

#include "sim/core/cell_check.hpp"
#include "sim/core/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace pinblast {

namespace {

// Boundary fill of a set of scalar fields and one velocity pair, used for the full state and for
// the Eulerian-stage velocities alike: scalars zero-gradient, the normal velocity mirrored at a wall.
void fill_boundaries(const Grid& g, const Boundaries& b, std::initializer_list<Field*> scalars,
                     Field* u, Field* v) {
  auto sign = [](const BoundarySpec& side) { return side.kind == BoundaryKind::wall ? -1.0 : 1.0; };
  for (Field* f : scalars) {
    fill_x_side(*f, 0, 1, 1.0);
    fill_x_side(*f, g.nx + 1, g.nx, 1.0);
    fill_y_side(*f, 0, 1, 1.0);
    fill_y_side(*f, g.ny + 1, g.ny, 1.0);
  }
  if (u) {
    fill_x_side(*u, 0, 1, sign(b.left));
    fill_x_side(*u, g.nx + 1, g.nx, sign(b.right));
    fill_y_side(*u, 0, 1, 1.0);
    fill_y_side(*u, g.ny + 1, g.ny, 1.0);
  }
  if (v) {
    fill_x_side(*v, 0, 1, 1.0);
    fill_x_side(*v, g.nx + 1, g.nx, 1.0);
    fill_y_side(*v, 0, 1, sign(b.bottom));
    fill_y_side(*v, g.ny + 1, g.ny, sign(b.top));
  }
}

}  // namespace

GasWork::GasWork(const Grid& g)
    : ut(g.make_field()), vt(g.make_field()), Et(g.make_field()), px(g.make_field()),
      py(g.make_field()), fm_x(g.make_field()), fu_x(g.make_field()), fv_x(g.make_field()),
      fe_x(g.make_field()), fm_y(g.make_field()), fu_y(g.make_field()), fv_y(g.make_field()),
      fe_y(g.make_field()) {}

void apply_boundaries(const Grid& g, const Boundaries& b, GasState& s) {
  fill_boundaries(g, b, {&s.rho, &s.E, &s.p}, &s.u, &s.v);
}

double stable_time_step(const Grid& g, const GasProperties& gas, const GasState& s, double courant,
                        int threads) {
  const int sy = g.nx + 2;
  const double* rho = s.rho.data();
  const double* p = s.p.data();
  const double* u = s.u.data();
  const double* v = s.v.data();
  const double gamma = gas.gamma;
  double smax = 0.0;
#pragma omp parallel for num_threads(threads) if (threads > 1) reduction(max : smax)
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const int k = i + j * sy;
      const double speed = std::sqrt(gamma * p[k] / rho[k]) + std::sqrt(u[k] * u[k] + v[k] * v[k]);
      smax = std::max(smax, speed);
    }
  }
  double h = std::numeric_limits<double>::infinity();
  if (g.nx > 1) h = std::min(h, g.dx);
  if (g.ny > 1) h = std::min(h, g.dy);
  if (!std::isfinite(h)) h = std::min(g.dx, g.dy);  // a single cell: nothing moves; any step
  return courant * h / smax;
}

void artificial_viscosity(const Grid& g, const GasProperties& gas, const Numerics& num,
                          const GasState& s, GasWork& w) {
  const double c2 = num.viscosity_quadratic, c1 = num.viscosity_linear;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double a = sound_speed(gas.gamma, s.rho(i, j), s.p(i, j));
      // Per direction, so that exchanging x and y exchanges q_x and q_y exactly.
      const double dux = std::min(0.0, 0.5 * (s.u(i + 1, j) - s.u(i - 1, j)));
      const double dvy = std::min(0.0, 0.5 * (s.v(i, j + 1) - s.v(i, j - 1)));
      w.px(i, j) = s.p(i, j) + s.rho(i, j) * (c2 * dux * dux - c1 * a * dux);
      w.py(i, j) = s.p(i, j) + s.rho(i, j) * (c2 * dvy * dvy - c1 * a * dvy);
    }
  }
  // The fictitious cells carry the neighbouring cell's q: a wall reflects the full P of the cell.
  fill_x_side(w.px, 0, 1, 1.0);
  fill_x_side(w.px, g.nx + 1, g.nx, 1.0);
  fill_y_side(w.py, 0, 1, 1.0);
  fill_y_side(w.py, g.ny + 1, g.ny, 1.0);
}

void euler_velocity_stage(const Grid& g, const GasState& s, const Field& px, const Field& py,
                          double dt, GasWork& w, int threads) {
  const int sy = g.nx + 2;
  const double cx = dt / g.dx, cy = dt / g.dy;
  const double *rho = s.rho.data(), *u = s.u.data(), *v = s.v.data();
  const double *Px = px.data(), *Py = py.data();
  double *ut = w.ut.data(), *vt = w.vt.data();
  for_rows(g, threads, [&](int j) {
    for (int i = 1; i <= g.nx; ++i) {
      const int k = i + j * sy;
      const double gx = 0.5 * (Px[k] + Px[k + 1]) - 0.5 * (Px[k - 1] + Px[k]);
      const double gy = 0.5 * (Py[k] + Py[k + sy]) - 0.5 * (Py[k - sy] + Py[k]);
      ut[k] = u[k] - cx / rho[k] * gx;
      vt[k] = v[k] - cy / rho[k] * gy;
    }
  });
}

void euler_energy_stage(const Grid& g, const GasState& s, const Field& px, const Field& py,
                        double dt, GasWork& w, int threads) {
  const int sy = g.nx + 2;
  const double cx = dt / g.dx, cy = dt / g.dy;
  const double *rho = s.rho.data(), *E = s.E.data();
  const double *Px = px.data(), *Py = py.data(), *ut = w.ut.data(), *vt = w.vt.data();
  double* Et = w.Et.data();
  for_rows(g, threads, [&](int j) {
    for (int i = 1; i <= g.nx; ++i) {
      const int k = i + j * sy;
      const double wr = 0.5 * (Px[k] + Px[k + 1]) * (0.5 * (ut[k] + ut[k + 1]));
      const double wl = 0.5 * (Px[k - 1] + Px[k]) * (0.5 * (ut[k - 1] + ut[k]));
      const double wt = 0.5 * (Py[k] + Py[k + sy]) * (0.5 * (vt[k] + vt[k + sy]));
      const double wb = 0.5 * (Py[k - sy] + Py[k]) * (0.5 * (vt[k - sy] + vt[k]));
      Et[k] = E[k] - (cx * (wr - wl) + cy * (wt - wb)) / rho[k];
    }
  });
}

namespace {

template <bool Limited>
void lagrange_fluxes_impl(const Grid& g, const GasState& s, double dt, GasWork& w, int threads) {
  transport_fluxes<Limited, 3>(g, s.rho.data(), {w.ut.data(), w.vt.data(), w.Et.data()},
                               MeanFaceVelocity{w.ut.data()}, MeanFaceVelocity{w.vt.data()}, dt,
                               w.fm_x.data(),
                               {w.fu_x.data(), w.fv_x.data(), w.fe_x.data()}, w.fm_y.data(),
                               {w.fu_y.data(), w.fv_y.data(), w.fe_y.data()}, threads);
}

}  // namespace

void lagrange_fluxes(const Grid& g, const GasState& s, FaceInterpolation interp, double dt,
                     GasWork& w, int threads) {
  if (interp == FaceInterpolation::minmod) {
    lagrange_fluxes_impl<true>(g, s, dt, w, threads);
  } else {
    lagrange_fluxes_impl<false>(g, s, dt, w, threads);
  }
}

bool final_stage(const Grid& g, const GasProperties& gas, const GasState& s, const GasWork& w,
                 GasState& next, int threads) {
  const int sy = g.nx + 2;
  const double gm1 = gas.gamma - 1.0;
  const double* rho = s.rho.data();
  const double *ut = w.ut.data(), *vt = w.vt.data(), *Et = w.Et.data();
  const double *fmx = w.fm_x.data(), *fux = w.fu_x.data(), *fvx = w.fv_x.data(),
               *fex = w.fe_x.data();
  const double *fmy = w.fm_y.data(), *fuy = w.fu_y.data(), *fvy = w.fv_y.data(),
               *fey = w.fe_y.data();
  double *rn = next.rho.data(), *un = next.u.data(), *vn = next.v.data(), *En = next.E.data(),
         *pn = next.p.data();
  int bad = 0;
#pragma omp parallel for num_threads(threads) if (threads > 1) reduction(| : bad) schedule(static)
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const int k = i + j * sy;
      const double r = rho[k] + net_inflow(fmx, fmy, k, sy);
      const double mu = rho[k] * ut[k] + net_inflow(fux, fuy, k, sy);
      const double mv = rho[k] * vt[k] + net_inflow(fvx, fvy, k, sy);
      const double me = rho[k] * Et[k] + net_inflow(fex, fey, k, sy);
      const double uu = mu / r, vv = mv / r;
      const double pp = gm1 * (me - 0.5 * (mu * uu + mv * vv));
      rn[k] = r;
      un[k] = uu;
      vn[k] = vv;
      En[k] = me / r;
      pn[k] = pp;
      const bool good = gas_cell_ok(r, uu, vv, pp);
      bad |= static_cast<int>(!good);
    }
  }
  return bad == 0;
}

NumericalFailure locate_failure(const Grid& g, const GasState& s) {
  return first_bad_cell(g, [&](int i, int j, const char*& field, double& value) {
    return gas_cell_fault(s.rho(i, j), s.u(i, j), s.v(i, j), s.p(i, j), field, value);
  });
}

GasSolver::GasSolver(const Grid& g, const Scene& scene, GasState initial)
    : grid_(g), gas_(scene.gas), bounds_(scene.boundaries), num_(scene.numerics),
      courant_(scene.time.courant),
      viscous_(scene.numerics.viscosity_quadratic > 0.0 || scene.numerics.viscosity_linear > 0.0),
      state_(std::move(initial)), next_(g), work_(g) {
  apply_boundaries(grid_, bounds_, state_);
}

double GasSolver::stable_dt() const {
  return stable_time_step(grid_, gas_, state_, courant_, num_.threads);
}

std::optional<NumericalFailure> GasSolver::step(double dt) {
  const int nt = num_.threads;
  // Chosen once per step, not per cell: without viscosity the stages read P directly.
  const Field* px = &state_.p;
  const Field* py = &state_.p;
  if (viscous_) {
    artificial_viscosity(grid_, gas_, num_, state_, work_);
    px = &work_.px;
    py = &work_.py;
  }
  euler_velocity_stage(grid_, state_, *px, *py, dt, work_, nt);
  fill_boundaries(grid_, bounds_, {}, &work_.ut, &work_.vt);
  euler_energy_stage(grid_, state_, *px, *py, dt, work_, nt);
  fill_boundaries(grid_, bounds_, {&work_.Et}, nullptr, nullptr);
  lagrange_fluxes(grid_, state_, num_.face_interpolation, dt, work_, nt);
  if (!final_stage(grid_, gas_, state_, work_, next_, nt)) return locate_failure(grid_, next_);
  std::swap(state_, next_);
  apply_boundaries(grid_, bounds_, state_);
  return std::nullopt;
}

double GasSolver::mass() const {
  const double v = grid_.cell_volume();
  return interior_sum(grid_, state_.rho) * v;
}

double GasSolver::energy() const {
  const double v = grid_.cell_volume();
  return interior_dot(grid_, state_.rho, state_.E) * v;
}

}  // namespace pinblast
