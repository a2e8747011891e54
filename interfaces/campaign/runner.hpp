// Runs a campaign's scenes as child processes of the pinblast binary, `EXE run SCENE --out DIR`,
// up to `jobs` at once: a run that crashes, hangs or fails numerically is recorded as failed and
// never stops the others. Every wait has a deadline: a run past its timeout is killed.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "interfaces/campaign/store.hpp"

namespace pinblast {

struct RunTask {
  std::string run_id;
  std::string scene_yaml;
  double timeout_s = 3600;  // wall time after which the run is killed and recorded failed
};

struct PoolOptions {
  std::string exe;       // the pinblast binary
  std::string work_dir;  // a folder per running run, removed once its result is taken
  int jobs = 1;
};

// Takes tasks from `next` (nullopt: none left) while fewer than `jobs` run, calls `started` as each
// starts and `finished` with each result, and returns once `next` is exhausted and every run has
// ended.
void run_pool(const PoolOptions& options, const std::function<std::optional<RunTask>()>& next,
              const std::function<void(const std::string&)>& started,
              const std::function<void(const RunResult&)>& finished);

// The metrics of a finished run's folder: the last series.csv row by column name (an empty cell is
// null), and every number and flag of summary.yaml as summary.<key.path> (true 1, false 0).
std::vector<std::pair<std::string, std::optional<double>>> read_metrics(const std::string& dir);

// A line on a terminal: runs finished of all, failures, and the time left at the pace so far.
// Silent when the stream is not a terminal; the clock and the terminal can be given (tests).
class CampaignProgress {
 public:
  using Clock = std::chrono::steady_clock;
  using Now = std::function<Clock::time_point()>;
  CampaignProgress(long total, long finished_before, std::FILE* stream);
  CampaignProgress(long total, long finished_before, std::FILE* stream, Now now, bool terminal);
  ~CampaignProgress();
  CampaignProgress(const CampaignProgress&) = delete;
  CampaignProgress& operator=(const CampaignProgress&) = delete;

  void on_finished(bool done);
  void finish();

 private:
  long total_;
  long before_;
  long done_now_ = 0;
  long failed_now_ = 0;
  std::FILE* stream_;
  bool enabled_;
  Now now_;
  Clock::time_point start_;
  int width_ = 0;
};

}  // namespace pinblast
