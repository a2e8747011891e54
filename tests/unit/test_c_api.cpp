// The C ABI (pinblast_predict.h) as a C program meets it: errors as statuses with their text (a
// missing file, a bad buffer naming its key, NULL arguments), predictions equal to the C++
// model's bit for bit, shared by threads, and no heap allocation in pinblast_predict().
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "pinblast_predict.h"
#include "reduced/from_scene.hpp"
#include "reduced/predictor.hpp"
#include "tests/count_allocations.hpp"  // operator new, counted

// malloc itself, counted too (what C code and the C++ runtime call beneath operator new). The
// address and thread sanitizers own malloc: under them only operator new is counted.
#if !defined(PINBLAST_SANITIZER_OWNS_MALLOC)
#define PINBLAST_COUNTS_MALLOC 1
extern "C" void* __libc_malloc(std::size_t n);
inline std::atomic<long> g_mallocs{0};
extern "C" void* malloc(std::size_t n) noexcept {
  ++g_mallocs;
  return __libc_malloc(n);
}
#endif

namespace pinblast::reduced {
namespace {

const std::string kContinuum =
    std::string(PINBLAST_SOURCE_DIR) + "/reduced/calibration/continuum.yaml";

std::string text_of(const std::string& path) {
  std::stringstream s;
  s << std::ifstream(path).rdbuf();
  return s.str();
}

std::string last_error() {
  char buf[1024];
  EXPECT_EQ(pinblast_last_error(buf, sizeof buf), PINBLAST_OK);
  return buf;
}

// The paper scene's operating point, both ways.
struct Point {
  Operating op;
  pinblast_operating c;
};
Point paper_point() {
  Point p;
  p.op = operating_of(load_scene(std::string(PINBLAST_SOURCE_DIR) + "/scenes/paper-fig2.yaml"));
  pinblast_operating_defaults(&p.c);
  p.c.delay_s = p.op.delay_s;
  p.c.pressure_pa = p.op.pressure_pa;
  p.c.energy_j = p.op.energy_j;
  p.c.layer_height_m = p.op.layer_height_m;
  p.c.x_m = p.op.x_m.data();
  p.c.sources = p.op.sources;
  p.c.reverse = p.op.reverse;
  p.c.cycles = p.op.cycles;
  p.c.first_fire_s = p.op.first_fire_s;
  return p;
}

// Random points inside the calibration's box (delay, pressure, energy; the layer and sources the
// paper scene's, which the box holds fixed).
std::vector<Point> random_points(const Calibration& cal, int n) {
  std::mt19937_64 rng(14);
  auto in = [&](const double (&r)[2]) { return std::uniform_real_distribution(r[0], r[1])(rng); };
  std::vector<Point> pts(n, paper_point());
  for (Point& p : pts) {
    p.c.delay_s = p.op.delay_s = in(cal.box.delay_s);
    p.c.pressure_pa = p.op.pressure_pa = in(cal.box.pressure_pa);
    p.c.energy_j = p.op.energy_j = in(cal.box.energy_j);
  }
  for (Point& p : pts) p.c.x_m = p.op.x_m.data();  // after the copies
  return pts;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

class CApi : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(pinblast_predictor_from_file(kContinuum.c_str(), &pred_), PINBLAST_OK)
        << last_error();
    ASSERT_EQ(pinblast_workspace_create(pred_, &ws_), PINBLAST_OK) << last_error();
  }
  void TearDown() override {
    EXPECT_EQ(pinblast_workspace_destroy(ws_), PINBLAST_OK);
    EXPECT_EQ(pinblast_predictor_destroy(pred_), PINBLAST_OK);
  }
  pinblast_predictor* pred_ = nullptr;
  pinblast_workspace* ws_ = nullptr;
};

TEST(CApiErrors, a_missing_file_is_a_status_naming_the_file) {
  pinblast_predictor* p = reinterpret_cast<pinblast_predictor*>(&g_allocations);  // overwritten
  EXPECT_EQ(pinblast_predictor_from_file("/nonexistent/cal.yaml", &p), PINBLAST_BAD_CALIBRATION);
  EXPECT_EQ(p, nullptr);
  const std::string why = last_error();
  std::printf("%s\n", why.c_str());
  EXPECT_NE(why.find("/nonexistent/cal.yaml: cannot open"), std::string::npos) << why;
}

TEST(CApiErrors, a_bad_buffer_is_a_status_naming_the_key) {
  std::string text = text_of(kContinuum);
  text.replace(text.find("slump:"), 6, "slumq:");
  pinblast_predictor* p = nullptr;
  EXPECT_EQ(pinblast_predictor_from_buffer(text.data(), text.size(), &p), PINBLAST_BAD_CALIBRATION);
  EXPECT_EQ(p, nullptr);
  std::string why = last_error();
  std::printf("%s\n", why.c_str());
  EXPECT_NE(why.find("(buffer):"), std::string::npos) << why;
  EXPECT_NE(why.find("coefficients.slumq: unknown key"), std::string::npos) << why;
  // A calibration of another major version, refused by name.
  text = text_of(kContinuum);
  const std::size_t at = text.find("code_version: ") + 14;
  text.replace(at, text.find('\n', at) - at, "9.0.0+abc");
  EXPECT_EQ(pinblast_predictor_from_buffer(text.data(), text.size(), &p), PINBLAST_BAD_CALIBRATION);
  why = last_error();
  std::printf("%s\n", why.c_str());
  EXPECT_NE(why.find("code_version: written by pinblast 9.0.0+abc (major version 9)"),
            std::string::npos)
      << why;
  // Not YAML at all; and a buffer read only to its length (the text after it is not parsed).
  const char garbage[] = "model_version: [1,";
  EXPECT_EQ(pinblast_predictor_from_buffer(garbage, sizeof garbage - 1, &p),
            PINBLAST_BAD_CALIBRATION);
  text = text_of(kContinuum) + "bogus: 1\n";
  EXPECT_EQ(pinblast_predictor_from_buffer(text.data(), text.size() - 9, &p), PINBLAST_OK)
      << last_error();
  EXPECT_EQ(pinblast_predictor_destroy(p), PINBLAST_OK);
}

TEST_F(CApi, null_arguments_are_refused_with_a_status) {
  pinblast_predictor* p = nullptr;
  pinblast_workspace* w = nullptr;
  Point pt = paper_point();
  pt.c.x_m = pt.op.x_m.data();  // its own sources, not the returned copy's
  pinblast_prediction out;
  double lo[4], hi[4];
  char buf[8];
  EXPECT_EQ(pinblast_predictor_from_file(nullptr, &p), PINBLAST_NULL_ARGUMENT);
  EXPECT_NE(last_error().find("pinblast_predictor_from_file: NULL"), std::string::npos);
  EXPECT_EQ(pinblast_predictor_from_file(kContinuum.c_str(), nullptr), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_predictor_from_buffer(nullptr, 0, &p), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_predictor_from_buffer("x", 1, nullptr), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_workspace_create(nullptr, &w), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_workspace_create(pred_, nullptr), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_predictor_box(nullptr, lo, hi), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_operating_defaults(nullptr), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_predict(nullptr, ws_, &pt.c, &out), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_predict(pred_, nullptr, &pt.c, &out), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_predict(pred_, ws_, nullptr, &out), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_predict(pred_, ws_, &pt.c, nullptr), PINBLAST_NULL_ARGUMENT);
  EXPECT_NE(last_error().find("pinblast_predict: NULL"), std::string::npos);
  pt.c.x_m = nullptr;
  EXPECT_EQ(pinblast_predict(pred_, ws_, &pt.c, &out), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_last_error(nullptr, 8), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_last_error(buf, 0), PINBLAST_NULL_ARGUMENT);
  EXPECT_EQ(pinblast_predictor_destroy(nullptr), PINBLAST_OK);
  EXPECT_EQ(pinblast_workspace_destroy(nullptr), PINBLAST_OK);
  EXPECT_EQ(pinblast_version(nullptr, nullptr, nullptr), PINBLAST_OK);
}

TEST_F(CApi, bad_operating_points_are_statuses_with_their_text) {
  Point pt = paper_point();
  pt.c.x_m = pt.op.x_m.data();  // its own sources, not the returned copy's
  pinblast_prediction out{};
  pt.c.cycles = 0;
  EXPECT_EQ(pinblast_predict(pred_, ws_, &pt.c, &out), PINBLAST_BAD_OPERATING_POINT);
  pt.c.cycles = 1;
  pt.c.sources = 33;
  EXPECT_EQ(pinblast_predict(pred_, ws_, &pt.c, &out), PINBLAST_BAD_OPERATING_POINT);
  pt.c.sources = 2;
  pt.c.cycles = PINBLAST_MAX_FIRINGS;
  EXPECT_EQ(pinblast_predict(pred_, ws_, &pt.c, &out), PINBLAST_TOO_MANY_FIRINGS);
  pt.c.cycles = 1;
  pt.c.delay_s = 10.0;  // far beyond the box
  EXPECT_EQ(pinblast_predict(pred_, ws_, &pt.c, &out), PINBLAST_OUTSIDE_BOX);
  const std::string why = last_error();
  std::printf("%s\n", why.c_str());
  EXPECT_NE(why.find("delay_s = 10 lies outside"), std::string::npos) << why;
}

TEST_F(CApi, predictions_equal_the_cpp_models_bit_for_bit) {
  const Calibration cal = load_calibration(kContinuum);
  const Model m(cal.tray, cal.coefficients, cal.settings);
  Workspace ws(cal.settings.cells);
  std::vector<Point> pts = random_points(cal, 200);
  pts.push_back(paper_point());
  // Each C point reads its own sources: point them there once the vector holds its last point.
  for (Point& p : pts) p.c.x_m = p.op.x_m.data();
  int differ = 0;
  for (const Point& p : pts) {
    Prediction want;
    const Status st = m.predict(p.op, ws, want);
    pinblast_prediction got{};
    const pinblast_status cst = pinblast_predict(pred_, ws_, &p.c, &got);
    EXPECT_EQ(cst, st == Status::ok ? PINBLAST_OK : PINBLAST_NOT_SETTLED) << last_error();
    const bool same = same_bits(got.transported_mass_kg_per_m, want.transported_mass_kg_per_m) &&
                      same_bits(got.transport_rate_kg_per_s_per_m,
                                want.transport_rate_kg_per_s_per_m) &&
                      same_bits(got.steady_rate_kg_per_s_per_m, want.steady_rate_kg_per_s_per_m) &&
                      same_bits(got.ejection_height_m, want.ejection_height_m) &&
                      same_bits(got.lost_kg_per_m, want.lost_kg_per_m) &&
                      same_bits(got.layer_kg_per_m, want.layer_kg_per_m) &&
                      same_bits(got.airborne_kg_per_m, want.airborne_kg_per_m) &&
                      same_bits(got.end_s, want.end_s) && got.steps == want.steps;
    differ += !same;
  }
  pinblast_prediction paper{};
  pinblast_predict(pred_, ws_, &pts.back().c, &paper);
  std::printf("points whose C prediction differs from the C++ one in any bit: %d of %zu "
              "(paper scene: %.9g kg/(s m))\n",
              differ, pts.size(), paper.transport_rate_kg_per_s_per_m);
  EXPECT_EQ(differ, 0);
}

TEST_F(CApi, one_predictor_shared_by_threads_predicts_as_one_thread) {
  const Calibration cal = load_calibration(kContinuum);
  const std::vector<Point> pts = random_points(cal, 64);
  std::vector<double> alone(pts.size()), shared(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    pinblast_prediction out{};
    pinblast_predict(pred_, ws_, &pts[k].c, &out);
    alone[k] = out.transported_mass_kg_per_m;
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      pinblast_workspace* w = nullptr;
      pinblast_workspace_create(pred_, &w);
      for (std::size_t k = t; k < pts.size(); k += 4) {
        pinblast_prediction out{};
        pinblast_predict(pred_, w, &pts[k].c, &out);
        shared[k] = out.transported_mass_kg_per_m;
      }
      pinblast_workspace_destroy(w);
    });
  for (auto& th : threads) th.join();
  int differ = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) differ += !same_bits(alone[k], shared[k]);
  std::printf("points predicted differently on 4 threads: %d of %zu\n", differ, pts.size());
  EXPECT_EQ(differ, 0);
}

