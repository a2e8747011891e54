// `pinblast calibrate` and `pinblast predict`: the commands behind the CLI. Each returns the exit
// code: 0 done, 1 I/O error, 2 bad input (nothing written).
#pragma once

#include <string>
#include <vector>

#include "sim/core/scene.hpp"

namespace pinblast::reduced {

int calibrate_command(const std::vector<std::string>& args);
int predict_command(const std::vector<std::string>& args);
int score_command(const std::vector<std::string>& args);
// `pinblast run` of a scene with model: reduced: the prediction with the default calibration,
// printed and written to OUT_DIR/summary.yaml.
int run_reduced_scene(const Scene& scene, const std::string& out_dir);

}  // namespace pinblast::reduced
