// The campaign database: one SQLite file holding the design, every run's resolved scene and
// status, and the finished runs' metrics. Each finished run is one transaction, committed at once
// (WAL journal, synchronous=FULL), so a campaign killed at any moment loses no finished run.
//
// Tables (schema version kStoreSchemaVersion, also PRAGMA user_version):
//   campaign(schema_version, design_hash, design_file, design_text, code_version, created_utc)
//   runs(run_id, point, parameters, scene_yaml, model, nx, ny, code_version, status, error,
//        exit_code, wall_s, finished_utc)     status: pending | running | done | failed
//   parameters(run_id, key, value, text)    the varied keys; value is NULL unless a number
//   metrics(run_id, name, value)            the final series.csv row by column, summary.<key>
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "interfaces/campaign/design.hpp"

struct sqlite3;

namespace pinblast {

inline constexpr int kStoreSchemaVersion = 1;

// A database this campaign may not use: another schema version, another design, not a database.
class StoreRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run's outcome as the campaign stores it.
struct RunResult {
  std::string run_id;
  bool done = false;  // false: failed
  std::string error;  // a failed run's one-line reason
  int exit_code = 0;  // the child's exit code; -signal when a signal ended it
  double wall_s = 0;
  std::vector<std::pair<std::string, std::optional<double>>> metrics;
};

struct CampaignInfo {
  std::string design_hash;
  std::string design_file;
  std::string design_text;
  std::string code_version;
};

class CampaignStore {
 public:
  // Opens `path`, creating it with every point pending if it does not exist (or is empty), else
  // checking it holds this campaign (schema version and design hash) and marking runs left
  // `running` by a killed campaign pending again. Throws StoreRefused, or std::runtime_error on an
  // I/O failure.
  CampaignStore(const std::string& path, const CampaignInfo& info,
                const std::vector<CampaignPoint>& points);
  ~CampaignStore();
  CampaignStore(const CampaignStore&) = delete;
  CampaignStore& operator=(const CampaignStore&) = delete;

  // Run ids not yet done or failed, in point order.
  std::vector<std::string> pending() const;
  long count(const char* status) const;
  void mark_running(const std::string& run_id);
  // One transaction: the run's status, error, wall time and metrics.
  void finish(const RunResult& result);

 private:
  void exec(const char* sql) const;
  void create(const CampaignInfo& info, const std::vector<CampaignPoint>& points);
  void check(const CampaignInfo& info);

  std::string path_;
  std::string
      code_version_;  // of this process: a resumed campaign's runs name the code that ran them
  sqlite3* db_ = nullptr;
};

}  // namespace pinblast
