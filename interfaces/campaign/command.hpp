// `pinblast campaign DESIGN.yaml --db FILE.sqlite [--jobs N]`: the command behind the CLI.
#pragma once

#include <string>
#include <vector>

namespace pinblast {

// Returns the exit code: 0 every run recorded (done or failed), 1 I/O error, 2 bad input (design,
// option, a database of another schema version or design).
int campaign_command(const std::vector<std::string>& args);

}  // namespace pinblast
