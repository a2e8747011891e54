// A plant's C++ program on the predictor core alone (pinblast::reduced: no YAML): the paper
// scene's transport rate. The plant keeps the calibration's numbers its own way; here they come
// from the calibration file's "key: value" lines (a tray with open ends).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <reduced/predictor.hpp>
#include <string>

using namespace pinblast::reduced;

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: predict CALIBRATION.yaml\n"), 2;
  std::map<std::string, double> v;
  std::map<std::string, std::string> text;  // the same values as written, for the named ones
  std::ifstream in(argv[1]);
  for (std::string line; std::getline(in, line);) {
    if (const auto colon = line.find(':'); colon != std::string::npos && line[0] == ' ') {
      const std::string key = line.substr(2, colon - 2);
      const auto start = line.find_first_not_of(' ', colon + 1);  // npos: a key with no value
      text[key] = start == std::string::npos ? "" : line.substr(start);
      v[key] = std::strtod(text[key].c_str(), nullptr);
    }
  }
  const Tray tray{v["length_m"],     v["thickness_m"], v["porosity"], v["grain_density_kg_m3"],
                  v["gravity_m_s2"], v["ambient_pa"],  v["gamma"],    v["repose_angle_deg"]};
  Settings set{int(v["cells"]), v["read_after_last_firing_s"], v["max_settle_s"],
               long(v["max_steps"])};
  if (text.count("launch") && !launch_named(text["launch"], set.launch))
    return std::fprintf(stderr, "predict: unknown launch %s\n", text["launch"].c_str()), 2;
  set.reach_stops_at_previous_source = text["reach_stops_at_previous_source"] == "true";
  std::array<double, kCoefficientCount> c{};
  for (std::size_t k = 0; k < kCoefficientCount; ++k) c[k] = v[std::string(kCoefficientNames[k])];

  const Model model(tray, from_array(c), set);  // read-only: share it between threads
  Workspace ws(set.cells);                      // one per thread; predict() allocates nothing
  Operating op;  // the paper scene: 0.03 s, 5e5 Pa, 40 J, 0.17 m (the defaults), two sources
  op.x_m[0] = 0.425, op.x_m[1] = 0.575, op.sources = 2;
  Prediction p;
  const Status st = model.predict(op, ws, p);  // noexcept: a status, never an exception
  if (st != Status::ok && st != Status::not_settled)
    return std::fprintf(stderr, "predict: %s\n", status_text(st).data()), 1;
  std::printf("%.9g,%.9g\n", p.transported_mass_kg_per_m, p.transport_rate_kg_per_s_per_m);
  return 0;
}
