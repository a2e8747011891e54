// Compressible Euler equations of an ideal gas in 2-D by the method of large particles
// (Belotserkovskii & Davydov), the gas solver of both of the seed's models:
//
//   d(rho)/dt   + div(rho V)        = 0
//   d(rho V)/dt + div(rho V V) + grad P = 0
//   d(rho E)/dt + div(rho E V) + div(P V) = 0
//
// A step splits by physical process:
//   1. euler_velocity_stage: mass frozen, velocities advanced by the pressure gradient alone
//        u~ = u - dt/(rho dx) (P_{i+1/2} - P_{i-1/2}),   P_{i+1/2} = (P_i + P_{i+1}) / 2
//   2. euler_energy_stage:   energy advanced by the pressure work, with the face velocities of
//      stage 1 (u~_{i+1/2} = (u~_i + u~_{i+1}) / 2)
//        E~ = E - dt/rho [ (P u~)_{i+1/2} - (P u~)_{i-1/2} ] / dx - (same in y)
//      Using u~ rather than u^n makes the acoustic part symplectic, hence neutrally stable for
//      a dt/dx <= 2; with u^n it grows by (1 + s^2)^(1/2) a step (docs/model-gas.md).
//   3. lagrange_fluxes: mass crossing each face in dt, from the donor (upwind) cell,
//        dM_{i+1/2} = rho_donor u~_{i+1/2} dt / dx   (per unit cell volume)
//      carrying the donor's u~, v~, E~. Face interpolation (named in the scene): `donor` takes
//      the donor cell's values (first order, the classical scheme); `minmod` adds the donor's
//      minmod-limited slope over the half cell crossed in dt, q_f = q_D + (1 - |c|)/2 minmod(..),
//      c = u~_f dt/dx (second order where smooth, no new extrema).
//   4. final_stage: new conservative values rho, rho u, rho v, rho E of every cell from its frozen
//      values and the face fluxes; P from the equation of state; the state is checked.
// Boundary conditions: one layer of fictitious cells, filled by apply_boundaries (wall: normal
// velocity mirrored; outflow: zero gradient).
// Artificial viscosity (optional, named in the scene): a pressure-like q, in compression only,
// added to P in stages 1 and 2 per direction,
//   q_x = rho (c2 du^2 + c1 a |du|) if du < 0,  du = (u_{i+1} - u_{i-1}) / 2,  likewise q_y with v.
// Every face quantity is formed so that the scheme is exactly (bit for bit) symmetric under
// mirroring and under exchange of x and y, and conserves mass and energy to round-off.
#pragma once

#include <optional>

#include "sim/core/frame.hpp"
#include "sim/core/scene.hpp"
#include "sim/gas/gas_state.hpp"

namespace pinblast {

// Scratch of one step, allocated once per run.
struct GasWork {
  Field ut, vt, Et;          // Eulerian-stage values
  Field px, py;              // pressure + artificial viscosity, per direction
  Field fm_x, fu_x, fv_x, fe_x;  // x-face fluxes; face i+1/2 stored at cell i (i = 0..nx)
  Field fm_y, fu_y, fv_y, fe_y;  // y-face fluxes; face j+1/2 stored at cell j (j = 0..ny)
  explicit GasWork(const Grid& g);
};

// Fills the fictitious cells of rho, u, v, E, p.
void apply_boundaries(const Grid& g, const Boundaries& b, GasState& s);

// The seed's step: dt = Ku min(dx, dy) / max(a + |V|). A direction with a single cell has no
// fluxes and does not limit the step.
double stable_time_step(const Grid& g, const GasProperties& gas, const GasState& s, double courant,
                        int threads);

void artificial_viscosity(const Grid& g, const GasProperties& gas, const Numerics& num,
                          const GasState& s, GasWork& w);
void euler_velocity_stage(const Grid& g, const GasState& s, const Field& px, const Field& py,
                          double dt, GasWork& w, int threads);
void euler_energy_stage(const Grid& g, const GasState& s, const Field& px, const Field& py,
                        double dt, GasWork& w, int threads);
void lagrange_fluxes(const Grid& g, const GasState& s, FaceInterpolation interp, double dt,
                     GasWork& w, int threads);
// Writes the new state into `next`; returns false if any cell is non-finite or has rho <= 0 or
// P <= 0 (then `next` is garbage and `s` is untouched).
bool final_stage(const Grid& g, const GasProperties& gas, const GasState& s, const GasWork& w,
                 GasState& next, int threads);

// The first bad cell of a state that final_stage refused (0-based interior indices).
NumericalFailure locate_failure(const Grid& g, const GasState& bad);

// Orchestrates the stages; owns the state, its double buffer and the scratch.
class GasSolver {
 public:
  GasSolver(const Grid& g, const Scene& scene, GasState initial);

  double stable_dt() const;
  // Advances by dt. On a numerical failure returns it and keeps the last good state.
  std::optional<NumericalFailure> step(double dt);

  const GasState& state() const { return state_; }
  const Grid& grid() const { return grid_; }
  double mass() const;    // kg in the domain
  double energy() const;  // J in the domain (total energy)

 private:
  Grid grid_;
  GasProperties gas_;
  Boundaries bounds_;
  Numerics num_;
  double courant_;
  bool viscous_;
  GasState state_;
  GasState next_;
  GasWork work_;
};

}  // namespace pinblast
