#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "interfaces/output/writers.hpp"

namespace fs = std::filesystem;
using namespace pinblast;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A fresh folder per test, removed afterwards, so tests can run in parallel and leave nothing
// behind.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("pinblast_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(part);
  return parts;
}

double parse(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "not a number: '" << s << "'";
  return v;
}

// Owns the grid and field arrays a Frame points into; not copyable so those pointers stay valid.
// Ghost cells hold NaN: writers must never read them.
class FrameSource {
 public:
  FrameSource(int nx, int ny, double length, double height, std::vector<std::string> names)
      : grid_(nx, ny, length, height, 1.0), names_(std::move(names)) {
    for (std::size_t k = 0; k < names_.size(); ++k) data_.push_back(grid_.make_field(kNaN));
  }
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;

  [[nodiscard]] const Grid& grid() const { return grid_; }
  Field& field(std::size_t k) { return data_[k]; }

  [[nodiscard]] Frame frame(double t, long step, bool last = false) const {
    Frame f;
    f.t = t;
    f.step = step;
    f.dt = 1e-3;
    f.last = last;
    f.grid = &grid_;
    f.scalars = {{"t_s", t},
                 {"step", static_cast<double>(step)},
                 {"dt_s", 1e-3},
                 {"mass_gas_kg", 1.5 + t},
                 {"energy_gas_j", 2.5e5 - t}};
    for (std::size_t k = 0; k < names_.size(); ++k) f.fields.push_back({names_[k], &data_[k]});
    return f;
  }

 private:
  Grid grid_;
  std::vector<std::string> names_;
  std::vector<Field> data_;
};

void fill_interior(FrameSource& src, std::size_t k, double (*value)(int i, int j)) {
  for (int j = 1; j <= src.grid().ny; ++j) {
    for (int i = 1; i <= src.grid().nx; ++i) src.field(k)(i, j) = value(i, j);
  }
}

}  // namespace

TEST(OutputWriters, atomic_write_leaves_no_temporary_file) {
  TempDir dir;
  const fs::path target = dir.path() / "a.txt";
  write_file_atomic(target, "hello\n");
  EXPECT_EQ(read_text(target), "hello\n");
  EXPECT_EQ(names_in(dir.path()), (std::set<std::string>{"a.txt"}));

  // A rename that fails (a non-empty folder is in the way) must not strand the temporary file.
  const fs::path blocked = dir.path() / "blocked";
  fs::create_directories(blocked / "inside");
  try {
    write_file_atomic(blocked, "x");
    FAIL() << "writing over a folder did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(blocked.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(names_in(dir.path()), (std::set<std::string>{"a.txt", "blocked"}));
  EXPECT_EQ(names_in(blocked), (std::set<std::string>{"inside"}));

  const fs::path nowhere = dir.path() / "missing" / "b.txt";
  try {
    write_file_atomic(nowhere, "x");
    FAIL() << "writing into a missing folder did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(nowhere.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(names_in(dir.path()), (std::set<std::string>{"a.txt", "blocked"}));
}

TEST(OutputWriters, atomic_write_replaces_existing_file_whole) {
  TempDir dir;
  const fs::path target = dir.path() / "series.csv";
  const std::string old_content(100000, 'o');
  write_file_atomic(target, old_content);

  // A reader that opened the old file keeps reading the old file whole: the new content arrives
  // as a different file, never by rewriting the old one in place.
  std::ifstream reader(target, std::ios::binary);
  ASSERT_TRUE(reader);
  write_file_atomic(target, "new\n");

  EXPECT_EQ(read_text(target), "new\n");
  std::ostringstream seen;
  seen << reader.rdbuf();
  EXPECT_EQ(seen.str(), old_content);
  EXPECT_EQ(names_in(dir.path()), (std::set<std::string>{"series.csv"}));
}

TEST(OutputWriters, series_csv_has_a_row_per_frame_with_header) {
  TempDir dir;
  FrameSource src(2, 2, 1.0, 1.0, {"alpha_gas"});
  fill_interior(src, 0, [](int, int) { return 1.0; });
  OutputWriter writer(dir.path() / "out", false);

  const std::vector<double> times = {0.0, 0.1, 0.1 + 0.2};
  for (std::size_t k = 0; k < times.size(); ++k) {
    writer.on_frame(src.frame(times[k], static_cast<long>(10 * k), k + 1 == times.size()));
    const auto lines = split(read_text(dir.path() / "out" / "series.csv"), '\n');
    ASSERT_EQ(lines.size(), k + 2) << "after frame " << k;
    EXPECT_EQ(lines[0], "t_s,step,dt_s,mass_gas_kg,energy_gas_j");
    for (std::size_t r = 0; r <= k; ++r) {
      const Frame expected = src.frame(times[r], static_cast<long>(10 * r));
      const auto cols = split(lines[r + 1], ',');
      ASSERT_EQ(cols.size(), expected.scalars.size());
      for (std::size_t c = 0; c < cols.size(); ++c) {
        EXPECT_EQ(parse(cols[c]), *expected.scalars[c].value) << "row " << r << " column " << c;
      }
    }
  }
  // Shortest round-trip text, not a rounded %g.
  EXPECT_EQ(split(read_text(dir.path() / "out" / "series.csv"), '\n')[3],
            "0.30000000000000004,20,0.001,1.8,249999.7");
  EXPECT_TRUE(fs::is_empty(dir.path() / "out" / "fields"));
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "final.csv"));
}

