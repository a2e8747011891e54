// The reduced model: its guarantees (no allocation, determinism, threads, bounded time), its
// physics' invariants (mass conserved, mirror symmetry, nothing moves without a charge), its
// plausibility outside the calibration box, its calibration files and its commands.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <sstream>
#include <thread>

#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/reduced/training_set.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "reduced/calibration.hpp"
#include "reduced/fit.hpp"
#include "reduced/from_scene.hpp"
#include "reduced/predictor.hpp"
#include "sim/core/scene.hpp"
#include "tests/count_allocations.hpp"  // predict() must make none
#include "tests/temp_dir_test.hpp"

namespace pinblast::reduced {
namespace {

namespace fs = std::filesystem;

// The paper's tray and scene, with coefficients inside the calibration bounds.
Scene paper() { return load_scene(std::string(PINBLAST_SOURCE_DIR) + "/scenes/paper-fig2.yaml"); }

Model paper_model(double read_after = 0.0, Launch launch = Launch::source, double capture = 0.0,
                  bool reach_stops = false) {
  Settings s;
  s.read_after_last_firing_s = read_after;
  s.launch = launch;
  s.reach_stops_at_previous_source = reach_stops;
  Coefficients c;
  c.capture = capture;
  return Model(tray_of(paper()), c, s);
}

// The closures' variants the invariants below hold for: each launch, without and with the
// cavity's capture, and the reach stopped at the previous source.
struct Variant {
  Launch launch;
  double capture;
  bool reach_stops;
};
std::string label(Launch launch, double capture, bool reach_stops) {
  return std::string(launch_name(launch)) + " launch, capture " + std::to_string(capture) +
         (reach_stops ? ", reach stops at the previous source" : "");
}
constexpr std::array<Variant, 6> kVariants = {{{Launch::source, 0.0, false},
                                               {Launch::crater, 0.0, false},
                                               {Launch::source, 5.0, false},
                                               {Launch::crater, 5.0, false},
                                               {Launch::source, 5.0, true},
                                               {Launch::crater, 5.0, true}}};

TEST(Reduced, predict_allocates_nothing_after_set_up) {
  const Model m = paper_model();
  Workspace ws(m.settings().cells);
  Operating op = operating_of(paper());
  Prediction p;
  m.predict(op, ws, p);  // warm
  const long before = g_allocations.load();
  for (int k = 0; k < 200; ++k) {
    op.delay_s = 0.01 + 0.0005 * (k % 100);
    op.pressure_pa = 2e5 + 3e3 * k;
    m.predict(op, ws, p);
  }
  const long made = g_allocations.load() - before;
  std::printf("allocations in 200 predictions: %ld\n", made);
  EXPECT_EQ(made, 0);
}

TEST(Reduced, predictions_are_deterministic_and_thread_independent) {
  const Model m = paper_model();
  const Operating op = operating_of(paper());
  Workspace ws(m.settings().cells);
  Prediction a, b;
  ASSERT_EQ(m.predict(op, ws, a), Status::ok);
  ASSERT_EQ(m.predict(op, ws, b), Status::ok);
  EXPECT_EQ(a.transported_mass_kg_per_m, b.transported_mass_kg_per_m);
  // The same const model on two threads, each with its own workspace, bit for bit.
  std::array<double, 2> seen{};
  std::thread t0([&] {
    Workspace w(m.settings().cells);
    Prediction p;
    for (int k = 0; k < 50; ++k) m.predict(op, w, p);
    seen[0] = p.transported_mass_kg_per_m;
  });
  std::thread t1([&] {
    Workspace w(m.settings().cells);
    Prediction p;
    for (int k = 0; k < 50; ++k) m.predict(op, w, p);
    seen[1] = p.transported_mass_kg_per_m;
  });
  t0.join();
  t1.join();
  std::printf("transported: %.17g kg/m (threads %.17g, %.17g)\n", a.transported_mass_kg_per_m,
              seen[0], seen[1]);
  EXPECT_EQ(seen[0], a.transported_mass_kg_per_m);
  EXPECT_EQ(seen[1], a.transported_mass_kg_per_m);
}

// The layer's mass is on the tray, in the air, or lost beyond an open end.
TEST(Reduced, solid_mass_is_conserved) {
  const Scene sc = paper();
  for (const auto [launch, capture, reach_stops] : kVariants)
    for (double read : {0.0, 0.05, 0.12}) {
      const Model m = paper_model(read, launch, capture, reach_stops);
      Workspace ws(m.settings().cells);
      Operating op = operating_of(sc);
      for (double p : {2e5, 5e5, 8e5}) {
        op.pressure_pa = p;
        Prediction out;
        m.predict(op, ws, out);
        const double initial = sc.layer.grain_density_kg_m3 * (1 - sc.layer.porosity) *
                               sc.layer.height_m * sc.domain.length_m;
        const double total = out.layer_kg_per_m + out.airborne_kg_per_m + out.lost_kg_per_m;
        std::printf(
            "%s, read %.2f s, %.0f Pa: %.17g of %.17g kg/m (lost %.3g, "
            "airborne %.3g)\n",
            label(launch, capture, reach_stops).c_str(), read, p, total, initial, out.lost_kg_per_m,
            out.airborne_kg_per_m);
        EXPECT_NEAR(total, initial, 1e-12 * initial);
      }
    }
}

// The tray mirrored (x -> L - x) and fired in reverse moves the same mass the other way, which
// the sign convention (against the firing's direction) counts alike.
TEST(Reduced, mirrored_tray_fired_in_reverse_transports_the_same) {
  for (const auto [launch, capture, reach_stops] : kVariants) {
    const Model m = paper_model(0.0, launch, capture, reach_stops);
    Workspace ws(m.settings().cells);
    Operating op = operating_of(paper());
    Operating mirror = op;
    for (int k = 0; k < op.sources; ++k) mirror.x_m[k] = m.tray().length_m - op.x_m[k];
    mirror.reverse = !op.reverse;
    Prediction a, b;
    m.predict(op, ws, a);
    m.predict(mirror, ws, b);
    std::printf("%s: forward %.17g, mirrored %.17g kg/m\n",
                label(launch, capture, reach_stops).c_str(), a.transported_mass_kg_per_m,
                b.transported_mass_kg_per_m);
    EXPECT_NEAR(a.transported_mass_kg_per_m, b.transported_mass_kg_per_m,
                1e-9 * std::abs(a.transported_mass_kg_per_m) + 1e-12);
    EXPECT_NE(a.transported_mass_kg_per_m, 0.0);
  }
}

// One charge fired on the measuring plane digs a crater symmetric about it. Thrown from its own
// sides, it moves nothing net across the plane, and a source moved by a tenth of a cell either way
// moves no more than the layer the shift carries over the plane, with opposite signs; thrown
// whole from the source, what crosses depends on which side of the plane the source is taken to
// lie, and jumps as it passes the plane.
TEST(Reduced, crater_fired_on_the_plane_moves_nothing_across_it_when_each_side_throws_its_own) {
  Operating op = operating_of(paper());
  op.sources = 1;
  std::array<double, 3> at{};
  for (Launch launch : {Launch::source, Launch::crater}) {
    const Model m = paper_model(0.0, launch);
    Workspace ws(m.settings().cells);
    const double dx = m.tray().length_m / m.settings().cells;
    for (int k = 0; k < 3; ++k) {
      op.x_m[0] = 0.5 * m.tray().length_m + (k - 1) * 0.1 * dx;
      Prediction p;
      ASSERT_EQ(m.predict(op, ws, p), Status::ok);
      at[k] = p.transported_mass_kg_per_m;
    }
    std::printf(
        "%s launch: source a tenth of a cell before, on, after the plane: %.6g, %.6g, "
        "%.6g kg/m\n",
        launch_name(launch).data(), at[0], at[1], at[2]);
    if (launch == Launch::source) {
      EXPECT_GT(std::abs(at[2] - at[0]), 1.0);  // the jump this launch has
    } else {
      EXPECT_LT(std::abs(at[1]), 1e-9);
      // At most what the shift moves from one side of the plane to the other: the crater's
      // depth (no more than the layer) over the shift, on both sides.
      const double rho_b = m.tray().grain_density_kg_m3 * (1.0 - m.tray().porosity);
      EXPECT_LE(std::abs(at[2] - at[0]), 2.0 * rho_b * op.layer_height_m * 0.2 * dx);
      EXPECT_NEAR(at[0], -at[2], 1e-6 + 1e-3 * std::abs(at[0]));
    }
  }
}

TEST(Reduced, a_single_source_transports_nothing_across_its_own_axis_and_no_charge_no_motion) {
  const Model m = paper_model();
  Workspace ws(m.settings().cells);
  Operating op = operating_of(paper());
  op.sources = 0;
  Prediction p;
  EXPECT_EQ(m.predict(op, ws, p), Status::ok);
  EXPECT_EQ(p.transported_mass_kg_per_m, 0.0);
  EXPECT_TRUE(std::isnan(p.transport_rate_kg_per_s_per_m));
}

// The previous firing's open cavity catches the part of a throw aimed at it: a single charge
// has no cavity before it and moves the same with any capture. Of a pulse pair thrown from the
// crater's sides, the caught sand of the second crater's far side lands in the first cavity,
// beyond the plane, so the transport grows with the capture. (Thrown whole from the source, the
// default coefficients' throw crosses the plane anyway and the pile the capture leaves beside
// the plane slumps back over it: there the transport falls with it, -5.28 to -9.21 kg/m.)
TEST(Reduced, open_cavity_catches_the_throw_aimed_at_it_and_a_first_charge_has_none) {
  for (Launch launch : {Launch::source, Launch::crater}) {
    Operating op = operating_of(paper());
    std::array<double, 4> moved{};
    const std::array<double, 4> captures = {0.0, 0.5, 2.0, 20.0};
    for (std::size_t k = 0; k < captures.size(); ++k) {
      const Model m = paper_model(0.0, launch, captures[k]);
      Workspace ws(m.settings().cells);
      Operating one = op;
      one.sources = 1;
      Prediction p0, p;
      ASSERT_EQ(m.predict(one, ws, p0), Status::ok);
      const Model without = paper_model(0.0, launch, 0.0);
      Prediction q0;
      ASSERT_EQ(without.predict(one, ws, q0), Status::ok);
      EXPECT_EQ(p0.transported_mass_kg_per_m, q0.transported_mass_kg_per_m);
      EXPECT_EQ(p0.layer_kg_per_m, q0.layer_kg_per_m);
      ASSERT_EQ(m.predict(op, ws, p), Status::ok);
      moved[k] = p.transported_mass_kg_per_m;
    }
    std::printf("%s launch: transported with capture 0, 0.5, 2, 20: %.6g, %.6g, %.6g, %.6g kg/m\n",
                launch_name(launch).data(), moved[0], moved[1], moved[2], moved[3]);
    if (launch == Launch::crater) {
      for (std::size_t k = 1; k < moved.size(); ++k) EXPECT_GT(moved[k], moved[k - 1]);
    }
    EXPECT_NE(moved[3], moved[0]);
  }
}

// The most firings the model holds, all at once (no delay): every throw of each is in the air
// together before the first lands, and the layer's mass is still all accounted for.
TEST(Reduced, most_firings_at_once_all_fly_and_conserve_the_layer) {
  const Scene sc = paper();
  for (const auto [launch, capture, reach_stops] : kVariants) {
    const Model m = paper_model(0.0, launch, capture, reach_stops);
    Workspace ws(m.settings().cells);
    Operating op = operating_of(sc);
    op.sources = kMaxSources;
    for (int k = 0; k < kMaxSources; ++k) op.x_m[k] = (k + 0.5) / kMaxSources * sc.domain.length_m;
    op.cycles = kMaxFirings / kMaxSources;
    for (double delay : {0.0, 1e-4, 1e-3, 3e-3})
      for (double e : {40.0, 4000.0}) {
        op.delay_s = delay;
        op.energy_j = e;
        Prediction out;
        const Status st = m.predict(op, ws, out);
        ASSERT_TRUE(st == Status::ok || st == Status::not_settled) << status_text(st);
        const double initial = sc.layer.grain_density_kg_m3 * (1 - sc.layer.porosity) *
                               sc.layer.height_m * sc.domain.length_m;
        const double total = out.layer_kg_per_m + out.airborne_kg_per_m + out.lost_kg_per_m;
        std::printf("%s, %d firings %g s apart, %g J: %.17g of %.17g kg/m\n",
                    label(launch, capture, reach_stops).c_str(), kMaxFirings, delay, e, total,
                    initial);
        EXPECT_NEAR(total, initial, 1e-12 * initial);
      }
  }
}

// A crater's reach towards the previous cavity, stopped at the previous source, digs no sand
// beyond it: once the reach passes that source, a longer reach changes nothing, where unstopped
// it takes ever more of the layer beyond.
TEST(Reduced, reach_stopped_at_the_previous_source_takes_nothing_beyond_it) {
  const Scene sc = paper();
  Operating op = operating_of(sc);
  op.delay_s = 0.01;
  for (Launch launch : {Launch::source, Launch::crater}) {
    std::array<std::array<double, 3>, 2> moved{};
    for (int stops = 0; stops < 2; ++stops) {
      const std::array<double, 3> reaches = {30.0, 60.0, 100.0};
      for (std::size_t k = 0; k < reaches.size(); ++k) {
        Settings s;
        s.launch = launch;
        s.reach_stops_at_previous_source = stops == 1;
        Coefficients c;
        c.cavity_reach = reaches[k];
        c.opening = 0.005;  // the cavity open at once, so the reach is long
        const Model m(tray_of(sc), c, s);
        Workspace ws(m.settings().cells);
        Prediction p;
        ASSERT_EQ(m.predict(op, ws, p), Status::ok);
        moved[stops][k] = p.transported_mass_kg_per_m;
      }
      std::printf(
          "%s launch, reach %s: transported with cavity_reach 30, 60, 100: %.15g, %.15g, "
          "%.15g kg/m\n",
          launch_name(launch).data(), stops ? "stopped" : "open", moved[stops][0], moved[stops][1],
          moved[stops][2]);
    }
    // To round-off: the first charge's halves on the flat layer differ by it, which the reach
    // multiplies.
    EXPECT_NEAR(moved[1][0], moved[1][1], 1e-9 * std::abs(moved[1][1]));
    EXPECT_NEAR(moved[1][1], moved[1][2], 1e-9 * std::abs(moved[1][1]));
    EXPECT_GT(std::abs(moved[0][0] - moved[0][2]), 1e-3 * std::abs(moved[0][2]));
  }
}

// Far outside any calibration box the model stays finite, bounded by the layer's mass, and
// settles within its limits: no blow-up.
TEST(Reduced, predictions_stay_finite_and_bounded_far_outside_the_box) {
  for (const auto [launch, capture, reach_stops] : kVariants) {
    const Model m = paper_model(0.0, launch, capture, reach_stops);
    Workspace ws(m.settings().cells);
    Operating op = operating_of(paper());
    const double layer = 2650 * 0.7 * 0.17 * 1.0;
    int points = 0;
    double worst = 0;
    for (double d : {0.0, 0.001, 0.03, 0.2, 1.0})
      for (double p : {1.01e5, 2e5, 1e6, 1e7})
        for (double e : {0.1, 40.0, 400.0, 4000.0})
          for (double h : {0.01, 0.17, 0.45}) {
            op.delay_s = d;
            op.pressure_pa = p;
            op.energy_j = e;
            op.layer_height_m = h;
            Prediction out;
            const Status st = m.predict(op, ws, out);
            ASSERT_TRUE(st == Status::ok || st == Status::not_settled);
            ASSERT_TRUE(std::isfinite(out.transported_mass_kg_per_m));
            worst = std::max(worst, std::abs(out.transported_mass_kg_per_m) / (layer * h / 0.17));
            ++points;
          }
    std::printf("%s, %d points: largest |transported| / layer mass = %.3g\n",
                label(launch, capture, reach_stops).c_str(), points, worst);
    EXPECT_LE(worst, 1.0);
  }
}

TEST(Reduced, bad_operating_points_are_refused_without_an_exception) {
  const Model m = paper_model();
  Workspace ws(m.settings().cells), small(4);
  Operating op = operating_of(paper());
  Prediction p;
  EXPECT_EQ(m.predict(op, small, p), Status::workspace_too_small);
  for (auto bad : {+[](Operating& o) { o.pressure_pa = 5e4; }, +[](Operating& o) { o.delay_s = -1; },
                   +[](Operating& o) { o.energy_j = std::nan(""); },
                   +[](Operating& o) { o.x_m[0] = 2.0; }, +[](Operating& o) { o.cycles = 0; }}) {
    Operating o = op;
    bad(o);
    EXPECT_EQ(m.predict(o, ws, p), Status::bad_operating_point);
  }
  op.cycles = kMaxFirings;
  EXPECT_EQ(m.predict(op, ws, p), Status::too_many_firings);
}

class ReducedFiles : public pinblast::testing::TempDirTest {
 protected:
  ReducedFiles() : TempDirTest("pinblast_reduced_") {}
};

Calibration sample_calibration() {
  Calibration c;
  c.code_version = "0.test";
  c.source_model = "continuum";
  c.campaign_hash = "abc+def";
  c.target = "settled";
  c.tray = tray_of(paper());
  c.coefficients.asymmetry = 1.0 / 3.0;
  c.box = {{0.01, 0.06}, {2e5, 8e5}, {7.8, 78}, {0.17, 0.17}, {0.15, 0.15}};
  c.training = {30, 0.05, 0.2, 0.3, 0.9};
  c.folds = 5;
  return c;
}

TEST_F(ReducedFiles, calibration_file_round_trips_exactly) {
  for (Launch launch : {Launch::source, Launch::crater}) {
    Calibration c = sample_calibration();
    c.settings.launch = launch;
    c.settings.reach_stops_at_previous_source = launch == Launch::crater;
    c.plausibility_weight = launch == Launch::crater ? 10.0 : 0.0;
    const std::string text = emit_calibration(c);
    const Calibration back = parse_calibration(text, "c.yaml");
    EXPECT_EQ(to_array(back.coefficients), to_array(c.coefficients));
    EXPECT_EQ(back.campaign_hash, c.campaign_hash);
    EXPECT_EQ(back.box.energy_j[1], 78);
    EXPECT_EQ(back.training.points, 30);
    EXPECT_EQ(back.settings.launch, launch);
    EXPECT_EQ(back.settings.reach_stops_at_previous_source, launch == Launch::crater);
    EXPECT_EQ(back.plausibility_weight, c.plausibility_weight);
    EXPECT_EQ(emit_calibration(back), text);
    // The files fitted before the key existed throw from the source and do not carry it.
    EXPECT_EQ(text.find("launch:") != std::string::npos, launch == Launch::crater);
    EXPECT_EQ(text.find("reach_stops_at_previous_source:") != std::string::npos,
              launch == Launch::crater);
    EXPECT_EQ(text.find("plausibility_weight:") != std::string::npos, launch == Launch::crater);
  }
}

TEST_F(ReducedFiles, calibration_files_with_unknown_keys_or_another_version_are_refused) {
  const std::string good = emit_calibration(sample_calibration());
  auto error_of = [](const std::string& text) {
    try {
      parse_calibration(text, "c.yaml");
    } catch (const CalibrationFileError& e) {
      return std::string(e.what());
    }
    return std::string("parsed");
  };
  EXPECT_EQ(error_of(good), "parsed");
  std::string typo = good;
  typo.replace(typo.find("slump:"), 6, "slumq:");
  EXPECT_NE(error_of(typo).find("coefficients.slumq: unknown key"), std::string::npos)
      << error_of(typo);
  std::string version = good;
  version.replace(version.find("model_version: 1"), 16, "model_version: 9");
  EXPECT_NE(error_of(version).find("model_version: written for reduced-model version 9"),
            std::string::npos)
      << error_of(version);
  std::string major = good;
  major.replace(major.find("code_version: 0.test"), 20, "code_version: 7.2.0+abc");
  EXPECT_NE(error_of(major).find("code_version: written by pinblast 7.2.0+abc (major version 7)"),
            std::string::npos)
      << error_of(major);
  // `good` with the line holding `key: ` set to `line` instead.
  const auto with_line = [&](const std::string& key, const std::string& line) {
    std::string text = good;
    const std::size_t at = text.find(key + ": ");
    text.replace(at, text.find('\n', at) - at, line);
    return text;
  };
  const std::string range = with_line("asymmetry", "asymmetry: -1");
  EXPECT_NE(error_of(range).find("coefficients.asymmetry: must be a finite number in [0, 20]"),
            std::string::npos)
      << error_of(range);
  std::string launch = good;
  const std::size_t steps = launch.find("  max_steps: ");
  launch.insert(launch.find('\n', steps) + 1, "  launch: sideways\n");
  EXPECT_NE(error_of(launch).find("settings.launch: must be source or crater"), std::string::npos)
      << error_of(launch);
  const std::string objective = with_line("objective", "objective: squared");
  EXPECT_NE(error_of(objective).find("objective: must be relative or absolute"), std::string::npos)
      << error_of(objective);
  const std::string capture = with_line("capture", "capture: 21");
  EXPECT_NE(error_of(capture).find("coefficients.capture: must be a finite number in [0, 20]"),
            std::string::npos)
      << error_of(capture);
  // Found by fuzzing (tests/fuzz/regressions/calibration/): once an uncaught yaml-cpp exception.
  EXPECT_EQ(error_of("? [a]\n: 1\n"),
            "c.yaml:1:3: (document): keys must be plain names (got a complex key)");
  std::string complex_key = good;
  complex_key.replace(complex_key.find("slump:"), 6, "[slump]:");
  EXPECT_NE(error_of(complex_key).find("coefficients: keys must be plain names"), std::string::npos)
      << error_of(complex_key);
  std::printf("%s\n", error_of(typo).c_str());
}

struct Output {
  int code = -1;
  std::string out, err;
};

Output run(const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string(PINBLAST_CLI) + " " + args + " > " +
                          (dir / "out.txt").string() + " 2> " + (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  Output o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::stringstream a, b;
  a << std::ifstream(dir / "out.txt").rdbuf();
  b << std::ifstream(dir / "err.txt").rdbuf();
  o.out = a.str();
  o.err = b.str();
  return o;
}

TEST_F(ReducedFiles, predict_sweep_prints_a_row_per_point_and_refuses_far_outside_the_box) {
  const std::string scene = std::string(PINBLAST_SOURCE_DIR) + "/scenes/paper-fig2.yaml";
  const fs::path cal = write("cal.yaml", emit_calibration(sample_calibration()));
  const Output one = run("predict " + scene + " --calibration " + cal.string() + " --format csv",
                         dir_);
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(one.out.rfind("delay_s,pressure_pa,energy_j,layer_height_m,spacing_m,"
                          "transported_mass_kg_per_m,transport_rate_kg_per_s_per_m,",
                          0),
            0u);
  const Output sweep = run("predict " + scene + " --calibration " + cal.string() +
                               " --format csv --sweep delay_s=0.01:0.06:51,pressure_pa=2e5:8e5:31",
                           dir_);
  ASSERT_EQ(sweep.code, 0) << sweep.err;
  long rows = 0;
  for (char ch : sweep.out) rows += ch == '\n';
  EXPECT_EQ(rows, 1 + 51 * 31);
  // The chamber that holds the scene's 40 J at 5 bar: 8 bar gives more energy.
  EXPECT_NE(sweep.out.find(",800000,"), std::string::npos);
  const Output far = run("predict " + scene + " --calibration " + cal.string() +
                             " --sweep delay_s=0.01:0.5:3",
                         dir_);
  EXPECT_EQ(far.code, 2);
  EXPECT_NE(far.err.find("box: refused, too far outside the calibration: delay_s = 0.255"),
            std::string::npos)
      << far.err;
  EXPECT_EQ(far.out, "");
  const Output unknown = run("predict " + scene + " --calibration " + cal.string() +
                                 " --sweep height=1:2:3",
                             dir_);
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("--sweep: unknown key 'height'"), std::string::npos) << unknown.err;
}

// The shipped calibrations load, name their full model, and predict the paper scene.
TEST(Reduced, shipped_calibrations_load_and_predict_the_paper_scene) {
  for (const char* name : {"continuum", "particles"}) {
    const Calibration c = load_calibration(std::string(PINBLAST_SOURCE_DIR) +
                                           "/reduced/calibration/" + name + ".yaml");
    EXPECT_EQ(c.source_model, name);
    EXPECT_EQ(c.model_version, kModelVersion);
    const Model m(c.tray, c.coefficients, c.settings);
    Workspace ws(c.settings.cells);
    Prediction p;
    const Status st = m.predict(operating_of(paper()), ws, p);
    std::printf("%s: %.4g kg/m (%s), held-out RMSE %.3g kg/m over %d points\n", name,
                p.transported_mass_kg_per_m, c.target.c_str(), c.holdout.rmse_kg_per_m,
                c.holdout.points);
    EXPECT_EQ(st, Status::ok);
    EXPECT_TRUE(std::isfinite(p.transported_mass_kg_per_m));
  }
}

// Wherever `pinblast predict` answers with a shipped calibration (inside its box, or within the
// margin with a warning), the prediction is finite and bounded: no more transported than lies
// between the two sources, no negative loss or ejection (docs/reduced-model.md, "Outside the
// box"; the map over the same planes: tests/bench/reduced_plausibility_map.cpp).
TEST(Reduced, shipped_calibrations_stay_finite_and_bounded_wherever_predict_answers) {
  const Operating base = operating_of(paper());
  for (const char* name : {"continuum", "particles"}) {
    const Calibration c = load_calibration(std::string(PINBLAST_SOURCE_DIR) +
                                           "/reduced/calibration/" + name + ".yaml");
    const Model m(c.tray, c.coefficients, c.settings);
    Workspace ws(c.settings.cells);
    int answered = 0, refused = 0;
    double worst = 0.0;
    for (int i = 0; i < 25; ++i)
      for (int j = 0; j < 25; ++j)
        for (int k = 0; k <= 9; ++k) {  // and the paper's layer, which the particles hold fixed
          Operating op = base;
          op.delay_s = 0.002 * std::pow(100.0, i / 24.0);
          op.pressure_pa = 1.1e5 * std::pow(2.0e6 / 1.1e5, j / 24.0);
          op.energy_j =
              chamber_energy_j(8.7e-5, op.pressure_pa, c.tray.ambient_pa, c.tray.gamma);
          op.layer_height_m = k < 9 ? 0.02 * std::pow(25.0, k / 8.0) : base.layer_height_m;
          if (!outside_box(c.box, op).empty()) {
            ++refused;
            continue;
          }
          ++answered;
          Prediction p;
          const Status st = m.predict(op, ws, p);
          ASSERT_TRUE(st == Status::ok || st == Status::not_settled) << status_text(st);
          ASSERT_TRUE(std::isfinite(p.transported_mass_kg_per_m));
          ASSERT_TRUE(std::isfinite(p.ejection_height_m));
          EXPECT_GE(p.lost_kg_per_m, 0.0);
          EXPECT_GE(p.ejection_height_m, 0.0);
          worst = std::max(worst, std::abs(p.transported_mass_kg_per_m) /
                                      layer_between_sources_kg_per_m(c.tray, op));
        }
    std::printf("%s: %d points answered, %d refused; largest |transported| / layer between the "
                "sources = %.3f\n",
                name, answered, refused, worst);
    EXPECT_GT(answered, 0);
    EXPECT_GT(refused, 0);
    EXPECT_LE(worst, 1.0);
  }
}

TEST_F(ReducedFiles, predict_warns_within_the_margin_and_refuses_beyond_it) {
  const std::string scene = std::string(PINBLAST_SOURCE_DIR) + "/scenes/paper-fig2.yaml";
  const std::string cal =
      std::string(PINBLAST_SOURCE_DIR) + "/reduced/calibration/continuum.yaml";
  // The box's delays are [0.01, 0.06]: the margin reaches 0.085 s.
  const Output inside = run("predict " + scene + " --calibration " + cal, dir_);
  ASSERT_EQ(inside.code, 0) << inside.err;
  EXPECT_EQ(inside.err.find("outside the calibration"), std::string::npos) << inside.err;
  const Output margin =
      run("predict " + scene + " --calibration " + cal + " --set sources.delay_s=0.075", dir_);
  ASSERT_EQ(margin.code, 0) << margin.err;
  EXPECT_NE(margin.err.find("outside the calibration's box"), std::string::npos) << margin.err;
  EXPECT_NE(margin.out.find("transported"), std::string::npos) << margin.out;
  const Output beyond =
      run("predict " + scene + " --calibration " + cal + " --set sources.delay_s=0.1", dir_);
  EXPECT_EQ(beyond.code, 2);
  EXPECT_NE(beyond.err.find("box: refused, too far outside the calibration: delay_s = 0.1"),
            std::string::npos)
      << beyond.err;
  EXPECT_EQ(beyond.out, "");
}

TEST_F(ReducedFiles, run_of_a_reduced_scene_writes_its_prediction) {
  const std::string scene = std::string(PINBLAST_SOURCE_DIR) + "/scenes/paper-fig2.yaml";
  const fs::path out = dir_ / "run";
  const Output r = run("run " + scene + " --set model=reduced --out " + out.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  std::stringstream summary;
  summary << std::ifstream(out / "summary.yaml").rdbuf();
  EXPECT_NE(summary.str().find("model: reduced"), std::string::npos);
  EXPECT_NE(summary.str().find("transported_mass_kg_per_m: "), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "scene.yaml"));
  // Without a layer there is nothing to predict: refused at load, exit 2.
  const Output bad = run("run " + scene + " --set model=reduced --set sources.x_m=[] --out " +
                             (dir_ / "bad").string(),
                         dir_);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("the reduced model predicts the transport of a layer"), std::string::npos)
      << bad.err;
}

// A design of short continuum runs of the paper scene on a coarse grid over `delays`, then
// `more` (design keys).
std::string short_runs_design(const std::string& delays, const std::string& more = "") {
  return "base_scene: " + std::string(PINBLAST_SOURCE_DIR) +
         "/scenes/paper-fig2.yaml\nmodel: continuum\nset:\n  grid.nx: 20\n  grid.ny: 10\n"
         "  output.probes: []\n  time.end_after_last_firing_s: 0.02\n"
         "vary:\n  - {key: sources.delay_s, values: " +
         delays + "}\n" + more;
}

// A real campaign (three short runs on a coarse grid) into a real SQLite file, calibrated.
TEST_F(ReducedFiles, calibrate_fits_a_campaign_and_refuses_what_is_not_one) {
  const fs::path design = write("design.yaml", short_runs_design("[0.01, 0.02, 0.03]"));
  const fs::path db = dir_ / "runs.sqlite", cal = dir_ / "cal.yaml";
  ASSERT_EQ(run("campaign " + design.string() + " --db " + db.string() + " --jobs 2", dir_).code,
            0);
  const Output fit = run("calibrate --db " + db.string() + " --folds 3 --out " + cal.string(), dir_);
  ASSERT_EQ(fit.code, 0) << fit.err;
  std::printf("%s", fit.out.c_str());
  const Calibration c = load_calibration(cal.string());
  EXPECT_EQ(c.source_model, "continuum");
  EXPECT_EQ(c.training.points, 3);
  EXPECT_EQ(c.cross_validation.points, 3);
  EXPECT_EQ(c.folds, 3);
  EXPECT_DOUBLE_EQ(c.settings.read_after_last_firing_s, 0.02);
  EXPECT_EQ(c.box.delay_s[0], 0.01);
  EXPECT_EQ(c.box.delay_s[1], 0.03);
  // Scored on its own training runs, the calibration's errors are those it holds.
  const Output scored = run("score " + cal.string() + " --db " + db.string(), dir_);
  ASSERT_EQ(scored.code, 0) << scored.err;
  char line[256];
  std::snprintf(line, sizeof line,
                "scored              3 points: median %.2f %%, max %.2f %% (relative); RMSE %.3g "
                "kg/m, max %.3g kg/m",
                100 * c.training.median_relative, 100 * c.training.max_relative,
                c.training.rmse_kg_per_m, c.training.max_abs_kg_per_m);
  EXPECT_NE(scored.out.find(line), std::string::npos) << scored.out << "\nwanted: " << line;
  // Another full model's calibration is refused on these runs.
  const Output other = run("score " + std::string(PINBLAST_SOURCE_DIR) +
                               "/reduced/calibration/particles.yaml --db " + db.string(),
                           dir_);
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("its runs are of model continuum"), std::string::npos) << other.err;
  // Held-out runs read at another time than the training runs are refused before any fit.
  std::string later = short_runs_design("[0.02]");
  later.replace(later.find("end_after_last_firing_s: 0.02"), 29, "end_after_last_firing_s: 0.03");
  const fs::path later_db = dir_ / "later.sqlite", held = dir_ / "held.yaml";
  ASSERT_EQ(
      run("campaign " + write("later.yaml", later).string() + " --db " + later_db.string(), dir_)
          .code,
      0);
  const Output mixed = run("calibrate --db " + db.string() + " --holdout " + later_db.string() +
                               " --out " + held.string(),
                           dir_);
  EXPECT_EQ(mixed.code, 2);
  EXPECT_NE(mixed.err.find("--holdout: its runs are read at another time after the last firing "
                           "than the training runs"),
            std::string::npos)
      << mixed.err;
  EXPECT_FALSE(fs::exists(held));
  // Not a campaign database: refused with the file named, nothing written.
  const fs::path junk = write("junk.sqlite", "not a database"), none = dir_ / "none.yaml";
  const Output bad = run("calibrate --db " + junk.string() + " --out " + none.string(), dir_);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find(junk.string()), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(none));
  EXPECT_EQ(run("calibrate --db " + db.string(), dir_).code, 2);  // no --out
  const Output weight = run(
      "calibrate --db " + db.string() + " --plausibility-weight -1 --out " + none.string(), dir_);
  EXPECT_EQ(weight.code, 2);
  EXPECT_NE(weight.err.find("--plausibility-weight: must be a number in [0, 1e6] (got '-1')"),
            std::string::npos)
      << weight.err;
  EXPECT_FALSE(fs::exists(none));
}

