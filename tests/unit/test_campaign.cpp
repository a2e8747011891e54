// Campaigns as a user meets them: real designs, the real binary as parent and children, a real
// SQLite file, and a campaign killed with SIGKILL and started again.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "interfaces/campaign/design.hpp"
#include "interfaces/campaign/mpi.hpp"
#include "interfaces/campaign/runner.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "tests/temp_dir_test.hpp"

namespace fs = std::filesystem;
using namespace pinblast;

namespace {

using Rows = std::vector<std::vector<std::string>>;

// Every row of `sql` as text (NULL as "NULL"); empty when the file holds no such table.
Rows query(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  Rows rows;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 5000);
    sqlite3_exec(
        h, sql.c_str(),
        [](void* out, int n, char** values, char**) {
          auto& r = static_cast<Rows*>(out)->emplace_back();
          for (int k = 0; k < n; ++k) r.emplace_back(values[k] ? values[k] : "NULL");
          return 0;
        },
        &rows, nullptr);
  }
  sqlite3_close(h);
  return rows;
}

long count(const fs::path& db, const std::string& where) {
  const Rows r = query(db, "SELECT count(*) FROM runs WHERE " + where);
  return r.empty() ? 0 : std::stol(r[0][0]);
}

// run id -> metric name -> value, leaving out the wall times (they differ from run to run).
std::map<std::string, std::map<std::string, std::string>> metrics(const fs::path& db) {
  std::map<std::string, std::map<std::string, std::string>> out;
  for (const auto& r : query(db,
                             "SELECT run_id, name, quote(value) FROM metrics "
                             "WHERE name <> 'summary.wall_s'"))
    out[r[0]][r[1]] = r[2];
  return out;
}

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Campaign : public pinblast::testing::TempDirTest {
 protected:
  Campaign() : TempDirTest("pinblast_campaign_") {}

  // `pinblast ARGS` with its exit code, stdout and stderr.
  Result cli(const std::string& args) {
    const std::string cmd = std::string(PINBLAST_CLI) + " " + args + " > " +
                            (dir_ / "stdout.txt").string() + " 2> " +
                            (dir_ / "stderr.txt").string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir_ / "stdout.txt"),
            slurp(dir_ / "stderr.txt")};
  }
  // The paper-fig2 tray, coarse and short, with the given lines appended (nx = 0: left to them).
  fs::path design(const std::string& name, const std::string& rest, int nx = 20, int ny = 12,
                  double end_s = 0.02) {
    return write(name, "base_scene: " + std::string(PINBLAST_SOURCE_DIR) +
                           "/scenes/paper-fig2.yaml\nmodel: continuum\nset:\n" +
                           (nx > 0 ? "  grid.nx: " + std::to_string(nx) + "\n" : "") +
                           "  grid.ny: " + std::to_string(ny) + "\n  time.end_s: " +
                           std::to_string(end_s) + "\n  output.probes: []\n" + rest);
  }
};

const char* kSixPoints = R"(vary:
  - {key: sources.delay_s, values: [0.005, 0.01, 0.015]}
  - {key: "sources.x_m[1]", range: [0.55, 0.6], levels: 2}
)";

}  // namespace

TEST_F(Campaign, every_point_is_one_done_run_holding_the_final_series_row) {
  const fs::path d = design("d.yaml", kSixPoints), db = dir_ / "c.sqlite";
  const Result r = cli("campaign " + d.string() + " --db " + db.string() + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count(db, "status = 'done'"), 6);
  EXPECT_EQ(query(db, "SELECT count(DISTINCT parameters) FROM runs")[0][0], "6");
  EXPECT_FALSE(fs::exists(dir_ / "c.sqlite.runs")) << "the runs' folders are removed";
  // A stored run reruns from its resolved scene to the same final row.
  const Rows run = query(db, "SELECT run_id, scene_yaml FROM runs WHERE point = 3");
  ASSERT_EQ(run.size(), 1u);
  const fs::path scene = write("again.yaml", run[0][1]);
  ASSERT_EQ(cli("run " + scene.string() + " --out " + (dir_ / "again").string()).code, 0);
  const auto stored = metrics(db).at(run[0][0]);
  const auto direct = read_metrics((dir_ / "again").string());
  int compared = 0;
  for (const auto& [name, value] : direct) {
    if (name.rfind("summary.", 0) == 0 || !value) continue;
    ASSERT_TRUE(stored.count(name)) << name;
    EXPECT_EQ(std::stod(stored.at(name)), *value) << name;
    ++compared;
  }
  std::printf("[campaign] %d series columns equal a direct run's\n", compared);
  EXPECT_GE(compared, 10);
  EXPECT_TRUE(stored.count("summary.layer.transported_mass_kg_per_m"));
}

