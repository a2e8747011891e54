// The pinblast command line as a user meets it: the real binary, real files, its exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "interfaces/scene/scene_yaml.hpp"
#include "tests/temp_dir_test.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code = -1;
  std::string err;
};

// Runs `pinblast ARGS`, capturing stderr; the exit code as the shell sees it.
Result run_cli(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd =
      std::string(PINBLAST_CLI) + " " + args + " > /dev/null 2> " + err.string();
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

class Cli : public pinblast::testing::TempDirTest {
 protected:
  Cli() : TempDirTest("pinblast_cli_") {}
};

const char* kSmallSod = R"(model: gas
domain: {length_m: 1.0, height_m: 0.01, thickness_m: 1.0}
grid: {nx: 100, ny: 1}
time: {end_s: 0.05, courant: 0.4, output_every_s: 0.025}
boundaries: {left: outflow, right: outflow, bottom: wall, top: wall}
initial:
  gas: {rho_kg_m3: 1.0, p_pa: 1.0}
  regions:
    - {box_m: [0.5, 0.0, 1.0, 0.01], gas: {rho_kg_m3: 0.125, p_pa: 0.1}}
)";

}  // namespace

TEST_F(Cli, run_writes_every_output_and_exits_zero) {
  const fs::path scene = write("sod.yaml", kSmallSod);
  const fs::path out = dir_ / "out";
  const Result r = run_cli("run " + scene.string() + " --out " + out.string(), dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* f : {"scene.yaml", "summary.yaml", "series.csv", "final.csv", "fields/run.pvd",
                        "fields/000000.vtr"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // The resolved scene reruns to the same scene.
  EXPECT_EQ(pinblast::emit_scene(pinblast::load_scene((out / "scene.yaml").string())),
            pinblast::emit_scene(pinblast::load_scene(scene.string())));
}

TEST_F(Cli, bad_input_exits_two_with_file_line_and_key) {
  const fs::path scene = write("bad.yaml", std::string(kSmallSod) + "grid2: {nx: 3}\n");
  const Result r = run_cli("run " + scene.string(), dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(scene.string() + ":10:1: grid2: unknown key"), std::string::npos) << r.err;
  EXPECT_EQ(run_cli("run " + (dir_ / "missing.yaml").string(), dir_).code, 2);
  EXPECT_EQ(run_cli("run " + scene.string() + " --set grid.nx=0", dir_).code, 2);
  EXPECT_EQ(run_cli("frobnicate", dir_).code, 2);
}

TEST_F(Cli, silent_surprises_are_refused_with_the_reason) {
  const fs::path missing = dir_ / "missing.yaml";
  Result r = run_cli("run " + missing.string(), dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, missing.string() + ": (file): cannot open file: No such file or directory\n");

  const fs::path empty = write("empty.yaml", "# nothing yet\n");
  r = run_cli("run " + empty.string() + " --out " + (dir_ / "out").string(), dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(empty.string() + ": (document): the file is empty"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "an empty scene ran";

  const fs::path sod = write("sod.yaml", kSmallSod);
  r = run_cli("run " + sod.string() + " --set grid.nx=20 --set time.courant=0", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("--set time.courant=0: time.courant: must be a number in (0, 10]", 0), 0u)
      << r.err;

  r = run_cli("run " + sod.string() + " --set layer.height_m=0.005", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("layer.height_m: the gas model has no layer"), std::string::npos) << r.err;

  r = run_cli("run " + sod.string() + " --set model=reduced", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("sources.x_m: the reduced model predicts the transport of a layer fired by "
                       "sources"),
            std::string::npos)
      << r.err;
}

TEST_F(Cli, max_steps_before_end_is_reported) {
  const fs::path sod = write("sod.yaml", kSmallSod);
  const fs::path out = dir_ / "out";
  Result r = run_cli("run " + sod.string() + " --set time.max_steps=5 --out " + out.string(), dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("pinblast: time.max_steps = 5 reached at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("before time.end_s = 0.05 s"), std::string::npos) << r.err;
  r = run_cli("run " + sod.string() + " --out " + out.string(), dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("time.max_steps ="), std::string::npos) << r.err;
}

TEST_F(Cli, numerical_failure_exits_three_and_keeps_the_last_good_state) {
  const fs::path scene = write("sod.yaml", kSmallSod);
  const fs::path out = dir_ / "out";
  const Result r =
      run_cli("run " + scene.string() + " --set time.courant=5 --out " + out.string(), dir_);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("numerical failure at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cell ("), std::string::npos) << r.err;
  std::ifstream in(out / "final.csv");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
}

TEST_F(Cli, help_lists_the_run_command) {
  const fs::path outp = dir_ / "help.txt";
  const std::string cmd = std::string(PINBLAST_CLI) + " --help > " + outp.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(outp);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("pinblast run SCENE"), std::string::npos);
}

TEST_F(Cli, particle_run_writes_particles_csv_at_every_frame) {
  // A 0.1 x 0.1 m box, 8 x 8 cells, a 0.05 m layer of particles at rest: three frames.
  const fs::path scene = write("particles.yaml", R"(model: particles
domain: {length_m: 0.1, height_m: 0.1, thickness_m: 0.02}
grid: {nx: 8, ny: 8}
time: {end_s: 0.002, courant: 0.4, output_every_s: 0.001}
boundaries: {left: wall, right: wall, bottom: wall, top: outflow}
layer: {height_m: 0.05, porosity: 0.3}
output: {fields: false}
)");
  const fs::path out = dir_ / "out";
  const Result r = run_cli("run " + scene.string() + " --out " + out.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "particles.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t_s,id,x_m,y_m,u_m_s,v_m_s,mass_kg,radius_m");
  std::map<std::string, int> per_frame;
  for (std::string line; std::getline(in, line);) ++per_frame[line.substr(0, line.find(','))];
  ASSERT_EQ(per_frame.size(), 3u);  // t = 0, 0.001, 0.002
  const int n = per_frame.begin()->second;
  EXPECT_GT(n, 0);
  for (const auto& [t, count] : per_frame) EXPECT_EQ(count, n) << "t = " << t;
}

// A rerun into the folder of an earlier run leaves none of the earlier run's files (a particle
// run's particles.csv was drawn over a later continuum run); a folder holding anything pinblast
// did not write is refused, exit 2, and nothing in it is touched.
TEST_F(Cli, rerun_replaces_an_earlier_run_and_refuses_a_folder_it_did_not_make) {
  const fs::path scene = write("sod.yaml", kSmallSod);
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run_cli("run " + scene.string() + " --out " + out.string(), dir_).code, 0);
  for (const char* stale :
       {"particles.csv", "probes.csv", "fields/000099.vtr", "plots/000000.png"}) {
    fs::create_directories((out / stale).parent_path());
    std::ofstream(out / stale) << "from an earlier run";
  }
  const Result r = run_cli("run " + scene.string() + " --out " + out.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* stale : {"particles.csv", "probes.csv", "fields/000099.vtr", "plots"}) {
    EXPECT_FALSE(fs::exists(out / stale)) << stale << " left from the earlier run";
  }
  EXPECT_TRUE(fs::exists(out / "series.csv"));

  std::ofstream(out / "notes.txt") << "mine";
  const Result refused = run_cli("run " + scene.string() + " --out " + out.string(), dir_);
  std::printf("%s", refused.err.c_str());
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("notes.txt"), std::string::npos) << refused.err;
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "series.csv")) << "a refused folder lost a file";
}

