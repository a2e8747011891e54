// The reduced coarse-grid transport predictor: the one header a plant embeds (standard library
// only; no YAML, DDS or I/O). docs/reduced-model.md derives it and lists its closures.
//
// The layer is a depth-averaged column of sand along the tray on `cells` coarse cells, its height
// h(x) at the poured packing. A firing at x_k with charge pressure P and energy E:
//   charge volume      V = E (gamma - 1) / (P [1 - (p0 / P)^((gamma - 1) / gamma)])
//   crater             half-width  a = c_w h_0 + w / 2 + (E / b) / (c_b rho_b g h_0^2)  (w: the
//                      charge's footprint in the pores; the last term the overburden the energy
//                      can lift), depth h_k (1 - |x - x_k| / a) where the layer is that deep,
//                      mass M_e
//   break-out          E_k = E / b - M_e g h_k     (less the work of lifting the crater)
//   launch speed       u = sqrt(2 eta E_k / M_e),      ejection height u^2 / (2 g)
//   cavity side        the crater reaches c_x Omega (H_+ - H_-) / h_0 of its half-width further
//                      on its lower side (the gas breaks out towards the previous cavity)
//   split              f_- = (1 + tanh(beta Omega (H_+ - H_-) / h_0)) / 2 of M_e thrown to -x:
//                      towards the lower side (H_-, H_+ the mean heights of the crater's halves),
//                      Omega = (1 - exp(-dt / t_o)) exp(-dt / t_c), t_o,c = c_o,c sqrt(h_0 / g):
//                      how open the previous firing's cavity is dt after it, opening as its gas
//                      lifts the crater and closing as the walls fall back (the pulse-interaction
//                      closure in the delay: either sign of its slope, as calibrated)
//   flight             launched at theta from the bottom, each part lands spread over
//                      [R / 2, 3 R / 2] from x_k, R = c_R u^2 sin(2 theta) / g, after
//                      2 u sin(theta) / g; beyond an open end it is lost
//   capture            of the part thrown towards the previous firing's cavity, a fraction
//                      min(1, c_k Omega (H_far - H_near) / h_0) falls into that cavity instead:
//                      over x_p -/+ min(|x_k - x_p| / 2, a_p) around the previous source x_p (its
//                      crater's half-width a_p, no further than midway to x_k): the wall between
//                      the two sources thrown into the first cavity; 0 unless that side is lower
// Between events the crater walls slump: the face flux q = -D (|dh/dx| - tan phi)+ sign(dh/dx),
// D = c_D sqrt(g h_0) h_0, until every slope is at the angle of repose (the settled state) or
// until the read time. The transported mass is the net mass per metre of width carried across the
// plane midway between the first two sources to fire (the two middle ones for cycles > 1),
// positive against the direction in which the firing proceeds: the full models' definition.
//
// Guarantees: predict() allocates nothing (a Workspace is sized once), is noexcept, deterministic,
// and bounded in time (at most Settings::max_steps slump steps); a const Model is shared by
// threads, each with its own Workspace.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

namespace pinblast::reduced {

inline constexpr int kModelVersion = 1;
inline constexpr int kMaxSources = 32;
inline constexpr int kMaxFirings = 1024;

// The tray: what a plant fixes once.
struct Tray {
  double length_m = 1.0;
  double thickness_m = 0.02;  // the width b across the tray
  double porosity = 0.3;
  double grain_density_kg_m3 = 2650.0;
  double gravity_m_s2 = 9.81;
  double ambient_pa = 1.0e5;
  double gamma = 1.4;
  double repose_angle_deg = 30.0;
  bool left_wall = false, right_wall = false;  // an open end loses what lands beyond it
};

// One operating point: what the controller chooses and the plant sets.
struct Operating {
  double delay_s = 0.03;
  double pressure_pa = 5.0e5;
  double energy_j = 40.0;
  double layer_height_m = 0.17;
  std::array<double, kMaxSources> x_m{};
  int sources = 0;
  bool reverse = false;  // fired in decreasing x
  int cycles = 1;
  double first_fire_s = 0.0;

