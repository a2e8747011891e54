// 200 random valid small scenes (seeded, so every run of the test draws the same ones), a third
// each of the gas, continuum and particle models, each run by the real `pinblast run` binary:
// each must finish (exit 0) or end in a clean numerical failure (exit 3); never a signal, a hang,
// an I/O or internal error (1), or a refusal (2) of a scene the loader has accepted. A finished
// run writes no nan or inf into any of its files.
//
// The draws span the schema's ranges where a small scene can take them: grids of 6 to 24 cells a
// side, end times of 2 to 20 ms (at most 3000 steps), Courant numbers 0.05 to 1.5 (past the
// methods' stability limits: those runs must fail cleanly), source pressures 0.12 to 5 MPa and
// energies 1 to 200 J, porosities 0.2 to 0.6, layers up to two thirds of the tray's height, and
// any side a wall or open. A draw the loader refuses (a charge's footprint too wide for the tray,
// say) is drawn again: only valid scenes are run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "interfaces/scene/scene_yaml.hpp"
#include "tests/temp_dir_test.hpp"

namespace pinblast {
namespace {

namespace fs = std::filesystem;

constexpr int kScenes = 200;
constexpr std::uint64_t kSeed = 15;
constexpr auto kHang = std::chrono::seconds(60);

// splitmix64: the same numbers from every standard library (std::uniform_real_distribution's are
// not specified).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : state_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  // Evenly in the logarithm: pressures, energies, Courant numbers across decades.
  double log_uniform(double lo, double hi) { return lo * std::pow(hi / lo, unit()); }
  int integer(int lo, int hi) { return lo + static_cast<int>(unit() * (hi - lo + 1)); }
  bool coin() { return unit() < 0.5; }

 private:
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

const char* side(Draw& d) { return d.coin() ? "wall" : "outflow"; }

// One draw of a scene of `model` as YAML text.
std::string draw_scene(Draw& d, const std::string& model) {
  const bool gas = model == "gas";
  const double length = d.uniform(0.2, 1.0), height = d.uniform(0.1, 0.5);
  const double end = d.log_uniform(0.002, 0.02);
  std::ostringstream y;
  y << "model: " << model << "\n"
    << "domain: {length_m: " << num(length) << ", height_m: " << num(height)
    << ", thickness_m: 0.02}\n"
    << "grid: {nx: " << d.integer(6, 24) << ", ny: " << d.integer(6, 24) << "}\n"
    << "time: {end_s: " << num(end) << ", courant: " << num(d.log_uniform(0.05, 1.5))
    << ", output_every_s: " << num(end / d.integer(1, 4)) << ", max_steps: 3000}\n"
    << "boundaries: {left: " << side(d) << ", right: " << side(d) << ", bottom: " << side(d)
    << ", top: " << side(d) << "}\n"
    << "initial:\n"
    << "  gas: {T_k: " << num(d.uniform(250, 400)) << ", p_pa: " << num(d.uniform(5e4, 2e5))
    << ", u_m_s: " << num(d.coin() ? 0.0 : d.uniform(-20, 20)) << "}\n";
  const int regions = d.integer(0, 2);
  if (regions > 0) y << "  regions:\n";
  for (int k = 0; k < regions; ++k) {
    const double x0 = d.uniform(0, 0.8 * length), y0 = d.uniform(0, 0.8 * height);
    y << "    - {box_m: [" << num(x0) << ", " << num(y0) << ", "
      << num(x0 + d.uniform(0.05, 0.2) * length) << ", " << num(y0 + d.uniform(0.05, 0.2) * height)
      << "], gas: {p_pa: " << num(d.log_uniform(1e4, 1e6)) << ", T_k: "
      << num(d.uniform(250, 600)) << ", u_m_s: " << num(d.uniform(-50, 50))
      << ", v_m_s: " << num(d.uniform(-50, 50)) << "}}\n";
  }
  y << "output: {fields: " << (d.coin() ? "true" : "false") << "}\n";
  if (gas) return y.str();
  const double layer = d.uniform(0.1, 0.66) * height;
  y << "layer: {height_m: " << num(layer) << ", porosity: " << num(d.uniform(0.2, 0.6))
    << ", grain_diameter_m: " << num(d.log_uniform(3e-4, 3e-3))
    << ", grain_density_kg_m3: " << num(d.uniform(1000, 3000)) << "}\n";
  const int sources = d.integer(1, 3);
  y << "sources: {x_m: [";
  for (int k = 0; k < sources; ++k)
    y << (k ? ", " : "") << num(length * (k + 1 + d.uniform(-0.3, 0.3)) / (sources + 1));
  y << "], pressure_pa: " << num(d.log_uniform(1.2e5, 5e6))
    << ", energy_j: " << num(d.log_uniform(1, 200)) << ", delay_s: " << num(d.uniform(0, 0.01))
    << ", order: " << (d.coin() ? "forward" : "reverse") << "}\n"
    << "physics: {added_mass: " << (d.coin() ? "true" : "false")
    << ", heat_exchange: " << (d.coin() ? "true" : "false") << "}\n";
  return y.str();
}

// A valid scene: draws until the loader accepts one; `refused` counts the others.
std::string valid_scene(Draw& d, const std::string& model, int& refused) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string text = draw_scene(d, model);
    try {
      parse_scene(text, "random.yaml");
      return text;
    } catch (const SceneError&) {
      ++refused;
    }
  }
  ADD_FAILURE() << "no valid " << model << " scene in 100 draws";
  return {};
}

