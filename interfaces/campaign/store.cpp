#include "interfaces/campaign/store.hpp"

#include <sqlite3.h>

#include <array>
#include <charconv>
#include <cmath>
#include <ctime>

namespace pinblast {

namespace {

const char* kSchema = R"(
CREATE TABLE campaign(
  schema_version INTEGER NOT NULL, design_hash TEXT NOT NULL, design_file TEXT NOT NULL,
  design_text TEXT NOT NULL, code_version TEXT NOT NULL, created_utc TEXT NOT NULL);
CREATE TABLE runs(
  run_id TEXT PRIMARY KEY, point INTEGER NOT NULL, parameters TEXT NOT NULL,
  scene_yaml TEXT NOT NULL, model TEXT NOT NULL, nx INTEGER NOT NULL, ny INTEGER NOT NULL,
  code_version TEXT NOT NULL,
  status TEXT NOT NULL CHECK(status IN ('pending', 'running', 'done', 'failed')),
  error TEXT, exit_code INTEGER, wall_s REAL, finished_utc TEXT);
CREATE TABLE parameters(
  run_id TEXT NOT NULL REFERENCES runs(run_id), key TEXT NOT NULL, value REAL, text TEXT NOT NULL,
  PRIMARY KEY(run_id, key));
CREATE TABLE metrics(
  run_id TEXT NOT NULL REFERENCES runs(run_id), name TEXT NOT NULL, value REAL,
  PRIMARY KEY(run_id, name));
)";

// A prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("database: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int k, const std::string& s) {
    sqlite3_bind_text(stmt_, k, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int k, long long x) {
    sqlite3_bind_int64(stmt_, k, x);
    return *this;
  }
  Statement& bind(int k, std::optional<double> x) {
    if (x)
      sqlite3_bind_double(stmt_, k, *x);
    else
      sqlite3_bind_null(stmt_, k);
    return *this;
  }
  // True while there is a row.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE)
      throw std::runtime_error(std::string("database: ") + sqlite3_errmsg(db_));
    return false;
  }
  void run() {
    while (step()) {
    }
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  long long integer(int col) const { return sqlite3_column_int64(stmt_, col); }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::optional<double> number(const std::string& s) {
  double x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) return std::nullopt;
  return x;
}

// The shortest text that reads back to x: valid JSON, unlike a value as given (".5").
std::string shortest(double x) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), r.ptr);
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// {"key": value, ...}: numbers as JSON numbers, other values as strings.
std::string parameters_json(const CampaignPoint& p) {
  std::string out = "{";
  for (const auto& [key, value] : p.parameters) {
    if (out.size() > 1) out += ", ";
    const std::optional<double> x = number(value);
    out += json_string(key) + ": " + (x && std::isfinite(*x) ? shortest(*x) : json_string(value));
  }
  return out + "}";
}

}  // namespace

CampaignStore::CampaignStore(const std::string& path, const CampaignInfo& info,
                             const std::vector<CampaignPoint>& points)
    : path_(path), code_version_(info.code_version) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw std::runtime_error(path + ": cannot open the database: " + why);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    // A file without tables is new, whatever its size: the first commit may still be in the WAL.
    long long tables = 0;
    try {
      Statement t(db_, "SELECT count(*) FROM sqlite_master");
      if (t.step()) tables = t.integer(0);
    } catch (const std::runtime_error& e) {
      throw StoreRefused(path_ + ": not a campaign database (" + e.what() + ")");
    }
    if (tables == 0) {
      exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;");
      create(info, points);
    } else {
      check(info);
      exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;");
      exec("UPDATE runs SET status = 'pending' WHERE status = 'running';");
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

CampaignStore::~CampaignStore() { sqlite3_close(db_); }

void CampaignStore::exec(const char* sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw std::runtime_error(path_ + ": database: " + why);
  }
}

