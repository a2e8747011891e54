// Collisions of the particle model (the seed's section 2): inelastic collisions of smooth spheres
// with one another and with the tray's walls, applied after the particles have moved in a step.
//
// Pair i, j (discs in the x-y plane), d = |x_j - x_i|, n = (x_j - x_i)/d, w = V_j - V_i:
// they collide when they overlap at the end of the step and approach,
//
//   d < R_i + R_j   and   w_n = w.n < 0.
//
// Momentum is exchanged along n only (smooth spheres: tangential velocities unchanged), the normal
// relative velocity becoming -e w_n, e the restitution coefficient. With mu = m_i m_j/(m_i + m_j):
//
//   J = -(1 + e) mu w_n                          impulse on j along n, -J on i
//   V_i' = V_i - J/m_i n,   V_j' = V_j + J/m_j n  (m_i V_i + m_j V_j unchanged)
//   w_n' = -e w_n,          Delta KE = -(1 - e^2) mu w_n^2 / 2
//
// and the overlap delta = R_i + R_j - d is removed along n, each moved inversely to its mass so
// the centre of mass stays:
//
//   x_i' = x_i - delta m_j/(m_i + m_j) n,   x_j' = x_j + delta m_i/(m_i + m_j) n.
//
// An overlapping pair that already recedes (w_n >= 0) is left as it is: it separates by itself,
// and moving it would displace mass with no momentum to show for it. Coincident centres (d = 0)
// take n = (1, 0).
//
// Walls: the sides of the box [0, L] x [0, H], each a wall or open; the left and right walls
// stand only below a height (the layer's surface: impenetrable below, open above, as the
// continuum model's outflow sides). A disc that crosses a wall is put back touching it, and its
// normal velocity, if it still points into the wall, becomes -e_wall times itself. A wall acts on
// the particles whose centre is below its top; above, they leave. Particles whose centre is
// outside the box have left through an open side: remove_escaped takes them out.
//
// A side wall below a top is a plate with two faces. Which one a disc meets is decided by where
// its centre was before the step's move, (x - u dt, y - v dt), and where that path crosses the
// plate's plane: a disc from inside that crosses it below the top has gone through the plate and
// is put back inside; one from inside that crosses above the top has gone over it and is outside;
// a disc outside (or come over the top to the outside) meets the outer face and stays outside,
// touching it at most. Without the outer face a grain thrown over the end wall that fell past its
// top outside was put back touching the inner face: a jump of up to a diameter into the end of
// the layer, which packed the cell there to a solid fraction of 0.94 and stopped the paper tray at
// 10.5 bar with a negative gas pressure in it (docs/model-particles.md).
//
// Rough contacts (layer.particle_friction mu > 0): Coulomb friction with rotation, Walton's model
// of rough inelastic spheres (O. R. Walton, Mech. Mater. 16 (1993) 239; C. K. K. Lun, J. Fluid
// Mech. 233 (1991) 539; as event-driven and hard-sphere DEM codes carry it). The lumps are spheres
// of radius R in the plane turning about z at omega, I = q m R^2, q = 2/5 (a solid sphere: they
// carry a sphere's mass). The pair's contact point c divides the line of centres in the ratio of
// the radii, arms a_i = lambda R_i and a_j = lambda R_j with lambda = d/(R_i + R_j) (1 when they
// touch; the stepping detects them a little overlapped), so that a_i + a_j = d and c is one point
// of both. With t = (-n_y, n_x), the relative velocity of the contact points
//
//   g_t = w.t - (a_i omega_i + a_j omega_j)
//
// is not changed by the normal impulse J_n = -(1 + e) mu w_n (>= 0, on j along n; mu the reduced
// mass here, mu_f the friction coefficient). A tangential impulse J_t t on j (-J_t t on i) at c
// changes it by J_t / m_t, m_t = mu q/(q + lambda^2) (2/7 mu touching), through
//
//   V_i' = V_i - J_t/m_i t,   V_j' = V_j + J_t/m_j t,
//   omega_i' = omega_i - a_i J_t/(q m_i R_i^2),   omega_j' = omega_j - a_j J_t/(q m_j R_j^2),
//
// and Walton's law takes the sticking impulse, which leaves g_t' = -beta0 g_t, unless it exceeds
// Coulomb's bound, when the contact slides:
//
//   J_t = -sign(g_t) min((1 + beta0) m_t |g_t|,  mu_f J_n),
//   Delta KE = -(1 - e^2) mu w_n^2 / 2 - (1 - beta^2) m_t g_t^2 / 2,   g_t' = -beta g_t,
//
// with beta = beta0 (sticking) or -1 < beta < beta0 (sliding), so that no contact gains energy
// for beta0 in [-1, 1]. Linear momentum is kept as in the smooth collision; so is angular momentum
// about c: each body's (x - c) x J there is a J_t, cancelled by its spin's I Delta omega = -a J_t.
// A wall is a body of infinite mass at rest, the grain put back touching it (a = R, m_t = 2/7 m):
// with n the wall's normal into the grain, g_t = V.t - R omega, the same law. mu_f = 0 is the
// smooth collision above, and the stage then never reads or writes omega.
//
// Rolling resistance (layer.particle_rolling_friction mu_r > 0, with mu_f > 0): Walton's law lets
// a sphere roll down a slope that would hold a block, so a pile of rough spheres stands below
// atan(mu_f) and its foot never stops rolling. Real grains are not spheres; their shape resists
// rolling, which DEM codes carry as a rolling-resistance couple (the constant-torque model, "type
// A" of Y. Ai, J.-P. Chen, J. M. Rotter, J. Y. Ooi, Powder Technol. 206 (2011) 269; shape as
// rolling friction: C. M. Wensrich, A. Katterfeld, Powder Technol. 217 (2012) 409). On the
// relative rotation omega_r = omega_i - omega_j it is a couple of at most mu_r R_r F_n,
// R_r = R_i R_j/(R_i + R_j) (R for a wall), against omega_r; as an impulse, after the tangential
// one, the angular impulse -M on i and +M on j with
//
//   M = sign(omega_r) min(|omega_r| / (1/I_i + 1/I_j),  mu_r R_r J_n),
//   omega_i' = omega_i - M/I_i,   omega_j' = omega_j + M/I_j,
//
// which stops the relative rotation at most, never reverses it: the rotational energy changes by
// -M omega_r + M^2 (1/I_i + 1/I_j)/2 <= -M omega_r / 2 <= 0. The couples are equal and opposite,
// so angular momentum is kept about any point, and linear momentum is untouched. A rigid rotation
// of a touching pair (omega_i = omega_j) meets no resistance. Against a wall omega_r = omega.
// mu_r = 0 is Walton's contact bit for bit.
//
// Detection: a uniform cell list of cells no smaller than the largest diameter, built by a
// counting sort into flat arrays, each pair tested once (its own cell and the 4 forward
// neighbours): O(N) per step. The seed's exhaustive pair search, O(N^2), is kept as the reference;
// both find the same set of overlapping pairs, returned sorted by (i, j), i < j.
//
// Resolution of many simultaneous contacts: pairs are processed one after another in (i, j)
// order, each seeing the velocities and positions its predecessors left (Gauss-Seidel). Every pair
// conserves momentum and loses energy, so the sweep does; the order is fixed ((i, j), and the
// reverse on alternate sweeps: CollisionOptions::alternate), so the result does not depend on how
// the pairs were found. A sweep leaves some overlaps in dense clusters (a separation can push a
// third particle into a neighbour); `sweeps` repeats detection, pairs and walls that many times per
// step. One sweep (default) is the seed's single pass: the remaining overlaps are taken up in the
// next steps. The walls come last in every sweep, so no particle ends a step beyond a wall.
#pragma once

