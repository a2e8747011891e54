#include "sim/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sim/continuum/two_fluid.hpp"
#include "sim/core/settled.hpp"
#include "sim/gas/initial.hpp"
#include "sim/gas/large_particles.hpp"
#include "sim/particles/particle_model.hpp"

namespace pinblast {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Times at which something happens (outputs, firings, probe readings); steps are shortened to
// land on them exactly. Either a sorted list, or every `every` up to `end`, counted on the fly so
// that a long run with a fine interval stores nothing.
class EventTimes {
 public:
  EventTimes() = default;
  EventTimes(double every, double end) : every_(every), end_(end) {}
  explicit EventTimes(std::vector<double> t) : t_(std::move(t)) { std::sort(t_.begin(), t_.end()); }
  double next() const {
    if (done_) return kInf;
    if (every_ > 0.0) {
      const double t = static_cast<double>(k_ + 1) * every_;
      return t < end_ * (1.0 - 1e-12) ? t : end_;  // the last interval ends exactly at `end`
    }
    return k_ < t_.size() ? t_[k_] : kInf;
  }
  // True (and advances) if the next time is at or before t.
  bool due(double t) {
    const double n = next();
    if (!(n <= t)) return false;
    ++k_;
    done_ = every_ > 0.0 && n >= end_;
    return true;
  }

 private:
  std::vector<double> t_;
  double every_ = 0.0;  // > 0: periodic
  double end_ = 0.0;
  std::size_t k_ = 0;
  bool done_ = false;
};

Grid make_grid(const Scene& s) {
  return Grid(s.grid.nx, s.grid.ny, s.domain.length_m, s.domain.height_m, s.domain.thickness_m);
}

// The pure gas model (issue scenes sod, blast2d).
class GasModel {
 public:
  explicit GasModel(const Scene& s)
      : scene_(s),
        grid_(make_grid(s)),
        solver_(grid_, s, initial_gas_state(s, grid_)),
        alpha_(grid_.make_field(1.0)),
        T_(grid_.make_field()) {}
  const Grid& grid() const { return grid_; }
  double stable_dt() const { return solver_.stable_dt(); }
  std::optional<NumericalFailure> step(double dt) { return solver_.step(dt); }
  double next_event() const { return kInf; }
  void at_time(double, RunObserver&) {}
  bool settled_after_firings() const { return false; }  // no solid (refused at load)

  Frame frame(double t, long step, double dt, bool last) {
    const GasState& s = solver_.state();
    T_ = s.p / (s.rho * scene_.gas.R_j_per_kg_k);
    Frame f{t, step, dt, last, &grid_, {}, {}, std::nullopt};
    f.scalars = {{"t_s", t},
                 {"step", static_cast<double>(step)},
                 {"dt_s", dt},
                 {"mass_gas_kg", solver_.mass()},
                 {"energy_gas_j", solver_.energy()}};
    f.fields = {{"alpha_gas", &alpha_}, {"rho_gas_kg_m3", &s.rho}, {"u_gas_m_s", &s.u},
                {"v_gas_m_s", &s.v},    {"p_gas_pa", &s.p},        {"T_gas_k", &T_}};
    return f;
  }
  std::optional<LayerSummary> layer_summary() const { return std::nullopt; }

