#include "sim/continuum/two_fluid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "sim/continuum/drag.hpp"
#include "sim/core/cell_check.hpp"
#include "sim/core/kernels.hpp"
#include "sim/gas/initial.hpp"

namespace pinblast {

namespace {

constexpr double kDensestPacking = 0.7405;  // pi / sqrt(18): face-centred cubic / hexagonal

// |(x, y)| without std::hypot's overflow guard, which costs more than the rest of a drag law.
inline double norm(double x, double y) { return std::sqrt(x * x + y * y); }

// Fastest signal of a cell: the gas's sound speed plus its speed, and where the cell holds
// grains the skeleton's wave speed cs plus theirs.
inline double signal_speed(double gamma, double cs, double a2, double p, double rho, double u1,
                           double v1, double u2, double v2) {
  const double a1 = 1.0 - a2;
  const double a = std::sqrt(gamma * p * a1 / rho);
  const double s1 = a + norm(u1, v1);
  const double s2 = a2 > kNoGrains ? cs + norm(u2, v2) : 0.0;
  return std::max(s1, s2);
}

double sign_of(const BoundarySpec& b) { return b.kind == BoundaryKind::wall ? -1.0 : 1.0; }

// Fill the fictitious cells of a vector pair (u, v) and any scalars: x-normal u takes the per-row
// sign on the left/right sides, y-normal v the side sign at bottom/top; tangential and scalars
// copy.
void fill_vector(const Grid& g, Field& u, Field& v, const std::vector<double>& left,
                 const std::vector<double>& right, double bottom, double top) {
  for (int j = 0; j < g.ny + 2; ++j) {
    u(0, j) = left[j] * u(1, j);
    u(g.nx + 1, j) = right[j] * u(g.nx, j);
    v(0, j) = v(1, j);
    v(g.nx + 1, j) = v(g.nx, j);
  }
  fill_y_side(u, 0, 1, 1.0);
  fill_y_side(u, g.ny + 1, g.ny, 1.0);
  fill_y_side(v, 0, 1, bottom);
  fill_y_side(v, g.ny + 1, g.ny, top);
}

void fill_scalar(const Grid& g, Field& f) {
  fill_x_side(f, 0, 1, 1.0);
  fill_x_side(f, g.nx + 1, g.nx, 1.0);
  fill_y_side(f, 0, 1, 1.0);
  fill_y_side(f, g.ny + 1, g.ny, 1.0);
}

}  // namespace

TwoFluidWork::TwoFluidWork(const Grid& g)
    : u1(g.make_field()),
      v1(g.make_field()),
      E1(g.make_field()),
      u2(g.make_field()),
      v2(g.make_field()),
      hx(g.make_field()),
      hy(g.make_field()),
      src(g.make_field()),
      d1(g.make_field()),
      gpx(g.make_field()),
      gpy(g.make_field()),
      d2(g.make_field()),
      s2(g.make_field()),
      a2s(g.make_field()),
      uf2(g.make_field()),
      vf2(g.make_field()),
      pfx(g.make_field()),
      pfy(g.make_field()),
      uf1(g.make_field()),
      vf1(g.make_field()),
      ui1(g.make_field()),
      vi1(g.make_field()),
      cb(g.make_field()),
      grain_rows(g.ny + 2, 1),
      row_bad(g.ny + 2, 0),
      row_speed(g.ny + 2, 0.0),
      sxx_x(g.make_field()),
      sxy_x(g.make_field()),
      rep(g.make_field()),
      sxy_y(g.make_field()),
      syy_y(g.make_field()),
      fa_x(g.make_field()),
      fa_y(g.make_field()),
      fm_x(g.make_field()),
      fm_y(g.make_field()) {
  for (auto& f : fs_x) f = g.make_field();
  for (auto& f : fs_y) f = g.make_field();
  for (auto& f : fg_x) f = g.make_field();
  for (auto& f : fg_y) f = g.make_field();
}

double charge_volume(double energy, double pressure, double p0, double gamma) {
  const double expansion = 1.0 - std::pow(p0 / pressure, (gamma - 1.0) / gamma);
  if (!(expansion > 0.0)) throw std::invalid_argument("charge pressure must exceed the ambient");
  return energy * (gamma - 1.0) / (pressure * expansion);
}

TwoFluidState initial_two_fluid_state(const Scene& scene, const Grid& g, const Material& m) {
  TwoFluidState s(g);
  s.gas = initial_gas_state(scene, g);  // material density rho1^0 so far
  const double a2_layer = 1.0 - scene.layer.porosity;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double x = g.xc(i), y = g.yc(j);
      double a2 = y < scene.layer.height_m ? a2_layer : 0.0;
      for (const Region& r : scene.initial.regions) {
        if (r.solid && x >= r.box_m[0] && x < r.box_m[2] && y >= r.box_m[1] && y < r.box_m[3]) {
          a2 = r.solid->alpha_solid;
        }
      }
      s.solid.alpha(i, j) = a2;
      s.solid.T(i, j) = scene.layer.temperature_k;
    }
  }
  // Skeleton in equilibrium with gravity (K0 state): on every y face the compaction carries the
  // weight of the grains above it (the gas's own weight is neglected, README): the packing gives
  // the volumetric strain e and the displacement the same strain along y, none along x, so
  //   sigma_yy = alpha2f (lambda + 2 mu) e = -W,   alpha2f = alpha_ref / (1 + e)
  // with alpha2f the face packing the stress stage forms: the mean of the two cells' on interior
  // faces, the bottom cell's continued linearly to the wall (stress_packing) on the bottom face.
  // With n layer cells in a column these are n equations for the n cell packings; their solution
  // is the smooth one (no odd-even alternation) up to the profile's own curvature.
  const PhysicsSpec& ph = scene.physics;
  const double modulus = ph.effective_stress ? m.lambda_f + 2.0 * m.mu_f : m.lambda_f + m.mu_f;
  const double gdy = ph.gravity_m_s2 * g.dy * m.rho_grain;
  const Field poured = s.solid.alpha;
  for (int i = 1; i <= g.nx; ++i) {
    // The weight depends on the compacted packing it produces: a fixed point, reached to round-off
    // in a few sweeps since compaction changes the packing by parts in 1e4.
    for (int sweep = 0; sweep < 5; ++sweep) {
      std::vector<double> weight(g.ny + 1, 0.0);  // on face j+1/2, j = 0..ny
      for (int j = g.ny; j >= 1; --j) weight[j - 1] = weight[j] + s.solid.alpha(i, j) * gdy;
      std::vector<double> af;  // face packing on faces 0 .. n-1 (face j below cell j + 1)
      double hy = 0.0;
      for (int j = 0; j < g.ny; ++j) {
        if (!(poured(i, j + 1) > 0.0 && weight[j] > 0.0)) break;
        double e = 0.0;
        for (int it = 0; it < 6; ++it) e = -weight[j] * (1.0 + e) / (m.alpha_ref * modulus);
        af.push_back(m.alpha_ref / (1.0 + e));
        hy += (j == 0 ? 0.5 : 1.0) * g.dy * e;
        s.solid.hy(i, j + 1) = hy;
      }
      const int n = static_cast<int>(af.size());
      if (n == 1) s.solid.alpha(i, 1) = af[0];  // one cell deep: the wall face copies it
      if (n >= 2) {
        // a_j + a_{j+1} = 2 af_j (faces 1 .. n-1) gives a_j = p_j + q_j a_n; the bottom face,
        // 1.5 a_1 - 0.5 a_2 = af_0, fixes a_n.
        std::vector<double> p(n + 1), q(n + 1);
        p[n] = 0.0;
        q[n] = 1.0;
        for (int j = n - 1; j >= 1; --j) {
          p[j] = 2.0 * af[j] - p[j + 1];
          q[j] = -q[j + 1];
        }
        const double top = (af[0] - 1.5 * p[1] + 0.5 * p[2]) / (1.5 * q[1] - 0.5 * q[2]);
        for (int j = 1; j <= n; ++j) s.solid.alpha(i, j) = p[j] + q[j] * top;
      }
      // Above the layer the grid holds no grains; their displacement continues the top's, so
      // that strains formed across the surface see no jump.
      for (int j = 1; j <= g.ny; ++j) {
        if (poured(i, j) <= 0.0 && j > 1) s.solid.hy(i, j) = s.solid.hy(i, j - 1);
      }
    }
  }
  s.gas.rho *= 1.0 - s.solid.alpha;  // bulk gas density alpha1 rho1^0 of the final packing
  return s;
}