TEST_F(CApi, predict_allocates_nothing_after_creation) {
  const std::vector<Point> pts = random_points(load_calibration(kContinuum), 1000);
  pinblast_prediction out{};
  pinblast_predict(pred_, ws_, &pts[0].c, &out);  // warm
  const long news = g_allocations.load();
#ifdef PINBLAST_COUNTS_MALLOC
  const long mallocs = g_mallocs.load();
#endif
  int failed = 0;
  for (const Point& p : pts) {
    const pinblast_status st = pinblast_predict(pred_, ws_, &p.c, &out);
    failed += st != PINBLAST_OK && st != PINBLAST_NOT_SETTLED;
  }
  const long made = g_allocations.load() - news;
#ifdef PINBLAST_COUNTS_MALLOC
  const long malloced = g_mallocs.load() - mallocs;
  std::printf("in %zu predictions through the C ABI: %ld operator new, %ld malloc\n", pts.size(),
              made, malloced);
  EXPECT_EQ(malloced, 0);
#else
  std::printf("in %zu predictions through the C ABI: %ld operator new (malloc not counted "
              "under the address sanitizer)\n",
              pts.size(), made);
#endif
  EXPECT_EQ(made, 0);
  EXPECT_EQ(failed, 0);
  // The counters see the library's own allocations: a workspace is one.
  pinblast_workspace* w = nullptr;
  pinblast_workspace_create(pred_, &w);
  pinblast_workspace_destroy(w);
  EXPECT_GT(g_allocations.load() - news, made);
#ifdef PINBLAST_COUNTS_MALLOC
  EXPECT_GT(g_mallocs.load() - mallocs, malloced);
#endif
}

}  // namespace
}  // namespace pinblast::reduced
