#include "reduced/from_scene.hpp"

#include <stdexcept>
#include <string>

namespace pinblast::reduced {

Tray tray_of(const Scene& s) {
  Tray t;
  t.length_m = s.domain.length_m;
  t.thickness_m = s.domain.thickness_m;
  t.porosity = s.layer.porosity;
  t.grain_density_kg_m3 = s.layer.grain_density_kg_m3;
  t.gravity_m_s2 = s.physics.gravity_m_s2;
  t.ambient_pa = s.initial.gas.p_pa;
  t.gamma = s.gas.gamma;
  t.repose_angle_deg = s.layer.friction_angle_deg;
  t.left_wall = s.boundaries.left.kind == BoundaryKind::wall;
  t.right_wall = s.boundaries.right.kind == BoundaryKind::wall;
  return t;
}

Operating operating_of(const Scene& s) {
  Operating op;
  const SourcesSpec& src = s.sources;
  if (src.x_m.size() > static_cast<std::size_t>(kMaxSources))
    throw std::invalid_argument("the reduced model holds at most " + std::to_string(kMaxSources) +
                                " sources (the scene has " + std::to_string(src.x_m.size()) + ")");
  op.delay_s = src.delay_s;
  op.pressure_pa = src.pressure_pa;
  op.energy_j = src.energy_j;  // the loader has applied a chamber volume
  op.layer_height_m = s.layer.height_m;
  op.sources = static_cast<int>(src.x_m.size());
  for (int k = 0; k < op.sources; ++k) op.x_m[k] = src.x_m[k];
  op.reverse = src.order == FiringOrder::reverse;
  op.cycles = src.cycles;
  op.first_fire_s = src.first_fire_s;
  return op;
}

double read_after_last_firing(const Scene& s) {
  if (s.time.stop_when_settled) return 0.0;
  return s.time.end_s - last_firing_s(s.sources);
}

}  // namespace pinblast::reduced