TwoFluidSolver::TwoFluidSolver(const Grid& g, const Scene& scene, TwoFluidState initial)
    : grid_(g),
      scene_(scene),
      mat_(make_material(scene.layer)),
      p_ref_(scene.initial.gas.p_pa),
      rho_ambient_(state_density(scene.initial.gas, scene.gas)),
      charge_side_(0.0),
      charge_rho_(0.0),
      state_(std::move(initial)),
      next_(g),
      work_(g) {
  const Boundaries& b = scene.boundaries;
  bounds_.gas = b;
  bounds_.inflow_superficial = b.bottom.inflow_superficial_m_s;
  bounds_.inflow_T = b.bottom.inflow_T_k;
  bounds_.inflow_ramp = b.bottom.inflow_ramp_s;
  bounds_.gas_left_sign.assign(g.ny + 2, sign_of(b.left));
  bounds_.gas_right_sign.assign(g.ny + 2, sign_of(b.right));
  bounds_.solid_left_sign.assign(g.ny + 2, sign_of(b.left));
  bounds_.solid_right_sign.assign(g.ny + 2, sign_of(b.right));
  // Open sides hold the layer in below its surface: the tray's side walls.
  for (int j = 0; j < g.ny + 2; ++j) {
    if ((j - 0.5) * g.dy < scene.layer.height_m) {
      bounds_.solid_left_sign[j] = -1.0;
      bounds_.solid_right_sign[j] = -1.0;
    }
  }
  bounds_.solid_bottom_sign = b.bottom.inflow_superficial_m_s ? -1.0 : sign_of(b.bottom);
  bounds_.solid_top_sign = sign_of(b.top);

  if (!scene.sources.x_m.empty()) {
    const double v =
        charge_volume(scene.sources.energy_j, scene.sources.pressure_pa, p_ref_, scene.gas.gamma);
    // The pocket's gas fills the pores of a square footprint at the bottom of the layer.
    charge_side_ = std::sqrt(v / (scene.layer.porosity * g.thickness));
    charge_rho_ = scene.sources.pressure_pa / (scene.gas.R_j_per_kg_k * scene.sources.T_k);
  }
  apply_boundaries(state_);
}

double TwoFluidSolver::inflow_now() const {
  const double ramp = bounds_.inflow_ramp;
  return *bounds_.inflow_superficial * (ramp > 0.0 ? std::min(1.0, t_ / ramp) : 1.0);
}

void TwoFluidSolver::fill_gas_velocity(Field& u, Field& v) const {
  const Boundaries& b = bounds_.gas;
  fill_vector(grid_, u, v, bounds_.gas_left_sign, bounds_.gas_right_sign, sign_of(b.bottom),
              sign_of(b.top));
  if (bounds_.inflow_superficial) {
    // Distributor: the gas enters at the interstitial inflow velocity of the bottom cell (the
    // face flux itself is set in velocity_phase).
    for (int i = 1; i <= grid_.nx; ++i) {
      v(i, 0) = inflow_now() / (1.0 - state_.solid.alpha(i, 1));
    }
  }
}

void TwoFluidSolver::open_to_ambient(TwoFluidState& s) const {
  // An open side is a far-field pressure outlet: unless the gas leaves faster than sound, the
  // fictitious cell holds the ambient pressure (and, where gas enters, the ambient density), so a
  // blast in an open tray neither reflects from the sides nor drains the tray below ambient.
  const Grid& g = grid_;
  GasState& gs = s.gas;
  const double gamma = scene_.gas.gamma, gm1 = gamma - 1.0;
  auto side = [&](int gi, int gj, int ii, int jj, double outward_u, double outward_v) {
    const double a1 = 1.0 - s.solid.alpha(ii, jj);
    const double rho0 = gs.rho(ii, jj) / a1;
    const double un = outward_u * gs.u(ii, jj) + outward_v * gs.v(ii, jj);
    if (un >= std::sqrt(gamma * gs.p(ii, jj) / rho0)) return;  // supersonic outflow: extrapolate
    const double a1g = 1.0 - s.solid.alpha(gi, gj);
    const double rho_g = un > 0.0 ? rho0 : rho_ambient_;
    const double u = gs.u(gi, gj), v = gs.v(gi, gj);
    gs.p(gi, gj) = p_ref_;
    gs.rho(gi, gj) = a1g * rho_g;
    gs.E(gi, gj) = p_ref_ / (gm1 * rho_g) + 0.5 * (u * u + v * v);
  };
  const Boundaries& b = bounds_.gas;
  for (int j = 1; j <= g.ny; ++j) {
    if (b.left.kind == BoundaryKind::outflow) side(0, j, 1, j, -1.0, 0.0);
    if (b.right.kind == BoundaryKind::outflow) side(g.nx + 1, j, g.nx, j, 1.0, 0.0);
  }
  for (int i = 1; i <= g.nx; ++i) {
    if (b.bottom.kind == BoundaryKind::outflow && !bounds_.inflow_superficial)
      side(i, 0, i, 1, 0.0, -1.0);
    if (b.top.kind == BoundaryKind::outflow) side(i, g.ny + 1, i, g.ny, 0.0, 1.0);
  }
}

void TwoFluidSolver::fill_solid_volume(Field& a) const {
  // Nothing lies outside an open side: grains leave through it but never enter.
  const Grid& g = grid_;
  for (int j = 0; j < g.ny + 2; ++j) {
    a(0, j) = bounds_.solid_left_sign[j] < 0.0 ? a(1, j) : 0.0;
    a(g.nx + 1, j) = bounds_.solid_right_sign[j] < 0.0 ? a(g.nx, j) : 0.0;
  }
  for (int i = 0; i < g.nx + 2; ++i) {
    a(i, 0) = bounds_.solid_bottom_sign < 0.0 ? a(i, 1) : 0.0;
    a(i, g.ny + 1) = bounds_.solid_top_sign < 0.0 ? a(i, g.ny) : 0.0;
  }
}

void TwoFluidSolver::stress_packing(const Field& a, Field& a2s) const {
  // Behind a wall the packing continues linearly (not copied), so that the wall face carries the
  // stress of the packing extrapolated to it: a layer whose packing grows linearly with depth is
  // then in equilibrium with gravity in every cell, the bottom one included, without an odd-even
  // alternation of the packing.
  const Grid& g = grid_;
  a2s = a;
  // Only where both cells hold packed grains: beside a layer one cell deep the wall face copies.
  const double packed = mat_.packed;
  auto cont = [packed](double inner, double next) {
    return inner > packed && next > packed ? std::max(0.0, 2.0 * inner - next) : inner;
  };
  for (int j = 1; j <= g.ny; ++j) {
    if (bounds_.solid_left_sign[j] < 0.0) a2s(0, j) = cont(a(1, j), a(2, j));
    if (bounds_.solid_right_sign[j] < 0.0) a2s(g.nx + 1, j) = cont(a(g.nx, j), a(g.nx - 1, j));
  }
  for (int i = 1; i <= g.nx; ++i) {
    if (bounds_.solid_bottom_sign < 0.0) a2s(i, 0) = cont(a(i, 1), a(i, 2));
    if (bounds_.solid_top_sign < 0.0) a2s(i, g.ny + 1) = cont(a(i, g.ny), a(i, g.ny - 1));
  }
}

void TwoFluidSolver::fill_solid_velocity(Field& u, Field& v) const {
  fill_vector(grid_, u, v, bounds_.solid_left_sign, bounds_.solid_right_sign,
              bounds_.solid_bottom_sign, bounds_.solid_top_sign);
}

void TwoFluidSolver::apply_boundaries(TwoFluidState& s) const {
  GasState& gs = s.gas;
  SolidState& ss = s.solid;
  fill_solid_volume(ss.alpha);
  fill_scalar(grid_, ss.T);
  fill_solid_velocity(ss.u, ss.v);
  fill_solid_velocity(ss.hx, ss.hy);
  fill_scalar(grid_, gs.rho);
  fill_scalar(grid_, gs.E);
  fill_scalar(grid_, gs.p);
  fill_gas_velocity(gs.u, gs.v);
  open_to_ambient(s);
  if (bounds_.inflow_superficial) {
    const double cv = scene_.gas.R_j_per_kg_k / (scene_.gas.gamma - 1.0);
    for (int i = 1; i <= grid_.nx; ++i) {
      const double a1 = 1.0 - ss.alpha(i, 1);
      gs.rho(i, 0) = a1 * gs.p(i, 1) / (scene_.gas.R_j_per_kg_k * bounds_.inflow_T);
      gs.E(i, 0) =
          cv * bounds_.inflow_T + 0.5 * (gs.u(i, 0) * gs.u(i, 0) + gs.v(i, 0) * gs.v(i, 0));
    }
  }
}

double TwoFluidSolver::signal_speed_max() const {
  const Grid& g = grid_;
  const GasState& gs = state_.gas;
  const SolidState& ss = state_.solid;
  const double gamma = scene_.gas.gamma, cs = skeleton_wave_speed();
  // Each row's fastest signal, then theirs: max is exact in any order.
  std::vector<double> row_max(g.ny + 1, 0.0);
  for_rows(g, scene_.numerics.threads, [&](int j) {
    double m = 0.0;
    for (int i = 1; i <= g.nx; ++i) {
      m = std::max(m, signal_speed(gamma, cs, ss.alpha(i, j), gs.p(i, j), gs.rho(i, j), gs.u(i, j),
                                   gs.v(i, j), ss.u(i, j), ss.v(i, j)));
    }
    row_max[j] = m;
  });
  return *std::max_element(row_max.begin(), row_max.end());
}

double TwoFluidSolver::stable_dt() const {
  const Grid& g = grid_;
  // A continuum step leaves the fastest signal of its new state behind; otherwise it is found.
  const double smax = speed_valid_ ? speed_max_ : signal_speed_max();
  double h = std::numeric_limits<double>::infinity();
  if (g.nx > 1) h = std::min(h, g.dx);
  if (g.ny > 1) h = std::min(h, g.dy);
  if (!std::isfinite(h)) h = std::min(g.dx, g.dy);
  const double dt = scene_.time.courant * h / smax;
  if (!check_pressure_) return dt;
  const double dt_p = pressure_step_limit(h);
  check_pressure_ = dt_p < dt;
  return std::min(dt, dt_p);
}

