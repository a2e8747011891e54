#include "reduced/predictor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pinblast::reduced {

const std::array<std::string_view, kCoefficientCount> kCoefficientNames = {
    "kinetic_fraction", "crater_width", "breakout", "asymmetry",    "range",
    "launch_angle_deg", "slump",        "opening",  "cavity_reach", "closing",
    "capture"};
// The search box of a calibration: each closure's physically possible range.
const std::array<double, kCoefficientCount> kCoefficientLower = {1e-4, 0.0,  1.0, 0.0,  1e-3, 5.0,
                                                                 0.01, 5e-3, 0.0, 0.02, 0.0};
const std::array<double, kCoefficientCount> kCoefficientUpper = {
    1.0, 3.0, 1e4, 20.0, 1.0, 85.0, 5.0, 20.0, 100.0, 1000.0, 20.0};

std::array<double, kCoefficientCount> to_array(const Coefficients& c) {
  return {c.kinetic_fraction, c.crater_width, c.breakout, c.asymmetry,    c.range,
          c.launch_angle_deg, c.slump,        c.opening,  c.cavity_reach, c.closing,
          c.capture};
}

Coefficients from_array(const std::array<double, kCoefficientCount>& a) {
  return {a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10]};
}

std::string_view status_text(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::bad_operating_point: return "operating point outside what the model takes";
    case Status::too_many_firings: return "more firings than the model holds (sources x cycles)";
    case Status::workspace_too_small: return "workspace made for fewer cells than the model's";
    case Status::not_settled: return "not settled within the model's time or step limit";
  }
  return "unknown status";
}

std::string_view launch_name(Launch l) { return l == Launch::crater ? "crater" : "source"; }

bool launch_named(std::string_view name, Launch& out) {
  for (Launch l : {Launch::source, Launch::crater}) {
    if (name == launch_name(l)) {
      out = l;
      return true;
    }
  }
  return false;
}

Workspace::Workspace(int cells)
    : h_(static_cast<std::size_t>(std::max(cells, 1))),
      q_(static_cast<std::size_t>(std::max(cells, 1)) + 1),
      packets_(kPacketsPerFiring * static_cast<std::size_t>(kMaxFirings)) {}

Model::Model(const Tray& tray, const Coefficients& c, const Settings& s)
    : tray_(tray), c_(c), s_(s) {}

namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite(double v) { return std::isfinite(v); }

// The firing sequence: the sources sorted along x, reversed for a reverse wave.
int firing_order(const Operating& op, std::array<double, kMaxSources>& xs) {
  const int n = op.sources;
  std::copy(op.x_m.begin(), op.x_m.begin() + n, xs.begin());
  std::sort(xs.begin(), xs.begin() + n);
  if (op.reverse) std::reverse(xs.begin(), xs.begin() + n);
  return n;
}

// The part of [lo, hi] below x (of its length).
double fraction_below(double lo, double hi, double x) {
  if (x <= lo) return 0.0;
  if (x >= hi) return 1.0;
  return (x - lo) / (hi - lo);
}

}  // namespace

Status Model::check(const Operating& op) const noexcept {
  const Tray& t = tray_;
  if (!(finite(op.delay_s) && op.delay_s >= 0.0)) return Status::bad_operating_point;
  if (!(finite(op.pressure_pa) && op.pressure_pa > t.ambient_pa)) return Status::bad_operating_point;
  if (!(finite(op.energy_j) && op.energy_j > 0.0)) return Status::bad_operating_point;
  if (!(finite(op.layer_height_m) && op.layer_height_m > 0.0)) return Status::bad_operating_point;
  if (!(finite(op.first_fire_s) && op.first_fire_s >= 0.0)) return Status::bad_operating_point;
  if (op.sources < 0 || op.sources > kMaxSources || op.cycles < 1)
    return Status::bad_operating_point;
  for (int k = 0; k < op.sources; ++k)
    if (!(op.x_m[k] > 0.0 && op.x_m[k] < t.length_m)) return Status::bad_operating_point;
  if (static_cast<long>(op.sources) * op.cycles > kMaxFirings) return Status::too_many_firings;
  return Status::ok;
}

