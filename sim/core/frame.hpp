// What a solver shows the outside world at an output time: named scalars (a row of series.csv) and
// named cell fields (final.csv columns, VTK arrays). Writers depend on this, never on a model's
// state.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/core/grid.hpp"

namespace pinblast {

// A name is its column's name and ends in the unit (`mass_solid_kg`, `t_s`), as scene keys do.
struct NamedScalar {
  std::string name;
  std::optional<double> value;  // empty: no meaning yet at this frame (an empty CSV cell)
};

struct NamedField {
  std::string name;
  const Field* data = nullptr;  // full array with ghost layer; writers read i = 1..nx, j = 1..ny
};

// The particles of a particle-model frame, column by column (particles.csv). omega is empty
// unless the contacts are rough (layer.particle_friction > 0): smooth grains never turn.
struct ParticleColumns {
  std::span<const long> id;
  std::span<const double> x, y, u, v, mass, radius;
  std::span<const double> omega = {};
};

struct Frame {
  double t = 0.0;
  long step = 0;
  double dt = 0.0;
  bool last = false;  // the final state of the run (end time reached, or last good state)
  const Grid* grid = nullptr;
  std::vector<NamedScalar> scalars;  // always starts t_s, step, dt_s, mass_gas_kg, energy_gas_j
  std::vector<NamedField> fields;  // always starts alpha_gas, rho_gas_kg_m3, u_gas_m_s, v_gas_m_s,
                                   // p_gas_pa, T_gas_k
  std::optional<ParticleColumns> particles;  // the particle model's particles
};

// A numerical failure: the first bad value found after a step.
struct NumericalFailure {
  double t = 0.0;  // time the failed step would have reached
  long step = 0;   // number of the failed step
  int i = 0;       // 0-based interior cell index
  int j = 0;
  std::string field;
  double value = 0.0;
};

// The first interior cell (row by row) that `classify(i, j, field, value)` finds bad; i, j of the
// result are 0-based. Every solver's stability guard reports through this.
template <class Classify>
NumericalFailure first_bad_cell(const Grid& g, Classify&& classify) {
  NumericalFailure f;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      const char* field = nullptr;
      double value = 0.0;
      if (classify(i, j, field, value)) {
        f.i = i - 1;
        f.j = j - 1;
        f.field = field;
        f.value = value;
        return f;
      }
    }
  }
  f.field = "unknown";
  return f;
}

// One probe's reading: what a plant's gauge at that point would see (the cell holding it).
struct ProbeReading {
  const std::string* name = nullptr;
  double p_gas = 0.0, T_gas = 0.0, u_gas = 0.0, v_gas = 0.0;
  double alpha_solid = 0.0, u_solid = 0.0, v_solid = 0.0;
};

// Receives frames while a run goes on. The run calls on_frame at t = 0, at every output time and
// once with last = true; on_step after every accepted step (cheap; for progress reports).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_frame(const Frame& /*frame*/) {}
  virtual void on_step(double /*t*/, long /*step*/, double /*dt*/) {}
  // Every output.probe_every_s, for scenes with probes.
  virtual void on_probes(double /*t*/, const std::vector<ProbeReading>& /*readings*/) {}
};

}  // namespace pinblast