struct Outcome {
  bool exited = false;
  int code = -1;    // the exit code, when exited
  int signal = 0;   // the signal that ended it, otherwise
  bool hung = false;
};

// `pinblast run SCENE --out OUT`, its output and errors to LOG; killed past kHang.
Outcome run_pinblast(const fs::path& scene, const fs::path& out, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(log.c_str(), "w", stdout) || ::dup2(::fileno(stdout), 2) < 0) ::_exit(127);
    ::execl(PINBLAST_CLI, PINBLAST_CLI, "run", scene.c_str(), "--out", out.c_str(), nullptr);
    ::_exit(127);
  }
  Outcome o;
  const auto deadline = std::chrono::steady_clock::now() + kHang;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      o.hung = true;
      return o;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  o.exited = WIFEXITED(status);
  if (o.exited) o.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  return o;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first word of a file that spells a non-finite number ("nan", "-inf", ".nan", "infinity";
// any case), as printf and YAML write them; empty if none.
std::string non_finite_word(const std::string& text) {
  std::string word;
  const auto judge = [&]() -> bool {
    std::string w = word;
    word.clear();
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return std::tolower(c); });
    while (!w.empty() && (w[0] == '-' || w[0] == '+' || w[0] == '.')) w.erase(0, 1);
    return w == "nan" || w == "inf" || w == "infinity";
  };
  for (const char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' ||
        c == '_') {
      word += c;
    } else if (!word.empty()) {
      const std::string seen = word;
      if (judge()) return seen;
    }
  }
  const std::string seen = word;
  return judge() ? seen : std::string();
}

class RandomScenes : public testing::TempDirTest {
 protected:
  RandomScenes() : TempDirTest("pinblast_random_scenes_") {}
};

TEST_F(RandomScenes, random_valid_small_scenes_finish_or_fail_cleanly) {
  const char* models[] = {"gas", "continuum", "particles"};
  Draw d(kSeed);
  int refused = 0, finished = 0, failed = 0;
  int by_model[3][2] = {};
  for (int k = 0; k < kScenes; ++k) {
    const std::string model = models[k % 3];
    const std::string text = valid_scene(d, model, refused);
    const std::string name = "scene" + std::to_string(k);
    const fs::path scene = write(name + ".yaml", text);
    const fs::path out = dir_ / name, log = dir_ / (name + ".log");
    const Outcome o = run_pinblast(scene, out, log);
    const auto context = [&] {
      return "scene " + std::to_string(k) + ":\n" + text + "output:\n" + slurp(log);
    };
    ASSERT_FALSE(o.hung) << "no end within 60 s, " << context();
    ASSERT_TRUE(o.exited) << "ended by signal " << o.signal << ", " << context();
    ASSERT_TRUE(o.code == 0 || o.code == 3) << "exit " << o.code << ", " << context();
    if (o.code == 3) {
      ++failed;
      ++by_model[k % 3][1];
      EXPECT_NE(slurp(log).find("numerical failure at t ="), std::string::npos) << context();
    } else {
      ++finished;
      ++by_model[k % 3][0];
      for (const auto& f : fs::recursive_directory_iterator(out)) {
        if (!f.is_regular_file()) continue;
        const std::string bad = non_finite_word(slurp(f.path()));
        EXPECT_TRUE(bad.empty()) << f.path().filename() << " holds '" << bad << "', "
                                 << context();
      }
    }
    fs::remove_all(out);
  }
  std::printf("[random scenes] %d scenes (seed %llu): %d finished, %d failed cleanly (exit 3); "
              "%d draws refused by the loader and drawn again\n",
              kScenes, static_cast<unsigned long long>(kSeed), finished, failed, refused);
  for (int m = 0; m < 3; ++m)
    std::printf("[random scenes] %-9s finished %d, failed cleanly %d\n", models[m],
                by_model[m][0], by_model[m][1]);
}

}  // namespace
}  // namespace pinblast