Status Model::predict(const Operating& op, Workspace& ws, Prediction& out) const noexcept {
  out = Prediction{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.transport_rate_kg_per_s_per_m = nan;
  out.steady_rate_kg_per_s_per_m = nan;
  if (const Status st = check(op); st != Status::ok) return st;
  const int n = s_.cells;
  if (ws.cells() < n) return Status::workspace_too_small;

  const Tray& t = tray_;
  const double g = t.gravity_m_s2, b = t.thickness_m, L = t.length_m;
  const double dx = L / n;
  const double rho_b = t.grain_density_kg_m3 * (1.0 - t.porosity);
  const double h0 = op.layer_height_m;
  const double tan_repose = std::tan(t.repose_angle_deg * kPi / 180.0);
  const double diffusivity = c_.slump * std::sqrt(g * h0) * h0;
  const double dt_max = 0.4 * dx * dx / diffusivity;
  const double t_open = c_.opening * std::sqrt(h0 / g);
  const double t_close = c_.closing * std::sqrt(h0 / g);

  // The charge: its volume and its footprint's width in the layer's pores.
  const double expansion =
      1.0 - std::pow(t.ambient_pa / op.pressure_pa, (t.gamma - 1.0) / t.gamma);
  const double volume = op.energy_j * (t.gamma - 1.0) / (op.pressure_pa * expansion);
  const double area = volume / (t.porosity * b);
  const double side = std::sqrt(area);
  const double footprint = side <= h0 ? side : area / h0;

  std::array<double, kMaxSources> xs{};
  const int ns = firing_order(op, xs);
  const int firings = ns * op.cycles;
  const double period = ns * op.delay_s;
  const double last_fire = op.first_fire_s + (firings > 0 ? (firings - 1) * op.delay_s : 0.0);

  // The measuring plane: the face nearest midway between the first two to fire (the two middle
  // ones for cycles > 1), the transport counted positive against the firing's direction.
  double plane = 0.5 * L, toward = -1.0;
  if (ns >= 2) {
    std::array<double, kMaxSources> sorted = xs;
    std::sort(sorted.begin(), sorted.begin() + ns);
    const int a = op.cycles > 1 ? ns / 2 - 1 : 0;
    const double mid = op.cycles > 1 ? 0.5 * (sorted[a] + sorted[a + 1]) : 0.5 * (xs[0] + xs[1]);
    plane = std::clamp(std::round(mid / dx), 0.0, static_cast<double>(n)) * dx;
    toward = xs[1] > xs[0] ? -1.0 : 1.0;
  }
  const int plane_face = static_cast<int>(std::lround(plane / dx));

  double* h = ws.h_.data();
  double* q = ws.q_.data();
  std::fill(h, h + n, h0);
  std::fill(q, q + n + 1, 0.0);
  auto* packets = ws.packets_.data();
  int np = 0;

  const double t_read = s_.read_after_last_firing_s > 0.0
                            ? last_fire + s_.read_after_last_firing_s
                            : std::numeric_limits<double>::infinity();
  double t_limit = std::min(t_read, last_fire + s_.max_settle_s);
  double crossed = 0.0, lost = 0.0, crossed_cycle1 = nan, crossed_last = nan;
  double ejection = 0.0, t_prev_fire = -1.0;
  double x_prev = 0.0, a_prev = 0.0;  // the previous firing's source and crater half-width
  int next_fire = 0, next_cycle_end = 1;
  double time = 0.0;
  long steps = 0;
  bool settled = false;

  auto fire = [&](double x_k, double now) {
    // The crater widens with the charge's energy: the overburden it can lift, E / b over
    // c_b rho_b g h^2, beyond the footprint and a base width c_w h_0.
    const double a = std::max(c_.crater_width * h0 + 0.5 * footprint +
                                  op.energy_j / b / (c_.breakout * rho_b * g * h0 * h0),
                              dx);
    // Every sum over the crater weighs a cell by its exact overlap, so the answer varies
    // smoothly with the crater's position and width (no cell enters or leaves at once).
    const int i0 = std::max(0, static_cast<int>(std::floor((x_k - a) / dx))),
              i1 = std::min(n - 1, static_cast<int>(std::floor((x_k + a) / dx)));
    const auto overlap = [&](int i, double lo, double hi) {
      return std::max(0.0, std::min(hi, (i + 1) * dx) - std::max(lo, i * dx));
    };
    double hk = 0.0, hl = 0.0, hr = 0.0, wk = 0.0, wl = 0.0, wr = 0.0;
    for (int i = i0; i <= i1; ++i) {
      const double ol = overlap(i, x_k - a, x_k), or_ = overlap(i, x_k, x_k + a);
      hl += ol * h[i];
      wl += ol;
      hr += or_ * h[i];
      wr += or_;
    }
    wk = wl + wr;
    if (!(wk > 0.0)) return;
    hk = (hl + hr) / wk;
    hl = wl > 0.0 ? hl / wl : hk;
    hr = wr > 0.0 ? hr / wr : hk;
    // The previous firing's cavity, opened by Omega, lowers one half: the gas breaks out towards
    // it, and the crater reaches further on that side, by c_x Omega (H_+ - H_-) / h_0 of its width.
    // Omega: how open the previous firing's cavity is after the delay, opening over t_o as its
    // gas lifts the crater and closing over t_c as the crater's walls and roof fall back in.
    const double since = now - t_prev_fire;
    const double omega = t_prev_fire < 0.0
                             ? 1.0
                             : (1.0 - std::exp(-since / t_open)) * std::exp(-since / t_close);
    const double lean = omega * (hr - hl) / h0;
    double a_left = a * (1.0 + c_.cavity_reach * std::max(0.0, lean)),
           a_right = a * (1.0 + c_.cavity_reach * std::max(0.0, -lean));
    // Which way the previous firing's cavity lies: -1, +1, or 0 before the first firing.
    const double to_cavity = t_prev_fire < 0.0 ? 0.0 : (x_prev < x_k ? -1.0 : 1.0);
    if (s_.reach_stops_at_previous_source && to_cavity != 0.0) {
      double& reach_side = to_cavity < 0.0 ? a_left : a_right;
      reach_side = std::min(reach_side, std::max(a, std::abs(x_k - x_prev)));
    }
    const int j0 = std::max(0, static_cast<int>(std::floor((x_k - a_left) / dx))),
              j1 = std::min(n - 1, static_cast<int>(std::floor((x_k + a_right) / dx)));
    // The cone's mean depth over a cell: the integral of h_k (1 - |x - x_k| / a_side) over the
    // cell's part inside the crater, per cell width.
    const auto cone = [&](int i) {
      const auto part = [&](double lo, double hi, double extent) {  // over [lo, hi], one side
        lo = std::clamp(lo, -extent, extent);
        hi = std::clamp(hi, -extent, extent);
        const auto primitive = [&](double x) {
          return x - std::copysign(x * x, x) / (2.0 * extent);
        };
        return hi > lo ? primitive(hi) - primitive(lo) : 0.0;
      };
      const double lo = i * dx - x_k, hi = (i + 1) * dx - x_k;
      return hk * (part(lo, std::min(hi, 0.0), a_left) + part(std::max(lo, 0.0), hi, a_right)) / dx;
    };
    // The crater's mass: the cone, no deeper than the layer anywhere (each cell's depth kept in
    // q, free between slump steps); and the parts of it on either side of the measuring plane
    // with their centres of mass.
    double me = 0.0;
    std::array<double, 2> part_mass{}, part_moment{};
    for (int i = j0; i <= j1; ++i) {
      q[i] = std::min(h[i], cone(i));
      const double m = q[i] * rho_b * dx;
      me += m;
      part_mass[i < plane_face ? 0 : 1] += m;
      part_moment[i < plane_face ? 0 : 1] += m * (i + 0.5) * dx;
    }
    if (!(me > 0.0)) return;
    const double work = op.energy_j / b - me * g * hk;
    if (!(work > 0.0)) return;  // the charge cannot lift its crater: its gas filters away
    for (int i = j0; i <= j1; ++i) h[i] -= q[i];
    const double u = std::sqrt(2.0 * c_.kinetic_fraction * work / me);
    ejection = std::max(ejection, 0.5 * u * u / g);
    // beta times `lean`, written out in the order the shipped calibrations were fitted with (the
    // product regrouped would move their answers in the last bit: tests/regression).
    const double f_minus = 0.5 * (1.0 + std::tanh(c_.asymmetry * omega * (hr - hl) / h0));
    const double theta = c_.launch_angle_deg * kPi / 180.0;
    const double reach = c_.range * u * u * std::sin(2.0 * theta) / g,
                 flight = 2.0 * u * std::sin(theta) / g;
    // The previous firing's cavity catches min(1, c_k Omega (H_far - H_near) / h_0) of the part
    // thrown towards it, if that side of the crater is the lower one.
    const double caught =
        to_cavity == 0.0 ? 0.0 : std::clamp(c_.capture * lean * -to_cavity, 0.0, 1.0);
    const double cavity = std::max(std::min(0.5 * std::abs(x_k - x_prev), a_prev), 0.5 * dx);
    // A packet of mass m launched from x0 to land over centre -/+ spread, and its crossing
    // marker: the part landing on the plane's other side, counted when the packet's centre
    // passes the plane (at once for a part thrown away from it).
    const auto launch = [&](double x0, double side_of, double centre, double spread, double m) {
      // (The workspace holds kPacketsPerFiring for each of the most firings, so the bound never
      // binds; it keeps a later closure that launches more from writing past the buffer.)
      if (!(m > 0.0) || np + 1 >= static_cast<int>(ws.packets_.size())) return;
      const double below = fraction_below(centre - spread, centre + spread, plane);
      const double across = side_of > 0 ? below : 1.0 - below;
      double when = now;
      const double distance = std::abs(centre - x0);
      if (distance > 0.0 && (plane - x0) * (centre - x0) > 0.0)
        when = now + flight * std::min(1.0, std::abs(plane - x0) / distance);
      packets[np++] = {now + flight, centre, spread, m, side_of};
      // Settled means landed and still: the limit counts from the last landing.
      if (s_.read_after_last_firing_s <= 0.0)
        t_limit = std::max(t_limit, now + flight + s_.max_settle_s);
      packets[np++] = {when, plane, -1.0, m * across, side_of};  // a crossing marker: half < 0
    };
    // The throws: the whole crater from the source, or each side's part from its centre.
    const bool by_side = s_.launch == Launch::crater;
    for (int group = 0; group < (by_side ? 2 : 1); ++group) {
      const double mg = by_side ? part_mass[group] : me;
      if (!(mg > 0.0)) continue;
      const double x0 = by_side ? part_moment[group] / mg : x_k;
      const double side_of = by_side ? (group == 0 ? -1.0 : 1.0) : (x_k < plane ? -1.0 : 1.0);
      for (int part = 0; part < 2; ++part) {
        const double dir = part == 0 ? -1.0 : 1.0;
        const double m = mg * (part == 0 ? f_minus : 1.0 - f_minus);
        if (m <= 0.0) continue;
        const double into_cavity = dir == to_cavity ? caught : 0.0;
        // It lands spread over [x0 + dir reach / 2, x0 + dir 3 reach / 2] (at least a cell);
        // the caught part in the previous cavity, on the previous source's side of the
        // midpoint between the two sources (at least a cell).
        const double centre = x0 + dir * reach, spread = std::max(0.5 * reach, 0.5 * dx);
        launch(x0, side_of, centre, spread, m * (1.0 - into_cavity));
        launch(x0, side_of, x_prev, cavity, m * into_cavity);
      }
    }
    t_prev_fire = now;
    x_prev = x_k;
    a_prev = a;
  };

  auto land = [&](const Workspace::Packet& p) {
    if (p.half < 0.0) {  // crossing
      crossed += p.mass * (-p.sign * toward);
      return;
    }
    const double lo = p.centre - p.half, hi = p.centre + p.half, per = p.mass / (hi - lo);
    // Beyond an open end it is lost; at a wall it piles into the end cell.
    if (lo < 0.0) {
      const double m = per * (std::min(hi, 0.0) - lo);
      if (t.left_wall) h[0] += m / (rho_b * dx);
      else lost += m;
    }
    if (hi > L) {
      const double m = per * (hi - std::max(lo, L));
      if (t.right_wall) h[n - 1] += m / (rho_b * dx);
      else lost += m;
    }
    const int i0 = std::max(0, static_cast<int>(std::floor(lo / dx))),
              i1 = std::min(n - 1, static_cast<int>(std::floor(hi / dx)));
    for (int i = i0; i <= i1; ++i) {
      const double overlap = std::min(hi, (i + 1) * dx) - std::max(lo, i * dx);
      if (overlap > 0.0) h[i] += per * overlap / (rho_b * dx);
    }
  };

  auto next_packet_time = [&]() {
    double tn = std::numeric_limits<double>::infinity();
    for (int k = 0; k < np; ++k) tn = std::min(tn, packets[k].t);
    return tn;
  };
  auto fire_time = [&](int k) { return op.first_fire_s + k * op.delay_s; };
  auto cycle_end = [&](int c) { return op.first_fire_s + c * period; };

  Status status = Status::ok;
  for (;;) {
    // Events due now.
    while (next_fire < firings && fire_time(next_fire) <= time) {
      fire(xs[next_fire % ns], time);
      ++next_fire;
    }
    for (int k = 0; k < np;) {
      if (packets[k].t <= time) {
        land(packets[k]);
        packets[k] = packets[--np];
      } else {
        ++k;
      }
    }
    if (op.cycles > 1 && ns >= 2) {
      while (next_cycle_end <= op.cycles && cycle_end(next_cycle_end) <= time) {
        if (next_cycle_end == 1) crossed_cycle1 = crossed;
        if (next_cycle_end == op.cycles) crossed_last = crossed;
        ++next_cycle_end;
      }
    }
    if (time >= t_limit) break;

    // The slump fluxes on the interior faces (the ends hold the layer). The loops below run on
    // vectors; each gives what its one-face-at-a-time form gave, to the bit.
    int moving = 0;
    for (int f = 1; f < n; ++f) {
      const double s = (h[f] - h[f - 1]) / dx;
      // At the angle of repose to within a thousandth of it the slope holds (a slump's flux
      // decays exponentially: this ends it in finite time).
      const double e = std::abs(s) - tan_repose;
      // (Quiet comparisons, which may not trap: the loop then runs on vectors.)
      const double flux = diffusivity * e;
      const double downhill = std::isgreater(s, 0.0) ? -flux : flux;
      const double qf = std::isgreater(e, 1e-3 * tan_repose) ? downhill : 0.0;
      q[f] = qf;
      moving |= std::isgreater(std::abs(qf), 0.0);
    }
    double t_event = std::min(next_fire < firings ? fire_time(next_fire) : t_limit,
                              next_packet_time());
    if (op.cycles > 1 && next_cycle_end <= op.cycles)
      t_event = std::min(t_event, cycle_end(next_cycle_end));
    t_event = std::min(t_event, t_limit);
    if (!moving) {
      if (next_fire >= firings && np == 0 && time >= last_fire) {
        settled = true;
        break;
      }
      time = std::max(time, t_event);  // nothing moves until the next event
      continue;
    }
    if (++steps > s_.max_steps) {
      status = Status::not_settled;
      break;
    }
    double dt = std::min(dt_max, t_event - time);
    // No cell gives more than a quarter of what it holds in one step. A face that limits the
    // step shortens it for the faces after it, so that pass runs face by face, and only if
    // some face would give too much at the step's first length.
    const auto donor = [&](int f) { return q[f] > 0.0 ? h[f - 1] : h[f]; };
    int limited = 0;
    for (int f = 1; f < n; ++f) limited |= std::abs(q[f]) * dt > 0.25 * donor(f) * dx;
    if (limited) {
      for (int f = 1; f < n; ++f) {
        const double need = std::abs(q[f]) * dt;
        if (need > 0.25 * donor(f) * dx) dt = 0.25 * donor(f) * dx / std::abs(q[f]);
      }
    }
    dt = std::max(dt, 1e-9);
    if (plane_face > 0 && plane_face < n) crossed += rho_b * q[plane_face] * dt * toward;
    // Each cell takes its left face's move and gives its right face's, in that order.
    q[0] = q[n] = 0.0;
    for (int f = 1; f < n; ++f) q[f] = q[f] * dt / dx;
    for (int i = 0; i < n; ++i) h[i] = (h[i] + q[i]) - q[i + 1];
    time += dt;
  }
  if (!settled && s_.read_after_last_firing_s <= 0.0 && status == Status::ok)
    status = Status::not_settled;

  out.transported_mass_kg_per_m = crossed;
  if (ns >= 2 && op.cycles == 1 && op.delay_s > 0.0)
    out.transport_rate_kg_per_s_per_m = crossed / op.delay_s;
  if (op.cycles > 1 && period > 0.0 && std::isfinite(crossed_cycle1) && std::isfinite(crossed_last))
    out.steady_rate_kg_per_s_per_m = (crossed_last - crossed_cycle1) / ((op.cycles - 1) * period);
  out.ejection_height_m = ejection;
  out.lost_kg_per_m = lost;
  out.end_s = time;
  out.steps = steps;
  double layer = 0.0, airborne = 0.0;
  for (int i = 0; i < n; ++i) layer += h[i];
  for (int k = 0; k < np; ++k)
    if (packets[k].half >= 0.0) airborne += packets[k].mass;
  out.layer_kg_per_m = layer * rho_b * dx;
  out.airborne_kg_per_m = airborne;
  return status;
}

}  // namespace pinblast::reduced
