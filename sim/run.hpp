// The library entry point: a validated scene in, results out. The CLI, the tests and campaign
// runners all go through this one function.
#pragma once

#include <optional>

#include "sim/core/frame.hpp"
#include "sim/core/scene.hpp"

namespace pinblast {

struct RunSummary {
  bool ok = true;                           // false: stopped by a numerical failure
  std::optional<NumericalFailure> failure;  // set when !ok
  double t = 0.0;                           // time of the last good state
  long steps = 0;                           // accepted steps
  long cells = 0;
  double wall_s = 0.0;
};

// Runs the scene to its end time (or until a numerical failure), reporting frames to the observer.
// The scene must be valid (interfaces/scene validates); throws std::invalid_argument otherwise.
RunSummary run_scene(const Scene& scene, RunObserver& observer);

}  // namespace pinblast
