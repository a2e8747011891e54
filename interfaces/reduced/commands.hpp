// `pinblast calibrate` and `pinblast predict`: the commands behind the CLI. Each returns the exit
// code: 0 done, 1 I/O error, 2 bad input (nothing written).
#pragma once

#include <string>
#include <vector>

namespace pinblast::reduced {

int calibrate_command(const std::vector<std::string>& args);
int predict_command(const std::vector<std::string>& args);

}  // namespace pinblast::reduced