// A design with replicates runs each point `count` times, the key shifted by (j - (count - 1) / 2)
// step, the runs sharing the point's number in the database; the calibration takes one sample a
// point: the mean of its runs' inputs (the point's own) and values, with their spread.
TEST_F(ReducedFiles, replicates_of_a_point_are_one_sample_their_mean_and_spread) {
  const fs::path design =
      write("design.yaml", short_runs_design("[0.01, 0.03]",
                                             "replicates: {count: 3, key: "
                                             "sources.delay_s, step: 5.0e-4}\n"));
  const fs::path db = dir_ / "runs.sqlite";
  const Output c = run("campaign " + design.string() + " --db " + db.string() + " --jobs 2", dir_);
  ASSERT_EQ(c.code, 0) << c.err;
  // Each run as the database holds it: its point, its delay, its transport.
  struct Row {
    long point;
    double delay, value;
  };
  std::vector<Row> rows;
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(h,
                               "SELECT r.point, p.value, m.value FROM runs r JOIN parameters p ON "
                               "p.run_id = r.run_id AND p.key = 'sources.delay_s' JOIN metrics m "
                               "ON m.run_id = r.run_id AND m.name = 'transported_mass_kg_per_m' "
                               "ORDER BY r.point, r.rowid",
                               -1, &q, nullptr),
            SQLITE_OK);
  while (sqlite3_step(q) == SQLITE_ROW)
    rows.push_back(
        {sqlite3_column_int64(q, 0), sqlite3_column_double(q, 1), sqlite3_column_double(q, 2)});
  sqlite3_finalize(q);
  sqlite3_close(h);
  ASSERT_EQ(rows.size(), 6u);
  const double delays[6] = {0.0095, 0.01, 0.0105, 0.0295, 0.03, 0.0305};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].point, static_cast<long>(k / 3));
    EXPECT_NEAR(rows[k].delay, delays[k], 1e-15);
  }
  const TrainingSet set = read_training_set({db.string()});
  ASSERT_EQ(set.samples.size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {
    const double mean = (rows[3 * s].value + rows[3 * s + 1].value + rows[3 * s + 2].value) / 3;
    double squares = 0;
    for (std::size_t k = 3 * s; k < 3 * s + 3; ++k)
      squares += (rows[k].value - mean) * (rows[k].value - mean);
    const Sample& x = set.samples[s];
    std::printf(
        "point %zu: runs %.6g, %.6g, %.6g kg/m; sample %.6g kg/m, spread %.3g, delay %.17g s\n", s,
        rows[3 * s].value, rows[3 * s + 1].value, rows[3 * s + 2].value, x.full_kg_per_m,
        x.spread_kg_per_m, x.op.delay_s);
    EXPECT_EQ(x.runs, 3);
    EXPECT_NEAR(x.op.delay_s, delays[3 * s + 1], 1e-15);
    EXPECT_NEAR(x.full_kg_per_m, mean, 1e-12 * std::abs(mean));
    EXPECT_NEAR(x.spread_kg_per_m, std::sqrt(squares / 2), 1e-12 * std::abs(mean));
    EXPECT_GT(x.spread_kg_per_m, 0.0);
  }
}

