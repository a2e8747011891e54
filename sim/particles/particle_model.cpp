#include "sim/particles/particle_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/continuum/drag.hpp"
#include "sim/particles/remap.hpp"

namespace pinblast {

namespace {

// The part of a particle's box beyond a wall is counted in the cell inside it: the deposit then
// keeps a particle touching a wall whole in the domain's cells, and the gather reads the cells it
// lies in, not the wall's fictitious values. Beyond an open side the part lies in the fictitious
// cell, outside the domain: a particle leaving through it takes its mass out of the domain's cells
// continuously, and is removed once its whole box has left (its centre half a cell beyond). A
// side that is a wall below the layer's surface and open above folds the part by a fraction that
// goes from 1 to 0 over the cell height around the wall's top, so that a particle crossing that
// height does not move mass between cells in a jump.
struct PartWeights {
  CellWeights w;
  double fold_x = 0.0;  // fraction of the part beyond the left or right side counted inside
  double fold_y = 0.0;  // likewise beyond the bottom or top
};

inline double side_fold(BoxSide side, double wall_top, double y, double dy) {
  if (side != BoxSide::wall) return 0.0;
  return std::clamp((wall_top - y) / dy + 0.5, 0.0, 1.0);
}

inline PartWeights part_weights(const Grid& g, const ParticleBox& box, double x, double y) {
  PartWeights p{cell_weights(g, x, y)};
  if (p.w.x.next == 0) p.fold_x = side_fold(box.left, box.left_wall_top, y, g.dy);
  if (p.w.x.next == g.nx + 1) p.fold_x = side_fold(box.right, box.right_wall_top, y, g.dy);
  if (p.w.y.next == 0) p.fold_y = box.bottom == BoxSide::wall ? 1.0 : 0.0;
  if (p.w.y.next == g.ny + 1) p.fold_y = box.top == BoxSide::wall ? 1.0 : 0.0;
  return p;
}

// Calls f(i, j, weight) for the cells of a particle's box: the (up to) four overlapped cells, a
// part beyond a side split between the fictitious cell and the interior one by the fold.
template <class F>
inline void for_parts(const PartWeights& p, F&& f) {
  const CellWeights& w = p.w;
  auto column = [&](int i, int j, double weight) {
    if (i == w.x.own || p.fold_x == 0.0) {
      f(i, j, weight);
    } else {
      f(w.x.own, j, weight * p.fold_x);
      if (p.fold_x < 1.0) f(i, j, weight * (1.0 - p.fold_x));
    }
  };
  auto row = [&](int j, double weight) {
    auto both = [&](int jj, double ww) {
      column(w.x.own, jj, ww * w.x.w_own);
      column(w.x.next, jj, ww * w.x.w_next);
    };
    if (j == w.y.own || p.fold_y == 0.0) {
      both(j, weight);
    } else {
      both(w.y.own, weight * p.fold_y);
      if (p.fold_y < 1.0) both(j, weight * (1.0 - p.fold_y));
    }
  };
  row(w.y.own, w.y.w_own);
  row(w.y.next, w.y.w_next);
}

// Two sweeps a step, the second in the reverse order of the first: a symmetric Gauss-Seidel pass,
// whose result hardly depends on which end of the tray the particles are numbered from. With one
// sweep the transported mass of the paper scene fired forward and in reverse differed by 3 %; with
// two, by 0.1-0.3 % (README).
CollisionOptions model_collision_options(const LayerSpec& layer) {
  CollisionOptions o = collision_options(layer);
  o.sweeps = 2;
  o.alternate = true;
  return o;
}

}  // namespace

ParticleSolver::ParticleSolver(const Grid& g, const Scene& scene)
    : grid_(g), scene_(scene), p_(initial_particles(scene, g)),
      collisions_(particle_box(scene), model_collision_options(scene.layer)), mass_(g.make_field()),
      px_(g.make_field()), py_(g.make_field()), ke_(g.make_field()), du_(g.make_field()),
      dv_(g.make_field()), relax_(g.make_field()),
      sxx_sum_(g.make_field()), syy_sum_(g.make_field()), sxy_sum_(g.make_field()),
      // Collisions, not a skeleton, resist the grains' compression: no wave runs ahead of them.
      mix_(g, scene, initial_state(scene), 0.0) {
}

TwoFluidState ParticleSolver::initial_state(const Scene& scene) {
  // The continuum's initial state gives the gas; the solid is the particles' deposit, and the gas's
  // bulk density follows the deposit's pore volume at the gas's material density.
  TwoFluidState s = initial_two_fluid_state(scene, grid_, make_material(scene.layer));
  const Field a1_cont = 1.0 - s.solid.alpha;
  deposit(s.solid);
  for (int j = 1; j <= grid_.ny; ++j) {
    for (int i = 1; i <= grid_.nx; ++i) {
      s.gas.rho(i, j) *= (1.0 - s.solid.alpha(i, j)) / a1_cont(i, j);
    }
  }
  s.solid.hx.setZero();
  s.solid.hy.setZero();
  s.solid.T.setConstant(scene.layer.temperature_k);
  return s;
}

void ParticleSolver::deposit(SolidState& s) {
  const Grid& g = grid_;
  for (Field* f : {&mass_, &px_, &py_, &ke_}) f->setZero();
  const std::size_t n = p_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double m = p_.mass[k], u = p_.u[k], v = p_.v[k];
    const double mu = m * u, mv = m * v, e = m * (u * u + v * v);
    for_parts(part_weights(g, collisions_.box(), p_.x[k], p_.y[k]), [&](int i, int j, double w) {
      mass_(i, j) += w * m;
      px_(i, j) += w * mu;
      py_(i, j) += w * mv;
      ke_(i, j) += w * e;
    });
  }
  const double grains = scene_.layer.grain_density_kg_m3 * g.cell_volume();
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double M = mass_(i, j);
      s.alpha(i, j) = M / grains;
      s.u(i, j) = M > 0.0 ? px_(i, j) / M : 0.0;
      s.v(i, j) = M > 0.0 ? py_(i, j) / M : 0.0;
    }
  }
}

