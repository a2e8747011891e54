// A campaign's finished runs as the reduced model's training (or held-out) set.
#pragma once

#include <string>
#include <vector>

#include "reduced/fit.hpp"

namespace pinblast::reduced {

// Reads every done run of the campaign databases. Throws std::invalid_argument (exit 2) for a
// file that is not a campaign database of this schema, campaigns of different models or trays,
// runs read at different times, or no done run.
TrainingSet read_training_set(const std::vector<std::string>& databases);

// Whether two trays are the same (every field equal).
bool same_tray(const Tray& a, const Tray& b);

}  // namespace pinblast::reduced
