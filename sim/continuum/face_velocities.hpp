// Face velocities of the Lagrangian stage of both phases, (1.1) and (1.2), and the gas pressure on
// the faces for the pressure force of (1.3), (1.4) and the work of (1.16):
//   gas_face_pressures     the mean of the two cells', a bed's surface taking the free side's
//   gas_face_velocities    superficial face fluxes alpha1 V1 with the Rhie-Chow correction
//   solid_face_velocities  the solid's face velocities with the mean-stress correction; the
//                          skeleton's surface moves with its top cell
#pragma once

#include "sim/continuum/two_fluid_state.hpp"

namespace pinblast {

// Gas pressure on every face, for the pressure force on both phases (a cell's gradient is the
// difference of its faces' pressures) and the pressure work: the mean of the two cells', except
// on a face between a packed cell and a looser one (a bed's surface, a cavity's wall), which takes
// the looser cell's pressure: the gas there flows freely, and the bed's drop ends at its surface.
// The plain mean would give a bed's top cell a quarter less pressure gradient than the cells
// below it and the cell above a spurious one.
// distributor: the bottom faces pass a distributor's gas. Writes w.pfx, w.pfy.
void gas_face_pressures(const Grid& g, const GasState& gs, const SolidState& ss, double packed,
                        bool distributor, TwoFluidWork& w, int threads);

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
// Reads the velocity stage's w.u1, w.v1, w.d1, w.gpx, w.gpy; writes w.uf1, w.vf1, w.ui1, w.vi1.
void gas_face_velocities(const Grid& g, const GasState& gs, const SolidState& ss, TwoFluidWork& w,
                         int threads);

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
// Reads w.u2, w.v2, w.d2, w.s2, w.a2s, w.grain_rows; writes w.uf2, w.vf2.
void solid_face_velocities(const Grid& g, const SolidState& ss, double coefficient, double packed,
                           TwoFluidWork& w, int threads);

}  // namespace pinblast
