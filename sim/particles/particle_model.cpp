#include "sim/particles/particle_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pinblast {

namespace {

// Two sweeps a step unless the scene gives more, the second in the reverse order of the first: a
// symmetric Gauss-Seidel pass, whose result hardly depends on which end of the tray the particles
// are numbered from. With one sweep the transported mass of the paper scene fired forward and in
// reverse differed by 3 %; with two, by 0.1-0.3 % (docs/model-particles.md).
CollisionOptions model_collision_options(const Scene& scene) {
  CollisionOptions o = collision_options(scene.layer);
  o.sweeps = scene.particles.collision_sweeps.value_or(2);
  o.alternate = true;
  return o;
}

}  // namespace

ParticleParm particle_parm(const Scene& scene, const Grid& g) {
  return {particle_force_constants(scene), scene.physics.drag, scene.time.courant,
          scene.particles.representation,
          std::min(g.dx, g.dy) / lattice_side(scene.particles.per_cell)};
}

ParticleSolver::ParticleSolver(const Grid& g, const Scene& scene)
    : grid_(g),
      parm_(particle_parm(scene, g)),
      p_(initial_particles(scene, g)),
      collisions_(particle_box(scene), model_collision_options(scene)),
      dep_(g),
      cells_(g),
      sxx_sum_(g.make_field()),
      syy_sum_(g.make_field()),
      sxy_sum_(g.make_field()),
      // Collisions, not a skeleton, resist the grains' compression: no wave runs ahead of them.
      mix_(g, scene, initial_state(scene), 0.0) {}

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
  pinblast::deposit(grid_, collisions_.box(), p_, dep_, parm_.representation);
  cell_solid(grid_, dep_, parm_.forces.rho_grain, s.alpha, s.u, s.v);
}

void ParticleSolver::move(double dt, const TwoFluidState& before, const Field& u2, const Field& v2,
                          Field& src, SolidState& after) {
  const Grid& g = grid_;
  if (parm_.drag == DragLaw::ergun) {
    cell_velocity_update<DragLaw::ergun>(g, parm_.forces, dt, before, u2, v2, dep_, cells_, src);
  } else {
    cell_velocity_update<DragLaw::seed>(g, parm_.forces, dt, before, u2, v2, dep_, cells_, src);
  }
  if (parm_.representation == ParticleRepresentation::pic) {
    move_as<ParticleRepresentation::pic>(dt, before);
  } else {
    move_as<ParticleRepresentation::cellular>(dt, before);
  }
  deposit(after);
}

// The step's particle stages after the cells' velocity update, in one representation: velocity,
// move, collisions, contact stress, transport, removal of the escaped.
template <ParticleRepresentation R>
void ParticleSolver::move_as(double dt, const TwoFluidState& before) {
  const Grid& g = grid_;
  const std::size_t n = p_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto parts = particle_parts<R>(g, collisions_.box(), p_.x[k], p_.y[k], p_.radius[k]);
    advance_particle_velocity(parts, cells_, before.solid.u, before.solid.v, p_.u[k], p_.v[k]);
    p_.x[k] += dt * p_.u[k];
    p_.y[k] += dt * p_.v[k];
  }
  contacts_.reset(n);
  const CollisionCounts c = collisions_.apply(p_, &contacts_, dt);
  // The contacts' impulse-branch products, to the cells of each particle's box, summed until the
  // next frame asks for the stress.
  for (std::size_t k = 0; k < n; ++k) {
    if (contacts_.xx[k] == 0.0 && contacts_.yy[k] == 0.0 && contacts_.xy[k] == 0.0) continue;
    for_parts(particle_parts<R>(g, collisions_.box(), p_.x[k], p_.y[k], p_.radius[k]),
              [&](int i, int j, double w) {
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
      const bool leaves = has_left(box, p_.x[k], p_.y[k], 0.5 * g.dx, 0.5 * g.dy);
      if (leaves && p_.x[k] > plane_x_) out_plus += p_.mass[k];
    }
  }
  mass_out_ += remove_escaped(p_, box, 0.5 * g.dx, 0.5 * g.dy);
  if (plane_) {
    out_plus_ += out_plus;
    transported_ = plane_sign_ * (mass_beyond_plane_as<R>() + out_plus_ - plane_origin_);
  }
}

double ParticleSolver::stable_dt() const {
  double vmax = 0.0;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    vmax = std::max(vmax, std::abs(p_.u[k]) + std::abs(p_.v[k]));
  }
  const double dt = mix_.stable_dt();
  if (!(vmax > 0.0)) return dt;
  // A particle moves at most a Courant fraction of its lattice spacing per step (of a cell for the
  // cellular lumps): the collision stage then never lets one pass through another.
  return std::min(dt, parm_.courant * parm_.spacing / vmax);
}

double ParticleSolver::mass_beyond_plane() const {
  return parm_.representation == ParticleRepresentation::pic
             ? mass_beyond_plane_as<ParticleRepresentation::pic>()
             : mass_beyond_plane_as<ParticleRepresentation::cellular>();
}

// The mass the gas sees beyond the plane: each particle's share of its box there (cellular), or
// the whole particle once its centre has crossed (pic).
template <ParticleRepresentation R>
double ParticleSolver::mass_beyond_plane_as() const {
  double m = 0.0;
  const double h = grid_.dx;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    if constexpr (R == ParticleRepresentation::cellular) {
      m += p_.mass[k] * std::clamp((p_.x[k] + 0.5 * h - plane_x_) / h, 0.0, 1.0);
    } else {
      m += p_.x[k] >= plane_x_ ? p_.mass[k] : 0.0;
    }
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

double ParticleSolver::kinetic_energy_solid() const {
  double e = 0.0;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    e += p_.mass[k] * (p_.u[k] * p_.u[k] + p_.v[k] * p_.v[k]);
  }
  return 0.5 * e;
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
