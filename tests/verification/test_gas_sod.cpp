// Sod's shock tube against the exact solution: the gas solver's accuracy, its convergence, and its
// indifference to the direction the tube points in.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/run.hpp"
#include "tests/verification/exact_riemann.hpp"
#include "tests/verification/gas_scenes.hpp"
#include "tests/verification/run_capture.hpp"

namespace pinblast::verification {
namespace {

constexpr double kGamma = 1.4;
constexpr double kX0 = 0.5;  // initial discontinuity
const PrimitiveState kLeft{1.0, 0.0, 1.0};
const PrimitiveState kRight{0.125, 0.0, 0.1};

// Half-width of the zone around each wave (fan head and tail, contact, shock) where a captured
// solution is smeared by construction; outside them it must be close pointwise.
constexpr double kSmearHalfWidth = 0.05;

// What each face interpolation achieves on Sod at 400 cells, t = 0.2, courant 0.4, no artificial
// viscosity, measured with the solver when these tests were written (printed by the tests, so
// they are easy to re-measure). The runs are deterministic, so the margins only have to absorb
// harmless changes such as reordered sums (~1e-14), not noise: a few percent on the errors. A real
// change of the scheme moves these numbers by more; look at it, then re-set the constants.
struct SchemeCase {
  const char* name;
  FaceInterpolation interpolation;
  double l1_max;         // L1(rho) at 400 cells
  double outside_max;    // max |rho error| outside the smeared zones, 400 cells
  double shock_cells;    // |shock midpoint - exact| in cells, 400 cells
  double contact_cells;  // |contact midpoint - exact| in cells, 400 cells
  double min_order;      // observed L1 order, 100 -> 200 and 200 -> 400
};

const SchemeCase kSchemes[] = {
    // The classical first-order scheme. Measured: L1 5.661e-3; max off the waves 9.11e-3 (inside
    // the fan, next to the zone round its tail); shock -0.04 cells, contact -0.90 cells; orders
    // 0.588 and 0.660. A first-order scheme smears a contact over a width growing like sqrt(dx)
    // (a contact does not self-steepen as a shock does), so its L1 order tends to 1/2 however
    // correct the scheme is: 1/2 is the floor, not a margin below the measurement.
    {"donor", FaceInterpolation::donor, 5.8e-3, 9.5e-3, 0.25, 1.0, 0.5},
    // Limited half-slopes. Measured: L1 2.536e-3; max off the waves 3.93e-3; shock -0.12 cells,
    // contact -0.10 cells; orders 0.799 and 0.890. By the same argument a second-order limited
    // scheme's contact converges at order 2/3 in L1, its floor.
    {"minmod", FaceInterpolation::minmod, 2.6e-3, 4.1e-3, 0.25, 0.25, 2.0 / 3.0},
};

Numerics numerics_for(const SchemeCase& c, double viscosity_quadratic = 0.0) {
  Numerics n;
  n.face_interpolation = c.interpolation;
  n.viscosity_quadratic = viscosity_quadratic;
  return n;
}

struct SodResult {
  int n = 0;
  double t = 0.0;
  long steps = 0;
  std::vector<double> rho;  // along the tube, first cell at its x = 0 (or y = 0) end
  std::vector<double> u;    // velocity along the tube
  std::vector<double> p;
};

SodResult run_sod(int n, Axis axis, const Numerics& numerics) {
  RunCapture capture;
  const RunSummary summary = run_scene(sod_scene(n, axis, numerics), capture);
  EXPECT_TRUE(summary.ok) << "Sod run failed at step "
                          << (summary.failure ? summary.failure->step : 0) << " in "
                          << (summary.failure ? summary.failure->field : std::string());
  EXPECT_TRUE(capture.last());
  SodResult r;
  r.n = n;
  r.t = capture.t();
  r.steps = summary.steps;
  const Field& rho = capture.field("rho_gas_kg_m3");
  const Field& u = capture.field(axis == Axis::x ? "u_gas_m_s" : "v_gas_m_s");
  const Field& p = capture.field("p_gas_pa");
  for (int k = 1; k <= n; ++k) {
    const int i = axis == Axis::x ? k : 1;
    const int j = axis == Axis::x ? 1 : k;
    r.rho.push_back(rho(i, j));
    r.u.push_back(u(i, j));
    r.p.push_back(p(i, j));
  }
  return r;
}

struct SodErrors {
  double l1 = 0.0;           // sum |rho - exact cell average| dx
  double max_outside = 0.0;  // max |rho - exact cell average| away from the waves
  double x_shock = 0.0;      // where rho crosses halfway between the states either side
  double x_contact = 0.0;
};

// Where the profile crosses `level` within [lo, hi], from linear interpolation between centres;
// NaN if it does not.
double crossing(const std::vector<double>& rho, double dx, double level, double lo, double hi) {
  for (std::size_t k = 0; k + 1 < rho.size(); ++k) {
    const double xa = (static_cast<double>(k) + 0.5) * dx;
    const double xb = xa + dx;
    if (xa < lo || xb > hi) continue;
    const double fa = rho[k] - level, fb = rho[k + 1] - level;
    if (fa == 0.0) return xa;
    if (fa * fb < 0.0) return xa + fa / (fa - fb) * dx;
  }
  return std::nan("");
}

SodErrors sod_errors(const SodResult& r) {
  const ExactRiemann exact(kLeft, kRight, kGamma);
  const double dx = 1.0 / r.n;
  const auto w = exact.wave_speeds();
  const double waves[] = {kX0 + w[0] * r.t, kX0 + w[1] * r.t, kX0 + w[2] * r.t, kX0 + w[4] * r.t};
  SodErrors e;
  for (int k = 0; k < r.n; ++k) {
    const double xa = k * dx, xb = (k + 1) * dx;
    const double err = std::abs(r.rho[k] - cell_average_density(exact, xa, xb, kX0, r.t));
    e.l1 += err * dx;
    const double xc = 0.5 * (xa + xb);
    const bool smeared = std::any_of(std::begin(waves), std::end(waves), [&](double xw) {
      return std::abs(xc - xw) < kSmearHalfWidth;
    });
    if (!smeared) e.max_outside = std::max(e.max_outside, err);
  }
  e.x_shock = crossing(r.rho, dx, 0.5 * (exact.rho_star_right() + kRight.rho),
                       waves[3] - kSmearHalfWidth, waves[3] + kSmearHalfWidth);
  e.x_contact = crossing(r.rho, dx, 0.5 * (exact.rho_star_left() + exact.rho_star_right()),
                         waves[2] - kSmearHalfWidth, waves[2] + kSmearHalfWidth);
  return e;
}

TEST(GasSod, sod_along_x_matches_exact_solution) {
  for (const SchemeCase& c : kSchemes) {
    SCOPED_TRACE(testing::Message() << "face_interpolation " << c.name);
    const SodResult r = run_sod(400, Axis::x, numerics_for(c));
    // The run must land on the end time itself, or the comparison below is at the wrong time.
    EXPECT_DOUBLE_EQ(r.t, kSodEnd);
    const SodErrors e = sod_errors(r);
    const ExactRiemann exact(kLeft, kRight, kGamma);
    const double shock = kX0 + exact.wave_speeds()[4] * r.t;
    const double contact = kX0 + exact.wave_speeds()[2] * r.t;
    const double dx = 1.0 / r.n;
    std::printf("Sod, 400 cells along x, face_interpolation %s, t = %.6g after %ld steps:\n",
                c.name, r.t, r.steps);
    std::printf("  L1(rho)                   = %.4e (threshold %.2e)\n", e.l1, c.l1_max);
    std::printf("  max |rho error| off waves = %.4e (threshold %.2e)\n", e.max_outside,
                c.outside_max);
    std::printf("  shock   at x = %.5f, exact %.5f (%+.2f cells)\n", e.x_shock, shock,
                (e.x_shock - shock) / dx);
    std::printf("  contact at x = %.5f, exact %.5f (%+.2f cells)\n", e.x_contact, contact,
                (e.x_contact - contact) / dx);

    EXPECT_LT(e.l1, c.l1_max);
    EXPECT_LT(e.max_outside, c.outside_max);
    // A conservative scheme moves the shock at the Rankine-Hugoniot speed, so its midpoint sits
    // within a fraction of a cell of the exact one; the smeared contact's midpoint may lag by
    // about a cell at this resolution (less in metres as the grid is refined).
    EXPECT_NEAR(e.x_shock, shock, c.shock_cells * dx);
    EXPECT_NEAR(e.x_contact, contact, c.contact_cells * dx);
    // The open ends are still untouched at t = 0.2 (the outermost waves are at x = 0.26, 0.85).
    EXPECT_DOUBLE_EQ(r.rho.front(), kLeft.rho);
    EXPECT_DOUBLE_EQ(r.rho.back(), kRight.rho);
  }
}

double max_rel_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double diff = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    diff = std::max(diff, std::abs(a[k] - b[k]));
    scale = std::max(scale, std::abs(a[k]));
  }
  return diff / scale;
}

