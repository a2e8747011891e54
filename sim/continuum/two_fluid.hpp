// The two-fluid continuum model of the seed's section 1: gas and granular skeleton as two
// interpenetrating continua, alpha1 + alpha2 = 1, by the method of large particles on the gas
// solver's grid and stages. Equations (docs/model-continuum.md, for the derivations and the
// corrections of the printed seed):
//
//   d(rho1)/dt + div(rho1 V1) = 0,  rho1 = alpha1 rho1^0                         (1.1)
//   d(alpha2)/dt + div(alpha2 V2) = 0  (grains incompressible, rho2 = alpha2 rho2^0) (1.2)
//   rho1 dV1/dt = -alpha1 grad P - F - Fm                                         (1.3)
//   rho2 dV2/dt = -alpha2 grad P + div sigma_f + F + Fm + rho2 g                   (1.4)
//   F = K (V1 - V2) (drag.hpp),  Fm = chi alpha2 rho1 (dV1/dt - dV2/dt)           (1.5)
//   d(rho1 E1)/dt + div(rho1 E1 V1) + div(alpha1 P V1) + P d(alpha1)/dt
//        = -F.V2 - Fm.V1 + Q1                                                     (1.16)
//   rho2 c2 dT2/dt = Q2 = -Q1                                                     (1.17)-(1.22)
//   P = rho1^0 R T1                                                               (1.15)
//   sigma_f by Hooke's law on the tracked skeleton displacement h2                (1.23)-(1.26)
//
// A step (TwoFluidSolver::step), each stage a free function in the file named beside it:
//   1. effective_stress       skeleton_stress   sigma_f on every face (1.23)-(1.26): volumetric
//                                               part from the packing (continued linearly behind
//                                               walls, stress_packing), deviatoric part from h2,
//                                               no tension, friction-capped; the cells' mean stress
//   2. skeleton_viscosity     skeleton_stress   the odd-even artificial viscosity of the skeleton
//   3. surface_impact         skeleton_stress   grains in flight landing on the skeleton
//   4. gas_face_pressures     face_velocities   the gas pressure on every face
//   5. velocity_stage         velocity_stage    Eulerian stage of both phases (1.3)-(1.5): the
//                                               forces; drag and added mass implicit
//   6. gas_face_velocities    face_velocities   the gas's superficial face fluxes (Rhie-Chow)
//   7. solid_face_velocities  face_velocities   the solid's, with the mean-stress correction
//   8. solid_fluxes           lagrange_stage    Lagrangian stage of the solid (1.2): alpha2
//                                               carrying V2, h2, T2
//   9. gas_energy_stage       energy_stage      Eulerian stage of the gas energy (1.16), the
//                                               pore-volume work on the solid's own fluxes
//  10. gas_fluxes             lagrange_stage    Lagrangian stage of the gas (1.1): rho1 carrying
//                                               V1, E1
//  11. final_stage            final_stage       new values of both phases, P from (1.15), the
//                                               state checked; in the same row loop
//      heat_exchange_row      heat_exchange     exact relaxation of T1 and T2 over dt (1.17)-(1.22)
//  12. apply_two_fluid_boundaries  boundaries   the fictitious cells (outlet, distributor)
// Around it: initial_state (the layer at rest under gravity), sources (the charges), time_step
// (the Courant and pressure limits of dt).
#pragma once

#include <optional>

#include "sim/continuum/boundaries.hpp"
#include "sim/continuum/heat_exchange.hpp"
#include "sim/continuum/initial_state.hpp"
#include "sim/continuum/material.hpp"
#include "sim/continuum/mohr_coulomb_plastic.hpp"
#include "sim/continuum/sources.hpp"
#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/frame.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

// The physics constants and numerical options the stages read, resolved once from the scene.
struct TwoFluidParm {
  GasProperties gas;
  Material mat;
  double gravity = 9.81;               // m/s2
  double added_mass = 0.0;             // chi of (1.5); 0: no added mass
  DragLaw drag = DragLaw::seed;        // (1.6)-(1.9)
  bool effective_stress = true;        // deviatoric skeleton stress, h2 tracked (1.23)
  Friction friction = Friction::none;  // the skeleton's friction (mohr_coulomb_plastic.hpp)
  FrictionalPressure frictional{};     // its Johnson-Jackson pressure
  double overburden_weight = 0.0;      // rho_s g of the friction cap's overburden; 0: none
  double floor_friction = 0.0;         // tan of the floor's friction angle; 0: none
  double wall_friction = 0.0;          // 1/m, wall_friction.hpp; 0: none
  bool heat_exchange = true;           // (1.17)-(1.22), T2 tracked
  HeatParm heat{};
  double viscosity_solid = 0.0;          // coefficient of skeleton_viscosity; 0: none
  double stress_correction_solid = 1.0;  // of solid_face_velocities
  FaceInterpolation face_interpolation = FaceInterpolation::minmod;
  int threads = 1;
  double courant = 0.5;
  double solid_signal_speed = 0.0;  // m/s: the solid's signal speed beyond its own velocity
};

// solid_signal_speed: the solid's own (none: the skeleton's wave speed, material.hpp).
TwoFluidParm two_fluid_parm(const Scene& scene, std::optional<double> solid_signal_speed);

