// Scenes of the continuum (two-fluid) verification problems, built in code so each test states its
// whole setup, and a run observer that keeps what the whole-run checks need: every series row, and
// full copies of the cell fields at chosen output times.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/core/frame.hpp"
#include "sim/core/grid.hpp"
#include "sim/core/scene.hpp"

namespace pinblast::verification {

// ---------------------------------------------------------------------------------------------
// Scenes

// The seed's tray of Figs 2-3 (scenes/paper-fig2.yaml without its probes): a 0.17 m layer of
// quartz sand, porosity 0.3, 1 mm grains of 2650 kg/m3 on a 1.0 x 0.5 x 0.02 m tray, 80 x 50
// cells; open sides and top, a wall below; two sources at 0.425 and 0.575 m, 5e5 Pa and 40 J each,
// the second fired 0.03 s after the first. No files written.
inline Scene seed_tray_scene() {
  Scene s;
  s.model = Model::continuum;
  s.domain = {1.0, 0.5, 0.02};
  s.grid = {80, 50};
  s.time.end_s = 0.15;
  s.time.courant = 0.4;
  s.time.output_every_s = 0.005;
  s.gas = GasProperties{};  // gamma 1.4, R 287, mu 1.7e-5
  s.boundaries.left = {BoundaryKind::outflow, std::nullopt, 293.0};
  s.boundaries.right = {BoundaryKind::outflow, std::nullopt, 293.0};
  s.boundaries.bottom = {BoundaryKind::wall, std::nullopt, 293.0};
  s.boundaries.top = {BoundaryKind::outflow, std::nullopt, 293.0};
  s.initial.gas = GasStateSpec{293.0, std::nullopt, 1.0e5, 0.0, 0.0};
  s.layer.height_m = 0.17;
  s.layer.porosity = 0.3;
  s.layer.grain_diameter_m = 1.0e-3;
  s.layer.grain_density_kg_m3 = 2650.0;
  s.sources.x_m = {0.425, 0.575};
  s.sources.pressure_pa = 5.0e5;
  s.sources.energy_j = 40.0;
  s.sources.delay_s = 0.03;
  s.sources.first_fire_s = 0.0;
  s.sources.order = FiringOrder::forward;
  s.physics.added_mass = true;
  s.physics.heat_exchange = true;
  s.physics.effective_stress = true;
  s.output.fields = false;
  return s;
}

// The seed tray with all four sides walls: nothing can leave.
inline Scene closed_tray_scene() {
  Scene s = seed_tray_scene();
  s.boundaries.left.kind = s.boundaries.right.kind = BoundaryKind::wall;
  s.boundaries.top.kind = s.boundaries.bottom.kind = BoundaryKind::wall;
  return s;
}

// The skeleton's two stresses (physics.friction): the checks of the seed's model run on both.
inline constexpr Friction kBothFrictions[] = {Friction::none, Friction::mohr_coulomb};
inline const char* friction_name(Friction f) {
  return f == Friction::none ? "friction none" : "friction mohr_coulomb";
}

// Sand at its poured packing (or at solid fraction alpha) in the box (x0, y0, x1, y1) m of a scene
// without a layer or sources, with the skeleton's friction on: the released column of the heap
// test, the sliding slab and the loose grains of the floor's friction.
inline void place_sand_alone(Scene& s, std::array<double, 4> box_m, double alpha = 0.0) {
  s.layer.height_m = 0.0;
  s.sources.x_m.clear();
  Region sand;
  sand.box_m = box_m;
  sand.solid = SolidStateSpec{alpha > 0.0 ? alpha : 1.0 - s.layer.porosity};
  s.initial.regions.push_back(sand);
  s.physics.friction = Friction::mohr_coulomb;  // not yet the default
}

// A column for stationary blowing: 0.1 x 0.5 m, 8 x 50 cells (the tray's cell size), side walls,
// the top open, a gas distributor below blowing superficial velocity U at 293 K through the seed's
// 0.17 m layer. No sources.
inline Scene blown_column_scene(double superficial_m_s, double end_s) {
  Scene s = seed_tray_scene();
  s.domain = {0.1, 0.5, 0.02};
  s.grid = {8, 50};
  s.time.end_s = end_s;
  s.boundaries.left.kind = s.boundaries.right.kind = BoundaryKind::wall;
  s.boundaries.top.kind = BoundaryKind::outflow;
  s.boundaries.bottom = {BoundaryKind::wall, superficial_m_s, 293.0};
  s.sources.x_m.clear();
  return s;
}

// ---------------------------------------------------------------------------------------------
// Physical reference values

constexpr double kPi = 3.14159265358979323846;

inline double ideal_gas_density(const Scene& s, double p_pa, double T_k) {
  return p_pa / (s.gas.R_j_per_kg_k * T_k);
}

// Buoyant weight of the poured layer per unit tray area: alpha2 (rho_grain - rho_gas) g H, the gas
// at the scene's background state.
inline double buoyant_weight_pa(const Scene& s) {
  const double a2 = 1.0 - s.layer.porosity;
  const double rho_gas =
      ideal_gas_density(s, s.initial.gas.p_pa, s.initial.gas.T_k.value_or(293.0));
  return a2 * (s.layer.grain_density_kg_m3 - rho_gas) * s.physics.gravity_m_s2 * s.layer.height_m;
}

// Ergun's pressure drop over the layer height at superficial velocity U:
//   dp = H [150 mu U alpha2^2 / (alpha1^3 d^2) + 1.75 rho U^2 alpha2 / (alpha1^3 d)].
struct Ergun {
  double viscous;   // Pa per (m/s): H 150 mu alpha2^2 / (alpha1^3 d^2)
  double inertial;  // Pa per (m/s)^2 per (kg/m3): H 1.75 alpha2 / (alpha1^3 d)
  double dp(double U, double rho) const { return viscous * U + inertial * rho * U * U; }
  // The superficial velocity at which dp reaches the given value.
  double velocity_for(double dp_target, double rho) const {
    const double b = inertial * rho;
    return (-viscous + std::sqrt(viscous * viscous + 4.0 * b * dp_target)) / (2.0 * b);
  }
};

// The porosity at which Ergun's gradient at superficial velocity U equals the buoyant weight of
// the grains per unit volume of bed, (1 - eps) (rho_grain - rho) g: where a bed blown above its
// lifting velocity comes to rest when it expands homogeneously. Bisection on [porosity, 0.99].
inline double expanded_porosity(const Scene& s, double U, double rho) {
  const double mu = s.gas.mu_pa_s, d = s.layer.grain_diameter_m;
  const double w = (s.layer.grain_density_kg_m3 - rho) * s.physics.gravity_m_s2;
  auto excess = [&](double eps) {  // per unit solid volume fraction: drag - weight
    const double a2 = 1.0 - eps;
    return 150.0 * mu * U * a2 / (eps * eps * eps * d * d) +
           1.75 * rho * U * U / (eps * eps * eps * d) - w;
  };
  double lo = s.layer.porosity, hi = 0.99;
  if (excess(lo) <= 0.0) return lo;  // below the lifting velocity: the bed keeps its packing
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

inline Ergun ergun(const Scene& s) {
  const double a2 = 1.0 - s.layer.porosity, a1 = s.layer.porosity, d = s.layer.grain_diameter_m;
  const double H = s.layer.height_m;
  return {H * 150.0 * s.gas.mu_pa_s * a2 * a2 / (a1 * a1 * a1 * d * d),
          H * 1.75 * a2 / (a1 * a1 * a1 * d)};
}

// ---------------------------------------------------------------------------------------------
// Observer

// Keeps every series row, full copies of all fields at the requested output times (and, if asked,
// at the last frame), and calls an optional hook on every frame while its fields are alive.
class FrameCapture : public RunObserver {
 public:
  struct Snapshot {
    double t = 0.0;
    std::map<std::string, Field, std::less<>> fields;
    std::map<std::string, double, std::less<>> scalars;
    const Field& field(std::string_view name) const {
      auto it = fields.find(name);
      if (it == fields.end())
        throw std::out_of_range("FrameCapture: no field '" + std::string(name) + "'");
      return it->second;
    }
    double scalar(std::string_view name) const {
      auto it = scalars.find(name);
      if (it == scalars.end())
        throw std::out_of_range("FrameCapture: no scalar '" + std::string(name) + "'");
      return it->second;
    }
    bool has_scalar(std::string_view name) const { return scalars.count(name) > 0; }
  };

  explicit FrameCapture(std::vector<double> snapshot_times = {}, bool keep_last = true)
      : times_(std::move(snapshot_times)), keep_last_(keep_last) {}

  std::function<void(const Frame&)> hook;

  void on_frame(const Frame& f) override {
    if (f.grid != nullptr) grid_ = *f.grid;
    std::map<std::string, double, std::less<>> row;
    for (const NamedScalar& s : f.scalars) {
      if (s.value) row[s.name] = *s.value;  // an empty one (no meaning yet) is not in the row
    }
    rows_.push_back(row);
    if (hook) hook(f);
    bool want = keep_last_ && f.last;
    for (double t : times_) want = want || std::abs(f.t - t) < 1e-9;
    if (!want) return;
    Snapshot snap;
    snap.t = f.t;
    snap.scalars = row;
    for (const NamedField& nf : f.fields) snap.fields.emplace(nf.name, *nf.data);
    if (f.last) last_ = snap;
    if (!f.last || !snaps_.count(key(f.t))) snaps_[key(f.t)] = std::move(snap);
  }

  const Grid& grid() const { return grid_; }
  const std::vector<std::map<std::string, double, std::less<>>>& rows() const { return rows_; }
  double row_scalar(std::size_t k, std::string_view name) const {
    auto it = rows_.at(k).find(name);
    if (it == rows_.at(k).end())
      throw std::out_of_range("FrameCapture: no scalar '" + std::string(name) + "'");
    return it->second;
  }
  bool has_scalar(std::string_view name) const {
    return !rows_.empty() && rows_[0].count(name) > 0;
  }

  // The snapshot taken at output time t (throws if none was taken).
  const Snapshot& at(double t) const {
    auto it = snaps_.find(key(t));
    if (it == snaps_.end())
      throw std::out_of_range("FrameCapture: no snapshot at t = " + std::to_string(t));
    return it->second;
  }
  const Snapshot& last() const {
    if (!last_) throw std::out_of_range("FrameCapture: no last frame kept");
    return *last_;
  }

 private:
  static long long key(double t) { return std::llround(t * 1e8); }
  std::vector<double> times_;
  bool keep_last_;
  Grid grid_;
  std::vector<std::map<std::string, double, std::less<>>> rows_;
  std::map<long long, Snapshot> snaps_;
  std::optional<Snapshot> last_;
};

// ---------------------------------------------------------------------------------------------
// Field reductions over interior cells

// Mean over i of a field's row j.
inline double row_mean(const Field& f, const Grid& g, int j) {
  double s = 0.0;
  for (int i = 1; i <= g.nx; ++i) s += f(i, j);
  return s / g.nx;
}

// Centre of mass of the solid along y.
inline double y_cm(const Field& alpha, const Grid& g) {
  double m = 0.0, my = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      m += alpha(i, j);
      my += alpha(i, j) * g.yc(j);
    }
  }
  return m > 0.0 ? my / m : 0.0;
}

