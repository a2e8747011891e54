// The typed, validated description of one run: what a campaign runner, the CLI and the tests hand
// to a solver. Plain data with defaults; no parsing here (YAML lives in interfaces/scene).
// Units are SI and stated in the member names.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace pinblast {

enum class Model { gas, continuum, particles, reduced };

enum class BoundaryKind {
  wall,     // impenetrable, slip: normal velocity mirrored in the fictitious cell
  outflow,  // free outflow: zero-gradient fictitious cell
};

struct Domain {
  double length_m = 1.0;     // x extent
  double height_m = 0.5;     // y extent (y up)
  double thickness_m = 0.02; // z extent of the tray: turns per-area results into masses
};

struct GridSpec {
  int nx = 80;
  int ny = 50;
};

struct TimeSpec {
  double end_s = 0.2;
  double courant = 0.4;        // Ku in dt = Ku min(dx, dy) / max(a + |V|)
  double output_every_s = 0.005;
  long max_steps = 0;          // 0: no limit
};

struct GasProperties {
  double gamma = 1.4;
  double R_j_per_kg_k = 287.0;
  double mu_pa_s = 1.7e-5;
};

struct BoundarySpec {
  BoundaryKind kind = BoundaryKind::outflow;
};

struct Boundaries {
  BoundarySpec left{BoundaryKind::outflow};
  BoundarySpec right{BoundaryKind::outflow};
  BoundarySpec bottom{BoundaryKind::wall};
  BoundarySpec top{BoundaryKind::outflow};
};

// A gas state is (T_k or rho_kg_m3) + p_pa, with a velocity. Exactly one of T_k and rho_kg_m3 is set
// after validation.
struct GasStateSpec {
  std::optional<double> T_k;
  std::optional<double> rho_kg_m3;
  double p_pa = 1.0e5;
  double u_m_s = 0.0;
  double v_m_s = 0.0;
};

// An axis-aligned box [x0, y0, x1, y1] painted over the background; cells whose centre lies inside
// (x0 <= x < x1, y0 <= y < y1) take its state. Later regions paint over earlier ones.
struct Region {
  std::array<double, 4> box_m{0.0, 0.0, 0.0, 0.0};
  std::optional<GasStateSpec> gas;
};

struct Initial {
  GasStateSpec gas{293.0, std::nullopt, 1.0e5, 0.0, 0.0};
  std::vector<Region> regions;
};

// How the Lagrangian stage takes a face's transported value from its donor cell.
enum class FaceInterpolation {
  donor,   // the donor cell's value: the classical first-order scheme
  minmod,  // donor value plus a minmod-limited half slope, time-centred (van Leer / Fromm)
};

// Numerical choices of the method of large particles, each named and with its coefficient.
struct Numerics {
  FaceInterpolation face_interpolation = FaceInterpolation::minmod;
  // Artificial viscosity added to the pressure in the Eulerian stage, in compression only:
  // q = rho (c_quadratic |du|^2 + c_linear a |du|), du the cell's velocity jump (see README).
  double viscosity_quadratic = 0.0;
  double viscosity_linear = 0.0;
  int threads = 1;  // OpenMP threads for the cell loops
};

struct OutputSpec {
  bool fields = true;  // write VTK snapshots at every output time
};

struct Scene {
  Model model = Model::gas;
  Domain domain;
  GridSpec grid;
  TimeSpec time;
  GasProperties gas;
  Boundaries boundaries;
  Initial initial;
  Numerics numerics;
  OutputSpec output;
};

}  // namespace pinblast
