// Exact solution of the Riemann problem for the 1-D Euler equations of an ideal (polytropic) gas,
// the reference the gas solver is verified against. Follows the structure of Toro, "Riemann Solvers
// and Numerical Methods for Fluid Dynamics", ch. 4: the star pressure is the root of
// f(p) = f_L(p) + f_R(p) + (u_R - u_L), then the self-similar solution is sampled at xi = x / t.
// Header-only so every verification program can use it without touching the build.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace pinblast::verification {

// Primitive variables of one side of the problem (named apart from the solver's pinblast::GasState,
// which holds whole fields).
struct PrimitiveState {
  double rho = 0.0;
  double u = 0.0;
  double p = 0.0;
};

struct StarState {
  double p = 0.0;
  double u = 0.0;
  int iterations = 0;
};

class ExactRiemann {
 public:
  ExactRiemann(const PrimitiveState& left, const PrimitiveState& right, double gamma)
      : l_(left), r_(right), g_(gamma) {
    if (!(gamma > 1.0) || !(left.rho > 0.0) || !(right.rho > 0.0) || !(left.p > 0.0) ||
        !(right.p > 0.0)) {
      throw std::invalid_argument("ExactRiemann: need gamma > 1 and positive rho, p on both sides");
    }
    a_l_ = std::sqrt(g_ * l_.p / l_.rho);
    a_r_ = std::sqrt(g_ * r_.p / r_.rho);
    // Beyond this velocity difference the two rarefactions would leave a vacuum between them,
    // which has no star region to sample; none of the verification problems needs it.
    if (2.0 * (a_l_ + a_r_) / (g_ - 1.0) <= r_.u - l_.u) {
      throw std::domain_error("ExactRiemann: the data generate a vacuum");
    }
    solve_star();
  }

  [[nodiscard]] const StarState& star() const { return star_; }
  [[nodiscard]] double gamma() const { return g_; }

  // Density on either side of the contact.
  [[nodiscard]] double rho_star_left() const { return rho_star(l_, star_.p); }
  [[nodiscard]] double rho_star_right() const { return rho_star(r_, star_.p); }

  // Characteristic speeds of the wave pattern, left to right: for a shock the head and tail
  // coincide at the shock speed. Cell averages split cells at these so each piece is smooth.
  [[nodiscard]] std::array<double, 5> wave_speeds() const {
    const double ul = star_.u;
    std::array<double, 5> s{};
    if (star_.p > l_.p) {
      s[0] = s[1] = l_.u - a_l_ * shock_factor(l_.p);
    } else {
      s[0] = l_.u - a_l_;
      s[1] = ul - a_l_ * std::pow(star_.p / l_.p, (g_ - 1.0) / (2.0 * g_));
    }
    s[2] = ul;
    if (star_.p > r_.p) {
      s[3] = s[4] = r_.u + a_r_ * shock_factor(r_.p);
    } else {
      s[3] = ul + a_r_ * std::pow(star_.p / r_.p, (g_ - 1.0) / (2.0 * g_));
      s[4] = r_.u + a_r_;
    }
    return s;
  }

  // The solution at xi = (x - x0) / t.
  [[nodiscard]] PrimitiveState sample(double xi) const {
    return xi <= star_.u ? sample_left(xi) : sample_right(xi);
  }

  // The solution at position x and time t for an initial discontinuity at x0. At t = 0 it is the
  // initial data, x0 itself belonging to the right as in the scene's region test x0 <= x.
  [[nodiscard]] PrimitiveState at(double x, double x0, double t) const {
    if (t <= 0.0) return x < x0 ? l_ : r_;
    return sample((x - x0) / t);
  }