  bool operator==(const Operating&) const = default;  // every field equal
};

// The closures' coefficients: what a calibration sets (docs/reduced-model.md, table of bounds).
struct Coefficients {
  double kinetic_fraction = 0.05;  // eta
  double crater_width = 0.8;       // c_w
  double breakout = 30.0;          // c_b
  double asymmetry = 2.0;          // beta
  double range = 0.5;              // c_R: the air's drag shortening the throw
  double launch_angle_deg = 60.0;  // theta, from the tray's bottom
  double slump = 0.3;              // c_D
  double opening = 1.0;            // c_o
  double cavity_reach = 0.0;       // c_x
  double closing = 1000.0;         // c_c
  double capture = 0.0;            // c_k: the open cavity catching the throw aimed at it
};
inline constexpr std::size_t kCoefficientCount = 11;
std::array<double, kCoefficientCount> to_array(const Coefficients& c);
Coefficients from_array(const std::array<double, kCoefficientCount>& a);
// Their names (calibration files) and the bounds a calibration searches in.
extern const std::array<std::string_view, kCoefficientCount> kCoefficientNames;
extern const std::array<double, kCoefficientCount> kCoefficientLower, kCoefficientUpper;

// Where a crater's throw starts from. source: the whole crater's mass from the source, as the
// first calibrations were fitted (a crater reaching across the measuring plane then throws the
// sand it digs beyond the plane from the source's side, across it). crater: each side of the plane
// throws its own part of the crater from that part's centre of mass, so sand dug beyond the plane
// crosses it only if it lands back on the source's side.
enum class Launch { source, crater };
// Its name in calibration files and on the command line ("source", "crater"), and back: false
// for any other name.
std::string_view launch_name(Launch l);
bool launch_named(std::string_view name, Launch& out);

struct Settings {
  int cells = 40;
  // 0: read when settled; > 0: read this long after the last firing (a full model whose layer
  // does not come to rest is calibrated on its value at that time).
  double read_after_last_firing_s = 0.0;
  double max_settle_s = 10.0;  // after the last landing, at most
  long max_steps = 200000;
  Launch launch = Launch::source;  // after the first four: their aggregate order is the API's
  // true: the crater's reach towards the previous firing's cavity ends at that firing's source
  // (the gas vents into the cavity; it digs no further); false, as files without the key were
  // fitted: the reach c_x Omega (H_+ - H_-) / h_0 alone sets it.
  bool reach_stops_at_previous_source = false;
};

enum class Status {
  ok,
  bad_operating_point,  // a value outside what the model takes (see check())
  too_many_firings,     // sources x cycles > kMaxFirings
  workspace_too_small,  // a Workspace made for fewer cells
  not_settled,          // max_settle_s or max_steps reached first: the values are at that time
};
std::string_view status_text(Status s);

struct Prediction {
  double transported_mass_kg_per_m = 0.0;
  double transport_rate_kg_per_s_per_m = 0.0;  // transported / delay; NaN below 2 sources or
                                               // for cycles > 1
  double steady_rate_kg_per_s_per_m = 0.0;     // cycles > 1: whole cycles after the first; else NaN
  double ejection_height_m = 0.0;              // the highest launch, u^2 / (2 g)
  double lost_kg_per_m = 0.0;                  // landed beyond an open end
  double layer_kg_per_m = 0.0;                 // on the tray when read
  double airborne_kg_per_m = 0.0;              // thrown and not yet landed when read
  double end_s = 0.0;                          // when read
  long steps = 0;
};

// Per-thread scratch space, sized once for a number of cells.
class Workspace {
 public:
  explicit Workspace(int cells = 40);
  int cells() const { return static_cast<int>(h_.size()); }

 private:
  friend class Model;
  // Each firing launches at most 2 sides x 2 directions x (thrown + caught) packets, each with
  // its crossing marker: room for every one of the most firings in the air at once.
  static constexpr std::size_t kPacketsPerFiring = 16;
  struct Packet {
    double t, centre, half, mass, sign;  // sign: +1 launched on the transport's far side
  };
  std::vector<double> h_, q_;
  std::vector<Packet> packets_;
};

class Model {
 public:
  Model(const Tray& tray, const Coefficients& c, const Settings& s);
  // Status::ok, or why the point cannot be predicted (no allocation, no exception).
  Status check(const Operating& op) const noexcept;
  Status predict(const Operating& op, Workspace& ws, Prediction& out) const noexcept;
  const Tray& tray() const { return tray_; }
  const Coefficients& coefficients() const { return c_; }
  const Settings& settings() const { return s_; }

 private:
  Tray tray_;
  Coefficients c_;
  Settings s_;
};

}  // namespace pinblast::reduced
