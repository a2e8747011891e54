// The particle model of the seed's section 2: the transported mass as discrete spherical lumps of
// grains in an Euler gas, in the cellular-continuous representation (remap.hpp), with inelastic
// collisions (collisions.hpp). docs/model-particles.md has the derivations. The representation is
// the scene's (particles.representation): the cellular lumps, or classic particle-in-cell (n^2
// particles a cell, nearest grid point) to measure the seed's claim against (docs/pic-noise.md);
// every stage that maps particles to cells is a template on it, dispatched once a step.
//
// The gas is the mixture gas of the continuum model (two_fluid.hpp) with the cell's solid given by
// the particles: alpha2 is their deposited mass over rho2^0 V_calc, and the solid's cell velocity
// their deposited momentum over that mass. A step:
//   velocity stage     (TwoFluidSolver) gas and the cells' solid together: pressure (-alpha1 grad P
//                      on the gas, -alpha2 grad P on the grains: Archimedes), drag (1.6)-(1.10) and
//                      added mass implicit in one 2x2 solve per cell, gravity on the grains. The
//                      solid part of the cell gains dV2 over the step.
//   particle velocity  (forces.hpp) each particle's mass lies in up to 4 cells (its box); each
//                      part receives its cell's dV2, and its deviation from the cell's mean
//                      velocity relaxes under the same implicit drag, by f = (rho2 + m) / (rho2 +
//                      m + dt K) (rho2 = alpha2 rho2^0, m the added mass). The particle's new
//                      velocity is the mean over its parts. The cell's momentum changes by exactly
//                      M_cell dV2, the reaction the gas received, so gas and particles exchange
//                      momentum to round-off; the kinetic energy the deviations lose heats the gas.
//   move               x += V dt
//   collisions         pairs and walls (CollisionStage); particles that left the box are removed
//   deposit            (remap.hpp) the new alpha2, solid cell velocity and kinetic energy
//   gas                (TwoFluidSolver) energy stage with the pore work P dAlpha2 of the new
//                      deposit, Lagrangian stage, final stage with alpha1 = 1 - alpha2.
// Not modelled (the seed's section 2 leaves them out): heat exchange (the grains stay at the
// layer's temperature) and a skeleton stress (contacts are collisions).
#pragma once

#include <optional>
#include <vector>

#include "sim/continuum/two_fluid.hpp"
#include "sim/particles/collisions.hpp"
#include "sim/particles/forces.hpp"
#include "sim/particles/packing.hpp"
#include "sim/particles/particles.hpp"
#include "sim/particles/remap.hpp"

namespace pinblast {

// The constants the particle model's step reads, resolved from the scene once; the problem's
// set-up (domain, layer, boundaries, initial state) is read only by the constructor.
struct ParticleParm {
  ParticleForceConstants forces;
  DragLaw drag;
  double courant;  // a particle moves at most this fraction of its lattice spacing per step
  ParticleRepresentation representation;
  // The initial packing's spacing in the shorter direction: min(dx, dy) / n for n^2 particles a
  // cell (particle-in-cell), min(dx, dy) for the cellular lumps.
  double spacing;
};

ParticleParm particle_parm(const Scene& scene, const Grid& g);

struct ParticleTotals {
  double mass_gas_injected = 0.0;  // kg (from the mixture gas)
  double mass_solid_out = 0.0;     // kg, particles that left through an open side
  double transported = 0.0;        // kg, net mass across the measuring plane (see move)
};

class ParticleSolver final : private SolidMover {
 public:
  ParticleSolver(const Grid& g, const Scene& scene);

  double stable_dt() const;
  std::optional<NumericalFailure> step(double dt) { return mix_.step_with(dt, *this); }
  void fire_source(double x_centre) { mix_.fire_source(x_centre); }

  const TwoFluidState& state() const { return mix_.state(); }
  const Material& material() const { return mix_.material(); }
  const Particles& particles() const { return p_; }
  // Whether the contacts are rough (layer.particle_friction > 0), so that the grains turn.
  bool rotates() const { return contact_options().roughness.friction > 0.0; }
  // The contact stage's options, from the scene's layer and particles keys.
  const CollisionOptions& contact_options() const { return collisions_.options(); }
  const TwoFluidSolver& mixture() const { return mix_; }
  ParticleTotals totals() const;
  // The x face (index i of face i+1/2, at x = i dx) across which particle centres count as
  // transport, and the sign of the count.
  void set_measuring_plane(int face_i, double sign) {
    plane_x_ = face_i * grid_.dx;
    plane_sign_ = sign;
    plane_ = true;
    plane_origin_ = mass_beyond_plane();
    out_plus_ = 0.0;
  }
  double mass_gas() const { return mix_.mass_gas(); }
  double energy_gas() const { return mix_.energy_gas(); }
  double mass_solid() const;
  // The particles' kinetic energy of translation, sum of 1/2 m |V|^2, J for the tray's width.
  double kinetic_energy_solid() const;
  double x_cm_solid() const;
  // The contact stress of the cells since the last call (t: now), compressive negative, Pa: the
  // contacts' impulses times branch vectors (collisions.hpp, ContactStress) deposited with the
  // particles' weights, over the cell's volume and the time since the last call. Returns the mean
  // upward force per unit area the tray bottom has exerted on the particles over the same time.
  // Both 0 at the first call.
  double cell_stress(Field& sxx, Field& syy, Field& sxy, double t);

 private:
  void move(double dt, const TwoFluidState& before, const Field& u2, const Field& v2, Field& src,
            SolidState& after) override;
  template <ParticleRepresentation R>
  void move_as(double dt, const TwoFluidState& before);
  template <ParticleRepresentation R>
  double mass_beyond_plane_as() const;
  void deposit(SolidState& s);
  TwoFluidState initial_state(const Scene& scene);
  double mass_beyond_plane() const;

  Grid grid_;
  ParticleParm parm_;
  Particles p_;
  CollisionStage collisions_;
  ParticleDeposit dep_;
  CellVelocityUpdate cells_;  // per cell: the solid's dV2 and the deviations' relaxation factor
  ContactStress contacts_;    // the step's contacts, per particle
  Field sxx_sum_, syy_sum_, sxy_sum_;  // contacts' impulse-branch products since the last frame
  TwoFluidSolver mix_;
  double mass_out_ = 0.0, transported_ = 0.0, bottom_impulse_ = 0.0;
  double stress_impulse_ = 0.0, stress_t_ = 0.0;  // at the last cell_stress call
  bool plane_ = false;
  double plane_x_ = 0.0, plane_sign_ = 1.0;
  // Mass beyond the plane at the start; mass that left the domain beyond it.
  double plane_origin_ = 0.0, out_plus_ = 0.0;
};

}  // namespace pinblast
