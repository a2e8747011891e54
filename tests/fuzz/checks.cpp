#include "tests/fuzz/checks.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/scene/scene_yaml.hpp"

namespace pinblast::fuzz {

namespace {

// A promise of the loaders broken: a finding, reported as a crash (the fuzzer keeps the input).
[[noreturn]] void broken(const std::string& what) {
  std::fprintf(stderr, "pinblast fuzz: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

void round_trip(const Scene& scene) {
  const std::string emitted = emit_scene(scene);
  Scene back;
  try {
    back = parse_scene(emitted, "emitted");
  } catch (const SceneError& e) {
    broken("the loader refuses its own emitted scene: " + std::string(e.what()) + "\n" + emitted);
  }
  if (!(back == scene))
    broken("the emitted scene reads back to another scene:\n" + emitted + "\nread back as\n" +
           emit_scene(back));
}

std::string paper_scene_text() {
  const std::string path = std::string(PINBLAST_SOURCE_DIR) + "/scenes/paper-fig2.yaml";
  std::ifstream in(path, std::ios::binary);
  if (!in) broken("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// More overrides than a command line holds add nothing but time.
constexpr std::size_t kMaxOverrides = 64;

}  // namespace

void scene_text(const std::string& text) {
  Scene scene;
  try {
    scene = parse_scene(text, "fuzz.yaml");
  } catch (const SceneError&) {
    return;
  }
  round_trip(scene);
}

void set_overrides(const std::string& text) {
  static const std::string base = paper_scene_text();
  std::vector<std::string> overrides;
  std::istringstream lines(text);
  for (std::string line; overrides.size() < kMaxOverrides && std::getline(lines, line);)
    overrides.push_back(line);
  Scene scene;
  try {
    scene = parse_scene(base, "paper-fig2.yaml", overrides);
  } catch (const SceneError&) {
    return;
  }
  round_trip(scene);
}

void calibration_text(const std::string& text) {
  using reduced::CalibrationFileError;
  reduced::Calibration c;
  try {
    c = reduced::parse_calibration(text, "fuzz.yaml");
  } catch (const CalibrationFileError&) {
    return;
  }
  const std::string emitted = reduced::emit_calibration(c);
  std::string again;
  try {
    again = reduced::emit_calibration(reduced::parse_calibration(emitted, "emitted"));
  } catch (const CalibrationFileError& e) {
    broken("the loader refuses its own emitted calibration: " + std::string(e.what()) + "\n" +
           emitted);
  }
  if (again != emitted)
    broken("the emitted calibration reads back to another:\n" + emitted + "\nread back as\n" +
           again);
}

Check check_named(const std::string& name) {
  if (name == "scene") return scene_text;
  if (name == "set") return set_overrides;
  if (name == "calibration") return calibration_text;
  throw std::invalid_argument("no fuzz target named '" + name + "'");
}

}  // namespace pinblast::fuzz
