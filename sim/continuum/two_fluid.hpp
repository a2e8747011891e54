// The two-fluid continuum model of the seed's section 1: gas and granular skeleton as two
// interpenetrating continua, alpha1 + alpha2 = 1, by the method of large particles on the gas
// solver's grid and stages. Equations (README, model section, for the derivations and the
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
// A step:
//   effective_stress        sigma_f on every face: volumetric part from the packing (continued
//                           linearly behind walls, stress_packing), deviatoric part from h2
//                           (compact differences), no tension, friction-capped; the cells' mean
//                           stress for the solid's face correction
//   skeleton_viscosity      the odd-even artificial viscosity of the skeleton, added to sigma_f
//   surface_impact          grains in flight landing on the skeleton: the face stress that stops
//                           their approach
//   gas_face_pressures      the gas pressure on every face (a bed's surface takes the free side's)
//   velocity_stage          Eulerian stage of both phases: pressure, stress, gravity, and drag
//                           and added mass implicit in one 2x2 solve per cell
//   gas_face_velocities     superficial face fluxes of the gas with the Rhie-Chow correction
//   solid_face_velocities   the solid's face velocities with the mean-stress correction; the
//                           skeleton's surface moves with its top cell
//   solid_fluxes            Lagrangian stage of the solid (alpha2 carrying V2, h2, T2)
//   gas_energy_stage        Eulerian stage of the gas energy; the pore-volume work uses the
//                           solid's own fluxes, so gas and grains exchange volume consistently
//   gas_fluxes              Lagrangian stage of the gas (rho1 carrying V1, E1)
//   final_stage             new values of both phases, P from the EOS, the state checked
//   heat_exchange           exact relaxation of T1 and T2 over dt (energy conserving)
#pragma once

#include <optional>
#include <vector>

#include "sim/continuum/material.hpp"
#include "sim/core/frame.hpp"
#include "sim/core/scene.hpp"
#include "sim/gas/gas_state.hpp"

namespace pinblast {

// Gas of the mixture: GasState with rho the bulk density alpha1 rho1^0; the solid alongside.
struct SolidState {
  Field alpha;   // alpha2
  Field u, v;    // V2
  Field hx, hy;  // skeleton displacement h2
  Field T;       // grain temperature T2
  explicit SolidState(const Grid& g)
      : alpha(g.make_field()),
        u(g.make_field()),
        v(g.make_field()),
        hx(g.make_field()),
        hy(g.make_field()),
        T(g.make_field()) {}
};

struct TwoFluidState {
  GasState gas;
  SolidState solid;
  explicit TwoFluidState(const Grid& g) : gas(g), solid(g) {}
};

struct TwoFluidWork {
  Field u1, v1, E1;      // gas Eulerian-stage values
  Field u2, v2, hx, hy;  // solid Eulerian-stage values
  Field src;             // gas energy source of the velocity stage, J/m3 over dt
  Field d1, gpx, gpy;    // gas velocity response to a pressure gradient (s m3/kg), central grad P
  Field d2, s2;          // solid velocity response to a stress gradient; cell mean stress
  Field a2s;             // packing the stress reads: alpha2, continued linearly into walls
  Field uf2, vf2;        // solid face velocities (x faces, y faces) of the Lagrangian stage
  Field pfx, pfy;        // gas pressure on x faces and y faces
  Field uf1, vf1;        // gas face fluxes as superficial velocities alpha1 V1 (x faces, y faces)
  Field ui1, vi1;        // the same over the donor cell's porosity: the transport's velocity
  Field cb;              // cbrt(alpha2^2) of the cells the dilute drag law reads
  std::vector<unsigned char> grain_rows;  // per row j: 1 where a cell of it holds grains
  std::vector<unsigned char> row_bad;     // per row j: 1 where the final stage found a bad cell
  std::vector<double> row_speed;          // per row j: the fastest signal of the new state
  Field sxx_x, sxy_x;                     // effective stress on x faces (face i+1/2 at cell i)
  Field rep;                              // cell stress beyond the densest packing
  Field sxy_y, syy_y;                     // effective stress on y faces
  Field fa_x, fa_y;                       // solid volume fluxes
  std::array<Field, 5> fs_x, fs_y;        // solid carried fluxes: u2, v2, hx, hy, T2
  Field fm_x, fm_y;                       // gas mass fluxes
  std::array<Field, 3> fg_x, fg_y;        // gas carried fluxes: u1, v1, E1
  explicit TwoFluidWork(const Grid& g);
};

// Boundary behaviour of each side per phase, resolved once from the scene: for the solid the
// left and right sides are impenetrable below the layer's surface and open above it.
struct TwoFluidBoundaries {
  Boundaries gas;
  std::optional<double> inflow_superficial;  // bottom distributor
  double inflow_ramp = 0.0;                  // s: the distributor's rise from 0
  double inflow_T = 293.0;
  std::vector<double> gas_left_sign, gas_right_sign;      // per row j: -1 wall, +1 open
  std::vector<double> solid_left_sign, solid_right_sign;  // per row j: -1 wall, +1 open
  double solid_bottom_sign = -1.0, solid_top_sign = 1.0;
};

// Below this solid fraction a cell holds no grains: its solid velocity follows the gas.
inline constexpr double kNoGrains = 1e-9;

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
  double mass_gas_injected = 0.0;  // kg
  double mass_solid_out = 0.0;     // kg, left through the boundaries
  double transported = 0.0;        // kg crossing the measuring plane in the transport direction
};

