#include "sim/continuum/initial_state.hpp"

#include <algorithm>
#include <vector>

#include "sim/gas/initial.hpp"

namespace pinblast {

TwoFluidState initial_two_fluid_state(const Scene& scene, const Grid& g, const Material& m) {
  TwoFluidState s(g);
  s.gas = initial_gas_state(scene, g);  // material density rho1^0 so far
  const double a2_layer = 1.0 - scene.layer.porosity;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const double x = g.xc(i), y = g.yc(j);
      double a2 = y < scene.layer.height_m ? a2_layer : 0.0;
      for (const Region& r : scene.initial.regions) {
        if (r.solid && x >= r.box_m[0] && x < r.box_m[2] && y >= r.box_m[1] && y < r.box_m[3]) {
          a2 = r.solid->alpha_solid;
        }
      }
      s.solid.alpha(i, j) = a2;
      s.solid.T(i, j) = scene.layer.temperature_k;
    }
  }
  // Skeleton in equilibrium with gravity (K0 state): on every y face the compaction carries the
  // weight of the grains above it (the gas's own weight is neglected, docs/model-continuum.md): the
  // packing gives the volumetric strain e and the displacement the same strain along y, none along
  // x, so
  //   sigma_yy = alpha2f (lambda + 2 mu) e = -W,   alpha2f = alpha_ref / (1 + e)
  // with alpha2f the face packing the stress stage forms: the mean of the two cells' on interior
  // faces, the bottom cell's continued linearly to the wall (stress_packing) on the bottom face.
  // With n layer cells in a column these are n equations for the n cell packings; their solution
  // is the smooth one (no odd-even alternation) up to the profile's own curvature.
  const PhysicsSpec& ph = scene.physics;
  const double modulus = ph.effective_stress ? m.lambda_f + 2.0 * m.mu_f : m.lambda_f + m.mu_f;
  const double gdy = ph.gravity_m_s2 * g.dy * m.rho_grain;
  // With friction (physics.friction) the contacts carry the frictional pressure at the poured
  // packing on top of Hooke's stress (johnson_jackson_pressure.hpp): the compaction carries the
  // rest of the weight.
  const double p_poured = scene.model == Model::continuum && ph.friction != Friction::none
                              ? scene.layer.frictional_pressure_pa
                              : 0.0;
  const Field poured = s.solid.alpha;
  for (int i = 1; i <= g.nx; ++i) {
    // The weight depends on the compacted packing it produces: a fixed point, reached to round-off
    // in a few sweeps since compaction changes the packing by parts in 1e4.
    for (int sweep = 0; sweep < 5; ++sweep) {
      std::vector<double> weight(g.ny + 1, 0.0);  // on face j+1/2, j = 0..ny
      for (int j = g.ny; j >= 1; --j) weight[j - 1] = weight[j] + s.solid.alpha(i, j) * gdy;
      std::vector<double> af;  // face packing on faces 0 .. n-1 (face j below cell j + 1)
      double hy = 0.0;
      for (int j = 0; j < g.ny; ++j) {
        // The skeleton is compacted from the floor up to its first loose cell (below `packed`):
        // loose grains keep the packing they were given, their weight resting on what is below.
        if (!(poured(i, j + 1) >= m.packed && weight[j] > 0.0)) break;
        double e = 0.0;
        const double load = p_poured > 0.0 ? std::max(0.0, weight[j] - p_poured) : weight[j];
        for (int it = 0; it < 6; ++it) e = -load * (1.0 + e) / (m.alpha_ref * modulus);
        af.push_back(m.alpha_ref / (1.0 + e));
        hy += (j == 0 ? 0.5 : 1.0) * g.dy * e;
        s.solid.hy(i, j + 1) = hy;
      }
      const int n = static_cast<int>(af.size());
      if (n == 1) s.solid.alpha(i, 1) = af[0];  // one cell deep: the wall face copies it
      if (n >= 2) {
        // a_j + a_{j+1} = 2 af_j (faces 1 .. n-1) gives a_j = p_j + q_j a_n; the bottom face,
        // 1.5 a_1 - 0.5 a_2 = af_0, fixes a_n.
        std::vector<double> p(n + 1), q(n + 1);
        p[n] = 0.0;
        q[n] = 1.0;
        for (int j = n - 1; j >= 1; --j) {
          p[j] = 2.0 * af[j] - p[j + 1];
          q[j] = -q[j + 1];
        }
        const double top = (af[0] - 1.5 * p[1] + 0.5 * p[2]) / (1.5 * q[1] - 0.5 * q[2]);
        for (int j = 1; j <= n; ++j) s.solid.alpha(i, j) = p[j] + q[j] * top;
      }
      // Above the layer the grid holds no grains; their displacement continues the top's, so
      // that strains formed across the surface see no jump.
      for (int j = 1; j <= g.ny; ++j) {
        if (poured(i, j) <= 0.0 && j > 1) s.solid.hy(i, j) = s.solid.hy(i, j - 1);
      }
    }
  }
  s.gas.rho *= 1.0 - s.solid.alpha;  // bulk gas density alpha1 rho1^0 of the final packing
  return s;
}

}  // namespace pinblast
