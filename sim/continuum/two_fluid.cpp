#include "sim/continuum/two_fluid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sim/continuum/energy_stage.hpp"
#include "sim/continuum/face_velocities.hpp"
#include "sim/continuum/final_stage.hpp"
#include "sim/continuum/lagrange_stage.hpp"
#include "sim/continuum/skeleton_stress.hpp"
#include "sim/continuum/time_step.hpp"
#include "sim/continuum/velocity_stage.hpp"
#include "sim/continuum/wall_friction.hpp"
#include "sim/core/cell_check.hpp"
#include "sim/core/kernels.hpp"
#include "sim/gas/initial.hpp"

namespace pinblast {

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

TwoFluidParm two_fluid_parm(const Scene& scene, std::optional<double> solid_signal_speed) {
  const PhysicsSpec& ph = scene.physics;
  const Numerics& num = scene.numerics;
  TwoFluidParm p;
  p.gas = scene.gas;
  p.mat = make_material(scene.layer);
  p.gravity = ph.gravity_m_s2;
  p.added_mass = ph.added_mass ? ph.added_mass_coefficient : 0.0;
  p.drag = ph.drag;
  p.effective_stress = ph.effective_stress;
  p.friction = ph.friction;
  p.frictional = make_frictional_pressure(scene.layer, kDensestPacking);
  if (ph.friction != Friction::none) {
    p.overburden_weight = scene.layer.grain_density_kg_m3 * ph.gravity_m_s2;
    p.floor_friction =
        std::tan(scene.layer.floor_friction_angle_deg * 3.14159265358979323846 / 180.0);
  }
  p.wall_friction = wall_friction_per_stress(scene);
  p.heat_exchange = ph.heat_exchange;
  p.heat = heat_parm(scene.gas, p.mat);
  p.viscosity_solid = num.viscosity_solid;
  p.stress_correction_solid = num.stress_correction_solid;
  p.face_interpolation = num.face_interpolation;
  p.threads = num.threads;
  p.courant = scene.time.courant;
  p.solid_signal_speed = solid_signal_speed.value_or(p.mat.wave_speed);
  return p;
}

TwoFluidSolver::TwoFluidSolver(const Grid& g, const Scene& scene, TwoFluidState initial,
                               std::optional<double> solid_signal_speed)
    : grid_(g),
      parm_(two_fluid_parm(scene, solid_signal_speed)),
      prob_{scene.initial.gas.p_pa, state_density(scene.initial.gas, scene.gas),
            scene_charge(scene)},
      bounds_(two_fluid_boundaries(g, scene)),
      state_(std::move(initial)),
      next_(g),
      work_(g) {
  apply_boundaries(state_);
  if (parm_.friction == Friction::mohr_coulomb && parm_.effective_stress) {
    // The stored shear stress starts as the seed's elastic one of the initial displacement h2
    // (the layer's K0 state), so the layer at rest starts in the same equilibrium.
    plastic_.emplace(g);
    stress_packing(g, bounds_, parm_.mat.alpha_ref, state_.solid.alpha, work_.a2s);
    FrictionStep fs{parm_.frictional, &*plastic_, &state_.solid.hx, &state_.solid.hy, 1.0, true};
    effective_stress(g, parm_.mat, state_.solid, state_.gas.p, prob_.p_ref, true, work_, nullptr,
                     parm_.threads, &fs);
  }
}

void TwoFluidSolver::skeleton_stress(const unsigned char* grains, double scale, bool commit,
                                     int threads) {
  const SolidState& ss = state_.solid;
  TwoFluidWork& w = work_;
  stress_packing(grid_, bounds_, parm_.mat.alpha_ref, ss.alpha, w.a2s);
  if (parm_.friction == Friction::none) {
    effective_stress(grid_, parm_.mat, ss, state_.gas.p, prob_.p_ref, parm_.effective_stress, w,
                     grains, threads);
    return;
  }
  FrictionStep fs{parm_.frictional, plastic_ ? &*plastic_ : nullptr, &ss.u, &ss.v, scale,
                  commit,           parm_.overburden_weight};
  effective_stress(grid_, parm_.mat, ss, state_.gas.p, prob_.p_ref, parm_.effective_stress, w,
                   grains, threads, &fs);
}

double TwoFluidSolver::inflow_now() const {
  return bounds_.inflow_superficial ? distributor_inflow(bounds_, t_) : 0.0;
}

void TwoFluidSolver::apply_boundaries(TwoFluidState& s) const {
  apply_two_fluid_boundaries(grid_, bounds_, parm_.gas, prob_.p_ref, prob_.rho_ambient,
                             inflow_now(), s);
}

double TwoFluidSolver::stable_dt() const {
  const Grid& g = grid_;
  // A continuum step leaves the fastest signal of its new state behind; otherwise it is found.
  const double smax = speed_valid_ ? speed_max_
                                   : signal_speed_max(g, parm_.gas.gamma, parm_.solid_signal_speed,
                                                      state_, parm_.threads);
  double h = std::numeric_limits<double>::infinity();
  if (g.nx > 1) h = std::min(h, g.dx);
  if (g.ny > 1) h = std::min(h, g.dy);
  if (!std::isfinite(h)) h = std::min(g.dx, g.dy);
  const double dt = parm_.courant * h / smax;
  if (!check_pressure_) return dt;
  const double dt_p = pressure_step_limit(g, state_, h, parm_.threads);
  check_pressure_ = dt_p < dt;
  return std::min(dt, dt_p);
}

void TwoFluidSolver::fire_source(double xc) {
  speed_valid_ = false;
  check_pressure_ = true;
  fire_charge(grid_, parm_.gas, prob_.charge, xc, state_, totals_.mass_gas_injected);
  apply_boundaries(state_);
}

// Stages 1-6: the skeleton's face stresses (continuum_stress; a moved solid has none), the face
// pressures, the velocity stage of both phases and the gas's face fluxes.
void TwoFluidSolver::velocity_phase(double dt, bool continuum_stress) {
  const Grid& g = grid_;
  const int nt = parm_.threads;
  const Material& mat = parm_.mat;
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
    skeleton_stress(grains, dt, true, nt);
    if (parm_.viscosity_solid > 0.0) {
      skeleton_viscosity(g, mat, parm_.viscosity_solid, ss, w, grains, nt);
    }
    surface_impact(g, mat, ss, dt, w, grains, nt, parm_.friction != Friction::none,
                   bounds_.solid_bottom_sign < 0.0);
  }
  // The walls' friction acts on the continuum's skeleton (its mean stress w.s2), not on a mover's.
  VelocityParams vp{dt,
                    parm_.gravity,
                    parm_.added_mass,
                    parm_.gas.mu_pa_s,
                    mat.d,
                    mat.rho_grain,
                    continuum_stress ? parm_.wall_friction : 0.0};
  if (continuum_stress && plastic_ && parm_.floor_friction > 0.0 &&
      bounds_.solid_bottom_sign < 0.0) {
    // The floor's normal stress is the weight of the touching grains on it (the bottom row of
    // the stress stage's weight field), the load of a layer resting or sliding on the floor
    // (docs/model-continuum.md: why not the wall face's elastic stress, nor the effective
    // overburden).
    vp.floor_friction = parm_.floor_friction / g.dy;
    vp.floor_normal = &plastic_->weight(0, 1);
  }
  gas_face_pressures(g, gs, ss, mat.packed, bounds_.inflow_superficial.has_value(), w, nt);
  velocity_stage(g, vp, parm_.drag, gs, ss, w, nt);
  fill_gas_velocity(g, bounds_, ss.alpha, inflow_now(), w.u1, w.v1);
  fill_solid_velocity(g, bounds_, w.u2, w.v2);
  fill_solid_velocity(g, bounds_, w.hx, w.hy);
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

// Stages 9-10: the gas's energy stage with the pore volume inflow(k) the solid moves into cell k,
// and its Lagrangian stage.
template <class PoreInflow>
void TwoFluidSolver::gas_phase(double dt, PoreInflow&& inflow) {
  const Grid& g = grid_;
  const int nt = parm_.threads;
  GasState& gs = state_.gas;
  TwoFluidWork& w = work_;
  gas_energy_stage(g, gs, dt, w, inflow, nt);
  fill_scalar(g, w.E1);
  if (bounds_.inflow_superficial) {
    for (int i = 1; i <= g.nx; ++i) w.E1(i, 0) = gs.E(i, 0);
  }
  gas_fluxes(g, gs, dt, parm_.face_interpolation, w, nt);
}

std::optional<NumericalFailure> TwoFluidSolver::check_next() const {
  const GasState& gn = next_.gas;
  const SolidState& sn = next_.solid;
  return first_bad_cell(grid_, [&](int i, int j, const char*& field, double& value) {
    return mixture_cell_fault(sn.alpha(i, j), gn.rho(i, j), gn.u(i, j), gn.v(i, j), gn.p(i, j),
                              sn.u(i, j), sn.v(i, j), field, value);
  });
}

// Bookkeeping of the solid that the step's fluxes carried across the boundaries and the measuring
// plane.
void TwoFluidSolver::count_solid_crossings() {
  const Grid& g = grid_;
  const TwoFluidWork& w = work_;
  const double solid_kg = parm_.mat.rho_grain * g.cell_volume();
  double out = 0.0, top = 0.0;
  for (int j = 1; j <= g.ny; ++j) out += w.fa_x(g.nx, j) - w.fa_x(0, j);
  const double sides = out;
  for (int i = 1; i <= g.nx; ++i) {
    out += w.fa_y(i, g.ny) - w.fa_y(i, 0);
    top += w.fa_y(i, g.ny);
  }
  totals_.mass_solid_out += out * solid_kg;
  totals_.mass_solid_out_sides += sides * solid_kg;
  totals_.mass_solid_out_top += top * solid_kg;
  if (plane_i_ >= 0) {
    double across = 0.0;
    for (int j = 1; j <= g.ny; ++j) across += w.fa_x(plane_i_, j);
    totals_.transported += plane_sign_ * across * solid_kg;
  }
}

// The new state becomes the current one, at t + dt, with its fictitious cells.
void TwoFluidSolver::finish_step(double dt) {
  std::swap(state_, next_);
  t_ += dt;
  apply_boundaries(state_);
}

std::optional<NumericalFailure> TwoFluidSolver::step(double dt) {
  const Grid& g = grid_;
  const int nt = parm_.threads;
  TwoFluidWork& w = work_;
  speed_valid_ = false;
  velocity_phase(dt, true);
  solid_face_velocities(g, state_.solid, parm_.stress_correction_solid, parm_.mat.packed, w, nt);
  solid_fluxes(g, state_.solid, dt, parm_.face_interpolation, parm_.effective_stress,
               parm_.heat_exchange, w, nt);
  {
    const double *fax = w.fa_x.data(), *fay = w.fa_y.data();
    const int sy = g.nx + 2;
    gas_phase(dt, [fax, fay, sy](int k) { return net_inflow(fax, fay, k, sy); });
  }
  const MixtureEndParm mp{parm_.gas.gamma - 1.0, parm_.mat.T0, parm_.effective_stress,
                          parm_.heat_exchange};
  const HeatParm* heat = parm_.heat_exchange ? &parm_.heat : nullptr;
  if (!final_stage(g, mp, heat, dt, parm_.gas.gamma, parm_.solid_signal_speed, state_, w, next_,
                   nt)) {
    return check_next();
  }
  // The rows' fastest signals: max is exact in any order.
  const double smax = *std::max_element(w.row_speed.begin(), w.row_speed.end());
  count_solid_crossings();
  finish_step(dt);
  speed_max_ = smax;
  speed_valid_ = true;
  return std::nullopt;
}

std::optional<NumericalFailure> TwoFluidSolver::step_with(double dt, SolidMover& mover) {
  TwoFluidWork& w = work_;
  speed_valid_ = false;
  // The solid's resistance to compression is the mover's (collisions), not a skeleton stress: the
  // stress fields of the velocity stage stay zero.
  velocity_phase(dt, false);
  mover.move(dt, state_, w.u2, w.v2, w.src, next_.solid);
  const double *a_new = next_.solid.alpha.data(), *a_old = state_.solid.alpha.data();
  gas_phase(dt, [a_new, a_old](int k) { return a_new[k] - a_old[k]; });
  if (!gas_final_stage(grid_, parm_.gas.gamma - 1.0, state_, w, next_, parm_.threads)) {
    return check_next();
  }
  next_.solid.T =
      state_.solid
          .T;  // the particle model is adiabatic (docs/model-particles.md): the grains keep T0
  finish_step(dt);
  return std::nullopt;
}

double TwoFluidSolver::mass_gas() const {
  return interior_sum(grid_, state_.gas.rho) * grid_.cell_volume();
}

double TwoFluidSolver::energy_gas() const {
  return interior_dot(grid_, state_.gas.rho, state_.gas.E) * grid_.cell_volume();
}

double TwoFluidSolver::mass_solid() const {
  return interior_sum(grid_, state_.solid.alpha) * parm_.mat.rho_grain * grid_.cell_volume();
}

double TwoFluidSolver::kinetic_energy_solid() const {
  // Row by row in the fixed order of interior_sum, so every build adds the same numbers alike.
  const SolidState& ss = state_.solid;
  double s = 0.0;
  for (int j = 1; j <= grid_.ny; ++j) {
    for (int i = 1; i <= grid_.nx; ++i) {
      s += ss.alpha(i, j) * (ss.u(i, j) * ss.u(i, j) + ss.v(i, j) * ss.v(i, j));
    }
  }
  return 0.5 * parm_.mat.rho_grain * grid_.cell_volume() * s;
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
  skeleton_stress(nullptr, 0.0, false, 1);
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