double TwoFluidSolver::pressure_step_limit(double h) const {
  // Where a charge has just been released the Eulerian stage accelerates the gas beside it by
  // dt alpha1 |grad P| / rho1 within one step, far beyond the sound speed the Courant number
  // bounds (a charge of 5e6 Pa next to ambient air: 1.6e8 m/s^2, about 1800 m/s in a step of the
  // acoustic estimate), and the Lagrangian stage would move more gas out of a cell than it holds.
  // The step is kept so that the face velocity the stage can produce, |u| + dt A with A that
  // acceleration (the gas's alone: drag and added mass only lower it), crosses at most half a
  // cell: dt (|u| + dt A) <= h / 2, solved per cell.
  const Grid& g = grid_;
  const GasState& gs = state_.gas;
  const SolidState& ss = state_.solid;
  const double c = 0.5 * h;
  std::vector<double> row_min(g.ny + 1, std::numeric_limits<double>::infinity());
  for_rows(g, scene_.numerics.threads, [&](int j) {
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

namespace {

// The odd-even part of q across the face between k and n = k + st: the compact difference less the
// mean of the two cells' central differences,
//   (q_n - q_k) - [(q_n - q_{k-st}) + (q_{n+st} - q_k)] / 4,
// zero wherever q is linear. An outer cell of the stencil outside the skeleton (solid fraction a
// below `packed`: loose, empty, beyond a free surface) beside a packed cell of the face is replaced
// by the linear continuation from the face's two cells: what lies there (grains in flight, the
// gas's placeholder velocity, the stress cut at zero tension) is not part of the skeleton's field.
inline double odd_even_part(const double* q, const double* a, double packed, int k, int st) {
  const int n = k + st;
  const double ql = a[k - st] < packed && a[k] >= packed ? 2.0 * q[k] - q[n] : q[k - st];
  const double qr = a[n + st] < packed && a[n] >= packed ? 2.0 * q[n] - q[k] : q[n + st];
  return (q[n] - q[k]) - 0.25 * ((q[n] - ql) + (qr - q[k]));
}

// The face loops of the skeleton's stress: x_row(j) for every row j of cells with grains, then
// y_row(j) for every row of y faces j+1/2 (y_first <= j <= y_last) beside one, each kind of row
// shared evenly among the threads. grains: per row j, whether it holds a cell with grains (null:
// every row does).
template <class XRow, class YRow>
void for_skeleton_face_rows(const Grid& g, const unsigned char* grains, int threads, int y_first,
                            int y_last, XRow&& x_row, YRow&& y_row) {
  auto cells = [grains](int j) { return !grains || grains[j] != 0; };
  auto faces = [grains](int j) { return !grains || grains[j] != 0 || grains[j + 1] != 0; };
  for_each_row_balanced(1, g.ny, threads, cells, [&](int j) {
    if (cells(j)) x_row(j);
  });
  for_each_row_balanced(y_first, y_last, threads, faces, [&](int j) {
    if (faces(j)) y_row(j);
  });
}

// Effective stress on every face, seed (1.23)-(1.26), split into its volumetric and deviatoric
// parts (README): the volumetric strain from the packing, e_vol = alpha_ref / alpha2 - 1 (the
// bulk volume per grain volume against the poured layer's), which
// mass conservation keeps exact however far the grains travel; the deviatoric strain from the
// tracked displacement h2 by compact differences across the face. A loose medium carries no
// tension (the mean stress is cut at zero) and its shear is bounded by dry friction,
// |s_dev| <= sin(phi) |s_mean|, so no principal stress is ever tensile. Given grains (per row j:
// whether it holds a cell with grains), the rows of faces between cells without grains are left
// as they are: the velocity stage reads the stress only on the faces of cells with grains.
template <bool Deviatoric>
void effective_stress(const Grid& g, const Material& m, const SolidState& s, const Field& p,
                      double p_ref, TwoFluidWork& w, const unsigned char* grains, int threads) {
  const int sy = g.nx + 2;
  const double *a2 = w.a2s.data(), *hx = s.hx.data(), *hy = s.hy.data(), *T2 = s.T.data();
  const double* P = p.data();
  const double idx = 1.0 / g.dx, idy = 1.0 / g.dy;
  const double kvol = m.lambda_f + m.mu_f;  // plane-strain bulk modulus
  const double mu = m.mu_f, th = m.theta_f, thermal = m.theta_f * m.bulk_f * m.beta_T;
  const double a_ref = m.alpha_ref, friction = m.sin_friction;
  // Beyond the densest packing of equal spheres the grains themselves would have to deform: each
  // cell then resists its own compaction, so a one-cell spike of packing (which face averages
  // do not see) is pushed apart.
  double* rep = w.rep.data();
  double* s2 = w.s2.data();
  for_each_row(0, g.ny + 1, threads, [&](int j) {
#pragma omp simd
    for (int k = j * sy; k < (j + 1) * sy; ++k) {
      rep[k] = a2[k] > kDensestPacking ? -a2[k] * kvol * (a2[k] / kDensestPacking - 1.0) : 0.0;
      // The same mean stress from the cell's own packing: the compact differences of the
      // solid's face velocity correction (solid_face_velocities) read it.
      const double a = std::max(a2[k], kNoGrains);
      s2[k] = a2[k] * std::min(0.0, kvol * (a_ref / a - 1.0) + th * (P[k] - p_ref) -
                                        thermal * (T2[k] - m.T0)) +
              rep[k];
    }
  });
  // Stress at the face between k and n, branch-free so that a row of faces runs on vectors.
  auto face = [&](int k, int n, bool xface, double& sxx, double& syy, double& sxy) {
    const double a2f = 0.5 * (a2[k] + a2[n]);
    const bool none = a2f <= 0.0;
    const double pf = 0.5 * (P[k] + P[n]) - p_ref;
    const double dT = 0.5 * (T2[k] + T2[n]) - m.T0;
    const double mean = a2f * std::min(0.0, kvol * (a_ref / a2f - 1.0) + th * pf - thermal * dT) +
                        0.5 * (rep[k] + rep[n]);
    double dxx = 0.0, dxy = 0.0;
    if constexpr (Deviatoric) {
      double exx, eyy, gxy;
      if (xface) {
        exx = (hx[n] - hx[k]) * idx;
        eyy = 0.25 * ((hy[k + sy] - hy[k - sy]) + (hy[n + sy] - hy[n - sy])) * idy;
        gxy = (hy[n] - hy[k]) * idx +
              0.25 * ((hx[k + sy] - hx[k - sy]) + (hx[n + sy] - hx[n - sy])) * idy;
      } else {
        eyy = (hy[n] - hy[k]) * idy;
        exx = 0.25 * ((hx[k + 1] - hx[k - 1]) + (hx[n + 1] - hx[n - 1])) * idx;
        gxy = (hx[n] - hx[k]) * idy +
              0.25 * ((hy[k + 1] - hy[k - 1]) + (hy[n + 1] - hy[n - 1])) * idx;
      }
      const double ex = a2f * mu * (exx - eyy);  // s_xx - s_mean = 2 mu (e_xx - e_mm / 2)
      const double ey = a2f * mu * gxy;
      const double dev = std::sqrt(ex * ex + ey * ey), cap = -friction * mean;
      const double scale = dev > 0.0 ? cap / dev : 0.0;
      const bool capped = dev > cap;
      dxx = capped ? ex * scale : ex;
      dxy = capped ? ey * scale : ey;
    }
    sxx = none ? 0.0 : mean + dxx;
    syy = none ? 0.0 : mean - dxx;
    sxy = none ? 0.0 : dxy;
  };
  double *sxx_x = w.sxx_x.data(), *sxy_x = w.sxy_x.data();
  double *sxy_y = w.sxy_y.data(), *syy_y = w.syy_y.data();
  for_skeleton_face_rows(
      g, grains, threads, 0, g.ny,
      [&](int j) {
#pragma omp simd
        for (int k = j * sy; k <= g.nx + j * sy; ++k) {
          double sxx, syy, sxy;
          face(k, k + 1, true, sxx, syy, sxy);
          sxx_x[k] = sxx;
          sxy_x[k] = sxy;
        }
      },
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) {
          double sxx, syy, sxy;
          face(k, k + sy, false, sxx, syy, sxy);
          sxy_y[k] = sxy;
          syy_y[k] = syy;
        }
      });
}

// Artificial viscosity of the skeleton against odd-even modes, added to the face stresses. On
// every interior face the compact velocity difference across it, less the mean of the two cells'
// central differences, drives tau = mu_v (that) / h, mu_v = c rho2f c_s h:
//   du = (u_n - u_k) - [(u_n - u_{k-1}) + (u_{n+1} - u_k)] / 4.
// It vanishes for any linear velocity field, so a smooth deformation of the layer (the throw
// itself) is not damped, and it is largest for the checkerboard that the method's face averages
// cannot see. rho2f comes from the lighter cell, ramped from the poured packing down to zero at
// half of it: loose grains in flight have no skeleton, and a nearly empty cell beside a packed
// one is never driven past stability. Rows of faces are skipped as in effective_stress.
void skeleton_viscosity(const Grid& g, const Material& m, double coefficient, const SolidState& s,
                        TwoFluidWork& w, const unsigned char* grains, int threads) {
  const int sy = g.nx + 2;
  const double *a2 = s.alpha.data(), *u = s.u.data(), *v = s.v.data();
  const double c = coefficient * m.rho_grain * m.wave_speed;  // mu_v / (alpha2f h)
  const double a_ref = m.alpha_ref;
  auto contact = [a_ref](double a) { return std::clamp(2.0 * a - a_ref, 0.0, a); };
  // Only faces between cells in contact get it (mu_h > 0), so both face cells are packed.
  const double packed = m.packed;
  auto odd_even = [a2, packed](const double* q, int k, int st) {
    return odd_even_part(q, a2, packed, k, st);
  };
  double *sxx_x = w.sxx_x.data(), *sxy_x = w.sxy_x.data();
  double *sxy_y = w.sxy_y.data(), *syy_y = w.syy_y.data();
  for_skeleton_face_rows(
      g, grains, threads, 1, g.ny - 1,
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k < g.nx + j * sy; ++k) {
          const double mu_h = c * contact(std::min(a2[k], a2[k + 1]));
          sxx_x[k] += mu_h * odd_even(u, k, 1);
          sxy_x[k] += mu_h * odd_even(v, k, 1);
        }
      },
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) {
          const double mu_h = c * contact(std::min(a2[k], a2[k + sy]));
          sxy_y[k] += mu_h * odd_even(u, k, sy);
          syy_y[k] += mu_h * odd_even(v, k, sy);
        }
      });
}

