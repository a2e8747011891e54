// Loops of the collision stage; the kernels and the equations are in collisions.hpp.
#include "sim/particles/collisions.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace pinblast {

ParticleBox particle_box(const Scene& scene) {
  const Boundaries& b = scene.boundaries;
  const double inf = std::numeric_limits<double>::infinity();
  ParticleBox box;
  box.length = scene.domain.length_m;
  box.height = scene.domain.height_m;
  box.left = box.right = BoxSide::wall;
  box.left_wall_top = b.left.kind == BoundaryKind::wall ? inf : scene.layer.height_m;
  box.right_wall_top = b.right.kind == BoundaryKind::wall ? inf : scene.layer.height_m;
  box.bottom = b.bottom.kind == BoundaryKind::wall ? BoxSide::wall : BoxSide::open;
  box.top = b.top.kind == BoundaryKind::wall ? BoxSide::wall : BoxSide::open;
  return box;
}

CollisionOptions collision_options(const LayerSpec& layer) {
  CollisionOptions o;
  o.restitution = o.wall_restitution = layer.restitution;
  o.roughness = {layer.particle_friction, layer.particle_tangential_restitution,
                 layer.particle_rolling_friction.value_or(0.0)};
  return o;
}

void find_pairs_exhaustive(const Particles& p, std::vector<ParticlePair>& out) {
  out.clear();
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (overlaps(p.x[j] - p.x[i], p.y[j] - p.y[i], p.radius[i] + p.radius[j])) {
        out.push_back({i, j});
      }
    }
  }
}

namespace {

// Cell coordinate of q, clamped to [0, n): a particle outside the box joins the boundary cell, and
// since clamping never pulls two coordinates further apart, neighbours stay neighbours. The
// negated test sends NaN to cell 0 instead of an undefined conversion.
inline int cell_coord(double q, double inv_width, int n) {
  const double c = q * inv_width;
  if (!(c > 0.0)) return 0;
  return c >= n - 1 ? n - 1 : static_cast<int>(c);
}

}  // namespace

void CellList::build(const Particles& p, const ParticleBox& box) {
  const std::size_t n = p.size();
  double r_max = 0.0;
  for (std::size_t k = 0; k < n; ++k) r_max = std::max(r_max, p.radius[k]);
  // Cells a little wider than the largest diameter: an overlapping pair is then less than one
  // cell apart even after the rounding of q / width (relative 1e-16 of at most 1e5 cells).
  // Cells far smaller than the particles' spacing would only be empty cells to visit, so their
  // number is also kept to a few per particle.
  const double max_cells = 4.0 * static_cast<double>(n) + 16.0;
  const double width =
      std::max(2.0 * r_max * (1.0 + 1e-9), std::sqrt(box.length * box.height / max_cells));
  nx_ = std::max(1, static_cast<int>(box.length / width));
  ny_ = std::max(1, static_cast<int>(box.height / width));
  const double inv_wx = nx_ / box.length, inv_wy = ny_ / box.height;
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;

  // Counting sort: counts, inclusive prefix sums (the end of each cell), then the particles placed
  // from the last down, which leaves start_[c] at the beginning of cell c and the particles of a
  // cell in increasing index.
  start_.assign(cells + 1, 0);
  cell_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int c = cell_coord(p.y[k], inv_wy, ny_) * nx_ + cell_coord(p.x[k], inv_wx, nx_);
    cell_[k] = c;
    ++start_[c];
  }
  for (std::size_t c = 1; c <= cells; ++c) start_[c] += start_[c - 1];
  index_.resize(n);
  xs_.resize(n);
  ys_.resize(n);
  rs_.resize(n);
  for (std::size_t k = n; k-- > 0;) {
    const int s = --start_[cell_[k]];
    index_[s] = static_cast<int>(k);
    xs_[s] = p.x[k];
    ys_[s] = p.y[k];
    rs_[s] = p.radius[k];
  }
}

