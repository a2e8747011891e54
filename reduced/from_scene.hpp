// A scene as the reduced model's inputs: its tray (fixed) and its operating point.
#pragma once

#include "reduced/predictor.hpp"
#include "sim/core/scene.hpp"

namespace pinblast::reduced {

Tray tray_of(const Scene& scene);
// Throws std::invalid_argument for more sources than the model holds.
Operating operating_of(const Scene& scene);
// The read time a scene asks for: 0 (settled) for time.stop_when_settled, else the time after
// its last firing at which it ends.
double read_after_last_firing(const Scene& scene);

}  // namespace pinblast::reduced