// Grains in flight landing on the skeleton: on a face between a packed cell and a looser one whose
// grains approach it, the loose cell's grains stop against the skeleton's surface (a perfectly
// inelastic impact) over the time they take to reach it. Their momentum flux toward the surface,
// alpha2 rho2^0 w^2 with w the normal approach velocity, is a compressive normal stress on the
// face: it brakes the loose grains and pushes the skeleton, conserving the solid's momentum, while
// their volume stays on the loose side (SolidFaceVelocity), where a new layer of the skeleton
// builds up.
void surface_impact(const Grid& g, const Material& m, const SolidState& s, double dt,
                    TwoFluidWork& w, const unsigned char* grains, int threads) {
  const int sy = g.nx + 2;
  const double *a2 = s.alpha.data(), *u = s.u.data(), *v = s.v.data();
  const double packed = m.packed, rho = m.rho_grain;
  // Normal stress on face k|n (n = k + st, vel the normal velocity): the loose side's grains
  // approaching the packed side.
  auto impact = [&](int k, int st, const double* vel, double h_over_dt) {
    const int n = k + st;
    const bool pk = a2[k] >= packed, pn = a2[n] >= packed;
    const double closing = vel[k] - vel[n];  // > 0: the two sides approach
    const double loose = pk ? a2[n] : a2[k];
    const bool hit = pk != pn && closing > 0.0 && loose >= kNoGrains;
    const double reduced = loose * a2[pk ? k : n] / (loose + a2[pk ? k : n]);
    return hit ? -reduced * rho * closing * h_over_dt : 0.0;
  };
  double *sxx_x = w.sxx_x.data(), *syy_y = w.syy_y.data();
  for_skeleton_face_rows(
      g, grains, threads, 1, g.ny - 1,
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k < g.nx + j * sy; ++k) sxx_x[k] += impact(k, 1, u, g.dx / dt);
      },
      [&](int j) {
#pragma omp simd
        for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) syy_y[k] += impact(k, sy, v, g.dy / dt);
      });
}

// Face velocity of the solid: the mean of the two cells', except at the surface of the skeleton.
// Between a packed cell (solid fraction at least half the poured one) and a looser one it is the
// packed cell's: the skeleton's surface moves with its top cell, and grains in flight above it
// neither drag it nor are pushed into it (they land through the impact stress, surface_impact).
// Beside a cell without grains it is the velocity of the cell that has them (a grain-free cell's
// velocity is the gas's, a placeholder: averaged in, the gas blowing out of a bed would drag its
// surface away).
struct SolidFaceVelocity {
  const double* a2;
  const double* vel;
  double packed;
  // Branch-free so that a row of faces runs on vectors.
  double operator()(int k, int s) const {
    const int n = k + s;
    const double vk = vel[k], vn = vel[n], mean = 0.5 * (vk + vn);  // symmetric in k and n
    const bool pk = a2[k] >= packed, pn = a2[n] >= packed;
    const bool empty_k = a2[k] < kNoGrains, empty_n = a2[n] < kNoGrains;
    const double grains_side = empty_k == empty_n ? mean : empty_k ? vn : vk;
    return pk != pn ? (pk ? vk : vn) : grains_side;
  }
};

// Face velocities of the solid for its Lagrangian stage: SolidFaceVelocity, corrected on interior
// faces (after Rhie and Chow, as the gas's) by the difference between the compact gradient of the
// mean stress across the face and the mean of the two cells' central gradients, times the solid's
// response coefficient d2 (inertia, implicit drag, added mass). The face-averaged packing of the
// stress stage leaves an odd-even alternation of the packing without any force; the correction
// moves grains from the denser cell of such a pair to the looser one and vanishes where the mean
// stress is linear. With s2 the cells' mean stress, the difference across face k|n is
//   (s_n - s_k) - [(s_n - s_{k-1}) + (s_{n+1} - s_k)] / 4   over h.
// Only faces beside a packed cell (the skeleton: solid fraction above half the poured one) are
// corrected, with the packed cells' response: a loose cell has no skeleton stress, and its
// response to one would be unbounded. On the face between a packed cell and a loose one (the
// free surface) the correction is what lets a surface cell packed beyond its neighbours by grains
// landing on it pass them on upwards instead of releasing the compaction at once.
void solid_face_velocities(const Grid& g, const SolidState& ss, double coefficient, double packed,
                           TwoFluidWork& w, int threads) {
  const int sy = g.nx + 2;
  const double cx = coefficient / g.dx, cy = coefficient / g.dy;
  const double* a2 = ss.alpha.data();
  const double *d = w.d2.data(), *s = w.s2.data();
  const SolidFaceVelocity fu{a2, w.u2.data(), packed}, fv{a2, w.v2.data(), packed};
  double *uf = w.uf2.data(), *vf = w.vf2.data();
  // The mean stress's odd-even part (odd_even_part: continued linearly past the skeleton, as the
  // stress cut at zero tension above a surface is not a curvature), on the stress's own packing.
  const double* ap = w.a2s.data();
  auto correction = [&](int k, int st, double c) {
    const int n = k + st;
    const bool pk = ap[k] >= packed, pn = ap[n] >= packed;
    const double df = pk && pn ? 0.5 * (d[k] + d[n]) : pk ? d[k] : pn ? d[n] : 0.0;
    return c * df * odd_even_part(s, ap, packed, k, st);
  };
  const unsigned char* grains = w.grain_rows.data();
  for_each_row_balanced(
      1, g.ny, threads, [grains](int j) { return grains[j] != 0; },
      [&](int j) {
        const int row = j * sy;
        uf[row] = fu(row, 1);
        if (grains[j]) {
#pragma omp simd
          for (int k = row + 1; k < row + g.nx; ++k) uf[k] = fu(k, 1) + correction(k, 1, cx);
        } else {
          const double* u = w.u2.data();
#pragma omp simd
          for (int k = row + 1; k < row + g.nx; ++k) uf[k] = 0.5 * (u[k] + u[k + 1]);
        }
        uf[row + g.nx] = fu(row + g.nx, 1);
      });
  auto corrected = [grains, ny = g.ny](int j) {
    return j > 0 && j < ny && (grains[j] || grains[j + 1]);
  };
  for_each_row_balanced(0, g.ny, threads, corrected, [&](int j) {
    const int first = 1 + j * sy, last = g.nx + j * sy;
    if (corrected(j)) {
#pragma omp simd
      for (int k = first; k <= last; ++k) vf[k] = fv(k, sy) + correction(k, sy, cy);
    } else if (j > 0 && j < g.ny) {
      const double* v = w.v2.data();
#pragma omp simd
      for (int k = first; k <= last; ++k) vf[k] = 0.5 * (v[k] + v[k + sy]);
    } else {
#pragma omp simd
      for (int k = first; k <= last; ++k) vf[k] = fv(k, sy);
    }
  });
}

// Gas pressure on every face, for the pressure force on both phases (a cell's gradient is the
// difference of its faces' pressures) and the pressure work: the mean of the two cells', except
// on a face between a packed cell and a looser one (a bed's surface, a cavity's wall), which takes
// the looser cell's pressure: the gas there flows freely, and the bed's drop ends at its surface.
// The plain mean would give a bed's top cell a quarter less pressure gradient than the cells
// below it and the cell above a spurious one.
void gas_face_pressures(const Grid& g, const GasState& gs, const SolidState& ss, double packed,
                        bool distributor, TwoFluidWork& w, int threads) {
  const int sy = g.nx + 2;
  const double *P = gs.p.data(), *a2 = ss.alpha.data();
  double *pfx = w.pfx.data(), *pfy = w.pfy.data();
  auto face = [&](int k, int n) {
    const bool pk = a2[k] >= packed, pn = a2[n] >= packed;
    const double mean = 0.5 * (P[k] + P[n]);
    return pk == pn ? mean : pk ? P[n] : P[k];
  };
  for_each_row(1, g.ny, threads, [&](int j) {
#pragma omp simd
    for (int k = j * sy; k <= g.nx + j * sy; ++k) pfx[k] = face(k, k + 1);
  });
  for_each_row(0, g.ny, threads, [&](int j) {
#pragma omp simd
    for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) pfy[k] = face(k, k + sy);
  });
  // Through a distributor the gas flows with the pressure gradient of the bed above it: its face
  // takes the bottom cells' pressure continued linearly (the fictitious cell's copy would halve
  // the bottom cell's gradient).
  if (distributor && g.ny > 1) {
    for (int k = 1; k <= g.nx; ++k) pfy[k] = 1.5 * P[k + sy] - 0.5 * P[k + 2 * sy];
  }
}