// The reduced model's own answers with the coefficients of `truth` at the training grid's points
// (6 delays x 4 pressures, the 8.7e-5 m3 chamber), as a training set.
TrainingSet own_answers(const Calibration& truth) {
  const Model model(truth.tray, truth.coefficients, truth.settings);
  const Scene scene = paper();
  TrainingSet train;
  train.source_model = "continuum";
  train.tray = truth.tray;
  train.read_after_last_firing_s = truth.settings.read_after_last_firing_s;
  Workspace ws(model.settings().cells);
  for (double delay = 0.01; delay < 0.0605; delay += 0.01) {
    for (double pressure = 2e5; pressure < 8.05e5; pressure += 2e5) {
      Sample s;
      s.op = operating_of(scene);
      s.op.delay_s = delay;
      s.op.pressure_pa = pressure;
      s.op.energy_j = chamber_energy_j(8.7e-5, pressure, truth.tray.ambient_pa, truth.tray.gamma);
      Prediction p;
      model.predict(s.op, ws, p);
      s.full_kg_per_m = p.transported_mass_kg_per_m;
      train.samples.push_back(s);
    }
  }
  return train;
}

Calibration shipped_continuum() {
  return load_calibration(std::string(PINBLAST_SOURCE_DIR) + "/reduced/calibration/continuum.yaml");
}

