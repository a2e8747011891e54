#include "interfaces/campaign/command.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "interfaces/campaign/design.hpp"
#include "interfaces/campaign/mpi.hpp"
#include "interfaces/campaign/runner.hpp"
#include "interfaces/campaign/store.hpp"
#include "interfaces/scene/scene_yaml.hpp"

#ifndef PINBLAST_CODE_VERSION
#define PINBLAST_CODE_VERSION "unknown"
#endif

namespace fs = std::filesystem;

namespace pinblast {

namespace {

constexpr int kExitIo = 1;
constexpr int kExitBadInput = 2;

int usage_error(const std::string& what) {
  std::cerr << "pinblast: " << what << "\n(see pinblast --help)\n";
  return kExitBadInput;
}

struct Options {
  std::string design;
  std::string db;
  int jobs = 0;  // 0: the core count
};

// Returns 0 or the exit code of a usage error.
int parse_options(const std::vector<std::string>& args, Options& o) {
  for (std::size_t k = 0; k < args.size(); ++k) {
    std::string a = args[k], value;
    const auto eq = a.find('=');
    const bool inline_value = a.rfind("--", 0) == 0 && eq != std::string::npos;
    if (inline_value) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
    }
    if (a == "--db" || a == "--jobs") {
      if (!inline_value) {
        if (k + 1 >= args.size()) return usage_error(a + " needs a value");
        value = args[++k];
      }
      if (a == "--db") {
        o.db = value;
      } else {
        const auto r = std::from_chars(value.data(), value.data() + value.size(), o.jobs);
        if (r.ec != std::errc{} || r.ptr != value.data() + value.size() || o.jobs < 1 ||
            o.jobs > 1024)
          return usage_error("--jobs must be an integer in [1, 1024] (got '" + value + "')");
      }
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option '" + args[k] + "'");
    } else if (o.design.empty()) {
      o.design = a;
    } else {
      return usage_error("one design file only (got '" + o.design + "' and '" + a + "')");
    }
  }
  if (o.design.empty()) return usage_error("campaign needs a DESIGN file");
  if (o.db.empty()) return usage_error("campaign needs --db FILE.sqlite");
  return 0;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The folder the runs write into, DB.runs/, held under an exclusive lock: one campaign at a time
// per database, since a second one would run the same runs twice. Removed when released.
class WorkDir {
 public:
  explicit WorkDir(std::string path) : path_(std::move(path)) {
    std::error_code ec;
    fs::create_directories(path_, ec);
    fd_ = ::open((path_ + "/lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    locked_ = fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) == 0;
  }
  ~WorkDir() {
    if (fd_ < 0) return;
    std::error_code ec;
    if (locked_) fs::remove_all(path_, ec);
    ::close(fd_);
  }
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;
  bool opened() const { return fd_ >= 0; }
  bool locked() const { return locked_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  bool locked_ = false;
};

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "/proc/self/exe" : p.string();
}

// Rank 0 (or the only process): validates, opens the database, runs or hands out the runs and
// records them. `dispatched` tells whether the workers, if any, have been released.
int coordinate(const Options& o, const MpiSession& mpi, bool& dispatched) {
  CampaignDesign design;
  std::vector<CampaignPoint> points;
  try {
    design = load_design(o.design);
    points = resolve_points(design);
  } catch (const SceneError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }

  const WorkDir work(o.db + ".runs");
  if (!work.opened()) {
    std::cerr << "pinblast: " << work.path() << ": cannot create the work folder\n";
    return kExitIo;
  }
  if (!work.locked()) {
    std::cerr << "pinblast: --db " << o.db << ": another campaign is running on it\n";
    return kExitBadInput;
  }

  const CampaignInfo info{campaign_hash(points), o.design, read_text(o.design),
                          PINBLAST_CODE_VERSION};
  try {
    CampaignStore store(o.db, info, points);
    std::map<std::string, const CampaignPoint*> by_id;
    for (const CampaignPoint& p : points) by_id[p.run_id] = &p;
    const std::vector<std::string> todo = store.pending();
    const long total = static_cast<long>(points.size());
    if (mpi.size() > 1)
      std::printf(
          "pinblast: campaign %s: %ld runs, %zu to run on %d ranks of %d jobs (database %s)\n",
          o.design.c_str(), total, todo.size(), mpi.size() - 1, o.jobs, o.db.c_str());
    else
      std::printf("pinblast: campaign %s: %ld runs, %zu to run on %d jobs (database %s)\n",
                  o.design.c_str(), total, todo.size(), o.jobs, o.db.c_str());
    std::fflush(stdout);

    CampaignProgress progress(total, total - static_cast<long>(todo.size()), stderr);
    std::size_t next = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const auto take = [&]() -> std::optional<RunTask> {
      if (next >= todo.size()) return std::nullopt;
      const std::string& id = todo[next++];
      return RunTask{id, by_id.at(id)->scene_yaml, design.run_timeout_s};
    };
    const auto started = [&](const std::string& id) { store.mark_running(id); };
    const auto finished = [&](const RunResult& r) {
      store.finish(r);
      progress.on_finished(r.done);
      if (!r.done) {
        progress.finish();
        std::string params;
        for (const auto& [k, v] : by_id.at(r.run_id)->parameters)
          params += (params.empty() ? "" : ", ") + k + "=" + v;
        std::fprintf(stderr, "pinblast: run %s (%s) failed: %s\n", r.run_id.c_str(), params.c_str(),
                     r.error.c_str());
      }
    };
    dispatched = true;
    if (mpi.size() > 1)
      mpi_coordinate(mpi, take, started, finished);
    else
      run_pool({self_exe(), work.path(), o.jobs}, take, started, finished);
    progress.finish();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "pinblast: campaign done: %ld done, %ld failed of %ld runs (%zu run now, in %.3g s)\n",
        store.count("done"), store.count("failed"), total, todo.size(), wall);
  } catch (const StoreRefused& e) {
    std::cerr << "pinblast: --db " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "pinblast: " << e.what() << "\n";
    return kExitIo;
  }
  return 0;
}

}  // namespace

int campaign_command(const std::vector<std::string>& args) {
  Options o;
  if (const int rc = parse_options(args, o)) return rc;
  const MpiSession mpi;
  if (mpi.launched_without_mpi()) {
    std::cerr << "pinblast: started by mpirun, but this pinblast is built without MPI "
                 "(PINBLAST_MPI=OFF): run it without mpirun\n";
    return kExitBadInput;
  }
  // Under MPI a rank is a core's worth of work: one run at a time unless --jobs says otherwise.
  if (o.jobs == 0)
    o.jobs =
        mpi.size() > 1 ? 1 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (mpi.rank() > 0) {
    // A worker may be on another machine: its runs' folders are its own.
    const fs::path work =
        fs::temp_directory_path() / ("pinblast-campaign-" + std::to_string(::getpid()));
    std::error_code ec;
    fs::create_directories(work, ec);
    mpi_work(mpi, {self_exe(), work.string(), o.jobs});
    fs::remove_all(work, ec);
    return 0;
  }
  bool dispatched = false;
  const int rc = coordinate(o, mpi, dispatched);
  if (!dispatched && mpi.size() > 1)
    mpi_coordinate(
        mpi, [] { return std::optional<RunTask>(); }, [](const std::string&) {},
        [](const RunResult&) {});
  return rc;
}

}  // namespace pinblast