 private:
  const Scene& scene_;
  Grid grid_;
  GasSolver solver_;
  Field alpha_, T_;
};

// The two solvers of a layer with sources, built from the scene; and the bottom effective stress
// (the continuum's skeleton on the tray bottom, or the particles' wall contacts since the last
// frame).
template <class Solver>
Solver make_mixture_solver(const Grid& g, const Scene& s);
template <>
TwoFluidSolver make_mixture_solver<TwoFluidSolver>(const Grid& g, const Scene& s) {
  return TwoFluidSolver(g, s, initial_two_fluid_state(s, g, make_material(s.layer)));
}
template <>
ParticleSolver make_mixture_solver<ParticleSolver>(const Grid& g, const Scene& s) {
  return ParticleSolver(g, s);
}
double bottom_stress(TwoFluidSolver& s, Field& sxx, Field& syy, Field& sxy, double) {
  return s.cell_stress(sxx, syy, sxy);
}
double bottom_stress(ParticleSolver& s, Field& sxx, Field& syy, Field& sxy, double t) {
  return s.cell_stress(sxx, syy, sxy, t);
}

// A layer with its sources, metrics and probes, on the continuum model (TwoFluidSolver) or the
// particle model (ParticleSolver): the same scene keys, the same series.csv and final.csv columns.
template <class Solver>
class MixtureModel {
 public:
  explicit MixtureModel(const Scene& s)
      : scene_(s),
        grid_(make_grid(s)),
        solver_(make_mixture_solver<Solver>(grid_, s)),
        probes_(s.output.probe_every_s, s.time.end_s),
        settle_(s.time.settle_fraction, s.time.settle_hold_s) {
    for (Field* f : {&alpha_gas_, &rho_gas_, &T_gas_, &rho_solid_, &sxx_, &syy_, &sxy_}) {
      *f = grid_.make_field();
    }
    // Firing sequence: a travelling wave along x, forward (increasing x) or reverse, repeated
    // sources.cycles times, each cycle len(x_m) * delay_s long.
    std::vector<double> xs = s.sources.x_m;
    std::sort(xs.begin(), xs.end());
    if (s.sources.order == FiringOrder::reverse) std::reverse(xs.begin(), xs.end());
    const std::size_t n = xs.size();
    period_ = static_cast<double>(n) * s.sources.delay_s;
    std::vector<double> times, ends;
    for (int c = 0; c < s.sources.cycles; ++c) {
      for (std::size_t k = 0; k < n; ++k) {
        fire_.push_back(
            {s.sources.first_fire_s + static_cast<double>(c * n + k) * s.sources.delay_s, xs[k]});
        times.push_back(fire_.back().t);
      }
    }
    fire_times_ = EventTimes(times);
    // Transport is measured across the cell face nearest the plane midway between the first two
    // sources to fire, counted positive against the direction in which the firing proceeds. In
    // continuous operation (cycles > 1) the plane lies midway between the two middle sources, where
    // the wave runs through whole, and the transport there is also averaged over whole cycles.
    if (n >= 2) {
      const std::size_t a = s.sources.cycles > 1 ? n / 2 - 1 : 0;
      const int face = static_cast<int>(std::lround(0.5 * (xs[a] + xs[a + 1]) / grid_.dx));
      solver_.set_measuring_plane(std::clamp(face, 0, grid_.nx), xs[1] > xs[0] ? -1.0 : 1.0);
      plane_x_m_ = std::clamp(face, 0, grid_.nx) * grid_.dx;
      if (s.sources.cycles > 1 && period_ > 0.0) {
        for (int c = 1; c <= s.sources.cycles; ++c) {
          ends.push_back(s.sources.first_fire_s + c * period_);
        }
      }
    }
    cycle_ends_ = EventTimes(ends);
    for (const Probe& p : s.output.probes) {
      const int i = std::clamp(static_cast<int>(p.x_m / grid_.dx) + 1, 1, grid_.nx);
      const int j = std::clamp(static_cast<int>(p.y_m / grid_.dy) + 1, 1, grid_.ny);
      probe_cells_.push_back({i, j});
      readings_.push_back(ProbeReading{&p.name});
    }
    mass_solid_initial_ = solver_.mass_solid();
  }

  const Grid& grid() const { return grid_; }
  double stable_dt() const { return solver_.stable_dt(); }
  std::optional<NumericalFailure> step(double dt) { return solver_.step(dt); }
  // Probes do not shorten steps: a reading is taken at the end of the first step that reaches
  // its time, and stamped with that step's time, as a sampling gauge would.
  double next_event() const { return std::min(fire_times_.next(), cycle_ends_.next()); }

  void at_time(double t, RunObserver& obs) {
    while (fire_times_.due(t)) {
      solver_.fire_source(fire_[fired_++].x);
      settle_.disturb(t);
    }
    settle_.observe(t, solver_.kinetic_energy_solid());
    while (cycle_ends_.due(t)) {
      transported_at_cycle_end_.push_back(solver_.totals().transported * (1.0 / grid_.thickness));
    }
    bool read = false;
    while (probes_.due(t)) read = true;
    if (!probe_cells_.empty() && read) {
      const TwoFluidState& s = solver_.state();
      for (std::size_t k = 0; k < probe_cells_.size(); ++k) {
        const auto [i, j] = probe_cells_[k];
        ProbeReading& r = readings_[k];
        const double a1 = 1.0 - s.solid.alpha(i, j);
        r.p_gas = s.gas.p(i, j);
        r.T_gas = s.gas.p(i, j) * a1 / (s.gas.rho(i, j) * scene_.gas.R_j_per_kg_k);
        r.u_gas = s.gas.u(i, j);
        r.v_gas = s.gas.v(i, j);
        r.alpha_solid = s.solid.alpha(i, j);
        r.u_solid = s.solid.u(i, j);
        r.v_solid = s.solid.v(i, j);
      }
      obs.on_probes(t, readings_);
    }
  }

  // The layer has come to rest after the last firing (time.stop_when_settled ends the run here).
  bool settled_after_firings() const { return fired_ == fire_.size() && settle_.settled(); }