class TwoFluidSolver {
 public:
  TwoFluidSolver(const Grid& g, const Scene& scene, TwoFluidState initial);

  double stable_dt() const;
  std::optional<NumericalFailure> step(double dt);
  // A step whose solid is moved by `mover` (no skeleton stress, no solid transport, no heat
  // exchange): the gas of the particle model.
  std::optional<NumericalFailure> step_with(double dt, SolidMover& mover);

  // Replaces the pore gas of the charge's footprint by the charge (a source firing).
  void fire_source(double x_centre);

  const TwoFluidState& state() const { return state_; }
  const Grid& grid() const { return grid_; }
  const Material& material() const { return mat_; }
  const TwoFluidTotals& totals() const { return totals_; }
  // The x face (index i of face i+1/2) whose solid flux is counted as transport, and its sign.
  void set_measuring_plane(int face_i, double sign) {
    plane_i_ = face_i;
    plane_sign_ = sign;
  }
  double mass_gas() const;
  double energy_gas() const;
  double mass_solid() const;
  double x_cm_solid() const;
  // Effective stress at cell centres (face averages), for output. Returns the mean effective
  // stress on the tray bottom (the wall faces), compressive positive, Pa.
  double cell_stress(Field& sxx, Field& syy, Field& sxy);

 private:
  void apply_boundaries(TwoFluidState& s) const;
  void fill_solid_velocity(Field& u, Field& v) const;
  void fill_solid_volume(Field& alpha) const;
  void stress_packing(const Field& alpha, Field& a2s) const;
  void open_to_ambient(TwoFluidState& s) const;
  void fill_gas_velocity(Field& u, Field& v) const;
  void velocity_phase(double dt, bool continuum_stress);
  template <class PoreInflow>
  void gas_phase(double dt, PoreInflow&& inflow);
  std::optional<NumericalFailure> check_next() const;
  // Particles carry no skeleton stress: their speed limits the step through the solid velocity.
  double skeleton_wave_speed() const {
    return scene_.model == Model::particles ? 0.0 : mat_.wave_speed;
  }
  double signal_speed_max() const;
  double pressure_step_limit(double h) const;

  Grid grid_;
  Scene scene_;
  Material mat_;
  TwoFluidBoundaries bounds_;
  double p_ref_;        // ambient pressure: the scene's background gas
  double rho_ambient_;  // ambient gas density
  double charge_side_;  // m, square footprint of a charge in the layer's pores
  double charge_rho_;   // kg/m3, rho1^0 of the charge
  TwoFluidState state_;
  TwoFluidState next_;
  TwoFluidWork work_;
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
  // The distributor's superficial velocity at the time of state_ (its ramp, then the scene's).
  double inflow_now() const;
};

// The pocket volume of a charge of pressure P and total energy E with allowance for the degree of
// expansion: E is the isentropic work of the gas expanding from P to the ambient p0,
//   E = P V / (gamma - 1) [1 - (p0 / P)^((gamma - 1) / gamma)].
double charge_volume(double energy, double pressure, double p0, double gamma);

TwoFluidState initial_two_fluid_state(const Scene& scene, const Grid& g, const Material& m);

}  // namespace pinblast