void CellList::emit_pairs() {
  found_.clear();
  const int* start = start_.data();
  auto test_range = [&](int a, int lo, int hi) {
    const double xa = xs_[a], ya = ys_[a], ra = rs_[a];
    for (int b = lo; b < hi; ++b) {
      if (overlaps(xs_[b] - xa, ys_[b] - ya, ra + rs_[b])) {
        const int ia = index_[a], ib = index_[b];
        found_.push_back(ia < ib ? ParticlePair{ia, ib} : ParticlePair{ib, ia});
      }
    }
  };
  // The forward neighbours of cell (cx, cy) are (cx+1, cy) and (cx-1..cx+1, cy+1): with the cells
  // numbered along x, the first is contiguous with the cell itself and the other three with each
  // other, so each particle scans two runs of the sorted arrays.
  for (int cy = 0; cy < ny_; ++cy) {
    for (int cx = 0; cx < nx_; ++cx) {
      const int c = cy * nx_ + cx;
      const int end_same = start[c + 1];
      if (start[c] == end_same) continue;
      const int end_right = cx + 1 < nx_ ? start[c + 2] : end_same;
      int up_lo = 0, up_hi = 0;
      if (cy + 1 < ny_) {
        const int up = c + nx_;
        up_lo = start[cx > 0 ? up - 1 : up];
        up_hi = start[cx + 1 < nx_ ? up + 2 : up + 1];
      }
      for (int a = start[c]; a < end_same; ++a) {
        test_range(a, a + 1, end_right);
        test_range(a, up_lo, up_hi);
      }
    }
  }
}

// Counting sort of the pairs by i, then an insertion sort, which only moves pairs within their
// bucket of equal i (a few each): O(N + pairs), where std::sort would add a log factor.
void CellList::sort_pairs(std::size_t n, std::vector<ParticlePair>& out) {
  first_.assign(n + 1, 0);
  for (const ParticlePair& q : found_) ++first_[q.i + 1];
  for (std::size_t k = 1; k <= n; ++k) first_[k] += first_[k - 1];
  out.resize(found_.size());
  for (const ParticlePair& q : found_) out[first_[q.i]++] = q;
  for (std::size_t k = 1; k < out.size(); ++k) {
    const ParticlePair q = out[k];
    std::size_t m = k;
    for (; m > 0 && q < out[m - 1]; --m) out[m] = out[m - 1];
    out[m] = q;
  }
}

void CellList::find_pairs(const Particles& p, const ParticleBox& box,
                          std::vector<ParticlePair>& out) {
  const std::size_t n = p.size();
  // Enough for any configuration with fewer than two overlaps per particle, so that the pair
  // buffers are sized on the first step, not whenever a denser one comes.
  if (found_.capacity() < 2 * n) found_.reserve(2 * n);
  if (out.capacity() < 2 * n) out.reserve(2 * n);
  build(p, box);
  emit_pairs();
  sort_pairs(n, out);
}

namespace {

// One pair, recording its impulse: P = m_j dV_j on j (on i, -P); branches -R_j n for j and R_i n
// for i, so the pair adds -(R_i + R_j) P (x) n, split between the two in proportion to the radii.
template <ContactLaw Law>
inline bool collide_pair_recorded(Particles& p, int i, int j, double e, ContactStress& s,
                                  const Roughness& rough) {
  const double uj = p.u[j], vj = p.v[j];
  double n[2];
  if (!collide_pair<Law>(p, i, j, e, n, rough)) return false;
  const double nx = n[0], ny = n[1];
  const double px = p.mass[j] * (p.u[j] - uj), py = p.mass[j] * (p.v[j] - vj);
  const double xx = px * nx, yy = py * ny, xy = 0.5 * (px * ny + py * nx);
  const double ri = p.radius[i], rj = p.radius[j];
  s.xx[i] -= ri * xx;
  s.yy[i] -= ri * yy;
  s.xy[i] -= ri * xy;
  s.xx[j] -= rj * xx;
  s.yy[j] -= rj * yy;
  s.xy[j] -= rj * xy;
  return true;
}

}  // namespace

template <ContactLaw Law>
long collide_pairs(Particles& p, const std::vector<ParticlePair>& pairs, double e, bool backward,
                   ContactStress* stress, const Roughness& rough) {
  long count = 0;
  auto one = [&](const ParticlePair& q) {
    return stress ? collide_pair_recorded<Law>(p, q.i, q.j, e, *stress, rough)
                  : collide_pair<Law>(p, q.i, q.j, e, nullptr, rough);
  };
  if (backward) {
    for (auto q = pairs.rbegin(); q != pairs.rend(); ++q) count += one(*q);
  } else {
    for (const ParticlePair& q : pairs) count += one(q);
  }
  return count;
}

