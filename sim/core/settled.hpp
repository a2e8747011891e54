// When a layer has come to rest: the solid's kinetic energy K (a total over the grains) has stayed
// at or below a fraction f of its peak over the run for a hold time t_hold,
//
//   settled(t)  <=>  K(t') <= f max_{t'' <= t'} K(t'')  for every step t' in [t - t_hold, t],
//
// with the hold started again at every firing of a source (a firing is a disturbance the solid has
// not yet answered at the step it happens in). Evaluated after every step from the one total, so it
// costs nothing beside the step. The defaults (docs/settled-transport.md):
//   f = 1e-4:      K scales with the square of the speed, so the solid moves at 1 % of its peak
//                  root-mean-square speed: the mass it still carries across a plane flows at 1 % of
//                  the rate at the peak, and falls further.
//   t_hold = 0.05 s: an oscillation K ~ sin^2(pi t / T) stays below f of its peak for only
//                  2 sqrt(f) T / pi = 0.0064 T around each zero, so a sloshing or bouncing layer of
//                  any period T under 7.8 s is not taken for one at rest; and grains rising at 1 %
//                  of a peak speed of a few m/s (a few cm/s) land again within 2 v / g < 0.01 s.
#pragma once

#include <algorithm>

namespace pinblast {

class SettleWatch {
 public:
  static constexpr double kFraction = 1e-4;
  static constexpr double kHold_s = 0.05;

  explicit SettleWatch(double fraction = kFraction, double hold_s = kHold_s)
      : fraction_(fraction), hold_(hold_s) {}

  // The kinetic energy of the state at time t (after a step, and at t = 0).
  void observe(double t, double kinetic_energy) {
    peak_ = std::max(peak_, kinetic_energy);
    t_ = t;
    if (kinetic_energy <= fraction_ * peak_) {
      if (!below_) since_ = t;
      below_ = true;
    } else {
      below_ = false;
    }
  }
  // A source fired at time t: the hold starts again there.
  void disturb(double t) { since_ = std::max(since_, t); }

  [[nodiscard]] bool settled() const { return below_ && t_ - since_ >= hold_ * (1.0 - 1e-12); }
  [[nodiscard]] double peak() const { return peak_; }
  [[nodiscard]] double fraction() const { return fraction_; }
  [[nodiscard]] double hold_s() const { return hold_; }
  // Since when the energy has stayed below the threshold (meaningful while it is below).
  [[nodiscard]] double since() const { return since_; }

 private:
  double fraction_, hold_;
  double peak_ = 0.0;
  double t_ = 0.0;
  double since_ = 0.0;
  bool below_ = false;
};

}  // namespace pinblast