  Frame frame(double t, long step, double dt, bool last) {
    t_last_ = t;
    const TwoFluidState& s = solver_.state();
    alpha_gas_ = 1.0 - s.solid.alpha;
    rho_gas_ = s.gas.rho / alpha_gas_;
    T_gas_ = s.gas.p / (rho_gas_ * scene_.gas.R_j_per_kg_k);
    rho_solid_.setConstant(solver_.material().rho_grain);
    const double bottom = bottom_stress(solver_, sxx_, syy_, sxy_, t);
    const auto tot = solver_.totals();
    const double per_m = 1.0 / grid_.thickness;
    Frame f{t, step, dt, last, &grid_, {}, {}, std::nullopt};
    f.scalars = {{"t_s", t},
                 {"step", static_cast<double>(step)},
                 {"dt_s", dt},
                 {"mass_gas_kg", solver_.mass_gas()},
                 {"energy_gas_j", solver_.energy_gas()},
                 {"mass_gas_injected_kg", tot.mass_gas_injected},
                 {"mass_solid_kg", solver_.mass_solid()},
                 {"mass_solid_out_kg", tot.mass_solid_out},
                 {"x_cm_solid_m", solver_.x_cm_solid()},
                 {"transported_mass_kg_per_m", tot.transported * per_m},
                 {"transport_rate_kg_per_s_per_m", transport_rate(t, tot.transported * per_m)},
                 {"bottom_stress_pa", bottom},
                 {"kinetic_energy_solid_j_per_m", solver_.kinetic_energy_solid() * per_m},
                 {"settled", settle_.settled() ? 1.0 : 0.0},
                 {"steady_rate_kg_per_s_per_m", steady_rate()}};
    f.fields = {{"alpha_gas", &alpha_gas_},      {"rho_gas_kg_m3", &rho_gas_},
                {"u_gas_m_s", &s.gas.u},         {"v_gas_m_s", &s.gas.v},
                {"p_gas_pa", &s.gas.p},          {"T_gas_k", &T_gas_},
                {"alpha_solid", &s.solid.alpha}, {"rho_solid_kg_m3", &rho_solid_},
                {"u_solid_m_s", &s.solid.u},     {"v_solid_m_s", &s.solid.v},
                {"sigma_xx_pa", &sxx_},          {"sigma_yy_pa", &syy_},
                {"sigma_xy_pa", &sxy_},          {"T_solid_k", &s.solid.T}};
    if constexpr (std::is_same_v<Solver, ParticleSolver>) {
      const Particles& p = solver_.particles();
      const std::span<const double> omega = solver_.rotates() ? p.omega : std::span<const double>{};
      f.particles = ParticleColumns{p.id, p.x, p.y, p.u, p.v, p.mass, p.radius, omega};
    }
    return f;
  }

  // The layer at the end (call after the last frame): masses, transport, and how fast the solid
  // still moves over the cells holding grains.
  std::optional<LayerSummary> layer_summary() const {
    const TwoFluidState& s = solver_.state();
    const auto tot = solver_.totals();
    LayerSummary L;
    L.mass_initial_kg = mass_solid_initial_;
    L.mass_kg = solver_.mass_solid();
    L.lost_kg = tot.mass_solid_out;
    L.measured = fire_.size() >= 2;
    L.plane_x_m = plane_x_m_;
    L.transported_kg = tot.transported;
    L.transported_kg_per_m = tot.transported * (1.0 / grid_.thickness);  // as series.csv has it
    L.transport_rate_kg_per_s_per_m = transport_rate(t_last_, L.transported_kg_per_m);
    L.kinetic_energy_solid_j_per_m = solver_.kinetic_energy_solid() / grid_.thickness;
    L.kinetic_energy_solid_peak_j_per_m = settle_.peak() / grid_.thickness;
    L.settled = settle_.settled();
    L.settle_fraction = settle_.fraction();
    L.settle_hold_s = settle_.hold_s();
    L.cycles = scene_.sources.cycles;
    L.steady_rate_kg_per_s_per_m = steady_rate();
    L.steady_cycles = transported_at_cycle_end_.size() >= 2
                          ? static_cast<int>(transported_at_cycle_end_.size()) - 1
                          : 0;
    double weight = 0.0, weighted = 0.0;
    for (int j = 1; j <= grid_.ny; ++j) {
      for (int i = 1; i <= grid_.nx; ++i) {
        const double a = s.solid.alpha(i, j);
        if (!(a > LayerSummary::kMovingAlpha)) continue;
        const double speed = std::hypot(s.solid.u(i, j), s.solid.v(i, j));
        weight += a;
        weighted += a * speed;
        L.max_speed_m_s = std::max(L.max_speed_m_s, speed);
      }
    }
    L.mean_speed_m_s = weight > 0.0 ? weighted / weight : 0.0;
    L.moving = L.mean_speed_m_s > LayerSummary::kMovingSpeed_m_s;
    return L;
  }