template <DragLaw Law>
void ParticleSolver::cell_updates(double dt, const TwoFluidState& before, const Field& u2,
                                  const Field& v2, Field& src) {
  const Grid& g = grid_;
  const GasState& gs = before.gas;
  const SolidState& ss = before.solid;
  const PhysicsSpec& ph = scene_.physics;
  const double chi = ph.added_mass ? ph.added_mass_coefficient : 0.0;
  const double rho_grain = material().rho_grain, d = material().d, mu = scene_.gas.mu_pa_s;
  const double per_volume = 1.0 / g.cell_volume();
  // Outside the domain (the fictitious cells beyond an open side) a part flies freely.
  du_.setZero();
  dv_.setConstant(-dt * ph.gravity_m_s2);
  relax_.setOnes();
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double a2 = ss.alpha(i, j);
      // A sliver of a box in a cell the velocity stage treats as gas alone falls freely too.
      if (a2 < kNoGrains) continue;
      du_(i, j) = u2(i, j) - ss.u(i, j);
      dv_(i, j) = v2(i, j) - ss.v(i, j);
      const double a1 = 1.0 - a2, r1 = gs.rho(i, j);
      const double slip = std::sqrt((gs.u(i, j) - ss.u(i, j)) * (gs.u(i, j) - ss.u(i, j)) +
                                    (gs.v(i, j) - ss.v(i, j)) * (gs.v(i, j) - ss.v(i, j)));
      const double K = drag_coefficient<Law>({a2, r1 / a1, slip, mu, d});
      const double inertia = a2 * rho_grain + chi * a2 * r1;
      const double f = inertia / (inertia + dt * K);
      relax_(i, j) = f;
      // Kinetic energy of the parts' deviations from the cell's mean velocity, which the drag
      // takes down by f^2; the rest heats the gas.
      const double M = mass_(i, j);
      const double dev =
          std::max(0.0, ke_(i, j) - M * (ss.u(i, j) * ss.u(i, j) + ss.v(i, j) * ss.v(i, j)));
      src(i, j) += 0.5 * (1.0 - f * f) * dev * per_volume;
    }
  }
}