TEST(GasSod, sod_along_y_equals_sod_along_x) {
  for (const SchemeCase& c : kSchemes) {
    SCOPED_TRACE(testing::Message() << "face_interpolation " << c.name);
    const SodResult x = run_sod(400, Axis::x, numerics_for(c));
    const SodResult y = run_sod(400, Axis::y, numerics_for(c));
    ASSERT_EQ(x.rho.size(), y.rho.size());
    EXPECT_EQ(x.steps, y.steps);
    EXPECT_EQ(x.t, y.t);
    const double d_rho = max_rel_diff(x.rho, y.rho);
    const double d_u = max_rel_diff(x.u, y.u);
    const double d_p = max_rel_diff(x.p, y.p);
    std::printf("Sod along y vs along x, %s: max relative difference rho %.2e, u/v %.2e, p %.2e\n",
                c.name, d_rho, d_u, d_p);
    EXPECT_LE(d_rho, 1e-12);
    EXPECT_LE(d_u, 1e-12) << "u along x vs v along y";
    EXPECT_LE(d_p, 1e-12);
  }
}

// log2 of successive error ratios, the observed order of convergence.
std::vector<double> observed_orders(const std::vector<double>& l1) {
  std::vector<double> orders;
  for (std::size_t k = 1; k < l1.size(); ++k) orders.push_back(std::log2(l1[k - 1] / l1[k]));
  return orders;
}