struct VelocityParams {
  double dt, gravity, chi, mu_gas, d, rho_grain;
};

// Eulerian stage of both phases in one cell loop. With r the explicit impulses over dt (pressure,
// stress, gravity), m = chi alpha2 rho1 the added mass and M = m + dt K (drag implicit):
//   (rho1 + M) d1 - M d2 = r1 - dt K w,   -M d1 + (rho2 + M) d2 = r2 + dt K w,
// solved exactly; rho1 d1 + rho2 d2 = r1 + r2, so the exchange conserves momentum to round-off.
template <DragLaw Law>
void velocity_stage(const Grid& g, const VelocityParams& vp, const GasState& gs,
                    const SolidState& ss, TwoFluidWork& w, int threads) {
  const int sy = g.nx + 2;
  const double dt = vp.dt, idx = 1.0 / g.dx, idy = 1.0 / g.dy;
  const double *r1p = gs.rho.data(), *u1 = gs.u.data(), *v1 = gs.v.data();
  const double *a2p = ss.alpha.data(), *u2 = ss.u.data(), *v2 = ss.v.data();
  const double *hx = ss.hx.data(), *hy = ss.hy.data();
  const double *sxx_x = w.sxx_x.data(), *sxy_x = w.sxy_x.data();
  const double *sxy_y = w.sxy_y.data(), *syy_y = w.syy_y.data();
  double *u1t = w.u1.data(), *v1t = w.v1.data(), *u2t = w.u2.data(), *v2t = w.v2.data();
  double *hxt = w.hx.data(), *hyt = w.hy.data(), *src = w.src.data();
  double *d1p = w.d1.data(), *gpxp = w.gpx.data(), *gpyp = w.gpy.data(), *d2p = w.d2.data();
  const double *pfx = w.pfx.data(), *pfy = w.pfy.data();
  double* cbp = w.cb.data();
  const unsigned char* grains = w.grain_rows.data();
  for_each_row_balanced(
      1, g.ny, threads, [grains](int j) { return grains[j] != 0; },
      [&](int j) {
        const int row = j * sy;
        if (!grains[j]) {  // a row without grains: the gas alone, the solid velocity following it
#pragma omp simd
          for (int k = row + 1; k <= row + g.nx; ++k) {
            const double a2 = a2p[k], a1 = 1.0 - a2;
            const double r1 = r1p[k];
            const double gpx = (pfx[k] - pfx[k - 1]) * idx;
            const double gpy = (pfy[k] - pfy[k - sy]) * idy;
            gpxp[k] = gpx;
            gpyp[k] = gpy;
            const double u_gas = u1[k] - dt * a1 * gpx / r1;
            const double v_gas = v1[k] - dt * a1 * gpy / r1;
            d1p[k] = dt * a1 / r1;
            d2p[k] = 0.0;
            u1t[k] = u_gas;
            v1t[k] = v_gas;
            u2t[k] = u_gas;
            v2t[k] = v_gas;
            hxt[k] = hx[k];
            hyt[k] = hy[k];
            src[k] = 0.0;
          }
          return;
        }
        // The cube roots of the dilute drag law first, only where it is read, so that the cell loop
        // below has no calls and runs on vectors.
        if constexpr (Law != DragLaw::ergun) {
          for (int k = row + 1; k <= row + g.nx; ++k) {
            const double a2 = a2p[k];
            cbp[k] = a2 >= kNoGrains && drag_needs_dilute<Law>(a2) ? std::cbrt(a2 * a2) : 0.0;
          }
        }
    // Every cell forms both branches (no grains: the gas alone, the solid velocity following the
    // gas; grains: the coupled solve) and keeps its own.
#pragma omp simd
        for (int k = row + 1; k <= row + g.nx; ++k) {
          const double a2 = a2p[k], a1 = 1.0 - a2;
          const double r1 = r1p[k], r2 = a2 * vp.rho_grain;
          const double gpx = (pfx[k] - pfx[k - 1]) * idx;
          const double gpy = (pfy[k] - pfy[k - sy]) * idy;
          gpxp[k] = gpx;
          gpyp[k] = gpy;
          const bool empty = a2 < kNoGrains;
          const double d1_gas = dt * a1 / r1;
          const double u_gas = u1[k] - dt * a1 * gpx / r1;
          const double v_gas = v1[k] - dt * a1 * gpy / r1;

          const double dsx = (sxx_x[k] - sxx_x[k - 1]) * idx + (sxy_y[k] - sxy_y[k - sy]) * idy;
          const double dsy = (sxy_x[k] - sxy_x[k - 1]) * idx + (syy_y[k] - syy_y[k - sy]) * idy;
          const double wx = u1[k] - u2[k], wy = v1[k] - v2[k];
          const double cb = Law == DragLaw::ergun ? 0.0 : cbp[k];
          const double K =
              drag_coefficient_select<Law>({a2, r1 / a1, norm(wx, wy), vp.mu_gas, vp.d}, cb);
          const double m = vp.chi * a2 * r1;
          const double M = m + dt * K;
          const double det = r1 * r2 + M * (r1 + r2);
          const double r1x = -dt * (a1 * gpx + K * wx), r1y = -dt * (a1 * gpy + K * wy);
          const double r2x = dt * (-a2 * gpx + dsx + K * wx);
          const double r2y = dt * (-a2 * gpy + dsy + K * wy - r2 * vp.gravity);
          const double d1x = ((r2 + M) * r1x + M * r2x) / det,
                       d1y = ((r2 + M) * r1y + M * r2y) / det;
          const double d2x = (M * r1x + (r1 + M) * r2x) / det,
                       d2y = (M * r1y + (r1 + M) * r2y) / det;
          // The gas velocity's response to a unit pressure gradient acting on both phases.
          const double d1 = dt * ((r2 + M) * a1 + M * a2) / det;
          const double U1 = u1[k] + d1x, V1 = v1[k] + d1y, U2 = u2[k] + d2x, V2 = v2[k] + d2y;
          // Gas energy over dt from drag (-F.V2) and added mass (-Fm.V1), with midpoint velocities;
          // the gas then gains exactly the dissipation F.w as internal energy.
          const double Fx = K * (U1 - U2), Fy = K * (V1 - V2);
          const double Fmx = m * (d1x - d2x), Fmy = m * (d1y - d2y);  // Fm dt
          const double q = -dt * 0.5 * (Fx * (u2[k] + U2) + Fy * (v2[k] + V2)) -
                           0.5 * (Fmx * (u1[k] + U1) + Fmy * (v1[k] + V1));
          d1p[k] = empty ? d1_gas : d1;
          d2p[k] = empty ? 0.0 : dt * (r1 + M) / det;
          u1t[k] = empty ? u_gas : U1;
          v1t[k] = empty ? v_gas : V1;
          u2t[k] = empty ? u_gas : U2;
          v2t[k] = empty ? v_gas : V2;
          hxt[k] = empty ? hx[k] : hx[k] + dt * U2;
          hyt[k] = empty ? hy[k] : hy[k] + dt * V2;
          src[k] = empty ? 0.0 : q;
        }
      });
}