void CampaignStore::create(const CampaignInfo& info, const std::vector<CampaignPoint>& points) {
  exec("BEGIN IMMEDIATE;");
  exec(kSchema);
  exec(("PRAGMA user_version = " + std::to_string(kStoreSchemaVersion) + ";").c_str());
  Statement c(db_,
              "INSERT INTO campaign(schema_version, design_hash, design_file, design_text, "
              "code_version, created_utc) VALUES (?, ?, ?, ?, ?, ?)");
  c.bind(1, static_cast<long long>(kStoreSchemaVersion))
      .bind(2, info.design_hash)
      .bind(3, info.design_file)
      .bind(4, info.design_text)
      .bind(5, info.code_version)
      .bind(6, utc_now())
      .run();
  Statement r(db_,
              "INSERT INTO runs(run_id, point, parameters, scene_yaml, model, nx, ny, "
              "code_version, status) VALUES (?, ?, ?, ?, ?, ?, ?, ?, 'pending')");
  Statement kv(db_, "INSERT INTO parameters(run_id, key, value, text) VALUES (?, ?, ?, ?)");
  for (std::size_t k = 0; k < points.size(); ++k) {
    const CampaignPoint& p = points[k];
    r.bind(1, p.run_id)
        .bind(2, static_cast<long long>(p.point))
        .bind(3, parameters_json(p))
        .bind(4, p.scene_yaml)
        .bind(5, p.model)
        .bind(6, static_cast<long long>(p.scene.grid.nx))
        .bind(7, static_cast<long long>(p.scene.grid.ny))
        .bind(8, info.code_version)
        .run();
    for (const auto& [key, value] : p.parameters)
      kv.bind(1, p.run_id).bind(2, key).bind(3, number(value)).bind(4, value).run();
  }
  exec("COMMIT;");
}

void CampaignStore::check(const CampaignInfo& info) {
  long long version = -1;
  {
    Statement v(db_, "PRAGMA user_version");
    if (v.step()) version = v.integer(0);
  }
  if (version != kStoreSchemaVersion)
    throw StoreRefused(path_ + ": the database has schema version " + std::to_string(version) +
                       "; this pinblast reads version " + std::to_string(kStoreSchemaVersion) +
                       " (give a new --db file)");
  Statement c(db_, "SELECT design_hash, design_file FROM campaign");
  if (!c.step())
    throw StoreRefused(path_ + ": the database holds no campaign (give a new --db file)");
  if (c.text(0) != info.design_hash)
    throw StoreRefused(path_ + ": the database holds another campaign (design " + c.text(1) +
                       ", hash " + c.text(0) + "; this design's is " + info.design_hash +
                       "): resume it with that design or give a new --db file");
}

std::vector<std::string> CampaignStore::pending() const {
  Statement s(db_, "SELECT run_id FROM runs WHERE status IN ('pending', 'running') ORDER BY point");
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(0));
  return out;
}

long CampaignStore::count(const char* status) const {
  Statement s(db_, "SELECT count(*) FROM runs WHERE status = ?");
  s.bind(1, std::string(status));
  return s.step() ? static_cast<long>(s.integer(0)) : 0;
}

void CampaignStore::mark_running(const std::string& run_id) {
  Statement s(db_, "UPDATE runs SET status = 'running' WHERE run_id = ?");
  s.bind(1, run_id).run();
}

void CampaignStore::finish(const RunResult& result) {
  exec("BEGIN IMMEDIATE;");
  try {
    Statement r(db_,
                "UPDATE runs SET status = ?, error = ?, exit_code = ?, wall_s = ?, "
                "finished_utc = ?, code_version = ? WHERE run_id = ?");
    r.bind(1, std::string(result.done ? "done" : "failed"))
        .bind(2, result.error)
        .bind(3, static_cast<long long>(result.exit_code))
        .bind(4, std::optional<double>(result.wall_s))
        .bind(5, utc_now())
        .bind(6, code_version_)
        .bind(7, result.run_id)
        .run();
    Statement d(db_, "DELETE FROM metrics WHERE run_id = ?");
    d.bind(1, result.run_id).run();
    Statement m(db_, "INSERT INTO metrics(run_id, name, value) VALUES (?, ?, ?)");
    for (const auto& [name, value] : result.metrics)
      m.bind(1, result.run_id).bind(2, name).bind(3, value).run();
    exec("COMMIT;");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
}

}  // namespace pinblast