// A scalar with no meaning yet (transport_rate_kg_per_s_per_m before the second firing) is an
// empty cell, not a number that reads as one.
TEST(OutputWriters, empty_scalar_is_an_empty_cell) {
  TempDir dir;
  FrameSource src(2, 2, 1.0, 1.0, {"alpha_gas"});
  fill_interior(src, 0, [](int, int) { return 1.0; });
  OutputWriter writer(dir.path(), false);
  Frame f = src.frame(0.0, 0);
  f.scalars.push_back({"rate_kg_per_s", std::nullopt});
  f.scalars.push_back({"after_kg", 2.0});
  writer.on_frame(f);
  f.scalars[5].value = 0.25;
  writer.on_frame(f);
  const auto lines = split(read_text(dir.path() / "series.csv"), '\n');
  ASSERT_EQ(lines.size(), 3u);
  std::printf("series.csv rows: '%s' then '%s'\n", lines[1].c_str(), lines[2].c_str());
  EXPECT_EQ(lines[1], "0,0,0.001,1.5,250000,,2");
  EXPECT_EQ(lines[2], "0,0,0.001,1.5,250000,0.25,2");
}

namespace {

// An earlier run's folder, as pinblast and tools/plot_fields.py leave it.
void write_earlier_run(const fs::path& dir) {
  for (const char* f : {"scene.yaml", "summary.yaml", "series.csv", "final.csv", "particles.csv",
                        "probes.csv", ".series.csv.tmp.123", "fields/000000.vtr", "fields/run.pvd",
                        "fields/.000001.vtr.tmp.99", "particles/000003.csv", "plots/t0.035s.png"}) {
    fs::create_directories((dir / f).parent_path());
    std::ofstream(dir / f) << "x";
  }
}

}  // namespace

TEST(OutputWriters, earlier_run_in_the_output_folder_is_removed) {
  TempDir dir;
  write_earlier_run(dir.path() / "out");
  prepare_output_folder(dir.path() / "out");
  EXPECT_TRUE(fs::is_directory(dir.path() / "out"));
  EXPECT_TRUE(fs::is_empty(dir.path() / "out")) << *fs::directory_iterator(dir.path() / "out");
  prepare_output_folder(dir.path() / "absent" / "out");  // created
  EXPECT_TRUE(fs::is_empty(dir.path() / "absent" / "out"));
}

TEST(OutputWriters, folder_holding_anything_else_is_refused_and_left_as_it_was) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  for (const char* foreign : {"notes.txt", "fields/mine.vtk", "plots/sketch.pdf", "data/a.csv"}) {
    write_earlier_run(out);
    fs::create_directories((out / foreign).parent_path());
    std::ofstream(out / foreign) << "mine";
    std::size_t before = 0;
    for (auto it = fs::recursive_directory_iterator(out); it != fs::recursive_directory_iterator();
         ++it)
      ++before;
    try {
      prepare_output_folder(out);
      ADD_FAILURE() << foreign << ": accepted";
    } catch (const OutputFolderError& e) {
      std::printf("%s: %s\n", foreign, e.what());
      EXPECT_NE(std::string(e.what()).find(fs::path(foreign).begin()->string()), std::string::npos);
    }
    std::size_t after = 0;
    for (auto it = fs::recursive_directory_iterator(out); it != fs::recursive_directory_iterator();
         ++it)
      ++after;
    EXPECT_EQ(after, before) << foreign << ": something was removed";
    fs::remove_all(out);
  }
  // Files pinblast writes, but no scene.yaml: not known to be a run's folder.
  fs::create_directories(out);
  std::ofstream(out / "series.csv") << "mine";
  EXPECT_THROW(prepare_output_folder(out), OutputFolderError);
  EXPECT_TRUE(fs::exists(out / "series.csv"));
}

