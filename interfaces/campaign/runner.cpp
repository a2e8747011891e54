#include "interfaces/campaign/runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace pinblast {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kPollInterval = std::chrono::milliseconds(20);

struct Child {
  RunTask task;
  pid_t pid = -1;
  fs::path dir;
  Clock::time_point started;
  Clock::time_point deadline;
};

std::optional<double> number(std::string_view s) {
  double x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size()) return std::nullopt;
  return x;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

void flatten(const YAML::Node& n, const std::string& path,
             std::vector<std::pair<std::string, std::optional<double>>>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, path + "." + kv.first.as<std::string>(), out);
  } else if (n.IsNull()) {
    out.emplace_back(path, std::nullopt);
  } else if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "false")
      out.emplace_back(path, s == "true" ? 1.0 : 0.0);
    else if (const auto x = number(s))
      out.emplace_back(path, x);
  }
}

// The last line starting "pinblast:" of the child's stderr: its one-line reason.
std::string reason(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("pinblast:", 0) == 0) last = line;
  return last;
}

// Forks `exe run SCENE --out DIR/out`, the child's output to DIR/stdout.txt and DIR/stderr.txt. The
// child has its own process group, so a Ctrl-C meant for the campaign does not fail its runs, and
// dies with the campaign (PR_SET_PDEATHSIG), so a killed campaign leaves no run writing behind it.
pid_t spawn(const std::string& exe, const fs::path& dir) {
  const std::string scene = (dir / "scene.yaml").string(), out = (dir / "out").string(),
                    out_log = (dir / "stdout.txt").string(),
                    err_log = (dir / "stderr.txt").string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);
  const int out_fd = ::open(out_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err_fd = ::open(err_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int null = ::open("/dev/null", O_RDONLY);
  if (out_fd < 0 || err_fd < 0 || null < 0) ::_exit(127);
  ::dup2(null, 0);
  ::dup2(out_fd, 1);
  ::dup2(err_fd, 2);
  const char* argv[] = {exe.c_str(), "run", scene.c_str(), "--out", out.c_str(), nullptr};
  ::execv(exe.c_str(), const_cast<char* const*>(argv));
  ::_exit(127);
}

RunResult result_of(const Child& c, int status, bool timed_out, double timeout_s) {
  RunResult r;
  r.run_id = c.task.run_id;
  r.wall_s = std::chrono::duration<double>(Clock::now() - c.started).count();
  if (timed_out) {
    r.exit_code = -SIGKILL;
    char buf[96];
    std::snprintf(buf, sizeof buf, "timed out: stopped after run_timeout_s = %g s", timeout_s);
    r.error = buf;
  } else if (WIFSIGNALED(status)) {
    r.exit_code = -WTERMSIG(status);
    r.error = std::string("crashed: ended by signal ") + std::to_string(WTERMSIG(status)) + " (" +
              ::strsignal(WTERMSIG(status)) + ")";
  } else {
    r.exit_code = WEXITSTATUS(status);
    r.done = r.exit_code == 0;
    if (!r.done) {
      r.error = reason(c.dir / "stderr.txt");
      // The run's folder is gone once its result is taken: do not point at it.
      if (const auto at = r.error.find(" written to "); at != std::string::npos) r.error.erase(at);
      if (r.error.empty()) r.error = "exit code " + std::to_string(r.exit_code);
    }
  }
  if (fs::exists(c.dir / "out" / "series.csv")) r.metrics = read_metrics((c.dir / "out").string());
  return r;
}

}  // namespace

std::vector<std::pair<std::string, std::optional<double>>> read_metrics(const std::string& dir) {
  std::vector<std::pair<std::string, std::optional<double>>> out;
  std::ifstream series(fs::path(dir) / "series.csv");
  std::string header, line, last;
  std::getline(series, header);
  while (std::getline(series, line))
    if (!line.empty()) last = line;
  const auto names = split(header), cells = split(last);
  for (std::size_t k = 0; k < names.size() && !last.empty(); ++k)
    out.emplace_back(names[k], k < cells.size() ? number(cells[k]) : std::nullopt);
  try {
    const YAML::Node summary = YAML::LoadFile((fs::path(dir) / "summary.yaml").string());
    if (summary.IsMap())
      for (const auto& kv : summary)
        flatten(kv.second, "summary." + kv.first.as<std::string>(), out);
  } catch (const YAML::Exception&) {
    // A run stopped before writing its summary: the series row is what there is.
  }
  return out;
}

