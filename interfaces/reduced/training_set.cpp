#include "interfaces/reduced/training_set.hpp"

#include <sqlite3.h>

#include <cmath>
#include <stdexcept>

#include "interfaces/scene/scene_yaml.hpp"
#include "reduced/from_scene.hpp"

namespace pinblast::reduced {

namespace {

// The campaign database's schema version this reader knows (interfaces/campaign/store.hpp).
constexpr int kCampaignSchema = 1;

class Db {
 public:
  explicit Db(const std::string& path) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
      fail("cannot open it as an SQLite database");
  }
  ~Db() { sqlite3_close(db_); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  [[noreturn]] void fail(const std::string& why) const {
    throw std::invalid_argument(path_ + ": " + why);
  }
  sqlite3* get() const { return db_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Query {
 public:
  Query(const Db& db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db.get(), sql, -1, &stmt_, nullptr) != SQLITE_OK)
      db.fail(std::string("not a pinblast campaign database (") + sqlite3_errmsg(db.get()) + ")");
  }
  ~Query() { sqlite3_finalize(stmt_); }
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;
  bool row() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) db_.fail(std::string("read failed: ") + sqlite3_errmsg(db_.get()));
    return false;
  }
  void bind(int k, const std::string& v) {
    sqlite3_bind_text(stmt_, k, v.c_str(), -1, SQLITE_TRANSIENT);
  }
  std::string text(int k) const {
    const auto* p = sqlite3_column_text(stmt_, k);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  bool null(int k) const { return sqlite3_column_type(stmt_, k) == SQLITE_NULL; }
  double number(int k) const { return sqlite3_column_double(stmt_, k); }
  long integer(int k) const { return static_cast<long>(sqlite3_column_int64(stmt_, k)); }

 private:
  const Db& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// The replicates of one point as one sample: the mean of their inputs (a replicate shifts one
// input either way about the point's own) and of their values, with the values' spread.
Sample mean_of(const std::vector<Sample>& runs, const Db& db) {
  Sample s = runs.front();
  const double n = static_cast<double>(runs.size());
  s.runs = static_cast<int>(runs.size());
  if (runs.size() == 1) return s;
  Operating& op = s.op;
  op.delay_s = op.pressure_pa = op.energy_j = op.layer_height_m = op.first_fire_s = 0.0;
  op.x_m.fill(0.0);
  s.full_kg_per_m = 0.0;
  for (const Sample& r : runs) {
    if (r.op.sources != op.sources || r.op.reverse != op.reverse || r.op.cycles != op.cycles)
      db.fail("runs " + runs.front().run_id + " and " + r.run_id +
              " share a point but differ in the sources, their order or the cycles");
    op.delay_s += r.op.delay_s / n;
    op.pressure_pa += r.op.pressure_pa / n;
    op.energy_j += r.op.energy_j / n;
    op.layer_height_m += r.op.layer_height_m / n;
    op.first_fire_s += r.op.first_fire_s / n;
    for (int k = 0; k < op.sources; ++k) op.x_m[k] += r.op.x_m[k] / n;
    s.full_kg_per_m += r.full_kg_per_m / n;
  }
  double squares = 0.0;
  for (const Sample& r : runs)
    squares += (r.full_kg_per_m - s.full_kg_per_m) * (r.full_kg_per_m - s.full_kg_per_m);
  s.spread_kg_per_m = std::sqrt(squares / (n - 1.0));
  return s;
}

}  // namespace

bool same_tray(const Tray& a, const Tray& b) {
  return a.length_m == b.length_m && a.thickness_m == b.thickness_m && a.porosity == b.porosity &&
         a.grain_density_kg_m3 == b.grain_density_kg_m3 && a.gravity_m_s2 == b.gravity_m_s2 &&
         a.ambient_pa == b.ambient_pa && a.gamma == b.gamma &&
         a.repose_angle_deg == b.repose_angle_deg && a.left_wall == b.left_wall &&
         a.right_wall == b.right_wall;
}

TrainingSet read_training_set(const std::vector<std::string>& databases) {
  if (databases.empty()) throw std::invalid_argument("--db: give at least one campaign database");
  TrainingSet set;
  bool first = true;
  for (const std::string& path : databases) {
    const Db db(path);
    {
      Query v(db, "PRAGMA user_version");
      if (!v.row() || v.integer(0) != kCampaignSchema)
        db.fail("not a campaign database of schema version " + std::to_string(kCampaignSchema));
    }
    Query c(db, "SELECT design_hash FROM campaign");
    if (!c.row()) db.fail("holds no campaign");
    if (!set.campaign_hash.empty()) set.campaign_hash.push_back('+');
    set.campaign_hash.append(c.text(0));
    Query runs(db,
               "SELECT r.run_id, r.scene_yaml, r.model, r.status, m.value, r.point FROM runs r "
               "LEFT JOIN metrics m ON m.run_id = r.run_id AND m.name = "
               "'transported_mass_kg_per_m' ORDER BY r.point, r.rowid");
    // The finished runs of one point (a design's replicates share it), averaged into a sample.
    std::vector<Sample> group;
    long group_point = -1;
    const auto close_group = [&]() {
      if (!group.empty()) set.samples.push_back(mean_of(group, db));
      group.clear();
    };
    while (runs.row()) {
      const std::string status = runs.text(3);
      if (status == "failed") ++set.failed;
      if (status != "done" || runs.null(4)) continue;
      const Scene scene = parse_scene(runs.text(1), path + " run " + runs.text(0));
      const std::string model = runs.text(2);
      const Tray tray = tray_of(scene);
      const double read = read_after_last_firing(scene);
      if (first) {
        set.source_model = model;
        set.tray = tray;
        set.read_after_last_firing_s = read;
        first = false;
      } else if (model != set.source_model) {
        db.fail("run " + runs.text(0) + " is of model " + model + ", the others of " +
                set.source_model + ": calibrate on one full model");
      } else if (!same_tray(tray, set.tray)) {
        db.fail("run " + runs.text(0) + " has another tray (length, width, material, ends): " +
                "a calibration holds one tray");
      } else if (std::abs(read - set.read_after_last_firing_s) > 1e-9) {
        db.fail("run " + runs.text(0) + " is read at another time after its last firing");
      }
      if (runs.integer(5) != group_point) close_group();
      group_point = runs.integer(5);
      group.push_back({runs.text(0), operating_of(scene), runs.number(4)});
    }
    close_group();
  }
  if (set.samples.empty()) throw std::invalid_argument("--db: no finished run to calibrate on");
  return set;
}

}  // namespace pinblast::reduced
