// The library entry point: a validated scene in, results out. The CLI, the tests and campaign
// runners all go through this one function.
#pragma once

#include <optional>

#include "sim/core/frame.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

// What a run with a layer (continuum, particles) did to it, from its last state: the answer a
// user asks for first. Masses are for the tray's width (domain.thickness_m), as series.csv's are.
struct LayerSummary {
  double mass_initial_kg = 0.0;       // the layer at t = 0
  double mass_kg = 0.0;               // in the domain at the end
  double lost_kg = 0.0;               // through the open boundaries (series.csv mass_solid_out_kg)
  bool measured = false;              // a measuring plane exists (two sources or more)
  double plane_x_m = 0.0;             // where (the cell face midway between the first two to fire)
  double transported_kg_per_m = 0.0;  // across the measuring plane (series.csv)
  double transported_kg = 0.0;        // the same for the tray's width
  // Transported mass / delay, once the second source has fired (empty before, or without a pair).
  std::optional<double> transport_rate_kg_per_s_per_m;
  // Settled transport (sim/core/settled.hpp): the solid's kinetic energy at the end and its peak,
  // per metre of width; settled: it has stayed at or below settle_fraction of the peak for
  // settle_hold_s since the last firing.
  double kinetic_energy_solid_j_per_m = 0.0;
  double kinetic_energy_solid_peak_j_per_m = 0.0;
  bool settled = false;
  double settle_fraction = 0.0;
  double settle_hold_s = 0.0;
  // Continuous operation (sources.cycles > 1): the transport rate across the plane between the
  // middle sources averaged over steady_cycles whole cycles after the first (empty before).
  int cycles = 1;
  std::optional<double> steady_rate_kg_per_s_per_m;
  int steady_cycles = 0;
  // Solid speed at the end over the cells holding grains (alpha_solid > kMovingAlpha): the
  // mass-weighted mean and the largest; the layer is still moving while the mean exceeds
  // kMovingSpeed_m_s.
  double mean_speed_m_s = 0.0;
  double max_speed_m_s = 0.0;
  bool moving = false;
  static constexpr double kMovingAlpha = 1e-3;
  static constexpr double kMovingSpeed_m_s = 1e-3;
};

struct RunSummary {
  bool ok = true;                           // false: stopped by a numerical failure
  std::optional<NumericalFailure> failure;  // set when !ok
  double t = 0.0;                           // time of the last good state
  long steps = 0;                           // accepted steps
  long cells = 0;
  double wall_s = 0.0;
  std::optional<LayerSummary> layer;  // models with a layer
};

// Runs the scene to its end time (or until a numerical failure), reporting frames to the observer.
// The scene must be valid (interfaces/scene validates); throws std::invalid_argument otherwise.
RunSummary run_scene(const Scene& scene, RunObserver& observer);

}  // namespace pinblast