void run_pool(const PoolOptions& options, const std::function<std::optional<RunTask>()>& next,
              const std::function<void(const std::string&)>& started,
              const std::function<void(const RunResult&)>& finished) {
  std::vector<Child> running;
  bool exhausted = false;
  while (true) {
    while (!exhausted && static_cast<int>(running.size()) < std::max(1, options.jobs)) {
      std::optional<RunTask> task = next();
      if (!task) {
        exhausted = true;
        break;
      }
      Child c;
      c.dir = fs::path(options.work_dir) / (task->run_id + "-" + std::to_string(::getpid()));
      fs::remove_all(c.dir);
      fs::create_directories(c.dir);
      { std::ofstream(c.dir / "scene.yaml", std::ios::binary) << task->scene_yaml; }
      c.task = std::move(*task);
      started(c.task.run_id);
      c.started = Clock::now();
      c.deadline = c.started + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(c.task.timeout_s));
      c.pid = spawn(options.exe, c.dir);
      if (c.pid < 0) {
        RunResult r;
        r.run_id = c.task.run_id;
        r.exit_code = -1;
        r.error = "could not start the run (fork failed)";
        finished(r);
        fs::remove_all(c.dir);
        continue;
      }
      running.push_back(std::move(c));
    }
    if (running.empty()) return;
    std::this_thread::sleep_for(kPollInterval);
    for (std::size_t k = 0; k < running.size();) {
      Child& c = running[k];
      int status = 0;
      pid_t got = ::waitpid(c.pid, &status, WNOHANG);
      const bool timed_out = got == 0 && Clock::now() > c.deadline;
      if (timed_out) {
        ::kill(c.pid, SIGKILL);
        got = ::waitpid(c.pid, &status, 0);
      }
      if (got == 0) {
        ++k;
        continue;
      }
      finished(result_of(c, status, timed_out, c.task.timeout_s));
      std::error_code ec;
      fs::remove_all(c.dir, ec);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
}

CampaignProgress::CampaignProgress(long total, long finished_before, std::FILE* stream)
    : CampaignProgress(total, finished_before, stream, Clock::now,
                       stream != nullptr && ::isatty(::fileno(stream)) == 1) {}

CampaignProgress::CampaignProgress(long total, long finished_before, std::FILE* stream, Now now,
                                   bool terminal)
    : total_(total),
      before_(finished_before),
      stream_(stream),
      enabled_(stream != nullptr && terminal),
      now_(std::move(now)),
      start_(now_()) {}

CampaignProgress::~CampaignProgress() { finish(); }

void CampaignProgress::on_finished(bool done) {
  (done ? done_now_ : failed_now_) += 1;
  if (!enabled_) return;
  const long now_count = done_now_ + failed_now_, finished = before_ + now_count;
  const double elapsed = std::chrono::duration<double>(now_() - start_).count();
  char eta[32] = "--";
  if (finished >= total_)
    std::snprintf(eta, sizeof eta, "0 s");
  else if (now_count > 0)
    std::snprintf(
        eta, sizeof eta, "%.0f s",
        elapsed * static_cast<double>(total_ - finished) / static_cast<double>(now_count));
  char line[128];
  const int n = std::snprintf(
      line, sizeof line, "runs %ld/%ld (%5.1f %%), %ld failed  ETA %s", finished, total_,
      total_ > 0 ? 100.0 * static_cast<double>(finished) / total_ : 100.0, failed_now_, eta);
  const int len = std::clamp(n, 0, static_cast<int>(sizeof line) - 1);
  std::fprintf(stream_, "\r%s%*s", line, std::max(0, width_ - len), "");
  std::fflush(stream_);
  width_ = std::max(width_, len);
}

void CampaignProgress::finish() {
  if (enabled_ && width_ > 0) {
    std::fprintf(stream_, "\r%*s\r", width_, "");
    std::fflush(stream_);
  }
  enabled_ = false;
}

}  // namespace pinblast