TEST(OutputWriters, summary_yaml_leaves_what_has_no_meaning_null) {
  Scene scene;
  scene.model = Model::continuum;
  RunSummary sum;
  sum.t = 0.15;
  sum.steps = 10;
  sum.layer = LayerSummary{};
  sum.layer->mass_initial_kg = 2.0;
  sum.layer->lost_kg = 0.5;
  std::string text = format_summary_yaml(sum, scene);
  std::printf("%s", text.c_str());
  EXPECT_NE(text.find("model: continuum\n"), std::string::npos);
  EXPECT_NE(text.find("  lost_percent: 25\n"), std::string::npos);
  EXPECT_NE(text.find("  transported_mass_kg_per_m: null\n"), std::string::npos);
  EXPECT_NE(text.find("  transport_rate_kg_per_s_per_m: null\n"), std::string::npos);
  sum.layer->measured = true;
  sum.layer->transported_kg_per_m = 7.5;
  sum.layer->transport_rate_kg_per_s_per_m = 250.0;
  text = format_summary_yaml(sum, scene);
  EXPECT_NE(text.find("  transported_mass_kg_per_m: 7.5\n"), std::string::npos);
  EXPECT_NE(text.find("  transport_rate_kg_per_s_per_m: 250\n"), std::string::npos);
}

// particles.csv grows with the run only once: each frame's particles go to a file of their own as
// the run goes (a run stopped on the way keeps every frame it finished), and the last frame joins
// them into particles.csv and removes them.
TEST(OutputWriters, particle_frames_are_written_as_the_run_goes_and_joined_at_the_last) {
  TempDir dir;
  FrameSource src(2, 2, 1.0, 1.0, {"alpha_gas"});
  fill_interior(src, 0, [](int, int) { return 1.0; });
  OutputWriter writer(dir.path(), false);
  const std::vector<long> id = {4, 7};
  std::vector<double> x = {0.1, 0.2};
  const std::vector<double> y = {0.3, 0.4}, u = {0.0, 1.0}, v = {2.0, 3.0}, m = {0.5, 0.5},
                            r = {0.01, 0.01};
  const std::vector<double> times = {0.0, 0.1, 0.2};
  const std::string header = "t_s,id,x_m,y_m,u_m_s,v_m_s,mass_kg,radius_m";
  for (std::size_t k = 0; k < times.size(); ++k) {
    Frame f = src.frame(times[k], static_cast<long>(k), k + 1 == times.size());
    x[0] = 0.1 + static_cast<double>(k);  // the first particle moves
    f.particles = ParticleColumns{id, x, y, u, v, m, r};
    writer.on_frame(f);
    if (k + 1 == times.size()) break;
    EXPECT_FALSE(fs::exists(dir.path() / "particles.csv")) << "after frame " << k;
    const std::set<std::string> files = names_in(dir.path() / "particles");
    ASSERT_EQ(files.size(), k + 1) << "after frame " << k;
    const auto lines = split(read_text(dir.path() / "particles" / *files.rbegin()), '\n');
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0], header);
    EXPECT_EQ(parse(split(lines[1], ',')[2]), x[0]);
  }
  EXPECT_FALSE(fs::exists(dir.path() / "particles")) << "the frames' files were not removed";
  const auto lines = split(read_text(dir.path() / "particles.csv"), '\n');
  ASSERT_EQ(lines.size(), 1 + 2 * times.size());
  EXPECT_EQ(lines[0], header);
  for (std::size_t k = 0; k < times.size(); ++k) {
    for (std::size_t p = 0; p < 2; ++p) {
      const auto cols = split(lines[1 + 2 * k + p], ',');
      ASSERT_EQ(cols.size(), 8u);
      EXPECT_EQ(parse(cols[0]), times[k]) << "row " << 2 * k + p;
      EXPECT_EQ(cols[1], std::to_string(id[p]));
      EXPECT_EQ(parse(cols[2]), p == 0 ? 0.1 + static_cast<double>(k) : 0.2);
    }
  }
}

