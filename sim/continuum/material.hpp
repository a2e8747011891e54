// Constants of the granular material derived once from the scene (seed (1.24)-(1.26)).
#pragma once

#include <cmath>

#include "sim/core/scene.hpp"

namespace pinblast {

struct Material {
  double rho_grain;  // rho_2^0, kg/m3
  double d;          // grain diameter 2a, m
  double lambda_f;   // Lame moduli of the sand mass (1.26) with E, nu of the mass
  double mu_f;
  double theta_f;       // cohesion modulus (1.25): bulk modulus of the mass / of the grain
  double bulk_f;        // lambda_f + 2 mu_f / 3
  double beta_T;        // volumetric thermal expansion, 1/K
  double c2;            // specific heat of the grains
  double lambda2;       // conductivity of the grains
  double nu2;           // Nu_2
  double T0;            // reference temperature of (1.24)
  double alpha_ref;     // stress-free packing: the poured layer's, 1 - porosity
  double packed;        // a cell with at least this solid fraction is part of the skeleton: half
                        // the poured packing (below it the grains are loose or in flight)
  double sin_friction;  // sin of the internal friction angle: the cap of the shear stress
  double wave_speed;    // longitudinal wave speed of the skeleton, sqrt((lambda+2mu)/rho_2^0)
};

inline Material make_material(const LayerSpec& l) {
  auto lame = [](double E, double nu, double& lambda, double& mu) {
    lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    mu = E / (2.0 * (1.0 + nu));
  };
  Material m{};
  m.rho_grain = l.grain_density_kg_m3;
  m.d = l.grain_diameter_m;
  lame(l.young_modulus_pa, l.poisson_ratio, m.lambda_f, m.mu_f);
  double lambda2 = 0.0, mu2 = 0.0;
  lame(l.grain_young_modulus_pa, l.grain_poisson_ratio, lambda2, mu2);
  m.bulk_f = m.lambda_f + 2.0 * m.mu_f / 3.0;
  m.theta_f = m.bulk_f / (lambda2 + 2.0 * mu2 / 3.0);
  m.beta_T = l.thermal_expansion_per_k;
  m.c2 = l.specific_heat_j_per_kg_k;
  m.lambda2 = l.conductivity_w_per_m_k;
  m.nu2 = l.nusselt_solid;
  m.T0 = l.temperature_k;
  m.alpha_ref = 1.0 - l.porosity;
  m.packed = 0.5 * m.alpha_ref;
  m.sin_friction = std::sin(l.friction_angle_deg * 3.14159265358979323846 / 180.0);
  m.wave_speed = std::sqrt((m.lambda_f + 2.0 * m.mu_f) / m.rho_grain);
  return m;
}

}  // namespace pinblast