TEST_F(Campaign, killed_campaign_resumes_without_redoing_or_losing_a_run) {
  const fs::path d = design("d.yaml", kSixPoints, 40, 25, 0.03);
  const fs::path whole = dir_ / "whole.sqlite", db = dir_ / "killed.sqlite";
  ASSERT_EQ(cli("campaign " + d.string() + " --db " + whole.string() + " --jobs 1").code, 0);

  // Killed twice with SIGKILL: as the second run is committed, and again inside the run after
  // the fourth, which is left `running` and must be rerun.
  long done_at_kill = 0;
  Rows before;
  for (const long kill_at : {2L, 4L}) {
    std::fflush(stdout);  // else the child would write the buffered lines a second time
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::freopen("/dev/null", "w", stdout);
      ::execl(PINBLAST_CLI, PINBLAST_CLI, "campaign", d.c_str(), "--db", db.c_str(), "--jobs", "1",
              nullptr);
      ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (count(db, "status = 'done'") < kill_at && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // The second time, a while into the next run (a run here takes some 100 ms or more).
    if (kill_at == 4) std::this_thread::sleep_for(std::chrono::milliseconds(60));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    done_at_kill = count(db, "status = 'done'");
    std::printf("[campaign] killed with %ld of 6 runs done, %ld running\n", done_at_kill,
                count(db, "status = 'running'"));
    ASSERT_GE(done_at_kill, kill_at);
    ASSERT_LT(done_at_kill, 6) << "the campaign ended before it could be killed";
    // Runs finished before a kill are kept as they were.
    for (const auto& row : before)
      EXPECT_EQ(query(db, "SELECT run_id, wall_s, finished_utc FROM runs WHERE run_id = '" +
                              row[0] + "'"),
                Rows{row});
    before = query(db,
                   "SELECT run_id, wall_s, finished_utc FROM runs "
                   "WHERE status = 'done' ORDER BY run_id");
  }

  const Result r = cli("campaign " + d.string() + " --db " + db.string() + " --jobs 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("6 runs, " + std::to_string(6 - done_at_kill) + " to run"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(count(db, "status = 'done'"), 6);
  EXPECT_EQ(query(db, "SELECT count(*), count(DISTINCT run_id) FROM runs"), (Rows{{"6", "6"}}));
  // Runs finished before the kill are kept as they were, not redone.
  for (const auto& row : before)
    EXPECT_EQ(
        query(db, "SELECT run_id, wall_s, finished_utc FROM runs WHERE run_id = '" + row[0] + "'"),
        Rows{row});
  EXPECT_EQ(metrics(db), metrics(whole));
  EXPECT_EQ(query(db, "SELECT run_id, parameters, scene_yaml, status FROM runs ORDER BY point"),
            query(whole, "SELECT run_id, parameters, scene_yaml, status FROM runs ORDER BY point"));
}

TEST_F(Campaign, failed_and_timed_out_runs_are_recorded_and_the_others_finish) {
  // 20 cells across finish in well under a second (a sanitizer build included); 2000 across take
  // about 100 s: past the timeout by far.
  const fs::path d = design("d.yaml", R"(run_timeout_s: 5
vary:
  - {key: time.courant, values: [0.4, 2.0]}
  - {key: grid.nx, values: [20, 2000]}
)",
                            0);
  const fs::path db = dir_ / "c.sqlite";
  const Result r = cli("campaign " + d.string() + " --db " + db.string() + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const Rows rows =
      query(db, "SELECT parameters, status, exit_code, error FROM runs ORDER BY point");
  for (const auto& row : rows)
    std::printf("[campaign] %s\n", (row[0] + " " + row[1] + " " + row[2] + " " + row[3]).c_str());
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][1], "done");
  EXPECT_EQ(rows[1][1], "failed");  // 2000 cells across: past the timeout
  EXPECT_NE(rows[1][3].find("timed out"), std::string::npos);
  EXPECT_EQ(rows[2][1], "failed");  // courant 2: a numerical failure, exit 3
  EXPECT_EQ(rows[2][2], "3");
  EXPECT_NE(rows[2][3].find("numerical failure at t = "), std::string::npos);
  EXPECT_NE(r.err.find("failed: pinblast: numerical failure"), std::string::npos) << r.err;
}

