// Initial gas state from a scene: the background state, then each region painted over it.
#pragma once

#include "sim/core/scene.hpp"
#include "sim/gas/gas_state.hpp"

namespace pinblast {

// Density of a state given as (T_k or rho_kg_m3) + p_pa.
double state_density(const GasStateSpec& s, const GasProperties& gas);

GasState initial_gas_state(const Scene& scene, const Grid& g);

}  // namespace pinblast
