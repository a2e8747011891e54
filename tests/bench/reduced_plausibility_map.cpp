// Where the reduced model's prediction stops being plausible (docs/reduced-model.md, "Outside the
// box"): a calibration's model on the paper tray, far beyond its box in two planes, every point
// classed by what `pinblast predict` does there (inside the box: predicted; within the margin:
// predicted with a warning; beyond: refused) and by the prediction itself, computed regardless:
//
//   implausible  a value not finite, a status other than ok / not_settled, |transported| above
//                the layer's mass over one source spacing (rho_s (1 - phi) h s: what lies between
//                the two sources), lost or ejection height negative, or a transport that changes
//                sign against a weaker charge at the same delay (a stronger blast reversing it)
//
// Usage: reduced_plausibility_map CALIBRATION.yaml SCENE.yaml > map.csv
//   plane delay_pressure: delay 0.002-0.2 s (log) x pressure 1.1-20 bar (log), layer 0.17 m
//   plane delay_height:   delay 0.002-0.2 s (log) x layer height 0.02-0.5 m (log), 5 bar
// the energy following the pressure in the paper's chamber (8.7e-5 m^3). Prints a summary per
// plane and class on stderr. tools/plot_reduced_map.py draws the CSV.
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "interfaces/reduced/calibration_file.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "reduced/calibration.hpp"
#include "reduced/from_scene.hpp"
#include "reduced/predictor.hpp"
#include "sim/core/scene.hpp"

namespace {

using namespace pinblast;
using namespace pinblast::reduced;

constexpr int kN = 61;  // points per axis
constexpr double kChamber = 8.7e-5;

double log_axis(double lo, double hi, int i) {
  return lo * std::pow(hi / lo, static_cast<double>(i) / (kN - 1));
}

const char* zone_of(const Calibration& cal, const Operating& op) {
  if (inside_box(cal.box, op)) return "inside";
  return outside_box(cal.box, op).empty() ? "margin" : "refused";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CALIBRATION.yaml SCENE.yaml > map.csv\n", argv[0]);
    return 2;
  }
  try {
    const Calibration cal = load_calibration(argv[1]);
    const Scene scene = load_scene(argv[2]);
    const reduced::Model model(cal.tray, cal.coefficients, cal.settings);
    Workspace ws(cal.settings.cells);
    const Operating base = operating_of(scene);
    std::printf(
        "plane,delay_s,pressure_pa,energy_j,layer_height_m,zone,status,transported_mass_kg_per_m,"
        "transport_rate_kg_per_s_per_m,ejection_height_m,lost_kg_per_m,plausible,why\n");
    std::map<std::string, long> count;
    for (const std::string plane : {"delay_pressure", "delay_height"}) {
      for (int j = 0; j < kN; ++j) {
        double previous = std::nan("");  // the transport at the weaker charge, same delay
        for (int k = 0; k < kN; ++k) {
          Operating op = base;
          op.delay_s = log_axis(0.002, 0.2, j);
          op.pressure_pa = plane == "delay_pressure" ? log_axis(1.1e5, 2.0e6, k) : 5.0e5;
          op.layer_height_m = plane == "delay_height" ? log_axis(0.02, 0.5, k) : 0.17;
          op.energy_j = chamber_energy_j(kChamber, op.pressure_pa, cal.tray.ambient_pa,
                                         cal.tray.gamma);
          Prediction p;
          const Status st = model.predict(op, ws, p);
          std::string why;
          const double layer = layer_between_sources_kg_per_m(cal.tray, op);
          if (st != Status::ok && st != Status::not_settled)
            why = std::string(status_text(st));
          else if (!std::isfinite(p.transported_mass_kg_per_m) ||
                   !std::isfinite(p.ejection_height_m) || !std::isfinite(p.lost_kg_per_m))
            why = "not finite";
          else if (std::abs(p.transported_mass_kg_per_m) > layer)
            why = "|transported| above the layer between the sources";
          else if (p.lost_kg_per_m < 0.0 || p.ejection_height_m < 0.0)
            why = "negative loss or ejection";
          else if (plane == "delay_pressure" && std::isfinite(previous) && previous > 0.0 &&
                   p.transported_mass_kg_per_m < 0.0)
            why = "a stronger charge reverses the transport";
          if (plane == "delay_pressure") previous = p.transported_mass_kg_per_m;
          const char* zone = zone_of(cal, op);
          ++count[plane + " " + zone + (why.empty() ? " plausible" : " implausible")];
          std::printf("%s,%.6g,%.6g,%.6g,%.6g,%s,%s,%.9g,%.9g,%.9g,%.9g,%d,%s\n", plane.c_str(),
                      op.delay_s, op.pressure_pa, op.energy_j, op.layer_height_m, zone,
                      std::string(status_text(st)).c_str(), p.transported_mass_kg_per_m,
                      p.transport_rate_kg_per_s_per_m, p.ejection_height_m, p.lost_kg_per_m,
                      why.empty() ? 1 : 0, why.c_str());
        }
      }
    }
    for (const auto& [what, n] : count) std::fprintf(stderr, "%-40s %ld\n", what.c_str(), n);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