// Largest solid speed over cells that hold grains (alpha_solid > threshold).
inline double max_solid_speed(const Field& alpha, const Field& u, const Field& v, const Grid& g,
                              double threshold = 1e-6) {
  double s = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      if (alpha(i, j) > threshold) s = std::max(s, std::hypot(u(i, j), v(i, j)));
    }
  }
  return s;
}

// Largest solid speed of a frame's fields over cells that hold grains (alpha_solid > threshold).
inline double frame_max_solid_speed(const Frame& f, double threshold = 1e-6) {
  const Field *a = nullptr, *u = nullptr, *v = nullptr;
  for (const NamedField& nf : f.fields) {
    if (nf.name == "alpha_solid") a = nf.data;
    if (nf.name == "u_solid_m_s") u = nf.data;
    if (nf.name == "v_solid_m_s") v = nf.data;
  }
  if (!(a && u && v)) throw std::out_of_range("frame_max_solid_speed: no solid fields");
  return max_solid_speed(*a, *u, *v, *f.grid, threshold);
}

// Mass-weighted mean of a velocity component of the solid.
inline double mean_solid_velocity(const Field& alpha, const Field& w, const Grid& g) {
  double m = 0.0, mw = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      m += alpha(i, j);
      mw += alpha(i, j) * w(i, j);
    }
  }
  return m > 0.0 ? mw / m : 0.0;
}

}  // namespace pinblast::verification