// The end of a run answers how much moved, how fast and whether the layer stopped, on stdout and
// in summary.yaml.
TEST_F(Cli, layer_run_prints_and_writes_its_summary) {
  const fs::path scene = write("layer.yaml", R"(model: continuum
domain: {length_m: 0.2, height_m: 0.1, thickness_m: 0.02}
grid: {nx: 16, ny: 8}
time: {end_s: 0.004, output_every_s: 0.002}
boundaries: {left: wall, right: wall, bottom: wall, top: outflow}
layer: {height_m: 0.04}
sources: {x_m: [0.06, 0.14], delay_s: 0.002, energy_j: 5.0}
output: {fields: false}
)");  // a charge whose footprint (4.5 cm wide under the 4 cm layer) fits beside the walls
  const fs::path out = dir_ / "out";
  const std::string cmd = std::string(PINBLAST_CLI) + " run " + scene.string() + " --out " +
                          out.string() + " > " + (dir_ / "stdout.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(dir_ / "stdout.txt");
  std::stringstream printed;
  printed << in.rdbuf();
  std::printf("%s", printed.str().c_str());
  for (const char* line :
       {"transported across x = 0.1 m: ", "kg for the tray's 0.02 m width",
        "transport rate (transported / delay 0.002 s): ", "solid lost through the boundaries: ",
        "layer at the end: ", "wall time"}) {
    EXPECT_NE(printed.str().find(line), std::string::npos) << line;
  }
  std::ifstream y(out / "summary.yaml");
  std::stringstream yaml;
  yaml << y.rdbuf();
  for (const char* key : {"ok: true", "  transported_mass_kg_per_m: ", "  transported_mass_kg: ",
                          "  transport_rate_kg_per_s_per_m: ", "  lost_kg: ",
                          "  solid_speed_mean_m_s: ", "  moving: ", "wall_s: "}) {
    EXPECT_NE(yaml.str().find(key), std::string::npos) << key;
  }
  EXPECT_EQ(yaml.str().find("transport_rate_kg_per_s_per_m: null"), std::string::npos);
}