// The problem's set-up apart from its boundaries: the ambient gas and the charges.
struct TwoFluidProb {
  double p_ref = 0.0;        // Pa, ambient pressure: the scene's background gas
  double rho_ambient = 0.0;  // kg/m3, ambient gas density
  Charge charge;
};

// The solid phase of the mixture when it is not a continuum (the particle model's grains). In a
// step with a mover (TwoFluidSolver::step_with) the solver runs the Eulerian velocity stage of both
// phases on the cells as usual (drag, added mass, pressure and gravity on the solid in each cell),
// then hands the solid to the mover instead of transporting it as a continuum, and finishes the
// gas with the pore volume the mover's solid leaves.
class SolidMover {
 public:
  virtual ~SolidMover() = default;
  // before: the state at the start of the step (solid cell fields: alpha2 and the mass-mean V2);
  // u2, v2: the solid's cell velocities after the velocity stage; src: the gas energy source of
  // the velocity stage (J/m3 over dt), to which the mover may add. Writes the interior cells of
  // after.alpha, after.u, after.v: the solid at the end of the step.
  virtual void move(double dt, const TwoFluidState& before, const Field& u2, const Field& v2,
                    Field& src, SolidState& after) = 0;
};

// Running totals a run reports in series.csv.
struct TwoFluidTotals {
  double mass_gas_injected = 0.0;     // kg
  double mass_solid_out = 0.0;        // kg, left through the boundaries
  double mass_solid_out_sides = 0.0;  // kg, of it through the left and right sides
  double mass_solid_out_top = 0.0;    // kg, of it through the top
  double transported = 0.0;           // kg crossing the measuring plane in the transport direction
};

class TwoFluidSolver {
 public:
  // solid_signal_speed: the solid's signal speed beyond its own velocity, for the step's Courant
  // limit; none: the skeleton's wave speed (a solid moved by a SolidMover supplies its own).
  TwoFluidSolver(const Grid& g, const Scene& scene, TwoFluidState initial,
                 std::optional<double> solid_signal_speed = std::nullopt);

  double stable_dt() const;
  std::optional<NumericalFailure> step(double dt);
  // A step whose solid is moved by `mover` (no skeleton stress, no solid transport, no heat
  // exchange): the gas of the particle model.
  std::optional<NumericalFailure> step_with(double dt, SolidMover& mover);

  // Replaces the pore gas of the charge's footprint by the charge (a source firing).
  void fire_source(double x_centre);

  const TwoFluidState& state() const { return state_; }
  const Grid& grid() const { return grid_; }
  const Material& material() const { return parm_.mat; }
  const TwoFluidTotals& totals() const { return totals_; }
  // The x face (index i of face i+1/2) whose solid flux is counted as transport, and its sign.
  void set_measuring_plane(int face_i, double sign) {
    plane_i_ = face_i;
    plane_sign_ = sign;
  }
  double mass_gas() const;
  double energy_gas() const;
  double mass_solid() const;
  // The solid's kinetic energy, sum of 1/2 alpha2 rho2^0 |V2|^2 over the cells, J for the tray's
  // width: the total that tells when the layer has come to rest (sim/core/settled.hpp).
  double kinetic_energy_solid() const;
  double x_cm_solid() const;
  // Effective stress at cell centres (face averages), for output. Returns the mean effective
  // stress on the tray bottom (the wall faces), compressive positive, Pa.
  double cell_stress(Field& sxx, Field& syy, Field& sxy);

 private:
  void apply_boundaries(TwoFluidState& s) const;
  void velocity_phase(double dt, bool continuum_stress);
  template <class PoreInflow>
  void gas_phase(double dt, PoreInflow&& inflow);
  void count_solid_crossings();
  void finish_step(double dt);
  std::optional<NumericalFailure> check_next() const;
  // The effective stress of state_ with the run's friction: scale the increment's time (dt in a
  // step, 0 to read the stored stress), commit whether it is stored.
  void skeleton_stress(const unsigned char* grains, double scale, bool commit, int threads);

  Grid grid_;
  TwoFluidParm parm_;
  TwoFluidProb prob_;
  TwoFluidBoundaries bounds_;
  TwoFluidState state_;
  TwoFluidState next_;
  TwoFluidWork work_;
  // The stored plastic shear stress (physics.friction: mohr_coulomb with the deviatoric stress).
  std::optional<PlasticStress> plastic_;
  TwoFluidTotals totals_;
  int plane_i_ = -1;
  // The fastest signal of state_, when the step that produced it found it (stable_dt).
  double speed_max_ = 0.0;
  bool speed_valid_ = false;
  // Whether stable_dt also bounds the gas's pressure-driven acceleration: from the start and after
  // every firing, for as long as that bound is the tighter one (mutable: stable_dt is a query).
  mutable bool check_pressure_ = true;
  double plane_sign_ = 1.0;
  double t_ = 0.0;  // time of state_, the sum of the steps taken
  // The distributor's superficial velocity at the time of state_ (its ramp, then the scene's); 0
  // without one.
  double inflow_now() const;
};

}  // namespace pinblast