template <ContactLaw Law>
long collide_walls(Particles& p, const ParticleBox& box, double e, double* bottom_impulse,
                   ContactStress* stress, const Roughness& rough, const double* x_before,
                   const double* y_before) {
  const std::size_t n = p.size();
  long count = 0;
  // A wall's impulse P along its normal, times the branch (the radius toward the wall): -P R.
  auto record = [&](std::vector<double>* comp, std::size_t k, double impulse) {
    if (stress) (*comp)[k] -= impulse * p.radius[k] * (impulse < 0.0 ? -1.0 : 1.0);
  };
  // The wall's friction on grain k, its normal velocity having gone from vn0 to vn: t = (-n_y, n_x)
  // is -x at the bottom (n = +y), +x at the top, +y on the left (n = +x), -y on the right.
  auto rub = [&](std::size_t k, double vn0, double vn, std::vector<double>& vt, double sign) {
    if constexpr (Law == ContactLaw::rough) {
      wall_friction(vn0, vn, vt[k], sign, p.omega[k], p.radius[k], rough);
    }
  };
  // One loop per wall, the side's kind decided once. Bottom and top first, so that the side walls
  // judge "below their top" by the corrected height.
  if (box.bottom == BoxSide::wall) {
    double impulse = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double v0 = p.v[k];
      if (wall_contact<true>(p.y[k], p.v[k], p.radius[k], 0.0, e)) {
        ++count;
        rub(k, v0, p.v[k], p.u, -1.0);
        const double dp = p.mass[k] * (p.v[k] - v0);
        impulse += dp;
        if (stress) record(&stress->yy, k, dp);
      }
    }
    if (bottom_impulse) *bottom_impulse += impulse;
  }
  if (box.top == BoxSide::wall) {
    for (std::size_t k = 0; k < n; ++k) {
      const double v0 = p.v[k];
      if (wall_contact<false>(p.y[k], p.v[k], p.radius[k], box.height, e)) {
        ++count;
        rub(k, v0, p.v[k], p.u, 1.0);
        if (stress) record(&stress->yy, k, p.mass[k] * (p.v[k] - v0));
      }
    }
  }
  // A side wall at x = w below `top` (see the header): its inner face holds a disc inside, its
  // outer face (a wall below a top only) one outside. `inside_sign` is +1 where the tray lies
  // at x > w (the left wall), -1 at x < w (the right).
  auto side = [&](double w, double top, double inside_sign) {
    const bool whole = !(top < std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < n; ++k) {
      if (!(p.y[k] < top)) continue;
      const double u0 = p.u[k];
      bool outside = false;
      if (!whole) {
        const double xb = x_before ? x_before[k] : p.x[k];
        const double yb = y_before ? y_before[k] : p.y[k];
        const bool out_before = inside_sign * (xb - w) < 0.0;
        outside = out_before;
        if (out_before != (inside_sign * (p.x[k] - w) < 0.0)) {
          // The path crossed the plate's plane: through the plate below its top (the side it
          // came from), over it above.
          const double yc = yb + (p.y[k] - yb) * (xb - w) / (xb - p.x[k]);
          if (!(yc < top)) outside = !out_before;
        }
      }
      const bool low = (inside_sign > 0.0) != outside;  // the disc lies at x > w
      const bool hit = low ? wall_contact<true>(p.x[k], p.u[k], p.radius[k], w, e)
                           : wall_contact<false>(p.x[k], p.u[k], p.radius[k], w, e);
      if (!hit) continue;
      ++count;
      rub(k, u0, p.u[k], p.v, low ? 1.0 : -1.0);
      if (stress) record(&stress->xx, k, p.mass[k] * (p.u[k] - u0));
    }
  };
  if (box.left == BoxSide::wall) side(0.0, box.left_wall_top, 1.0);
  if (box.right == BoxSide::wall) side(box.length, box.right_wall_top, -1.0);
  return count;
}