// Rough grains turn: their angular velocity is a last column, omega_rad_s, in every row.
TEST(OutputWriters, particle_spin_is_a_column_of_its_own_when_the_frames_carry_it) {
  TempDir dir;
  FrameSource src(2, 2, 1.0, 1.0, {"alpha_gas"});
  fill_interior(src, 0, [](int, int) { return 1.0; });
  OutputWriter writer(dir.path(), false);
  const std::vector<long> id = {4, 7};
  const std::vector<double> x = {0.1, 0.2}, y = {0.3, 0.4}, u = {0.0, 1.0}, v = {2.0, 3.0},
                            m = {0.5, 0.5}, r = {0.01, 0.01}, omega = {-12.5, 3.0};
  for (int k = 0; k < 2; ++k) {
    Frame f = src.frame(0.1 * k, k, k == 1);
    f.particles = ParticleColumns{id, x, y, u, v, m, r, omega};
    writer.on_frame(f);
  }
  const auto lines = split(read_text(dir.path() / "particles.csv"), '\n');
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "t_s,id,x_m,y_m,u_m_s,v_m_s,mass_kg,radius_m,omega_rad_s");
  for (std::size_t row = 1; row < 5; ++row) {
    const auto cols = split(lines[row], ',');
    ASSERT_EQ(cols.size(), 9u);
    EXPECT_EQ(parse(cols[8]), omega[(row - 1) % 2]);
  }
}

// probes.csv likewise: the readings since the last frame go to a file of their own at each frame,
// and the last frame joins them, so a reading is written once however long the run.
TEST(OutputWriters, probe_readings_are_written_a_frame_at_a_time_and_joined_at_the_last) {
  TempDir dir;
  FrameSource src(2, 2, 1.0, 1.0, {"alpha_gas"});
  fill_interior(src, 0, [](int, int) { return 1.0; });
  OutputWriter writer(dir.path(), false);
  const std::string gauge = "gauge", other = "other";
  const std::string header =
      "t_s,probe,p_gas_pa,T_gas_k,u_gas_m_s,v_gas_m_s,alpha_solid,u_solid_m_s,v_solid_m_s";
  auto reading = [](const std::string* name, double p) {
    ProbeReading r;
    r.name = name;
    r.p_gas = p;
    r.T_gas = 293.0;
    return r;
  };
  // Frames at 0, 0.1 and 0.2; readings at 0.05 and 0.1 between the first two, none between the
  // second and third (a frame without new readings writes no file), one at 0.2.
  writer.on_frame(src.frame(0.0, 0));
  EXPECT_FALSE(fs::exists(dir.path() / "probes"));
  writer.on_probes(0.05, {reading(&gauge, 1.0), reading(&other, 2.0)});
  writer.on_probes(0.1, {reading(&gauge, 3.0), reading(&other, 4.0)});
  writer.on_frame(src.frame(0.1, 1));
  EXPECT_FALSE(fs::exists(dir.path() / "probes.csv"));
  ASSERT_EQ(names_in(dir.path() / "probes").size(), 1u);
  const auto chunk = split(read_text(dir.path() / "probes" / "000001.csv"), '\n');
  ASSERT_EQ(chunk.size(), 5u);
  EXPECT_EQ(chunk[0], header);
  EXPECT_EQ(chunk[4], "0.1,other,4,293,0,0,0,0,0");
  writer.on_frame(src.frame(0.15, 2));
  EXPECT_EQ(names_in(dir.path() / "probes").size(), 1u);
  writer.on_probes(0.2, {reading(&gauge, 5.0), reading(&other, 6.0)});
  writer.on_frame(src.frame(0.2, 3, true));
  EXPECT_FALSE(fs::exists(dir.path() / "probes")) << "the frames' files were not removed";
  const auto lines = split(read_text(dir.path() / "probes.csv"), '\n');
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[0], header);
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto cols = split(lines[k], ',');
    ASSERT_EQ(cols.size(), 9u);
    EXPECT_EQ(cols[1], k % 2 == 1 ? gauge : other) << "row " << k;
    EXPECT_EQ(parse(cols[2]), static_cast<double>(k)) << "row " << k;
  }
}

TEST(OutputWriters, series_header_change_is_refused) {
  TempDir dir;
  FrameSource src(2, 2, 1.0, 1.0, {});
  OutputWriter writer(dir.path(), false);
  writer.on_frame(src.frame(0.0, 0));
  const std::string before = read_text(dir.path() / "series.csv");

  Frame renamed = src.frame(0.5, 5);
  renamed.scalars[3].name = "mass";
  EXPECT_THROW(writer.on_frame(renamed), std::logic_error);
  Frame longer = src.frame(0.5, 5);
  longer.scalars.push_back({"extra", 1.0});
  EXPECT_THROW(writer.on_frame(longer), std::logic_error);

  EXPECT_EQ(read_text(dir.path() / "series.csv"), before);
}