// A bad design: exit 2, one line naming the design file, line and key, and no database.
TEST_F(Campaign, bad_design_is_refused_at_its_line_before_anything_is_written) {
  struct Case {
    const char* rest;
    const char* where;  // "d.yaml:LINE:" and the key
    const char* says;
  };
  const Case cases[] = {
      {"vary_:\n  - {key: sources.delay_s, values: [0.01]}\n",
       "d.yaml:8:1: vary_:", "did you mean 'vary'"},
      {"vary:\n  - {key: sources.delay_z, values: [0.01]}\n",
       "d.yaml:9:11: sources.delay_z:", "did you mean 'delay_s'"},
      {"vary:\n  - {key: sources.delay_s, range: [0.03, 0.01], levels: 3}\n",
       "d.yaml:9:35: vary[0].range:", "an empty range"},
      {"vary:\n  - {key: sources.delay_s, values: []}\n",
       "d.yaml:9:36: vary[0].values:", "non-empty list"},
      {"vary:\n  - {key: layer.height_m, values: [0.1, 0.6]}\n",
       "d.yaml:9:41: layer.height_m:", "domain.height_m"},
      {"vary:\n  - {key: sources.pressure_pa, values: [-5]}\n",
       "d.yaml:9:41: sources.pressure_pa:", "(got -5)"},
      {"sampling: latin_hypercube\nvary:\n  - {key: sources.delay_s, range: [0.01, 0.03]}\n",
       "d.yaml:1:1: samples:", "needs samples"},
      {"vary:\n  - {key: model, values: [particles]}\n", "d.yaml:9:11: model:", "its own key"},
      {"vary:\n  - {key: sources.delay_s, values: [0.01]}\n"
       "replicates: {count: 3, key: sources.pressure_pa, step: 1.0e-4}\n",
       "replicates.key:", "is not varied"},
      {"vary:\n  - {key: sources.delay_s, values: [0.01]}\n"
       "replicates: {count: 0, key: sources.delay_s, step: 1.0e-4}\n",
       "replicates.count:", "[1, 100]"},
      {"vary:\n  - {key: sources.delay_s, values: [0.01]}\n"
       "replicates: {count: 3, key: sources.delay_s, step: 0}\n",
       "replicates.step:", "(got 0)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.rest);
    const fs::path d = design("d.yaml", c.rest), db = dir_ / "c.sqlite";
    const Result r = cli("campaign " + d.string() + " --db " + db.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(db));
    EXPECT_FALSE(fs::exists(dir_ / "c.sqlite.runs"));
  }
}

TEST_F(Campaign, database_of_another_schema_or_design_is_refused_and_left_as_it_was) {
  const fs::path d = design("d.yaml", kSixPoints), db = dir_ / "c.sqlite";
  ASSERT_EQ(cli("campaign " + d.string() + " --db " + db.string()).code, 0);
  const fs::path other =
      design("other.yaml", "vary:\n  - {key: sources.energy_j, values: [30, 50]}\n");
  const std::string bytes = slurp(db);
  Result r = cli("campaign " + other.string() + " --db " + db.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds another campaign"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(db), bytes);

  const fs::path junk = write("junk.sqlite", "not a database\n");
  r = cli("campaign " + d.string() + " --db " + junk.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a campaign database"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(junk), "not a database\n");

  ASSERT_EQ(std::system(("sqlite3 " + db.string() + " 'PRAGMA user_version = 99'").c_str()), 0);
  r = cli("campaign " + d.string() + " --db " + db.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("schema version 99"), std::string::npos) << r.err;
}

TEST_F(Campaign, latin_hypercube_puts_one_point_in_every_stratum_and_follows_its_seed) {
  const auto points = [&](int seed) {
    const fs::path d = design(
        "lhs.yaml", "sampling: latin_hypercube\nsamples: 8\nseed: " + std::to_string(seed) + R"(
vary:
  - {key: sources.delay_s, range: [0.01, 0.05]}
  - {key: sources.pressure_pa, range: [2.0e5, 8.0e5]}
)");
    return resolve_points(load_design(d.string()));
  };
  const auto a = points(7), b = points(7), c = points(8);
  ASSERT_EQ(a.size(), 8u);
  std::set<int> delay_strata, pressure_strata;
  for (const auto& p : a) {
    delay_strata.insert(static_cast<int>((p.scene.sources.delay_s - 0.01) / 0.04 * 8));
    pressure_strata.insert(static_cast<int>((p.scene.sources.pressure_pa - 2e5) / 6e5 * 8));
  }
  EXPECT_EQ(delay_strata.size(), 8u);
  EXPECT_EQ(pressure_strata.size(), 8u);
  EXPECT_EQ(campaign_hash(a), campaign_hash(b));
  EXPECT_NE(campaign_hash(a), campaign_hash(c));
}

TEST(CampaignProgress, shows_runs_finished_and_the_time_left_on_a_terminal) {
  using Clock = CampaignProgress::Clock;
  Clock::time_point now{};
  std::FILE* f = std::tmpfile();
  {
    CampaignProgress p(
        4, 0, f, [&] { return now; }, true);
    now += std::chrono::seconds(10);
    p.on_finished(true);
  }
  std::rewind(f);
  char buf[256] = {};
  std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string text = buf;
  std::printf("[campaign] progress line: %s\n", text.substr(1, text.find("  ETA") + 9).c_str());
  EXPECT_NE(text.find("runs 1/4"), std::string::npos) << text;
  EXPECT_NE(text.find("ETA 30 s"), std::string::npos) << text;
}

TEST(CampaignMessages, a_result_crosses_as_text_unchanged) {
  RunResult r;
  r.run_id = "0123456789abcdef";
  r.exit_code = 3;
  r.wall_s = 0.1234567890123456789;
  r.error = "pinblast: numerical failure at t = 1e-05 s";
  r.metrics = {{"t_s", 0.02},
               {"transport_rate_kg_per_s_per_m", std::nullopt},
               {"summary.layer.lost_kg", 1.0 / 3.0}};
  const RunResult back = decode_result(encode(r));
  EXPECT_EQ(back.run_id, r.run_id);
  EXPECT_EQ(back.done, r.done);
  EXPECT_EQ(back.exit_code, r.exit_code);
  EXPECT_EQ(back.wall_s, r.wall_s);
  EXPECT_EQ(back.error, r.error);
  EXPECT_EQ(back.metrics, r.metrics);
}

#ifdef PINBLAST_MPIRUN
// Rank 0 writes what the other ranks ran: the same database as one process writes.
TEST_F(Campaign, mpirun_ranks_fill_the_same_database_as_one_process) {
  const fs::path d = design("d.yaml", kSixPoints), one = dir_ / "one.sqlite";
  ASSERT_EQ(cli("campaign " + d.string() + " --db " + one.string() + " --jobs 2").code, 0);
  const char* runs =
      "SELECT run_id, point, parameters, scene_yaml, model, nx, ny, status, error, "
      "exit_code FROM runs ORDER BY point";
  for (const int ranks : {2, 3}) {
    const fs::path db = dir_ / ("ranks" + std::to_string(ranks) + ".sqlite");
    // Open MPI's own libraries leave allocations at exit that a sanitizer build's leak check
    // reports as a failure of every rank; the leak check is off for these processes only.
    const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 " + std::string(PINBLAST_MPIRUN) +
                            " -x ASAN_OPTIONS --allow-run-as-root --oversubscribe -n " +
                            std::to_string(ranks) + " " + PINBLAST_CLI + " campaign " + d.string() +
                            " --db " + db.string() + " > " + (dir_ / "mpi.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir_ / "mpi.txt");
    EXPECT_NE(slurp(dir_ / "mpi.txt").find("on " + std::to_string(ranks - 1) + " ranks"),
              std::string::npos);
    EXPECT_EQ(query(db, runs), query(one, runs));
    EXPECT_EQ(metrics(db), metrics(one));
    EXPECT_EQ(query(db, "SELECT design_hash FROM campaign"),
              query(one, "SELECT design_hash FROM campaign"));
    std::printf("[campaign] %d ranks: %zu runs, %zu with metrics, equal to one process's\n", ranks,
                query(db, runs).size(), metrics(db).size());
  }
}
#endif

TEST(CampaignFiles, every_shipped_design_loads_and_resolves) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(PINBLAST_SOURCE_DIR) / "scenes/campaigns")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    std::vector<CampaignPoint> points;
    ASSERT_NO_THROW(points = resolve_points(load_design(e.path().string())));
    std::printf("[campaign] %s: %zu runs\n", e.path().filename().c_str(), points.size());
    EXPECT_GT(points.size(), 1u);
    ++n;
  }
  EXPECT_GE(n, 1);
}
