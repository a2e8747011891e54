// The continuum's initial state: the gas of the scene's regions in the pores of the poured layer
// (and of any solid regions), the grains at the layer's temperature, and the skeleton at rest in
// equilibrium with gravity, (1.4) with V2 = 0 and the Hooke stress (1.23)-(1.26) of a K0 state
// (uniaxial compaction along y) carrying the weight of the grains above each face.
#pragma once

#include "sim/continuum/material.hpp"
#include "sim/continuum/two_fluid_state.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

TwoFluidState initial_two_fluid_state(const Scene& scene, const Grid& g, const Material& m);

}  // namespace pinblast