TEST(OutputWriters, final_csv_has_a_row_per_cell_with_cell_centres) {
  TempDir dir;
  FrameSource src(4, 3, 2.0, 0.7, {"alpha_gas", "p_gas"});
  fill_interior(src, 0, [](int i, int j) { return 10.0 * i + j; });
  fill_interior(src, 1, [](int i, int j) { return 1.0 / (i + 3.0 * j); });
  OutputWriter writer(dir.path(), false);

  writer.on_frame(src.frame(0.0, 0));
  EXPECT_FALSE(fs::exists(dir.path() / "final.csv")) << "final.csv before the last frame";
  writer.on_frame(src.frame(1.0, 7, true));

  const auto lines = split(read_text(dir.path() / "final.csv"), '\n');
  const Grid& g = src.grid();
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(g.cells()) + 1);
  EXPECT_EQ(lines[0], "x_m,y_m,alpha_gas,p_gas");
  std::size_t row = 1;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i, ++row) {
      const auto cols = split(lines[row], ',');
      ASSERT_EQ(cols.size(), 4U) << lines[row];
      EXPECT_EQ(parse(cols[0]), g.xc(i)) << "row " << row;
      EXPECT_EQ(parse(cols[1]), g.yc(j)) << "row " << row;
      EXPECT_EQ(parse(cols[2]), src.field(0)(i, j)) << "row " << row;
      EXPECT_EQ(parse(cols[3]), src.field(1)(i, j)) << "row " << row;
    }
  }
  EXPECT_EQ(format_cells_csv(src.frame(1.0, 7, true)), read_text(dir.path() / "final.csv"));
}

TEST(OutputWriters, non_finite_value_is_refused) {
  TempDir dir;
  FrameSource src(3, 2, 1.0, 1.0, {"rho_gas", "p_gas"});
  fill_interior(src, 0, [](int, int) { return 1.2; });
  fill_interior(src, 1, [](int, int) { return 1e5; });

  const auto expect_refused = [](const auto& call, const std::string& column) {
    try {
      call();
      ADD_FAILURE() << "no exception for a non-finite " << column;
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find("'" + column + "'"), std::string::npos) << e.what();
    }
  };

  Frame bad_scalar = src.frame(0.0, 0, true);
  bad_scalar.scalars[4].value = kNaN;
  OutputWriter writer(dir.path(), true);
  expect_refused([&] { writer.on_frame(bad_scalar); }, "energy_gas_j");
  // Refused before anything was written.
  EXPECT_FALSE(fs::exists(dir.path() / "series.csv"));
  EXPECT_TRUE(fs::is_empty(dir.path() / "fields"));

  src.field(1)(2, 2) = -kInf;
  const Frame bad_field = src.frame(0.0, 0, true);
  expect_refused([&] { writer.on_frame(bad_field); }, "p_gas");
  expect_refused([&] { (void)format_vtr(bad_field); }, "p_gas");
  expect_refused([&] { (void)format_cells_csv(bad_field); }, "p_gas");
  EXPECT_FALSE(fs::exists(dir.path() / "series.csv"));

  // Ghost cells are NaN throughout this test and are not written, so they are not refused.
  src.field(1)(2, 2) = 1e5;
  EXPECT_NO_THROW(writer.on_frame(src.frame(0.0, 0, true)));
  EXPECT_EQ(read_text(dir.path() / "series.csv").find("nan"), std::string::npos);
  EXPECT_EQ(read_text(dir.path() / "fields" / "000000.vtr").find("nan"), std::string::npos);
}