// Face fluxes of the gas for its Lagrangian stage and pressure work, as superficial velocities
// (volume of gas per face area and time, alpha1 V1): the mean of the two cells' alpha1 V1~,
// corrected on interior faces by the difference between the compact pressure gradient across the
// face and the mean of the cells' central gradients (after Rhie and Chow), with the cells' own
// response coefficient alpha1 d1 (inertia, implicit drag, added mass). The method's central
// gradient alone leaves odd and even cells uncoupled: a bed blown from below would settle into an
// odd-even pressure pattern. Zero where the pressure is linear. The superficial velocity, not the
// interstitial one, is what stays continuous where the porosity jumps (the surface of a bed, the
// wall of a cavity): averaging the interstitial velocities there passes the wrong flux, and the
// cells beyond answer with an odd-even velocity pattern that decays only slowly downstream.
void gas_face_velocities(const Grid& g, const GasState& gs, const SolidState& ss, TwoFluidWork& w,
                         int threads) {
  const int sy = g.nx + 2;
  const double idx = 1.0 / g.dx, idy = 1.0 / g.dy;
  const double *P = gs.p.data(), *ut = w.u1.data(), *vt = w.v1.data(), *d = w.d1.data();
  const double *gx = w.gpx.data(), *gy = w.gpy.data(), *a2 = ss.alpha.data();
  double *uf = w.uf1.data(), *vf = w.vf1.data(), *ui = w.ui1.data(), *vi = w.vi1.data();
  // The velocity the donor-cell transport reads: the superficial flux over the donor's porosity,
  // so that the donor's bulk density alpha1 rho1^0 carries rho1^0 times the superficial flux.
  auto interstitial = [a2](double q, int k, int n) { return q / (1.0 - a2[q > 0.0 ? k : n]); };
  auto mean = [a2](const double* q, int k, int n) {
    return 0.5 * ((1.0 - a2[k]) * q[k] + (1.0 - a2[n]) * q[n]);
  };
  auto correction = [&](int k, int n, double compact, const double* central) {
    return 0.5 * ((1.0 - a2[k]) * d[k] + (1.0 - a2[n]) * d[n]) *
           (compact - 0.5 * (central[k] + central[n]));
  };
  for_rows(g, threads, [&](int j) {
    const int row = j * sy;
    uf[row] = mean(ut, row, row + 1);
#pragma omp simd
    for (int k = row + 1; k < row + g.nx; ++k) {
      const int n = k + 1;
      uf[k] = mean(ut, k, n) - correction(k, n, (P[n] - P[k]) * idx, gx);
    }
    uf[row + g.nx] = mean(ut, row + g.nx, row + g.nx + 1);
#pragma omp simd
    for (int k = row; k <= row + g.nx; ++k) ui[k] = interstitial(uf[k], k, k + 1);
  });
  for_each_row(0, g.ny, threads, [&](int j) {
    const int first = 1 + j * sy, last = g.nx + j * sy;
    if (j > 0 && j < g.ny) {
#pragma omp simd
      for (int k = first; k <= last; ++k) {
        const int n = k + sy;
        vf[k] = mean(vt, k, n) - correction(k, n, (P[n] - P[k]) * idy, gy);
      }
    } else {
#pragma omp simd
      for (int k = first; k <= last; ++k) vf[k] = mean(vt, k, k + sy);
    }
#pragma omp simd
    for (int k = first; k <= last; ++k) vi[k] = interstitial(vf[k], k, k + sy);
  });
}

// Eulerian stage of the gas energy: rho1 E1~ = rho1 E1 - dt div(alpha1 P V1~) + P dAlpha2 + src,
// dAlpha2 = inflow(k) the solid volume fraction the step moves into cell k (-P d(alpha1)/dt dt):
// the continuum's Lagrangian fluxes, or the particles' new deposit less the old.
template <class PoreInflow>
void gas_energy_stage(const Grid& g, const GasState& gs, double dt, TwoFluidWork& w,
                      PoreInflow&& inflow, int threads) {
  const int sy = g.nx + 2;
  const double cx = dt / g.dx, cy = dt / g.dy;
  const double *P = gs.p.data(), *r1 = gs.rho.data(), *E = gs.E.data();
  const double *uf = w.uf1.data(), *vf = w.vf1.data(), *src = w.src.data();
  const double *pfx = w.pfx.data(), *pfy = w.pfy.data();
  double* Et = w.E1.data();
  for_rows(g, threads, [&](int j) {
#pragma omp simd
    for (int k = 1 + j * sy; k <= g.nx + j * sy; ++k) {
      const double wr = pfx[k] * uf[k];
      const double wl = pfx[k - 1] * uf[k - 1];
      const double wt = pfy[k] * vf[k];
      const double wb = pfy[k - sy] * vf[k - sy];
      const double work = -(cx * (wr - wl) + cy * (wt - wb)) + P[k] * inflow(k);
      Et[k] = E[k] + (work + src[k]) / r1[k];
    }
  });
}

}  // namespace

namespace {

// The gas of cell k at the end of a step: the cell's bulk density, momentum and total energy plus
// the net inflow of the Lagrangian stage's fluxes, its velocity and specific total energy, and the
// pressure (1.15) in the pore fraction a1. Both final stages (continuum and moved solid) use it.
struct GasCellEnd {
  double r1, U1, V1, E1, P;
};

// The arrays it reads, as plain pointers: a vector loop that reached them through the containers
// would load each pointer again in every lane. A loop takes a local copy.
struct GasEndInputs {
  const double *rho, *u, *v, *E, *fm_x, *fm_y;
  std::array<const double*, 3> fg_x, fg_y;
};

inline GasEndInputs gas_end_inputs(const GasState& gs, const TwoFluidWork& w) {
  return {gs.rho.data(),
          w.u1.data(),
          w.v1.data(),
          w.E1.data(),
          w.fm_x.data(),
          w.fm_y.data(),
          {w.fg_x[0].data(), w.fg_x[1].data(), w.fg_x[2].data()},
          {w.fg_y[0].data(), w.fg_y[1].data(), w.fg_y[2].data()}};
}

inline GasCellEnd gas_cell_end(const GasEndInputs& in, int k, int sy, double gm1, double a1) {
  const double r1o = in.rho[k];
  const double r1 = r1o + net_inflow(in.fm_x, in.fm_y, k, sy);
  const double m1u = r1o * in.u[k] + net_inflow(in.fg_x[0], in.fg_y[0], k, sy);
  const double m1v = r1o * in.v[k] + net_inflow(in.fg_x[1], in.fg_y[1], k, sy);
  const double m1e = r1o * in.E[k] + net_inflow(in.fg_x[2], in.fg_y[2], k, sy);
  const double U1 = m1u / r1, V1 = m1v / r1;
  return {r1, U1, V1, m1e / r1, gm1 * (m1e - 0.5 * (m1u * U1 + m1v * V1)) / a1};
}

}  // namespace

void TwoFluidSolver::fire_source(double xc) {
  const Grid& g = grid_;
  speed_valid_ = false;
  check_pressure_ = true;
  // Overlaps in cell units, from the distance to the charge's axis: mirrored cells see the same
  // numbers bit for bit, so a central charge fires a mirror-symmetric blast.
  const double half = 0.5 * charge_side_ / g.dx, centre = xc / g.dx;
  const double top = charge_side_ / g.dy;
  const double R = scene_.gas.R_j_per_kg_k, gm1 = scene_.gas.gamma - 1.0;
  const double e_charge = R * scene_.sources.T_k / gm1;
  GasState& gs = state_.gas;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double d = std::abs((i - 0.5) - centre);
      const double ox = std::min(d + 0.5, half) - std::max(d - 0.5, -half);
      const double oy = std::min(top, static_cast<double>(j)) - (j - 1);
      if (ox <= 0.0 || oy <= 0.0) continue;
      const double f = std::min(ox, 1.0) * std::min(oy, 1.0);
      const double a1 = 1.0 - state_.solid.alpha(i, j);
      const double r_old = gs.rho(i, j);
      const double ke = 0.5 * (gs.u(i, j) * gs.u(i, j) + gs.v(i, j) * gs.v(i, j));
      const double e_old = gs.E(i, j) - ke;
      const double rho0_old = r_old / a1;
      const double rho0_new = (1.0 - f) * rho0_old + f * charge_rho_;
      const double r_new = a1 * rho0_new;
      const double e_new = ((1.0 - f) * rho0_old * e_old + f * charge_rho_ * e_charge) / rho0_new;
      const double scale = r_old / r_new;  // the charge's gas is at rest: momentum is kept
      gs.u(i, j) *= scale;
      gs.v(i, j) *= scale;
      gs.rho(i, j) = r_new;
      gs.E(i, j) = e_new + 0.5 * (gs.u(i, j) * gs.u(i, j) + gs.v(i, j) * gs.v(i, j));
      gs.p(i, j) = gm1 * rho0_new * e_new;
      totals_.mass_gas_injected += (r_new - r_old) * g.cell_volume();
    }
  }
  apply_boundaries(state_);
}

void TwoFluidSolver::velocity_phase(double dt, bool continuum_stress) {
  const Grid& g = grid_;
  const int nt = scene_.numerics.threads;
  const PhysicsSpec& ph = scene_.physics;
  GasState& gs = state_.gas;
  SolidState& ss = state_.solid;
  TwoFluidWork& w = work_;

  // Rows (fictitious cells included) that hold a cell with grains.
  for (int j = 0; j < g.ny + 2; ++j) {
    bool any = false;
    for (int i = 0; i < g.nx + 2; ++i) any |= !(ss.alpha(i, j) < kNoGrains);
    w.grain_rows[j] = any ? 1 : 0;
  }
  if (continuum_stress) {
    const unsigned char* grains = w.grain_rows.data();
    stress_packing(ss.alpha, w.a2s);
    if (ph.effective_stress) {
      effective_stress<true>(g, mat_, ss, gs.p, p_ref_, w, grains, nt);
    } else {
      effective_stress<false>(g, mat_, ss, gs.p, p_ref_, w, grains, nt);
    }
    if (scene_.numerics.viscosity_solid > 0.0) {
      skeleton_viscosity(g, mat_, scene_.numerics.viscosity_solid, ss, w, grains, nt);
    }
    surface_impact(g, mat_, ss, dt, w, grains, nt);
  }
  const VelocityParams vp{
      dt,     ph.gravity_m_s2, ph.added_mass ? ph.added_mass_coefficient : 0.0, scene_.gas.mu_pa_s,
      mat_.d, mat_.rho_grain};
  gas_face_pressures(g, gs, ss, mat_.packed, bounds_.inflow_superficial.has_value(), w, nt);
  if (ph.drag == DragLaw::ergun) {
    velocity_stage<DragLaw::ergun>(g, vp, gs, ss, w, nt);
  } else {
    velocity_stage<DragLaw::seed>(g, vp, gs, ss, w, nt);
  }
  fill_gas_velocity(w.u1, w.v1);
  fill_solid_velocity(w.u2, w.v2);
  fill_solid_velocity(w.hx, w.hy);
  gas_face_velocities(g, gs, ss, w, nt);
  if (bounds_.inflow_superficial) {
    // The distributor's face passes exactly the superficial inflow velocity.
    const double inflow = inflow_now();
    for (int i = 1; i <= g.nx; ++i) {
      w.vf1(i, 0) = inflow;
      w.vi1(i, 0) = inflow / (1.0 - ss.alpha(i, 0));
    }
  }
}

