// The effective stress of the granular skeleton, sigma_f of (1.4), on every face: Hooke's law
// (1.23)-(1.26) on the skeleton's strain, with the corrections of docs/model-continuum.md,
//   sigma_f = alpha2 [(lambda_f + mu_f) e_vol + theta_f (P - p0) - theta_f K_f beta_T (T2 - T0)] I
//             + alpha2 2 mu_f dev(e),
// e_vol from the packing (mass conservation (1.2) keeps it exact), dev(e) from the tracked
// displacement h2; no tension, the shear capped by dry friction. Two face stresses join it:
//   skeleton_viscosity  an artificial viscosity against the odd-even modes the face averages miss
//   surface_impact      grains in flight landing on the skeleton's surface (inelastic impact)
#pragma once

#include "sim/continuum/material.hpp"
#include "sim/continuum/mohr_coulomb_plastic.hpp"
#include "sim/continuum/two_fluid_state.hpp"

namespace pinblast {

inline constexpr double kDensestPacking = 0.7405;  // pi / sqrt(18): face-centred cubic / hexagonal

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

// Effective stress on every face, seed (1.23)-(1.26), split into its volumetric and deviatoric
// parts (docs/model-continuum.md): the volumetric strain from the packing, e_vol = alpha_ref /
// alpha2 - 1 (the bulk volume per grain volume against the poured layer's), which mass conservation
// keeps exact however far the grains travel; the deviatoric strain from the tracked displacement h2
// by compact differences across the face. A loose medium carries no tension (the mean stress is cut
// at zero) and its shear is bounded by dry friction, |s_dev| <= sin(phi) |s_mean|, so no principal
// stress is ever tensile. Given grains (per row j: whether it holds a cell with grains), the rows
// of faces between cells without grains are left as they are: the velocity stage reads the stress
// only on the faces of cells with grains. deviatoric: whether the deviatoric part is formed
// (physics.effective_stress); without it the stress is the volumetric part alone. Reads w.a2s
// (stress_packing); writes w.sxx_x, w.sxy_x, w.sxy_y, w.syy_y, w.rep and the cells' mean stress
// w.s2. friction (physics.friction: mohr_coulomb; null: none): the mean compression is at least
// the Johnson-Jackson frictional pressure (johnson_jackson_pressure.hpp) and the deviator is the
// stored elastic-perfectly-plastic one (mohr_coulomb_plastic.hpp), advanced and, if
// friction->commit, stored.
void effective_stress(const Grid& g, const Material& m, const SolidState& s, const Field& p,
                      double p_ref, bool deviatoric, TwoFluidWork& w, const unsigned char* grains,
                      int threads, const FrictionStep* friction = nullptr);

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
                        TwoFluidWork& w, const unsigned char* grains, int threads);

// Grains in flight landing on the skeleton: on a face between a packed cell and a looser one whose
// grains approach it, the loose cell's grains stop against the skeleton's surface (a perfectly
// inelastic impact) over the time they take to reach it. Their momentum flux toward the surface,
// alpha2 rho2^0 w^2 with w the normal approach velocity, is a compressive normal stress on the
// face: it brakes the loose grains and pushes the skeleton, conserving the solid's momentum, while
// their volume stays on the loose side (SolidFaceVelocity), where a new layer of the skeleton
// builds up. frictional (physics.friction not none): only grains moving toward the skeleton land
// on it (a skeleton moving into loose grains takes them up through the transport, as a falling
// cell fills the half-empty one below it), and with floor (a solid wall below) the bottom row's
// loose grains land on the floor, which without it leaves them falling ever faster in place.
void surface_impact(const Grid& g, const Material& m, const SolidState& s, double dt,
                    TwoFluidWork& w, const unsigned char* grains, int threads,
                    bool frictional = false, bool floor = false);

}  // namespace pinblast