#include <cmath>
#include <compare>
#include <cstddef>
#include <limits>
#include <vector>

#include "sim/core/scene.hpp"
#include "sim/particles/particles.hpp"

namespace pinblast {

enum class PairSearch {
  cell_list,   // O(N)
  exhaustive,  // O(N^2), the seed's; the reference
};

// Walton's rough contact (above): Coulomb friction coefficient and tangential restitution.
struct Roughness {
  double friction = 0.0;                 // mu_f >= 0; 0: smooth
  double tangential_restitution = 0.35;  // beta0 in [-1, 1] of sticking contacts
  double rolling = 0.0;                  // mu_r >= 0 of the rolling-resistance couple; 0: none
};

// Which contact law a run uses, chosen once by the stage from Roughness::friction.
enum class ContactLaw { smooth, rough };

struct CollisionOptions {
  double restitution = 0.6;       // e of particle-particle collisions
  double wall_restitution = 0.6;  // e of particle-wall collisions
  Roughness roughness;            // of both, particle-particle and particle-wall
  int sweeps = 1;                 // detection + pairs + walls per step (>= 1)
  PairSearch search = PairSearch::cell_list;
  // Sweep the pairs in (i, j) order and in the reverse order on alternate sweeps: a one-way sweep
  // carries impulses further in its own direction along a chain of contacts, a bias to one side.
  bool alternate = true;
};

// The box of a scene, as the continuum model treats its solid: a `wall` side is a wall (a gas
// distributor at the bottom is one for grains); an `outflow` left or right side is a wall below
// the layer's surface and open above; an `outflow` bottom or top is open.
ParticleBox particle_box(const Scene& scene);
// Both restitution coefficients and the roughness from the layer's material.
CollisionOptions collision_options(const LayerSpec& layer);

struct ParticlePair {
  int i, j;  // i < j
  auto operator<=>(const ParticlePair&) const = default;
};

// The one overlap predicate of both searches, so that they agree bit for bit: (dx, dy) the
// separation of the centres (either sign), rsum the sum of the radii.
inline bool overlaps(double dx, double dy, double rsum) { return dx * dx + dy * dy < rsum * rsum; }

// Walton's tangential impulse (above) for the contact points' tangential relative velocity g_t,
// the normal impulse j_n >= 0 and the tangential effective mass m_t.
inline double tangential_impulse(double gt, double jn, double mt, const Roughness& r) {
  const double stick = -(1.0 + r.tangential_restitution) * mt * gt;
  const double bound = r.friction * jn;
  return stick > bound ? bound : (stick < -bound ? -bound : stick);
}

// M of the rolling-resistance couple (above; -M on i, +M on j) for the relative rotation
// omega_r = omega_i - omega_j, the normal impulse j_n >= 0, the rolling radius r_r and
// inv_inertia = 1/I_i + 1/I_j (against a wall: omega_r = omega, 1/I).
inline double rolling_impulse(double omega_r, double jn, double r_r, double inv_inertia,
                              const Roughness& r) {
  const double stop = omega_r / inv_inertia;
  const double bound = r.rolling * r_r * jn;
  return stop > bound ? bound : (stop < -bound ? -bound : stop);
}

// Collides particles i and j if they overlap and approach (the equations above); returns whether
// they did. If they did and `normal` is given, it receives n (normal[0], normal[1]).
template <ContactLaw Law = ContactLaw::smooth>
inline bool collide_pair(Particles& p, int i, int j, double e, double* normal = nullptr,
                         const Roughness& rough = {}) {
  const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
  const double rsum = p.radius[i] + p.radius[j];
  const double d2 = dx * dx + dy * dy;
  if (!(d2 < rsum * rsum)) return false;
  const double d = std::sqrt(d2);
  const double nx = d > 0.0 ? dx / d : 1.0, ny = d > 0.0 ? dy / d : 0.0;
  const double wn = (p.u[j] - p.u[i]) * nx + (p.v[j] - p.v[i]) * ny;
  if (!(wn < 0.0)) return false;
  // Both the impulse and the separation split with the same weights, m_j/M for i and m_i/M for j:
  // J/m_i = -(1 + e) w_n m_j/M, and m_i (m_j/M) = m_j (m_i/M) is what keeps momentum and the centre
  // of mass.
  const double total = p.mass[i] + p.mass[j];
  const double wi = p.mass[j] / total, wj = p.mass[i] / total;
  const double k = (1.0 + e) * wn;  // < 0
  if constexpr (Law == ContactLaw::rough) {
    // Tangential impulse per reduced mass, kt = J_t / mu, from the velocities before the normal
    // impulse (which leaves g_t as it is); arms a = lambda R.
    const double tx = -ny, ty = nx;
    const double lambda = d / rsum, ai = lambda * p.radius[i], aj = lambda * p.radius[j];
    const double gt =
        (p.u[j] - p.u[i]) * tx + (p.v[j] - p.v[i]) * ty - (ai * p.omega[i] + aj * p.omega[j]);
    constexpr double q = kSphereInertia;
    const double kt = tangential_impulse(gt, -k, q / (q + lambda * lambda), rough);
    p.u[i] -= kt * wi * tx;
    p.v[i] -= kt * wi * ty;
    p.u[j] += kt * wj * tx;
    p.v[j] += kt * wj * ty;
    p.omega[i] -= kt * wi * lambda / (q * p.radius[i]);
    p.omega[j] -= kt * wj * lambda / (q * p.radius[j]);
    if (rough.rolling > 0.0) {
      // Per reduced mass again: J_n / mu = -k, I_i / mu = q R_i^2 / wi.
      const double ri = p.radius[i], rj = p.radius[j];
      const double inv_i = wi / (q * ri * ri), inv_j = wj / (q * rj * rj);
      const double m =
          rolling_impulse(p.omega[i] - p.omega[j], -k, ri * rj / rsum, inv_i + inv_j, rough);
      p.omega[i] -= m * inv_i;
      p.omega[j] += m * inv_j;
    }
  }
  p.u[i] += k * wi * nx;
  p.v[i] += k * wi * ny;
  p.u[j] -= k * wj * nx;
  p.v[j] -= k * wj * ny;
  const double overlap = rsum - d;
  p.x[i] -= overlap * wi * nx;
  p.y[i] -= overlap * wi * ny;
  p.x[j] += overlap * wj * nx;
  p.y[j] += overlap * wj * ny;
  if (normal) {
    normal[0] = nx;
    normal[1] = ny;
  }
  return true;
}

// One coordinate against a wall at w, the inside at larger (Low) or smaller (!Low) values: put the
// disc back touching it and reflect the normal velocity if it points into the wall.
template <bool Low>
inline bool wall_contact(double& q, double& vq, double r, double w, double e) {
  const bool crossed = Low ? q - r < w : q + r > w;
  if (!crossed) return false;
  q = Low ? w + r : w - r;
  if (Low ? vq < 0.0 : vq > 0.0) vq = -e * vq;
  return true;
}

// The rough contact (above) of a grain that wall_contact has just reflected: vn the normal velocity
// before (into the wall: the normal impulse per mass is (1 + e) |vn|), vt the velocity along
// t = (-n_y, n_x) times `sign` (t = sign times the axis of vt), omega and radius r the grain's.
inline void wall_friction(double vn_before, double vn_after, double& vt, double sign, double& omega,
                          double r, const Roughness& rough) {
  constexpr double q = kSphereInertia;
  const double gt = sign * vt - r * omega;
  const double jn = std::abs(vn_after - vn_before);
  const double kt = tangential_impulse(gt, jn, q / (1.0 + q), rough);
  vt += sign * kt;
  omega -= kt / (q * r);
  if (rough.rolling > 0.0) {
    const double inv = 1.0 / (q * r * r);  // per mass
    omega -= rolling_impulse(omega, jn, r, inv, rough) * inv;
  }
}

// The overlapping pairs by the seed's exhaustive search, sorted by (i, j): the reference.
void find_pairs_exhaustive(const Particles& p, std::vector<ParticlePair>& out);

// Uniform cell list over the box; particles outside it are counted in the nearest boundary cell,
// which keeps every contact between neighbouring cells. Buffers only grow: once they have held a
// configuration, rebuilding for one no larger does not allocate.
class CellList {
 public:
  // The overlapping pairs for the current positions, sorted by (i, j).
  void find_pairs(const Particles& p, const ParticleBox& box, std::vector<ParticlePair>& out);

