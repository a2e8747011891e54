// What the hil tests share: a copy of scenes/hil.yaml of the test's own, the pinblast command run
// or started as a child process, and polling with a deadline.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace pinblast::test {

inline const std::string kSource = PINBLAST_SOURCE_DIR;

// scenes/hil.yaml with its paths made absolute, a partition of the test's own and `replace`
// applied (pairs of exact text and its replacement), written as DIR/hil.yaml into a fresh
// DIR = /tmp/pinblast_hil_PID_NAME, which is returned.
inline std::string config(const std::string& name,
                          const std::vector<std::pair<std::string, std::string>>& replace = {}) {
  std::ifstream in(kSource + "/scenes/hil.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto sub = [&](const std::string& a, const std::string& b) {
    const std::size_t at = text.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    text.replace(at, a.size(), b);
  };
  sub("tray_scene: paper-fig2.yaml", "tray_scene: " + kSource + "/scenes/paper-fig2.yaml");
  sub("calibration: ../reduced", "calibration: " + kSource + "/reduced");  // the controller's
  sub("calibration: ../reduced", "calibration: " + kSource + "/reduced");  // the plant's
  sub("partition: pinblast_hil", "partition: hil_test_" + std::to_string(::getpid()) + "_" + name);
  for (const auto& [a, b] : replace) sub(a, b);
  const std::string dir = "/tmp/pinblast_hil_" + std::to_string(::getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/hil.yaml") << text;
  return dir;
}

// Runs a shell command, echoes and returns its output (stdout and stderr), its exit code in
// *status.
inline std::string run(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = ::pclose(p);
  if (status) *status = WEXITSTATUS(st);
  std::printf("%s", out.c_str());
  return out;
}

// `pinblast hil DIR/hil.yaml --out DIR/out OPTIONS`, its output returned.
inline std::string hil(const std::string& dir, const std::string& options) {
  return run(std::string(PINBLAST_CLI) + " hil " + dir + "/hil.yaml --out " + dir + "/out " +
             options);
}

// A row of DIR/out/loop.csv.
struct Row {
  double t, target, delay, pressure, predicted, measured;
  int safe, fallback;
};
inline std::vector<Row> rows(const std::string& dir) {
  std::ifstream in(dir + "/out/loop.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Row> r;
  while (std::getline(in, line)) {
    Row x{};
    std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%d,%d", &x.t, &x.target, &x.delay,
                &x.pressure, &x.predicted, &x.measured, &x.safe, &x.fallback);
    r.push_back(x);
  }
  return r;
}

// The first row from which the measured rate, as the mean of each three consecutive rows, stays
// within `band` of the target (the measurement in row k is of the plan of row k-1). One pulse
// pair alone varies by 2-3 % at a fixed plan on the particle-calibrated plant (the valves' 0.2 ms
// timing jitter on its steep flank, and the 1 % sensor noise: docs/hil.md), so a single pair
// cannot be held to 5 %; inside_from counts the single pairs inside the band after that row.
inline bool inside(const Row& x, double band) {
  return std::fabs(x.measured - x.target) <= band * x.target;
}
inline std::size_t settled_from(const std::vector<Row>& r, double band) {
  std::size_t settled = r.size();
  for (std::size_t k = r.size(); k-- > 2;) {
    const Row mean{0, r[k].target, 0, 0, 0, (r[k].measured + r[k - 1].measured + r[k - 2].measured) / 3.0, 0, 0};
    if (!inside(mean, band)) break;
    settled = k;
  }
  return settled;
}
inline std::size_t inside_from(const std::vector<Row>& r, std::size_t from, double band) {
  std::size_t n = 0;
  for (std::size_t k = from; k < r.size(); ++k) n += inside(r[k], band);
  return n;
}

// `pinblast COMMAND CONFIG` as a child process, ended (SIGTERM) and reaped with this object.
class Child {
 public:
  Child(const char* command, const std::string& config) : pid_(::fork()) {
    if (pid_ == 0) {
      ::execl(PINBLAST_CLI, PINBLAST_CLI, command, config.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }
  bool started() const { return pid_ > 0; }
  bool running() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }

 private:
  pid_t pid_;
};

inline std::chrono::steady_clock::time_point after(double seconds) {
  return std::chrono::steady_clock::now() +
         std::chrono::microseconds(static_cast<long long>(seconds * 1e6));
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Polls `done` every 2 ms until it holds (true) or `seconds` have passed (false).
template <class Done>
bool wait_for(double seconds, Done done) {
  for (const auto until = after(seconds); !done();) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace pinblast::test