template long collide_pairs<ContactLaw::smooth>(Particles&, const std::vector<ParticlePair>&,
                                                double, bool, ContactStress*, const Roughness&);
template long collide_pairs<ContactLaw::rough>(Particles&, const std::vector<ParticlePair>&, double,
                                               bool, ContactStress*, const Roughness&);
template long collide_walls<ContactLaw::smooth>(Particles&, const ParticleBox&, double, double*,
                                                ContactStress*, const Roughness&, const double*,
                                                const double*);
template long collide_walls<ContactLaw::rough>(Particles&, const ParticleBox&, double, double*,
                                               ContactStress*, const Roughness&, const double*,
                                               const double*);

double remove_escaped(Particles& p, const ParticleBox& box, double margin_x, double margin_y) {
  const std::size_t n = p.size();
  double mass_out = 0.0;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (has_left(box, p.x[k], p.y[k], margin_x, margin_y)) {
      mass_out += p.mass[k];
      continue;
    }
    p.x[kept] = p.x[k];
    p.y[kept] = p.y[k];
    p.u[kept] = p.u[k];
    p.v[kept] = p.v[k];
    p.omega[kept] = p.omega[k];
    p.mass[kept] = p.mass[k];
    p.radius[kept] = p.radius[k];
    p.id[kept] = p.id[k];
    ++kept;
  }
  for (auto* q : {&p.x, &p.y, &p.u, &p.v, &p.omega, &p.mass, &p.radius}) q->resize(kept);
  p.id.resize(kept);
  return mass_out;
}

CollisionStage::CollisionStage(const ParticleBox& box, const CollisionOptions& options)
    : box_(box), options_(options) {
  if (!(box.length > 0.0 && box.height > 0.0)) throw std::invalid_argument("collision box: empty");
  if (options.sweeps < 1) throw std::invalid_argument("collision options: sweeps < 1");
  if (!(options.restitution >= 0.0 && options.restitution <= 1.0 &&
        options.wall_restitution >= 0.0 && options.wall_restitution <= 1.0)) {
    throw std::invalid_argument("collision options: restitution outside [0, 1]");
  }
  const Roughness& r = options.roughness;
  if (!(r.friction >= 0.0 && r.tangential_restitution >= -1.0 && r.tangential_restitution <= 1.0)) {
    throw std::invalid_argument(
        "collision options: friction < 0 or tangential restitution outside "
        "[-1, 1]");
  }
  if (!(r.rolling >= 0.0) || (r.rolling > 0.0 && !(r.friction > 0.0))) {
    throw std::invalid_argument(
        "collision options: rolling friction < 0, or > 0 on smooth contacts (they never turn)");
  }
}

CollisionCounts CollisionStage::apply(Particles& p, ContactStress* stress, double dt) {
  return options_.roughness.friction > 0.0 ? apply_law<ContactLaw::rough>(p, stress, dt)
                                           : apply_law<ContactLaw::smooth>(p, stress, dt);
}

template <ContactLaw Law>
CollisionCounts CollisionStage::apply_law(Particles& p, ContactStress* stress, double dt) {
  const Roughness& rough = options_.roughness;
  CollisionCounts counts;
  // The centres before the move, taken before the pairs change the velocities that made it.
  const std::size_t n = p.size();
  x_before_.resize(n);
  y_before_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    x_before_[k] = p.x[k] - dt * p.u[k];
    y_before_[k] = p.y[k] - dt * p.v[k];
  }
  for (int s = 0; s < options_.sweeps; ++s) {
    if (options_.search == PairSearch::cell_list) {
      cells_.find_pairs(p, box_, pairs_);
    } else {
      find_pairs_exhaustive(p, pairs_);
    }
    counts.pairs += static_cast<long>(pairs_.size());
    counts.collisions +=
        collide_pairs<Law>(p, pairs_, options_.restitution,
                           options_.alternate && (sweeps_done_++ % 2 == 1), stress, rough);
    counts.wall_hits +=
        collide_walls<Law>(p, box_, options_.wall_restitution, &counts.bottom_impulse, stress,
                           rough, x_before_.data(), y_before_.data());
  }
  return counts;
}

}  // namespace pinblast