const std::vector<int> kConvergenceGrids{100, 200, 400};

std::vector<double> sod_l1(const Numerics& numerics) {
  std::vector<double> l1;
  for (int n : kConvergenceGrids) l1.push_back(sod_errors(run_sod(n, Axis::x, numerics)).l1);
  return l1;
}

// Markdown, so the output can be pasted into the README as it is.
void print_table_header() {
  std::printf("| face_interpolation | viscosity_quadratic | N   | L1(rho)    | order |\n");
  std::printf("|--------------------|---------------------|-----|------------|-------|\n");
}

void print_table_rows(const char* interpolation, double c2, const std::vector<double>& l1) {
  const auto orders = observed_orders(l1);
  for (std::size_t k = 0; k < l1.size(); ++k) {
    char order[16] = "-";
    if (k > 0) std::snprintf(order, sizeof order, "%.3f", orders[k - 1]);
    std::printf("| %-18s | %-19.1f | %-3d | %.4e | %-5s |\n", interpolation, c2,
                kConvergenceGrids[k], l1[k], order);
  }
}

TEST(GasSod, sod_density_converges_first_order) {
  const SchemeCase& donor = kSchemes[0];
  const std::vector<double> l1 = sod_l1(numerics_for(donor));
  std::printf("Sod density L1 error at t = 0.2, courant 0.4, classical (donor-cell) scheme:\n");
  print_table_header();
  print_table_rows(donor.name, 0.0, l1);
  for (double order : observed_orders(l1)) EXPECT_GE(order, donor.min_order);
}

TEST(GasSod, sod_density_converges_with_minmod_face_interpolation) {
  const SchemeCase& minmod = kSchemes[1];
  const std::vector<double> l1 = sod_l1(numerics_for(minmod));
  std::printf("Sod density L1 error at t = 0.2, courant 0.4, minmod face interpolation:\n");
  print_table_header();
  print_table_rows(minmod.name, 0.0, l1);
  for (double order : observed_orders(l1)) EXPECT_GE(order, minmod.min_order);
  // The limited slopes exist to beat the donor cell; at equal cells they must.
  const std::vector<double> l1_donor = sod_l1(numerics_for(kSchemes[0]));
  for (std::size_t k = 0; k < l1.size(); ++k) EXPECT_LT(l1[k], l1_donor[k]);
}

TEST(GasSod, sod_converges_with_quadratic_viscosity_off_and_on) {
  std::printf("Sod density L1 error at t = 0.2, courant 0.4, every numerical option:\n");
  print_table_header();
  for (const SchemeCase& c : kSchemes) {
    for (double c2 : {0.0, 1.0}) {
      SCOPED_TRACE(testing::Message() << c.name << ", viscosity_quadratic = " << c2);
      const std::vector<double> l1 = sod_l1(numerics_for(c, c2));
      print_table_rows(c.name, c2, l1);
      // Whatever the coefficient, refining the grid must approach the exact solution at the
      // scheme's rate; how much the viscosity helps or costs on a given grid is tuning, not
      // correctness, so it is shown, not asserted.
      for (double order : observed_orders(l1)) EXPECT_GE(order, c.min_order);
    }
  }
}

}  // namespace
}  // namespace pinblast::verification