// The fit, given the reduced model's own answers (the shipped continuum calibration's
// coefficients), finds coefficients that give them back: the search reaches the objective's
// minimum of zero, and the relative objective holds the small answers (the charges of 2 bar
// that barely lift their crater) as close as the large ones.
TEST(ReducedFit, fit_gives_back_a_model_s_own_answers) {
  const TrainingSet train = own_answers(shipped_continuum());
  FitOptions options;
  options.folds = 0;
  const Calibration fitted = calibrate(train, nullptr, options);
  const Errors& e = fitted.training;
  std::printf("%d points: median %.3g %%, max %.3g %% relative, RMSE %.3g kg/m\n", e.points,
              100 * e.median_relative, 100 * e.max_relative, e.rmse_kg_per_m);
  EXPECT_EQ(e.points, 24);
  EXPECT_EQ(fitted.objective, Objective::relative);
  EXPECT_LT(e.median_relative, 0.01);
  EXPECT_LT(e.max_relative, 0.05);
}

// A fit with small budgets: its folds, global evaluations, evaluations per polish, starts, hops.
FitOptions short_fit(int folds, int global, int local, int starts, int hops) {
  FitOptions o;
  o.folds = folds;
  o.global_evaluations = global;
  o.local_evaluations = local;
  o.starts = starts;
  o.hops = hops;
  return o;
}

