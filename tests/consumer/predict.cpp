// A plant's C++ program on the predictor core alone (pinblast::reduced: the standard library
// only, no YAML): the paper scene's transport rate. The plant keeps the calibration's numbers its
// own way; here they are read from the installed calibration's "key: value" lines (the version
// checks and the box are the C ABI's and pinblast predict's, which read it as YAML).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <reduced/predictor.hpp>
#include <reduced/version.hpp>
#include <string>

using namespace pinblast::reduced;

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: predict CALIBRATION.yaml\n"), 2;
  std::map<std::string, double> v;  // "section.key" -> value
  std::ifstream in(argv[1]);
  std::string line, section;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos || line[0] == '#') continue;
    const auto first = line.find_first_not_of(' ');
    const std::string key = line.substr(first, colon - first);
    if (line[0] != ' ')
      section = key;
    else
      v[section + "." + key] = std::strtod(line.c_str() + colon + 1, nullptr);
  }
  Tray t;
  t.length_m = v["tray.length_m"], t.thickness_m = v["tray.thickness_m"];
  t.porosity = v["tray.porosity"], t.grain_density_kg_m3 = v["tray.grain_density_kg_m3"];
  t.gravity_m_s2 = v["tray.gravity_m_s2"], t.ambient_pa = v["tray.ambient_pa"];
  t.gamma = v["tray.gamma"], t.repose_angle_deg = v["tray.repose_angle_deg"];
  Settings s;
  s.cells = static_cast<int>(v["settings.cells"]);
  s.read_after_last_firing_s = v["settings.read_after_last_firing_s"];
  s.max_settle_s = v["settings.max_settle_s"];
  s.max_steps = static_cast<long>(v["settings.max_steps"]);
  std::array<double, kCoefficientCount> c{};
  for (std::size_t k = 0; k < kCoefficientCount; ++k)
    c[k] = v["coefficients." + std::string(kCoefficientNames[k])];

  const Model model(t, from_array(c), s);  // read-only: share it between threads
  Workspace ws(s.cells);                   // one per thread; predict() allocates nothing
  Operating op;                            // the paper scene: 0.03 s, 5e5 Pa, 40 J, 0.17 m
  op.x_m[0] = 0.425, op.x_m[1] = 0.575, op.sources = 2;
  Prediction p;
  const Status st = model.predict(op, ws, p);  // noexcept; a status, never an exception
  if (st != Status::ok && st != Status::not_settled)
    return std::fprintf(stderr, "predict: %s\n", status_text(st).data()), 1;
  std::printf("%.9g,%.9g\n", p.transported_mass_kg_per_m, p.transport_rate_kg_per_s_per_m);
  return 0;
}