  // Mean of the exact primitive variables over [xa, xb] at time t. A cell that a wave crosses is
  // split at the wave positions so every piece is smooth (constant, or inside a fan), and each
  // piece gets 8-point Gauss-Legendre: exact on constant pieces and ~1e-14 inside a fan, so the
  // reference adds nothing visible to an L1 error however the discontinuities cut the cells.
  [[nodiscard]] PrimitiveState cell_average(double xa, double xb, double x0, double t) const {
    if (!(xb > xa)) throw std::invalid_argument("ExactRiemann::cell_average: need xb > xa");
    std::vector<double> cuts{xa};
    if (t <= 0.0) {
      if (x0 > xa && x0 < xb) cuts.push_back(x0);
    } else {
      for (double s : wave_speeds()) {
        const double xw = x0 + s * t;
        if (xw > xa && xw < xb) cuts.push_back(xw);
      }
    }
    cuts.push_back(xb);
    std::sort(cuts.begin(), cuts.end());

    PrimitiveState sum{0.0, 0.0, 0.0};
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double a = cuts[k];
      const double b = cuts[k + 1];
      if (!(b > a)) continue;
      const double half = 0.5 * (b - a);
      const double mid = 0.5 * (a + b);
      for (std::size_t q = 0; q < kGaussNodes.size(); ++q) {
        const PrimitiveState s = at(mid + half * kGaussNodes[q], x0, t);
        const double w = half * kGaussWeights[q];
        sum.rho += w * s.rho;
        sum.u += w * s.u;
        sum.p += w * s.p;
      }
    }
    const double len = xb - xa;
    return {sum.rho / len, sum.u / len, sum.p / len};
  }

 private:
  // 8-point Gauss-Legendre on [-1, 1].
  static constexpr std::array<double, 8> kGaussNodes{
      -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
      0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static constexpr std::array<double, 8> kGaussWeights{
      0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
      0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

  // Shock speed relative to the pre-shock flow, in units of the pre-shock sound speed (from the
  // Rankine-Hugoniot conditions).
  [[nodiscard]] double shock_factor(double p_ahead) const {
    return std::sqrt((g_ + 1.0) / (2.0 * g_) * star_.p / p_ahead + (g_ - 1.0) / (2.0 * g_));
  }

  [[nodiscard]] double rho_star(const PrimitiveState& k, double p) const {
    const double ratio = p / k.p;
    if (p > k.p) {
      const double m = (g_ - 1.0) / (g_ + 1.0);
      return k.rho * (ratio + m) / (m * ratio + 1.0);  // Hugoniot
    }
    return k.rho * std::pow(ratio, 1.0 / g_);  // isentrope
  }

  // Velocity change across the wave that connects state k to pressure p, and its derivative: the
  // Hugoniot curve for p > p_k, the isentrope (Riemann invariant) below.
  void wave_function(const PrimitiveState& k, double a, double p, double& f, double& df) const {
    if (p > k.p) {
      const double A = 2.0 / ((g_ + 1.0) * k.rho);
      const double B = (g_ - 1.0) / (g_ + 1.0) * k.p;
      const double root = std::sqrt(A / (p + B));
      f = (p - k.p) * root;
      df = root * (1.0 - 0.5 * (p - k.p) / (p + B));
    } else {
      const double z = (g_ - 1.0) / (2.0 * g_);
      const double ratio = p / k.p;
      f = 2.0 * a / (g_ - 1.0) * (std::pow(ratio, z) - 1.0);
      df = 1.0 / (k.rho * a) * std::pow(ratio, -(g_ + 1.0) / (2.0 * g_));
    }
  }

  void solve_star() {
    const double du = r_.u - l_.u;
    auto f = [&](double p, double& df) {
      double fl = 0.0, dfl = 0.0, fr = 0.0, dfr = 0.0;
      wave_function(l_, a_l_, p, fl, dfl);
      wave_function(r_, a_r_, p, fr, dfr);
      df = dfl + dfr;
      return fl + fr + du;
    };

    // The two-rarefaction pressure is the exact root when both waves are rarefactions and a good
    // start otherwise.
    const double z = (g_ - 1.0) / (2.0 * g_);
    const double num = a_l_ + a_r_ - 0.5 * (g_ - 1.0) * du;
    const double den = a_l_ / std::pow(l_.p, z) + a_r_ / std::pow(r_.p, z);
    double p = std::pow(num / den, 1.0 / z);

    // f is increasing in p, so a bracket [lo, hi] around the root is kept and any Newton step that
    // would leave it is replaced by bisection: Newton's speed with no risk of a negative pressure.
    double lo = 0.0;
    double hi = std::max(l_.p, r_.p);
    double dummy = 0.0;
    while (f(hi, dummy) < 0.0) hi *= 2.0;
    if (!(p > lo && p < hi)) p = 0.5 * (lo + hi);

    for (int it = 1; it <= 200; ++it) {
      double df = 0.0;
      const double fp = f(p, df);
      if (fp < 0.0)
        lo = p;
      else
        hi = p;
      double next = p - fp / df;
      // Closed bracket: at the root rounding can put the Newton step exactly on an end.
      if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
      const double change = std::abs(next - p) / (0.5 * (next + p));
      p = next;
      star_.iterations = it;
      if (change < 1e-15 || hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * hi) break;
    }
    double fl = 0.0, fr = 0.0, d = 0.0;
    wave_function(l_, a_l_, p, fl, d);
    wave_function(r_, a_r_, p, fr, d);
    star_.p = p;
    star_.u = 0.5 * (l_.u + r_.u) + 0.5 * (fr - fl);
  }

  [[nodiscard]] PrimitiveState sample_left(double xi) const {
    const double ps = star_.p;
    if (ps > l_.p) {
      if (xi < l_.u - a_l_ * shock_factor(l_.p)) return l_;
      return {rho_star(l_, ps), star_.u, ps};
    }
    const double head = l_.u - a_l_;
    if (xi < head) return l_;
    const double a_star = a_l_ * std::pow(ps / l_.p, (g_ - 1.0) / (2.0 * g_));
    if (xi > star_.u - a_star) return {rho_star(l_, ps), star_.u, ps};
    // Inside the fan the left Riemann invariant u + 2a/(g-1) is carried from the left state and
    // the characteristic through the origin has u - a = xi.
    const double c = 2.0 / (g_ + 1.0);
    const double a = c * (a_l_ + 0.5 * (g_ - 1.0) * (l_.u - xi));
    const double ratio = a / a_l_;
    return {l_.rho * std::pow(ratio, 2.0 / (g_ - 1.0)), c * (a_l_ + 0.5 * (g_ - 1.0) * l_.u + xi),
            l_.p * std::pow(ratio, 2.0 * g_ / (g_ - 1.0))};
  }

  [[nodiscard]] PrimitiveState sample_right(double xi) const {
    const double ps = star_.p;
    if (ps > r_.p) {
      if (xi > r_.u + a_r_ * shock_factor(r_.p)) return r_;
      return {rho_star(r_, ps), star_.u, ps};
    }
    const double head = r_.u + a_r_;
    if (xi > head) return r_;
    const double a_star = a_r_ * std::pow(ps / r_.p, (g_ - 1.0) / (2.0 * g_));
    if (xi < star_.u + a_star) return {rho_star(r_, ps), star_.u, ps};
    // Mirror image of the left fan: u - 2a/(g-1) is carried from the right, u + a = xi.
    const double c = 2.0 / (g_ + 1.0);
    const double a = c * (a_r_ - 0.5 * (g_ - 1.0) * (r_.u - xi));
    const double ratio = a / a_r_;
    return {r_.rho * std::pow(ratio, 2.0 / (g_ - 1.0)), c * (-a_r_ + 0.5 * (g_ - 1.0) * r_.u + xi),
            r_.p * std::pow(ratio, 2.0 * g_ / (g_ - 1.0))};
  }

  PrimitiveState l_;
  PrimitiveState r_;
  double g_;
  double a_l_ = 0.0;
  double a_r_ = 0.0;
  StarState star_;
};

// One-shot form: the solution at xi = (x - x0) / t. Solves the star state on every call; use an
// ExactRiemann object when sampling many points.
inline PrimitiveState sample(const PrimitiveState& left, const PrimitiveState& right, double gamma,
                             double xi) {
  return ExactRiemann(left, right, gamma).sample(xi);
}

// Exact density averaged over the cell [xa, xb] at time t, discontinuity initially at x0.
inline double cell_average_density(const ExactRiemann& exact, double xa, double xb, double x0,
                                   double t) {
  return exact.cell_average(xa, xb, x0, t).rho;
}

}  // namespace pinblast::verification
