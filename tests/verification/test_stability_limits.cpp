// Clean failure as a property of each full method (docs/stability.md): the real pinblast binary,
// on a point of the stability map (40 x 25, the map's end time), finishes at the method's measured
// largest stable Courant number and, well past it, ends with exit 3 and the one-line diagnosis
// (time, step, cell, field, value); it never hangs (a deadline kills it), never crashes, and no
// file it writes holds nan or inf.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/temp_dir_test.hpp"

namespace fs = std::filesystem;

namespace {

// A method on the map's coarsest grid, with its limits as docs/stability.md records them
// (tools/stability_map.py, the Courant x grid slice at 40 x 25).
struct Method {
  const char* scene;      // under scenes/
  const char* sets;       // the map's --set keys of this method
  double largest_stable;  // the largest Courant number that finished, below the first failure
  double well_past;       // about twice that: fails within a few steps
};

constexpr int kNx = 40, kNy = 25;
const Method kGas{"blast2d.yaml", "--set time.end_s=2.5e-3 --set time.output_every_s=5e-4", 0.8,
                  1.5};
const Method kContinuum{
    "paper-fig2.yaml", "--set model=continuum --set time.end_s=0.04 --set time.output_every_s=0.01",
    0.5, 1.0};
const Method kParticles{
    "paper-fig2.yaml", "--set model=particles --set time.end_s=0.04 --set time.output_every_s=0.01",
    0.5, 1.0};

// A run that takes longer than this has hung (they take under a second; the sanitizer build
// up to about 3 s).
constexpr int kDeadline_s = 300;

struct Result {
  int code = -1;  // the exit code; -1: killed by a signal
  bool hung = false;
  std::string err;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result run_at(const Method& m, double courant, const fs::path& out, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  std::ostringstream cmd;
  cmd << "timeout -k 5 " << kDeadline_s << " " << PINBLAST_CLI << " run " << PINBLAST_SOURCE_DIR
      << "/scenes/" << m.scene << " " << m.sets << " --set grid.nx=" << kNx
      << " --set grid.ny=" << kNy << " --set time.courant=" << courant << " --out " << out.string()
      << " > /dev/null 2> " << err.string();
  const int status = std::system(cmd.str().c_str());
  Result r;
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  r.hung = r.code == 124 || r.code == 137;  // timeout's exit codes: TERM sent, KILL sent
  r.err = read_text(err);
  return r;
}

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Every "nan" or "inf" token (any case, not part of a longer word such as "info") in every file
// under dir, as "file: token".
std::vector<std::string> nonfinite_tokens(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::string text = read_text(e.path());
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const char* token : {"nan", "inf"}) {
      for (std::size_t at = text.find(token); at != std::string::npos;
           at = text.find(token, at + 1)) {
        const bool starts = at == 0 || !word_char(text[at - 1]);
        const std::size_t end = at + 3;
        const bool ends =
            end == text.size() || !word_char(text[end]) || text.compare(end, 5, "inity") == 0;
        if (starts && ends) found.push_back(fs::relative(e.path(), dir).string() + ": " + token);
      }
    }
  }
  return found;
}

class StabilityLimit : public pinblast::testing::TempDirTest {
 protected:
  StabilityLimit() : TempDirTest("pinblast_stability_") {}