template <class PoreInflow>
void TwoFluidSolver::gas_phase(double dt, PoreInflow&& inflow) {
  const Grid& g = grid_;
  const int nt = scene_.numerics.threads;
  GasState& gs = state_.gas;
  TwoFluidWork& w = work_;
  gas_energy_stage(g, gs, dt, w, inflow, nt);
  fill_scalar(g, w.E1);
  if (bounds_.inflow_superficial) {
    for (int i = 1; i <= g.nx; ++i) w.E1(i, 0) = gs.E(i, 0);
  }
  auto gas_fluxes = [&]<bool L>() {
    const double *ui = w.ui1.data(), *vi = w.vi1.data();
    transport_fluxes<L, 3>(
        g, gs.rho.data(), {w.u1.data(), w.v1.data(), w.E1.data()},
        [ui](int k, int) { return ui[k]; }, [vi](int k, int) { return vi[k]; }, dt, w.fm_x.data(),
        {w.fg_x[0].data(), w.fg_x[1].data(), w.fg_x[2].data()}, w.fm_y.data(),
        {w.fg_y[0].data(), w.fg_y[1].data(), w.fg_y[2].data()}, nt);
  };
  if (scene_.numerics.face_interpolation == FaceInterpolation::minmod) {
    gas_fluxes.template operator()<true>();
  } else {
    gas_fluxes.template operator()<false>();
  }
}

std::optional<NumericalFailure> TwoFluidSolver::check_next() const {
  const GasState& gn = next_.gas;
  const SolidState& sn = next_.solid;
  return first_bad_cell(grid_, [&](int i, int j, const char*& field, double& value) {
    return mixture_cell_fault(sn.alpha(i, j), gn.rho(i, j), gn.u(i, j), gn.v(i, j), gn.p(i, j),
                              sn.u(i, j), sn.v(i, j), field, value);
  });
}

std::optional<NumericalFailure> TwoFluidSolver::step(double dt) {
  const Grid& g = grid_;
  speed_valid_ = false;
  const int nt = scene_.numerics.threads;
  const PhysicsSpec& ph = scene_.physics;
  GasState& gs = state_.gas;
  SolidState& ss = state_.solid;
  TwoFluidWork& w = work_;

  velocity_phase(dt, true);

  const bool limited = scene_.numerics.face_interpolation == FaceInterpolation::minmod;
  // The solid carries its velocity, and its displacement and temperature only where the
  // physics that reads them is on (slots 0-1: u2, v2; then hx, hy; then T2).
  const bool track_h = ph.effective_stress, track_T = ph.heat_exchange;
  const int t_slot = track_h ? 4 : 2;
  solid_face_velocities(g, ss, scene_.numerics.stress_correction_solid, mat_.packed, w, nt);
  auto solid_fluxes = [&]<bool L>() {
    auto run = [&]<std::size_t N>(std::array<const double*, N> q) {
      std::array<double*, N> fx, fy;
      for (std::size_t k = 0; k < N; ++k) {
        fx[k] = w.fs_x[k].data();
        fy[k] = w.fs_y[k].data();
      }
      const double *uf = w.uf2.data(), *vf = w.vf2.data();
      transport_fluxes<L, N>(
          g, ss.alpha.data(), q, [uf](int k, int) { return uf[k]; },
          [vf](int k, int) { return vf[k]; }, dt, w.fa_x.data(), fx, w.fa_y.data(), fy, nt);
    };
    const double *u = w.u2.data(), *v = w.v2.data(), *hx = w.hx.data(), *hy = w.hy.data();
    const double* T = ss.T.data();
    if (track_h && track_T) {
      run(std::array<const double*, 5>{u, v, hx, hy, T});
    } else if (track_h) {
      run(std::array<const double*, 4>{u, v, hx, hy});
    } else if (track_T) {
      run(std::array<const double*, 3>{u, v, T});
    } else {
      run(std::array<const double*, 2>{u, v});
    }
  };
  if (limited) {
    solid_fluxes.template operator()<true>();
  } else {
    solid_fluxes.template operator()<false>();
  }
  const int sy = g.nx + 2;
  {
    const double *fax = w.fa_x.data(), *fay = w.fa_y.data();
    gas_phase(dt, [fax, fay, sy](int k) { return net_inflow(fax, fay, k, sy); });
  }

  // Final stage, then in each cell the interphase heat exchange (1.18)-(1.22), exact over dt for
  // frozen coefficients: T1 and T2 relax to their common mixture temperature, and the heat one
  // phase loses the other gains. The fastest signal of the new state is found on the way.
  const double gm1 = scene_.gas.gamma - 1.0;
  const double T0 = mat_.T0;
  const bool heat = ph.heat_exchange;
  const double R = scene_.gas.R_j_per_kg_k, cv = R / gm1;
  const double lam1 = scene_.gas.conductivity_w_per_m_k, mu = scene_.gas.mu_pa_s;
  const double pr033 = heat ? std::pow(scene_.gas.gamma * cv * mu / lam1, 0.33) : 0.0;
  const double ln2 = mat_.lambda2 * mat_.nu2, d = mat_.d;
  const double rho_g = mat_.rho_grain, c2 = mat_.c2;
  const double gamma = scene_.gas.gamma, cs = skeleton_wave_speed();
  GasState& gn = next_.gas;
  SolidState& sn = next_.solid;
  const GasEndInputs gas_in = gas_end_inputs(gs, w);
  for_each_row_balanced(
      1, g.ny, nt, [&w](int j) { return w.grain_rows[j] != 0; },
      [&](int j) {
        // Each row in passes: the cell values on vectors, the two transcendental functions of the
        // heat exchange by themselves in the cells that exchange heat, and the exchange's remaining
        // arithmetic on vectors again.
        const int row = j * sy, first = row + 1, last = row + g.nx;
        // The row's passes read and write through local pointers: the lambda reaches its captures
        // through references, and the vectoriser would load each pointer again in every lane.
        const GasEndInputs gas = gas_in;
        const double *a2_o = ss.alpha.data(), *fax = w.fa_x.data(), *fay = w.fa_y.data();
        const double *u2_o = w.u2.data(), *v2_o = w.v2.data(), *hx_o = w.hx.data(),
                     *hy_o = w.hy.data(), *T2_o = ss.T.data();
        const double *fux = w.fs_x[0].data(), *fuy = w.fs_y[0].data(), *fvx = w.fs_x[1].data(),
                     *fvy = w.fs_y[1].data();
        // Untracked slots point at a tracked one: the vectoriser may load both sides of a select,
        // so every pointer the loop names stays valid; their values are not used.
        const double *fhxx = w.fs_x[track_h ? 2 : 0].data(), *fhxy = w.fs_y[track_h ? 2 : 0].data();
        const double *fhyx = w.fs_x[track_h ? 3 : 0].data(), *fhyy = w.fs_y[track_h ? 3 : 0].data();
        const double *fTx = w.fs_x[track_T ? t_slot : 0].data(),
                     *fTy = w.fs_y[track_T ? t_slot : 0].data();
        double *hx_n = sn.hx.data(), *hy_n = sn.hy.data();
        double *r1_w = gn.rho.data(), *u1_w = gn.u.data(), *v1_w = gn.v.data(), *e1_w = gn.E.data(),
               *p1_w = gn.p.data();
        double *a2_w = sn.alpha.data(), *u2_w = sn.u.data(), *v2_w = sn.v.data(),
               *t2_w = sn.T.data();
        // The heat exchange's values of this row, indexed by i = k - row (a row's worth stays in
        // the cache): 1 where the cell exchanges heat, rho1^0, T1, Re (then Re^0.55, the
        // exponent, the decay) and the mixture temperature.
        thread_local std::vector<double> heat_row;
        heat_row.resize(5 * static_cast<std::size_t>(sy));
        double *hot_w = heat_row.data(), *rho0_w = hot_w + sy, *t1_w = rho0_w + sy,
               *re_w = t1_w + sy, *tm_w = re_w + sy;
        int bad_row = 0;
#pragma omp simd reduction(| : bad_row)
        for (int k = first; k <= last; ++k) {
          const double a2o = a2_o[k];
          const double a2 = a2o + net_inflow(fax, fay, k, sy);
          const double q0 = a2o * u2_o[k] + net_inflow(fux, fuy, k, sy);
          const double q1 = a2o * v2_o[k] + net_inflow(fvx, fvy, k, sy);
          const double q2 = track_h ? a2o * hx_o[k] + net_inflow(fhxx, fhxy, k, sy) : 0.0;
          const double q3 = track_h ? a2o * hy_o[k] + net_inflow(fhyx, fhyy, k, sy) : 0.0;
          const double q4 = track_T ? a2o * T2_o[k] + net_inflow(fTx, fTy, k, sy) : 0.0;
          const double a1 = 1.0 - a2;
          const auto [r1, U1, V1, E1, P] = gas_cell_end(gas, k, sy, gm1, a1);
          const bool empty = a2 < kNoGrains;
          const double inv = 1.0 / a2;
          const double U2 = empty ? U1 : q0 * inv, V2 = empty ? V1 : q1 * inv;
          const bool good = mixture_cell_ok(a2, r1, U1, V1, P, U2, V2);
          bad_row |= static_cast<int>(!good);
          r1_w[k] = r1;
          u1_w[k] = U1;
          v1_w[k] = V1;
          e1_w[k] = E1;
          p1_w[k] = P;
          a2_w[k] = a2;
          u2_w[k] = U2;
          v2_w[k] = V2;
          // A cell without grains keeps the displacement it had, so strains formed across a free
          // surface see no jump.
          hx_n[k] = empty ? hx_o[k] : q2 * inv;
          hy_n[k] = empty ? hy_o[k] : q3 * inv;
          t2_w[k] = empty || !track_T ? T0 : q4 * inv;
          // The heat exchange's inputs: the gas's material density and temperature, Re of the slip.
          const double rho0 = r1 / a1;
          const double T1 = P / (rho0 * R);
          const double slip = norm(U1 - U2, V1 - V2);
          hot_w[k - row] = heat && good && !empty ? 1.0 : 0.0;
          rho0_w[k - row] = rho0;
          t1_w[k - row] = T1;
          re_w[k - row] = d * rho0 * slip / mu;  // Re
        }
        w.row_bad[j] = static_cast<unsigned char>(bad_row);
        if (heat) {
          for (int i = 1; i <= g.nx; ++i) {
            if (hot_w[i] != 0.0) re_w[i] = std::pow(re_w[i], 0.55);
          }
#pragma omp simd
          for (int k = first; k <= last; ++k) {
            const int i = k - row;
            const double a2 = a2_w[k], r1 = r1_w[k], T1 = t1_w[i], T2 = t2_w[k];
            const double ln1 = lam1 * (2.0 + 0.459 * re_w[i] * pr033);
            const double H = 6.0 * a2 / d * (ln1 * ln2 / (ln1 + ln2)) / d;  // S12 h, W/(m3 K)
            const double C1 = r1 * cv, C2 = a2 * rho_g * c2;
            tm_w[i] = (C1 * T1 + C2 * T2) / (C1 + C2);
            re_w[i] = -H * dt * (1.0 / C1 + 1.0 / C2);
          }
          for (int i = 1; i <= g.nx; ++i) {
            if (hot_w[i] != 0.0) re_w[i] = std::exp(re_w[i]);
          }
        }
        // The exchange's result where a cell exchanges heat, and the fastest signal of the new
        // state.
        double smax_row = 0.0;
#pragma omp simd reduction(max : smax_row)
        for (int k = first; k <= last; ++k) {
          const int i = k - row;
          const double Tm = tm_w[i], T1 = t1_w[i], decay = re_w[i];
          const double T1n = Tm + (T1 - Tm) * decay;
          const bool h = hot_w[i] != 0.0;
          const double E = e1_w[k], P = p1_w[k], T2 = t2_w[k];
          const double E_h = E + cv * (T1n - T1), P_h = rho0_w[i] * R * T1n;
          const double T2_h = Tm + (T2 - Tm) * decay;
          const double Pk = h ? P_h : P;
          e1_w[k] = h ? E_h : E;
          p1_w[k] = Pk;
          t2_w[k] = h ? T2_h : T2;
          smax_row = std::max(smax_row, signal_speed(gamma, cs, a2_w[k], Pk, r1_w[k], u1_w[k],
                                                     v1_w[k], u2_w[k], v2_w[k]));
        }
        w.row_speed[j] = smax_row;
      });
  // The rows' verdicts and fastest signals: | and max are exact in any order.
  if (std::any_of(w.row_bad.begin(), w.row_bad.end(), [](unsigned char b) { return b != 0; })) {
    return check_next();
  }
  const double smax = *std::max_element(w.row_speed.begin(), w.row_speed.end());

  // Bookkeeping of the solid that crossed the boundaries and the measuring plane.
  const double solid_kg = mat_.rho_grain * g.cell_volume();
  double out = 0.0;
  for (int j = 1; j <= g.ny; ++j) out += w.fa_x(g.nx, j) - w.fa_x(0, j);
  for (int i = 1; i <= g.nx; ++i) out += w.fa_y(i, g.ny) - w.fa_y(i, 0);
  totals_.mass_solid_out += out * solid_kg;
  if (plane_i_ >= 0) {
    double across = 0.0;
    for (int j = 1; j <= g.ny; ++j) across += w.fa_x(plane_i_, j);
    totals_.transported += plane_sign_ * across * solid_kg;
  }

  std::swap(state_, next_);
  t_ += dt;
  speed_max_ = smax;
  speed_valid_ = true;
  apply_boundaries(state_);
  return std::nullopt;
}