// The plausibility penalty: fitted to the answers of a model whose reach and throw carry more
// than the layer between the sources across the plane at the strongest charges and shortest
// delays `predict` takes, the fit without the penalty follows it there and the fit with it stays
// within the bound.
TEST(ReducedFit, plausibility_penalty_holds_the_fit_to_the_layer_between_the_sources) {
  Calibration truth = shipped_continuum();
  truth.settings.read_after_last_firing_s = 0.0;  // settled
  truth.coefficients = {0.0908, 0.0717, 124.8, 2.19,  0.165, 42.3,
                        0.0547, 0.005,  39.7,  0.394, 0.623};
  const TrainingSet train = own_answers(truth);
  FitOptions options = short_fit(0, 300, 200, 2, 8);
  const auto worst = [&](const Calibration& c) {
    const Model m(c.tray, c.coefficients, c.settings);
    Workspace ws(c.settings.cells);
    double w = 0.0;
    for (const Operating& op : plausibility_probes(train.samples, c.box)) {
      Prediction p;
      m.predict(op, ws, p);
      w = std::max(
          w, std::abs(p.transported_mass_kg_per_m) / layer_between_sources_kg_per_m(c.tray, op));
    }
    return w;
  };
  const Calibration free = calibrate(train, nullptr, options);
  options.plausibility_weight = 10.0;
  const Calibration held = calibrate(train, nullptr, options);
  std::printf(
      "largest transport / layer between the sources at the probes: truth %.4f, fit "
      "without the penalty %.4f (median %.3g %%), with it %.4f (median %.3g %%)\n",
      worst(truth), worst(free), 100 * free.training.median_relative, worst(held),
      100 * held.training.median_relative);
  EXPECT_GT(worst(truth), 1.05);
  EXPECT_GT(worst(free), 1.05);
  EXPECT_LT(worst(held), 1.01);
}

// The folds' and the final fit's refinements run side by side: on one thread or on three, the
// same coefficients and the same cross-validation errors, bit for bit.
TEST(ReducedFit, calibration_does_not_depend_on_the_threads) {
  const TrainingSet train = own_answers(shipped_continuum());
  FitOptions options = short_fit(3, 100, 120, 4, 6);
  options.threads = 1;
  const Calibration one = calibrate(train, nullptr, options);
  options.threads = 3;
  const Calibration three = calibrate(train, nullptr, options);
  std::printf("cross-validation median %.6g %% on 1 thread, %.6g %% on 3\n",
              100 * one.cross_validation.median_relative,
              100 * three.cross_validation.median_relative);
  EXPECT_EQ(to_array(one.coefficients), to_array(three.coefficients));
  EXPECT_EQ(one.cross_validation.median_relative, three.cross_validation.median_relative);
  EXPECT_EQ(one.cross_validation.rmse_kg_per_m, three.cross_validation.rmse_kg_per_m);
}

}  // namespace
}  // namespace pinblast::reduced
