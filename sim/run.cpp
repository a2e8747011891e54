#include "sim/run.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/gas/initial.hpp"
#include "sim/gas/large_particles.hpp"

namespace pinblast {

namespace {

// Output-time bookkeeping shared by every model: frames at t = 0, every output_every_s, and at
// the end; steps are shortened to land on those times exactly.
class OutputClock {
 public:
  explicit OutputClock(const TimeSpec& t) : every_(t.output_every_s), end_(t.end_s) {}
  double next() const { return std::min(static_cast<double>(k_) * every_, end_); }
  // Clamp dt so the step lands on the next output time if it would reach or nearly reach it.
  double clamp(double t, double dt, bool& hit) const {
    const double target = next();
    hit = t + dt >= target || target - (t + dt) < 1e-6 * dt;
    return hit ? target - t : dt;
  }
  void advance() { ++k_; }
  bool at_end(double t) const { return t >= end_; }

 private:
  double every_;
  double end_;
  long k_ = 1;
};

class GasFrames {
 public:
  explicit GasFrames(const Grid& g) : alpha_(g.make_field(1.0)), T_(g.make_field()) {}

  Frame make(const GasSolver& solver, const GasProperties& gas, double t, long step, double dt,
             bool last) {
    const GasState& s = solver.state();
    T_ = s.p / (s.rho * gas.R_j_per_kg_k);
    Frame f;
    f.t = t;
    f.step = step;
    f.dt = dt;
    f.last = last;
    f.grid = &solver.grid();
    f.scalars = {{"t", t},
                 {"step", static_cast<double>(step)},
                 {"dt", dt},
                 {"mass_gas", solver.mass()},
                 {"energy_gas", solver.energy()}};
    f.fields = {{"alpha_gas", &alpha_}, {"rho_gas", &s.rho}, {"u_gas", &s.u},
                {"v_gas", &s.v},        {"p_gas", &s.p},     {"T_gas", &T_}};
    return f;
  }

 private:
  Field alpha_;
  Field T_;
};

RunSummary run_gas(const Scene& scene, RunObserver& observer) {
  const Grid g(scene.grid.nx, scene.grid.ny, scene.domain.length_m, scene.domain.height_m,
               scene.domain.thickness_m);
  GasSolver solver(g, scene, initial_gas_state(scene, g));
  GasFrames frames(g);
  OutputClock clock(scene.time);
  RunSummary sum;
  sum.cells = g.cells();

  double t = 0.0, dt = 0.0;
  long step = 0;
  observer.on_frame(frames.make(solver, scene.gas, t, step, dt, false));
  while (!clock.at_end(t)) {
    if (scene.time.max_steps > 0 && step >= scene.time.max_steps) break;
    bool hit = false;
    const double dt_try = clock.clamp(t, solver.stable_dt(), hit);
    if (auto failure = solver.step(dt_try)) {
      failure->t = t + dt_try;
      failure->step = step + 1;
      sum.ok = false;
      sum.failure = std::move(failure);
      break;
    }
    dt = dt_try;
    t = hit ? clock.next() : t + dt;
    ++step;
    observer.on_step(t, step, dt);
    if (hit) {
      clock.advance();
      if (!clock.at_end(t)) observer.on_frame(frames.make(solver, scene.gas, t, step, dt, false));
    }
  }
  sum.t = t;
  sum.steps = step;
  observer.on_frame(frames.make(solver, scene.gas, t, step, dt, true));
  return sum;
}

}  // namespace

RunSummary run_scene(const Scene& scene, RunObserver& observer) {
  const auto start = std::chrono::steady_clock::now();
  RunSummary sum;
  switch (scene.model) {
    case Model::gas:
      sum = run_gas(scene, observer);
      break;
    default:
      throw std::invalid_argument("model is not available in this build of pinblast");
  }
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sum;
}

}  // namespace pinblast