std::optional<NumericalFailure> TwoFluidSolver::step_with(double dt, SolidMover& mover) {
  const Grid& g = grid_;
  speed_valid_ = false;
  const int nt = scene_.numerics.threads;
  TwoFluidWork& w = work_;
  // The solid's resistance to compression is the mover's (collisions), not a skeleton stress: the
  // stress fields of the velocity stage stay zero.
  velocity_phase(dt, false);
  SolidState& sn = next_.solid;
  mover.move(dt, state_, w.u2, w.v2, w.src, sn);
  const double *a_new = sn.alpha.data(), *a_old = state_.solid.alpha.data();
  gas_phase(dt, [a_new, a_old](int k) { return a_new[k] - a_old[k]; });

  // Final stage of the gas, in the pore volume the mover's solid leaves.
  const int sy = g.nx + 2;
  const double gm1 = scene_.gas.gamma - 1.0;
  const GasState& gs = state_.gas;
  GasState& gn = next_.gas;
  const GasEndInputs gas_in = gas_end_inputs(gs, w);
  for_rows(g, nt, [&](int j) {
    unsigned char bad_row = 0;
    for (int i = 1; i <= g.nx; ++i) {
      const int k = i + j * sy;
      const double a2 = a_new[k], a1 = 1.0 - a2;
      const auto [r1, U1, V1, E1, P] = gas_cell_end(gas_in, k, sy, gm1, a1);
      gn.rho.data()[k] = r1;
      gn.u.data()[k] = U1;
      gn.v.data()[k] = V1;
      gn.E.data()[k] = E1;
      gn.p.data()[k] = P;
      const bool good = mixture_cell_ok(a2, r1, U1, V1, P, sn.u.data()[k], sn.v.data()[k]);
      bad_row |= static_cast<unsigned char>(!good);
    }
    w.row_bad[j] = bad_row;
  });
  if (std::any_of(w.row_bad.begin(), w.row_bad.end(), [](unsigned char b) { return b != 0; })) {
    return check_next();
  }
  sn.T = state_.solid.T;  // the particle model is adiabatic (README): the grains keep T0
  std::swap(state_, next_);
  t_ += dt;
  apply_boundaries(state_);
  return std::nullopt;
}

double TwoFluidSolver::mass_gas() const {
  return interior_sum(grid_, state_.gas.rho) * grid_.cell_volume();
}

double TwoFluidSolver::energy_gas() const {
  return interior_dot(grid_, state_.gas.rho, state_.gas.E) * grid_.cell_volume();
}

double TwoFluidSolver::mass_solid() const {
  return interior_sum(grid_, state_.solid.alpha) * mat_.rho_grain * grid_.cell_volume();
}

double TwoFluidSolver::x_cm_solid() const {
  double m = 0.0, mx = 0.0;
  for (int j = 1; j <= grid_.ny; ++j) {
    for (int i = 1; i <= grid_.nx; ++i) {
      m += state_.solid.alpha(i, j);
      mx += state_.solid.alpha(i, j) * grid_.xc(i);
    }
  }
  return m > 0.0 ? mx / m : 0.0;
}

double TwoFluidSolver::cell_stress(Field& sxx, Field& syy, Field& sxy) {
  // The face stresses of the current state, averaged to cell centres (in the step's scratch,
  // which the next step overwrites anyway).
  TwoFluidWork& w = work_;
  stress_packing(state_.solid.alpha, w.a2s);
  if (scene_.physics.effective_stress) {
    effective_stress<true>(grid_, mat_, state_.solid, state_.gas.p, p_ref_, w, nullptr, 1);
  } else {
    effective_stress<false>(grid_, mat_, state_.solid, state_.gas.p, p_ref_, w, nullptr, 1);
  }
  for (int j = 1; j <= grid_.ny; ++j) {
    for (int i = 1; i <= grid_.nx; ++i) {
      sxx(i, j) = 0.5 * (w.sxx_x(i - 1, j) + w.sxx_x(i, j));
      syy(i, j) = 0.5 * (w.syy_y(i, j - 1) + w.syy_y(i, j));
      sxy(i, j) = 0.25 * (w.sxy_x(i - 1, j) + w.sxy_x(i, j) + w.sxy_y(i, j - 1) + w.sxy_y(i, j));
    }
  }
  double bottom = 0.0;
  for (int i = 1; i <= grid_.nx; ++i) bottom -= w.syy_y(i, 0);
  return bottom / grid_.nx;
}

}  // namespace pinblast