void ParticleSolver::move(double dt, const TwoFluidState& before, const Field& u2, const Field& v2,
                          Field& src, SolidState& after) {
  const Grid& g = grid_;
  if (scene_.physics.drag == DragLaw::ergun) {
    cell_updates<DragLaw::ergun>(dt, before, u2, v2, src);
  } else {
    cell_updates<DragLaw::seed>(dt, before, u2, v2, src);
  }
  // The cells' mean solid velocity at the start of the step; read only where relax_ < 1 (cells
  // with grains), so the fictitious cells' boundary values never enter.
  const Field &uc = before.solid.u, &vc = before.solid.v;
  const std::size_t n = p_.size();
  for (std::size_t k = 0; k < n; ++k) {
    double du = 0.0, dv = 0.0;
    const double u = p_.u[k], v = p_.v[k];
    for_parts(part_weights(g, collisions_.box(), p_.x[k], p_.y[k]), [&](int i, int j, double w) {
      const double f1 = relax_(i, j) - 1.0;
      du += w * (du_(i, j) + f1 * (u - uc(i, j)));
      dv += w * (dv_(i, j) + f1 * (v - vc(i, j)));
    });
    p_.u[k] = u + du;
    p_.v[k] = v + dv;
    p_.x[k] += dt * p_.u[k];
    p_.y[k] += dt * p_.v[k];
  }
  contacts_.reset(n);
  const CollisionCounts c = collisions_.apply(p_, &contacts_);
  // The contacts' impulse-branch products, to the cells of each particle's box, summed until the
  // next frame asks for the stress.
  for (std::size_t k = 0; k < n; ++k) {
    if (contacts_.xx[k] == 0.0 && contacts_.yy[k] == 0.0 && contacts_.xy[k] == 0.0) continue;
    for_parts(part_weights(g, collisions_.box(), p_.x[k], p_.y[k]), [&](int i, int j, double w) {
      sxx_sum_(i, j) += w * contacts_.xx[k];
      syy_sum_(i, j) += w * contacts_.yy[k];
      sxy_sum_(i, j) += w * contacts_.xy[k];
    });
  }
  bottom_impulse_ += c.bottom_impulse;
  // Transport: the change of the particles' mass on the plane's +x side, each particle's share
  // being the part of its box beyond the plane (the mass the gas sees there), with what left the
  // domain on that side counted as still there: the net mass that crossed the plane.
  const ParticleBox& box = collisions_.box();
  double out_plus = 0.0;
  if (plane_) {
    for (std::size_t k = 0; k < n; ++k) {
      const bool leaves = !inside_box(box, p_.x[k], p_.y[k], 0.5 * g.dx, 0.5 * g.dy);
      if (leaves && p_.x[k] > plane_x_) out_plus += p_.mass[k];
    }
  }
  mass_out_ += remove_escaped(p_, box, 0.5 * g.dx, 0.5 * g.dy);
  if (plane_) {
    out_plus_ += out_plus;
    transported_ = plane_sign_ * (mass_beyond_plane() + out_plus_ - plane_origin_);
  }
  deposit(after);
}

double ParticleSolver::stable_dt() const {
  double vmax = 0.0;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    vmax = std::max(vmax, std::abs(p_.u[k]) + std::abs(p_.v[k]));
  }
  const double dt = mix_.stable_dt();
  if (!(vmax > 0.0)) return dt;
  // A particle moves at most a Courant fraction of a cell per step: the collision stage then
  // never lets one pass through another.
  return std::min(dt, scene_.time.courant * std::min(grid_.dx, grid_.dy) / vmax);
}

double ParticleSolver::mass_beyond_plane() const {
  double m = 0.0;
  const double h = grid_.dx;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    m += p_.mass[k] * std::clamp((p_.x[k] + 0.5 * h - plane_x_) / h, 0.0, 1.0);
  }
  return m;
}

ParticleTotals ParticleSolver::totals() const {
  ParticleTotals t;
  t.mass_gas_injected = mix_.totals().mass_gas_injected;
  t.mass_solid_out = mass_out_;
  t.transported = transported_;
  return t;
}

double ParticleSolver::mass_solid() const {
  double m = 0.0;
  for (const double q : p_.mass) m += q;
  return m;
}

double ParticleSolver::x_cm_solid() const {
  double m = 0.0, mx = 0.0;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    m += p_.mass[k];
    mx += p_.mass[k] * p_.x[k];
  }
  return m > 0.0 ? mx / m : 0.0;
}

double ParticleSolver::cell_stress(Field& sxx, Field& syy, Field& sxy, double t) {
  const double interval = t - stress_t_;
  const double area = grid_.nx * grid_.dx * grid_.thickness;
  double stress = 0.0;
  if (interval > 0.0) {
    const double per = 1.0 / (interval * grid_.cell_volume());
    sxx = sxx_sum_ * per;
    syy = syy_sum_ * per;
    sxy = sxy_sum_ * per;
    stress = (bottom_impulse_ - stress_impulse_) / (interval * area);
  } else {
    sxx.setZero();
    syy.setZero();
    sxy.setZero();
  }
  for (Field* f : {&sxx_sum_, &syy_sum_, &sxy_sum_}) f->setZero();
  stress_impulse_ = bottom_impulse_;
  stress_t_ = t;
  return stress;
}

}  // namespace pinblast