TEST(OutputWriters, vtr_snapshot_reads_back_with_vtk) {
  TempDir dir;
  FrameSource src(5, 3, 1.0, 0.7, {"f", "g"});
  fill_interior(src, 0, [](int i, int j) { return 10.0 * i + j; });
  fill_interior(src, 1, [](int i, int j) { return std::exp(-0.3 * i) / j; });
  const double t = 0.0123456789;
  OutputWriter writer(dir.path(), true);
  writer.on_frame(src.frame(t, 3));

  const fs::path vtr = dir.path() / "fields" / "000000.vtr";
  const std::string cmd = std::string("/usr/bin/python3 '") + PINBLAST_SOURCE_DIR +
                          "/tests/unit/read_vtr.py' '" + vtr.string() + "' 2>&1";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, n);
  const int status = ::pclose(pipe);
  ASSERT_EQ(status, 0) << cmd << "\n" << output;

  std::map<std::string, std::vector<std::string>> seen;
  std::vector<std::string> arrays;
  for (const std::string& line : split(output, '\n')) {
    auto words = split(line, ' ');
    if (words.empty()) continue;
    std::string key = words[0];
    words.erase(words.begin());
    if (key == "coords" || key == "array") {
      key += " " + words[0];
      if (words[0] != "x" && words[0] != "y" && words[0] != "z") arrays.push_back(words[0]);
      words.erase(words.begin());
    }
    seen[key] = words;
  }

  const Grid& g = src.grid();
  EXPECT_EQ(seen["dimensions"], (std::vector<std::string>{"6", "4", "1"})) << output;
  EXPECT_EQ(seen["cells"], (std::vector<std::string>{"15"})) << output;
  ASSERT_EQ(seen["time"].size(), 1U) << output;
  EXPECT_EQ(parse(seen["time"][0]), t);

  const std::vector<double> bounds = {0.0, g.nx * g.dx, 0.0, g.ny * g.dy, 0.0, 0.0};
  ASSERT_EQ(seen["bounds"].size(), bounds.size()) << output;
  for (std::size_t k = 0; k < bounds.size(); ++k)
    EXPECT_EQ(parse(seen["bounds"][k]), bounds[k]) << k;

  const auto expect_coords = [&](const std::string& axis, int n, double d) {
    const auto& v = seen["coords " + axis];
    ASSERT_EQ(v.size(), static_cast<std::size_t>(n) + 1) << output;
    for (int k = 0; k <= n; ++k) EXPECT_EQ(parse(v[k]), k * d) << axis << k;
  };
  expect_coords("x", g.nx, g.dx);
  expect_coords("y", g.ny, g.dy);
  expect_coords("z", 0, 0.0);

  ASSERT_EQ(arrays, (std::vector<std::string>{"f", "g"})) << output;
  for (std::size_t k = 0; k < arrays.size(); ++k) {
    const auto& v = seen["array " + arrays[k]];
    ASSERT_EQ(v.size(), 16U) << output;  // the count, then one value per cell
    EXPECT_EQ(v[0], "15");
    for (int cell = 0; cell < 15; ++cell) {
      const int i = cell % g.nx + 1;
      const int j = cell / g.nx + 1;
      EXPECT_EQ(parse(v[cell + 1]), src.field(k)(i, j)) << arrays[k] << " cell " << cell;
    }
  }
}

TEST(OutputWriters, pvd_lists_every_snapshot_with_its_time) {
  TempDir dir;
  FrameSource src(2, 2, 1.0, 1.0, {"p_gas"});
  fill_interior(src, 0, [](int i, int j) { return 1.0 * i * j; });
  OutputWriter writer(dir.path(), true);

  const std::vector<double> times = {0.0, 1.0 / 3.0, 0.7};
  const std::regex dataset(R"re(<DataSet\s+timestep="([^"]*)"[^>]*\sfile="([^"]*)")re");
  for (std::size_t k = 0; k < times.size(); ++k) {
    writer.on_frame(src.frame(times[k], static_cast<long>(k), k + 1 == times.size()));

    const std::string pvd = read_text(dir.path() / "fields" / "run.pvd");
    EXPECT_NE(pvd.find("type=\"Collection\""), std::string::npos);
    std::vector<std::pair<double, std::string>> listed;
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), dataset);
         it != std::sregex_iterator(); ++it) {
      listed.emplace_back(parse((*it)[1]), (*it)[2]);
    }
    ASSERT_EQ(listed.size(), k + 1) << pvd;
    for (std::size_t r = 0; r <= k; ++r) {
      char name[16];
      std::snprintf(name, sizeof name, "%06zu.vtr", r);
      EXPECT_EQ(listed[r].first, times[r]);
      EXPECT_EQ(listed[r].second, name);
      EXPECT_TRUE(fs::exists(dir.path() / "fields" / listed[r].second));
    }
  }
  EXPECT_EQ(names_in(dir.path() / "fields"),
            (std::set<std::string>{"000000.vtr", "000001.vtr", "000002.vtr", "run.pvd"}));
  EXPECT_EQ(names_in(dir.path()), (std::set<std::string>{"fields", "series.csv", "final.csv"}));
}
