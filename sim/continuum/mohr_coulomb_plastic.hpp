// The skeleton's shear stress as an elastic-perfectly-plastic solid with the Mohr-Coulomb yield
// condition (physics.friction: mohr_coulomb; docs/model-continuum.md "Friction"). The deviatoric
// stress is stored on every face and advanced by Hooke's law (1.23) in rate form, then returned
// radially to the cap:
//   s_trial = s^n + alpha2 mu_f dt (D_xx - D_yy, 2 D_xy),   D = sym grad V2,
//   s^{n+1} = s_trial min(1, sin(phi) p / |s_trial|),      p = -sigma_mean >= 0,
// with s = ((sigma_xx - sigma_yy) / 2, sigma_xy) and |s| the radius of Mohr's circle, so the cap
// is Mohr-Coulomb's for a cohesionless material in plane strain. At rest the stored stress is
// elastic and holds a slope below the friction angle; while the material flows it stays on the cap
// and points along the current strain rate, which is Schaeffer's (1987, J. Differential Equations
// 66, 19-50) frictional stress sin(phi) p D_dev / |D_dev| (MFiX's Schaeffer model, OpenFOAM's
// JohnsonJacksonSchaeffer frictional viscosity) in its rate-independent limit, with no viscous
// time-step limit. The stored stress is not carried with the solid (docs/model-continuum.md: why
// the convective term is dropped). The pressure p includes the Johnson-Jackson frictional pressure
// of touching loose grains (johnson_jackson_pressure.hpp) and, on the faces of a partly filled
// surface cell, the surface layer's pressure (surface_layer_pressure).
#pragma once

#include <cmath>

#include "sim/continuum/johnson_jackson_pressure.hpp"
#include "sim/core/grid.hpp"

namespace pinblast {

// The stored deviatoric stress (s_xx - s_yy) / 2 and s_xy on x faces (at cell i: face i+1/2) and
// y faces (at cell j: face j+1/2), Pa.
struct PlasticStress {
  Field dev_x, shear_x, dev_y, shear_y;
  Field overburden;  // per cell: effective weight per area of the touching grains above its
                     // bottom face (less what the gas's pressure drop carries), Pa
  Field weight;      // per cell: their weight per area, Pa (the floor's normal stress)
  Field bearing;     // per cell: 2 for the skeleton (kSkeletonPacking), 1 for a partly filled
                     // cell at the surface resting on it or on the floor, 0 elsewhere
  Field layer_x, layer_y;  // per face (x: i+1/2, y: j+1/2): the surface layer's pressure, Pa
                           // (surface_layer_pressure; 0 on other faces)
  explicit PlasticStress(const Grid& g)
      : dev_x(g.make_field()),
        shear_x(g.make_field()),
        dev_y(g.make_field()),
        shear_y(g.make_field()),
        overburden(g.make_field()),
        weight(g.make_field()),
        bearing(g.make_field()),
        layer_x(g.make_field()),
        layer_y(g.make_field()) {}
};

// What a stress evaluation with friction reads and writes. The increment is formed from the pair
// of fields (qx, qy) times `scale`: the solid velocity V2 times dt in a step, or the displacement
// h2 times 1 once at the start (the initial state's elastic K0 stress).
struct FrictionStep {
  FrictionalPressure pressure;
  PlasticStress* stress = nullptr;
  const Field* qx = nullptr;
  const Field* qy = nullptr;
  double scale = 0.0;
  bool commit = false;  // store the returned stress (a step), or only read it (output)
  double weight = 0.0;  // rho_s g, N/m3: the cap's overburden (0: Hooke's mean stress alone)
};

// The loosest cell counted in a column's overburden: one a twentieth full, so that the partly
// filled cells of a free surface (a heap's flank) count and the gaps of a cloud end the sum.
inline constexpr double kOverburdenPacking = 0.05;

// A cell at least this fraction of the poured packing belongs to the skeleton: it bears what
// rests on it.
inline constexpr double kSkeletonPacking = 0.95;

// The pressure of a surface layer: a partly filled cell resting on the skeleton (or the floor)
// stands for a thinner layer of grains at the poured packing, whose contacts carry the weight
// above them; on a face between two bearing cells looser than the poured packing the mean
// compressive stress is at least sigma_v, the mean stress of a slope standing at the friction
// angle (its Mohr circle through the slope-parallel plane's (sigma_v cos^2 beta,
// sigma_v cos beta sin beta) touches the envelope at beta = phi when its centre is sigma_v).
inline double surface_layer_pressure(double overburden) { return overburden; }

// The cap's pressure from the overburden sigma_v of a face, the mean stress of Rankine's active
// state sigma_v (1 + K_a) / 2 = sigma_v / (1 + sin(phi)): the least mean stress a cohesionless
// mass under sigma_v carries at yield, so the cap it gives, sin(phi) sigma_v / (1 + sin(phi)),
// never exceeds what that mass can hold (a vertical cut, sigma_h = 0, still fails).
inline double active_mean_stress(double overburden, double sin_phi) {
  return overburden / (1.0 + sin_phi);
}

// Radial return of the trial deviator (ex, ey) to the cap sin(phi) p.
inline void radial_return(double& ex, double& ey, double cap) {
  const double r = std::sqrt(ex * ex + ey * ey);
  const double f = r > cap ? (r > 0.0 ? cap / r : 0.0) : 1.0;
  ex *= f;
  ey *= f;
}

}  // namespace pinblast