  [[nodiscard]] int nx() const { return nx_; }
  [[nodiscard]] int ny() const { return ny_; }

 private:
  void build(const Particles& p, const ParticleBox& box);
  void emit_pairs();
  void sort_pairs(std::size_t n, std::vector<ParticlePair>& out);

  int nx_ = 0, ny_ = 0;
  std::vector<int> start_;            // first sorted slot of each cell, ncells + 1
  std::vector<int> cell_;             // cell of each particle
  std::vector<int> index_;            // particle of each sorted slot
  std::vector<double> xs_, ys_, rs_;  // positions and radii in sorted order: contiguous reads
  std::vector<ParticlePair> found_;   // pairs in cell order
  std::vector<int> first_;            // counting sort of the pairs by i
};

struct CollisionCounts {
  long pairs = 0;               // overlapping pairs found, over all sweeps
  long collisions = 0;          // pairs collided
  long wall_hits = 0;           // particle-wall contacts
  double bottom_impulse = 0.0;  // kg m/s the bottom wall gave the particles (upward positive)
};

// The contacts' share of the stress, per particle: the sum over its contacts in a step of the
// impulse it received times the branch vector from its centre to the contact point, P (x) l
// (kg m^2/s; symmetrised). Over a time T and a volume V, sigma = sum (P (x) l) / (V T) is the
// contact stress (compressive negative): for a packing at rest under gravity the sum over all
// particles of its yy part is -g sum m y (the virial of the weights; the bottom wall, at y = 0,
// adds nothing). Indexed like the particles; the caller sizes and zeroes it.
struct ContactStress {
  std::vector<double> xx, yy, xy;
  void reset(std::size_t n) {
    for (auto* q : {&xx, &yy, &xy}) q->assign(n, 0.0);
  }
};

// Collides the pairs in the given order (backward: in the reverse order); returns how many
// collided. With `stress`, adds each collision's impulses times branch vectors.
template <ContactLaw Law = ContactLaw::smooth>
long collide_pairs(Particles& p, const std::vector<ParticlePair>& pairs, double e,
                   bool backward = false, ContactStress* stress = nullptr,
                   const Roughness& rough = {});
// Every wall of the box against every particle; returns the contacts. If bottom_impulse is given,
// adds to it the momentum the bottom wall gave the particles; with `stress`, the walls' impulses
// times the branch vectors (radius along the wall's normal).
// The rough law adds the walls' friction; their tangential impulses are not in `stress`.
// x_before, y_before: the centres before the step's move (null: where they are now), which decide
// the face of a side wall a disc meets (above).
template <ContactLaw Law = ContactLaw::smooth>
long collide_walls(Particles& p, const ParticleBox& box, double e, double* bottom_impulse = nullptr,
                   ContactStress* stress = nullptr, const Roughness& rough = {},
                   const double* x_before = nullptr, const double* y_before = nullptr);
// Whether a centre lies in the box widened by margin_x (left, right) and margin_y (bottom, top).
inline bool inside_box(const ParticleBox& box, double x, double y, double margin_x = 0.0,
                       double margin_y = 0.0) {
  return x >= -margin_x && x <= box.length + margin_x && y >= -margin_y &&
         y <= box.height + margin_y;
}

// Whether a particle has left the tray: its centre outside the box widened by the margins, or
// beyond a side wall's plane and more than margin_y below its top (fallen over the wall outside
// it, where the wall's outer face holds it a radius from the plane: remap.hpp then counts none
// of its box inside from half a cell below the top, so it leaves without a jump).
inline bool has_left(const ParticleBox& box, double x, double y, double margin_x = 0.0,
                     double margin_y = 0.0) {
  if (!inside_box(box, x, y, margin_x, margin_y)) return true;
  return (x < 0.0 && box.left == BoxSide::wall && y < box.left_wall_top - margin_y) ||
         (x > box.length && box.right == BoxSide::wall && y < box.right_wall_top - margin_y);
}

// Takes out the particles that have left the tray (has_left), keeping the order of the others;
// returns their mass.
double remove_escaped(Particles& p, const ParticleBox& box, double margin_x = 0.0,
                      double margin_y = 0.0);

// The collision stage of a step. Owns its buffers: after the first step, a step with no more
// particles than an earlier one, and no more overlapping pairs than it or than two per particle,
// does not allocate.
class CollisionStage {
 public:
  CollisionStage(const ParticleBox& box, const CollisionOptions& options);
  // With `stress` (sized and zeroed by the caller), accumulates the contacts' impulse-branch
  // products of the step. dt: the step's move, x += u dt, that brought the particles here (0: the
  // centres before it are taken to be where they are now).
  CollisionCounts apply(Particles& p, ContactStress* stress = nullptr, double dt = 0.0);

  [[nodiscard]] const ParticleBox& box() const { return box_; }
  [[nodiscard]] const CollisionOptions& options() const { return options_; }

 private:
  template <ContactLaw Law>
  CollisionCounts apply_law(Particles& p, ContactStress* stress, double dt);

  ParticleBox box_;
  CollisionOptions options_;
  CellList cells_;
  std::vector<ParticlePair> pairs_;
  std::vector<double> x_before_, y_before_;  // the centres before the step's move
  long sweeps_done_ = 0;
};

}  // namespace pinblast