 private:
  // Transported mass / delay: the mass a pulse pair moves per delay. It means that only once the
  // second source has fired (before, it is the first blast's push divided by a delay that has not
  // happened); empty until then, and without a pair.
  // In continuous operation the transported mass sums every cycle's: empty there (see steady_rate).
  std::optional<double> transport_rate(double t, double transported_kg_per_m) const {
    if (fire_.size() < 2 || !(scene_.sources.delay_s > 0.0) || !(t > fire_[1].t) ||
        scene_.sources.cycles > 1) {
      return std::nullopt;
    }
    return transported_kg_per_m / scene_.sources.delay_s;
  }
  // Continuous operation: the mass per second per metre of width across the plane between the
  // middle sources, averaged over the whole cycles after the first that have ended (empty before
  // the second has ended, and with one cycle).
  std::optional<double> steady_rate() const {
    const std::size_t k = transported_at_cycle_end_.size();
    if (k < 2) return std::nullopt;
    return (transported_at_cycle_end_[k - 1] - transported_at_cycle_end_[0]) /
           (static_cast<double>(k - 1) * period_);
  }

  struct Firing {
    double t, x;
  };
  const Scene& scene_;
  Grid grid_;
  Solver solver_;
  std::vector<Firing> fire_;
  std::size_t fired_ = 0;
  EventTimes fire_times_;
  EventTimes cycle_ends_;                         // continuous operation: the end of each cycle
  double period_ = 0.0;                           // s, one cycle of the firing sequence
  std::vector<double> transported_at_cycle_end_;  // kg/m
  EventTimes probes_;
  SettleWatch settle_;
  std::vector<std::pair<int, int>> probe_cells_;
  std::vector<ProbeReading> readings_;
  Field alpha_gas_, rho_gas_, T_gas_, rho_solid_, sxx_, syy_, sxy_;
  double mass_solid_initial_ = 0.0;
  double t_last_ = 0.0;  // time of the latest frame
  double plane_x_m_ = 0.0;
};

// The time loop every model shares: frames at t = 0, every output time and the end; model events
// (firings, probes) at their exact times; a numerical failure stops the run with the last good
// state as the final frame.
template <class Model>
RunSummary run_model(const Scene& scene, Model& model, RunObserver& observer) {
  EventTimes outputs(scene.time.output_every_s, scene.time.end_s);
  RunSummary sum;
  sum.cells = model.grid().cells();
  double t = 0.0, dt = 0.0;
  long step = 0;
  model.at_time(t, observer);
  observer.on_frame(model.frame(t, step, dt, false));
  while (t < scene.time.end_s) {
    if (scene.time.max_steps > 0 && step >= scene.time.max_steps) break;
    const double target = std::min(outputs.next(), model.next_event());
    double dt_try = model.stable_dt();
    // Land on the next event, and never leave a sliver of a step before it.
    const bool hit = t + dt_try >= target || target - (t + dt_try) < 1e-6 * dt_try;
    if (hit) dt_try = target - t;
    if (auto failure = model.step(dt_try)) {
      failure->t = t + dt_try;
      failure->step = step + 1;
      sum.ok = false;
      sum.failure = std::move(failure);
      break;
    }
    dt = dt_try;
    t = hit ? target : t + dt;
    ++step;
    observer.on_step(t, step, dt);
    model.at_time(t, observer);
    if (scene.time.stop_when_settled && model.settled_after_firings()) break;
    if (outputs.due(t) && t < scene.time.end_s) observer.on_frame(model.frame(t, step, dt, false));
  }
  sum.t = t;
  sum.steps = step;
  observer.on_frame(model.frame(t, step, dt, true));
  sum.layer = model.layer_summary();
  return sum;
}

}  // namespace

RunSummary run_scene(const Scene& scene, RunObserver& observer) {
  const auto start = std::chrono::steady_clock::now();
  RunSummary sum;
  switch (scene.model) {
    case Model::gas: {
      GasModel m(scene);
      sum = run_model(scene, m, observer);
      break;
    }
    case Model::continuum: {
      MixtureModel<TwoFluidSolver> m(scene);
      sum = run_model(scene, m, observer);
      break;
    }
    case Model::particles: {
      MixtureModel<ParticleSolver> m(scene);
      sum = run_model(scene, m, observer);
      break;
    }
    default:
      throw std::invalid_argument("model is not available in this build of pinblast");
  }
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sum;
}

}  // namespace pinblast