  void finishes_at_its_largest_stable_courant_number(const Method& m) {
    const fs::path out = dir_ / "out";
    const Result r = run_at(m, m.largest_stable, out, dir_);
    ASSERT_FALSE(r.hung) << "no end within " << kDeadline_s << " s";
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("numerical failure"), std::string::npos) << r.err;
    const std::string summary = read_text(out / "summary.yaml");
    EXPECT_NE(summary.find("\nok: true\n"), std::string::npos) << summary;
    EXPECT_TRUE(fs::exists(out / "final.csv"));
    EXPECT_TRUE(fs::exists(out / "fields" / "run.pvd"));
    EXPECT_EQ(nonfinite_tokens(out), std::vector<std::string>{});
  }

  void fails_cleanly_past_its_stable_courant_number(const Method& m) {
    const fs::path out = dir_ / "out";
    const Result r = run_at(m, m.well_past, out, dir_);
    ASSERT_FALSE(r.hung) << "no end within " << kDeadline_s << " s";
    ASSERT_EQ(r.code, 3) << r.err;
    // One line, and only one, says what failed where.
    std::vector<std::string> lines;
    std::istringstream in(r.err);
    for (std::string line; std::getline(in, line);)
      if (line.find("numerical failure") != std::string::npos) lines.push_back(line);
    ASSERT_EQ(lines.size(), 1u) << r.err;
    const std::regex diagnosis(
        R"(pinblast: numerical failure at t = (\S+) s, step (\d+), cell \((\d+), (\d+)\): )"
        R"((\w+) = (\S+); last good state \(t = (\S+) s\) written to (.+))");
    std::smatch d;
    ASSERT_TRUE(std::regex_match(lines[0], d, diagnosis)) << lines[0];
    const double t = std::stod(d[1]), t_good = std::stod(d[7]), value = std::stod(d[6]);
    const long step = std::stol(d[2]);
    const int i = std::stoi(d[3]), j = std::stoi(d[4]);
    EXPECT_GT(t, 0.0);
    EXPECT_LT(t_good, t);
    EXPECT_GE(step, 1);
    EXPECT_LT(i, kNx);
    EXPECT_LT(j, kNy);
    EXPECT_FALSE(d[5].str().empty());
    EXPECT_TRUE(std::isfinite(value)) << "the value a diagnosis reports is the bad one, finite";
    EXPECT_EQ(d[8].str(), out.string());
    // The summary says the same, and the last good state is there to look at.
    const std::string summary = read_text(out / "summary.yaml");
    EXPECT_NE(summary.find("\nok: false\n"), std::string::npos) << summary;
    EXPECT_NE(summary.find("step: " + d[2].str() + ", i: " + d[3].str() + ", j: " + d[4].str() +
                           ", field: " + d[5].str()),
              std::string::npos)
        << summary;
    EXPECT_TRUE(fs::exists(out / "final.csv"));
    EXPECT_EQ(nonfinite_tokens(out), std::vector<std::string>{});
  }
};

}  // namespace

TEST_F(StabilityLimit, gas_runs_at_its_largest_stable_courant_number) {
  finishes_at_its_largest_stable_courant_number(kGas);
}

TEST_F(StabilityLimit, gas_past_its_stable_courant_number_fails_cleanly_with_exit_3) {
  fails_cleanly_past_its_stable_courant_number(kGas);
}

TEST_F(StabilityLimit, continuum_runs_at_its_largest_stable_courant_number) {
  finishes_at_its_largest_stable_courant_number(kContinuum);
}

TEST_F(StabilityLimit, continuum_past_its_stable_courant_number_fails_cleanly_with_exit_3) {
  fails_cleanly_past_its_stable_courant_number(kContinuum);
}

TEST_F(StabilityLimit, particles_run_at_their_largest_stable_courant_number) {
  finishes_at_its_largest_stable_courant_number(kParticles);
}

TEST_F(StabilityLimit, particles_past_their_stable_courant_number_fail_cleanly_with_exit_3) {
  fails_cleanly_past_its_stable_courant_number(kParticles);
}

// The check itself: it finds what it looks for and nothing else.
TEST_F(StabilityLimit, nonfinite_tokens_are_found_and_words_holding_them_are_not) {
  write("a.csv", "x,y\n1,-nan\n");
  write("b.vtr", "0 1 Inf 2\n");
  write("c.yaml", "info: inflow, nanometre, finance\n");
  fs::create_directories(dir_ / "sub");
  std::ofstream(dir_ / "sub" / "d.csv") << "-infinity";
  EXPECT_EQ(nonfinite_tokens(dir_).size(), 3u);
}
