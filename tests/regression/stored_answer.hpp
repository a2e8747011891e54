// The regression tier's stored answers (tests/regression/answers/NAME.txt): a list of named
// values, compared with this build's to 1e-12 of each group's scale (the largest stored magnitude
// of the group), or, with PINBLAST_REFRESH_ANSWERS=1 in the environment, stored anew.
//
// Tolerance: this build reproduces the answers bit for bit (native and portable builds are
// bit-identical); the margin admits a compiler that rounds a few operations differently, whose
// last-bit differences a few hundred steps grow by far less than 1e4, while any change to the
// method moves results by 1e-8 or more.
//
// Refresh, after a change meant to alter results or a renamed quantity (review the diff):
//   cmake --build build --target refresh-regression
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace pinblast::regression {

namespace fs = std::filesystem;

inline const fs::path kAnswers = fs::path(PINBLAST_SOURCE_DIR) / "tests" / "regression" / "answers";

// A quantity of the answer: "scalar mass_gas", "mean rho_gas", "cell rho_gas 40 0".
struct Entry {
  std::string group;  // entries of a group share one scale
  std::string key;
  double value = 0.0;
};

// The file's head: "# Stored answer of the regression tier " + `source` (its lines after the
// first start with "# "), then the refresh command and one "key = value" line per entry.
inline void write_answer(const fs::path& path, const std::string& source,
                         const std::vector<Entry>& entries) {
  std::ofstream out(path);
  out << "# Stored answer of the regression tier " << source
      << "\n# Refresh: cmake --build build --target refresh-regression\n";
  char value[32];
  for (const Entry& e : entries) {
    std::snprintf(value, sizeof value, "%.17g", e.value);
    out << e.key << " = " << value << "\n";
  }
}

inline std::map<std::string, double> read_answer(const fs::path& path) {
  std::map<std::string, double> stored;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find(" = ");
    if (line.empty() || line[0] == '#' || eq == std::string::npos) continue;
    stored[line.substr(0, eq)] = std::strtod(line.c_str() + eq + 3, nullptr);
  }
  return stored;
}

// Compares `entries` with answers/NAME.txt, or stores them there (PINBLAST_REFRESH_ANSWERS=1)
// with the head `source` (write_answer).
inline void expect_stored_answer(const std::string& name, const std::string& source,
                                 const std::vector<Entry>& entries) {
  ASSERT_FALSE(entries.empty());
  const fs::path path = kAnswers / (name + ".txt");
  const char* refresh = std::getenv("PINBLAST_REFRESH_ANSWERS");
  if (refresh != nullptr && std::string(refresh) == "1") {
    write_answer(path, source, entries);
    std::printf("[regression] %s: %zu values stored in %s\n", name.c_str(), entries.size(),
                path.string().c_str());
    return;
  }
  const std::map<std::string, double> stored = read_answer(path);
  ASSERT_FALSE(stored.empty()) << "no stored answer in " << path
                               << " (cmake --build build --target refresh-regression)";
  std::map<std::string, double> scale;
  for (const Entry& e : entries) {
    const auto s = stored.find(e.key);
    if (s != stored.end()) scale[e.group] = std::max(scale[e.group], std::abs(s->second));
  }
  double worst = 0.0;  // the largest difference relative to its scale
  std::string worst_key;
  long missing = 0;
  for (const Entry& e : entries) {
    const auto s = stored.find(e.key);
    if (s == stored.end()) {
      ++missing;
      ADD_FAILURE() << "'" << e.key << "' is not in the stored answer";
      continue;
    }
    const double tolerance = 1e-12 * scale[e.group];
    const double diff = std::abs(e.value - s->second);
    const double relative = scale[e.group] > 0 ? diff / scale[e.group] : diff;
    if (!(relative <= worst)) {
      worst = relative;
      worst_key = e.key;
    }
    EXPECT_LE(diff, tolerance) << e.key << ": " << e.value << " against the stored " << s->second;
  }
  EXPECT_EQ(stored.size(), entries.size() - static_cast<std::size_t>(missing))
      << "the stored answer has quantities this build no longer gives";
  std::printf("[regression] %s: %zu values, largest difference %.3e of its scale%s%s\n",
              name.c_str(), entries.size(), worst, worst_key.empty() ? "" : " at ",
              worst_key.c_str());
}

}  // namespace pinblast::regression
