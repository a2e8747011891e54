// State of the discrete particle model (the seed's section 2): the transported mass as individual
// spherical grains moving in the x-y plane of the tray. A grain is a disc of radius R in the plane
// for contact and a sphere for mass,
//
//   m = 4/3 pi R^3 rho2^0.
//
// Structure of arrays: the stages loop over one quantity of every particle at a time, and the
// collision search reads only x, y and radius.
//
// A grain rotates about the plane's normal z at omega (rough contacts, collisions.hpp, give it
// a spin; smooth ones never touch it): a sphere's moment of inertia, I = 2/5 m R^2.
#pragma once

#include <cassert>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

namespace pinblast {

struct Particles {
  std::vector<double> x, y;    // centre, m
  std::vector<double> u, v;    // velocity, m/s
  std::vector<double> omega;   // angular velocity about z (counter-clockwise positive), rad/s
  std::vector<double> mass;    // kg
  std::vector<double> radius;  // m
  std::vector<long> id;  // for the outputs: numbered in the order added, kept when others leave

  [[nodiscard]] std::size_t size() const {
    assert(y.size() == x.size() && u.size() == x.size() && v.size() == x.size() &&
           omega.size() == x.size() && mass.size() == x.size() && radius.size() == x.size() &&
           id.size() == x.size());
    return x.size();
  }

  void reserve(std::size_t n) {
    for (auto* q : {&x, &y, &u, &v, &omega, &mass, &radius}) q->reserve(n);
    id.reserve(n);
  }

  void add(double x_m, double y_m, double u_m_s, double v_m_s, double mass_kg, double radius_m) {
    x.push_back(x_m);
    y.push_back(y_m);
    u.push_back(u_m_s);
    v.push_back(v_m_s);
    omega.push_back(0.0);
    mass.push_back(mass_kg);
    radius.push_back(radius_m);
    id.push_back(id.empty() ? 0 : id.back() + 1);
  }
};

// The box the particles live in, [0, L] x [0, H]; its sides are walls or open (collisions.hpp
// reflects the particles at the walls, remap.hpp folds their boxes into the cells inside them).
enum class BoxSide { wall, open };

struct ParticleBox {
  double length = 1.0;  // L, x extent
  double height = 0.5;  // H, y extent (y up)
  BoxSide left = BoxSide::wall, right = BoxSide::wall, bottom = BoxSide::wall, top = BoxSide::open;
  // The left and right walls stand below these heights; infinity: the whole side.
  double left_wall_top = std::numeric_limits<double>::infinity();
  double right_wall_top = std::numeric_limits<double>::infinity();
};

// I / (m R^2) of a solid sphere: the lumps carry a sphere's mass (above), so they turn like one.
inline constexpr double kSphereInertia = 0.4;

inline double sphere_mass(double radius, double density) {
  return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density;
}

}  // namespace pinblast
