// Uniform Cartesian grid with one layer of fictitious (ghost) cells on every side, as the method of
// large particles needs for its boundary conditions. A field is an Eigen array of (nx+2) x (ny+2),
// column-major, so x is the contiguous index; interior cells are i = 1..nx, j = 1..ny.
#pragma once

#include <Eigen/Core>

namespace pinblast {

using Field = Eigen::ArrayXXd;

struct Grid {
  int nx = 0;
  int ny = 0;
  double dx = 0.0;
  double dy = 0.0;
  double thickness = 1.0;  // z extent: cell volume = dx dy thickness

  Grid() = default;
  Grid(int nx_, int ny_, double length, double height, double thickness_)
      : nx(nx_), ny(ny_), dx(length / nx_), dy(height / ny_), thickness(thickness_) {}

  [[nodiscard]] double cell_volume() const { return dx * dy * thickness; }
  // Cell centre of interior index i (1-based, ghost at 0).
  [[nodiscard]] double xc(int i) const { return (i - 0.5) * dx; }
  [[nodiscard]] double yc(int j) const { return (j - 0.5) * dy; }
  [[nodiscard]] Field make_field(double value = 0.0) const {
    return Field::Constant(nx + 2, ny + 2, value);
  }
  [[nodiscard]] long cells() const { return static_cast<long>(nx) * ny; }
};

// Sums over the interior cells, row by row in one fixed order, so a total is the same number on
// every build whatever its vector width (a vectorised reduction would add in another order).
[[nodiscard]] inline double interior_sum(const Grid& g, const Field& f) {
  double s = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) s += f(i, j);
  }
  return s;
}
[[nodiscard]] inline double interior_dot(const Grid& g, const Field& f, const Field& h) {
  double s = 0.0;
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) s += f(i, j) * h(i, j);
  }
  return s;
}

}  // namespace pinblast
