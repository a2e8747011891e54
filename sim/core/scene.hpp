// The typed, validated description of one run: what a campaign runner, the CLI and the tests hand
// to a solver. Plain data with defaults; no parsing here (YAML lives in interfaces/scene).
// Units are SI and stated in the member names. Every struct compares member by member (a defaulted
// operator==), so a new member takes part in every comparison without being listed anywhere.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace pinblast {

enum class Model { gas, continuum, particles, reduced };

enum class BoundaryKind {
  wall,     // impenetrable, slip: normal velocity mirrored in the fictitious cell
  outflow,  // free outflow: zero-gradient fictitious cell
};

struct Domain {
  double length_m = 1.0;      // x extent
  double height_m = 0.5;      // y extent (y up)
  double thickness_m = 0.02;  // z extent of the tray: turns per-area results into masses

  bool operator==(const Domain&) const = default;
};

struct GridSpec {
  int nx = 80;
  int ny = 50;

  bool operator==(const GridSpec&) const = default;
};

struct TimeSpec {
  double end_s = 0.2;
  double courant = 0.4;  // Ku in dt = Ku min(dx, dy) / max(a + |V|)
  double output_every_s = 0.005;
  long max_steps = 0;  // 0: no limit

  // Settled transport (sim/core/settled.hpp): the run ends once the layer has come to rest after
  // the last firing (at end_s at the latest); the solid's kinetic energy has then stayed at or
  // below settle_fraction of its peak for settle_hold_s.
  bool stop_when_settled = false;
  double settle_fraction = 1e-4;
  double settle_hold_s = 0.05;

  // A fixed read time for a layer that does not come to rest: when > 0 the loader sets end_s to
  // the last firing's time plus this (a scene with sources only), so runs of different delays
  // are read at the same time after their last pulse.
  double end_after_last_firing_s = 0.0;

  bool operator==(const TimeSpec&) const = default;
};

struct GasProperties {
  double gamma = 1.4;
  double R_j_per_kg_k = 287.0;
  double mu_pa_s = 1.7e-5;
  double conductivity_w_per_m_k = 0.0257;  // lambda_1 of (1.18), (1.21): air at 293 K

  bool operator==(const GasProperties&) const = default;
};

struct BoundarySpec {
  BoundaryKind kind = BoundaryKind::outflow;
  // A gas distributor (bottom only, continuum model): gas enters at this superficial velocity
  // and temperature while the solid sees a wall. Set when the scene gives
  // `bottom: {inflow_superficial_m_s: U, T_k: T, ramp_s: R}`; kind is then wall for the solid.
  std::optional<double> inflow_superficial_m_s;
  double inflow_T_k = 293.0;
  double inflow_ramp_s = 0.0;  // the inflow rises linearly from 0 to U over R (0: at once)

  bool operator==(const BoundarySpec&) const = default;
};

struct Boundaries {
  BoundarySpec left{BoundaryKind::outflow, std::nullopt, 293.0};
  BoundarySpec right{BoundaryKind::outflow, std::nullopt, 293.0};
  BoundarySpec bottom{BoundaryKind::wall, std::nullopt, 293.0};
  BoundarySpec top{BoundaryKind::outflow, std::nullopt, 293.0};

  bool operator==(const Boundaries&) const = default;
};

// A gas state is (T_k or rho_kg_m3) + p_pa, with a velocity. Exactly one of T_k and rho_kg_m3 is
// set after validation.
struct GasStateSpec {
  std::optional<double> T_k;
  std::optional<double> rho_kg_m3;
  double p_pa = 1.0e5;
  double u_m_s = 0.0;
  double v_m_s = 0.0;

  bool operator==(const GasStateSpec&) const = default;
};

// An axis-aligned box [x0, y0, x1, y1] painted over the background; cells whose centre lies inside
// (x0 <= x < x1, y0 <= y < y1) take its state. Later regions paint over earlier ones.
struct SolidStateSpec {
  double alpha_solid = 0.7;  // volume fraction of grains of the layer's material

  bool operator==(const SolidStateSpec&) const = default;
};

struct Region {
  std::array<double, 4> box_m{0.0, 0.0, 0.0, 0.0};
  std::optional<GasStateSpec> gas;
  std::optional<SolidStateSpec> solid;

  bool operator==(const Region&) const = default;
};

struct Initial {
  GasStateSpec gas{293.0, std::nullopt, 1.0e5, 0.0, 0.0};
  std::vector<Region> regions;

  bool operator==(const Initial&) const = default;
};

// How the Lagrangian stage takes a face's transported value from its donor cell.
enum class FaceInterpolation {
  donor,   // the donor cell's value: the classical first-order scheme
  minmod,  // donor value plus a minmod-limited half slope, time-centred (van Leer / Fromm)
};

// Numerical choices of the method of large particles, each named and with its coefficient.
struct Numerics {
  FaceInterpolation face_interpolation = FaceInterpolation::minmod;
  // Artificial viscosity added to the pressure in the Eulerian stage, in compression only:
  // q = rho (c_quadratic |du|^2 + c_linear a |du|), du the cell's velocity jump
  // (docs/model-gas.md).
  double viscosity_quadratic = 0.0;
  double viscosity_linear = 0.0;
  // Artificial viscosity of the granular skeleton (continuum model) against odd-even modes:
  // mu_v = c rho2 c_s h on the part of each face's velocity difference that a linear field does
  // not have (docs/model-continuum.md), c_s the skeleton's wave speed, where the grains are in
  // contact.
  double viscosity_solid = 0.1;
  // Coefficient of the solid's face velocity correction by its mean stress (continuum model, after
  // Rhie and Chow, docs/model-continuum.md): 1 the full correction, 0 none.
  double stress_correction_solid = 1.0;
  int threads = 1;  // OpenMP threads for the cell loops

  bool operator==(const Numerics&) const = default;
};

// The poured layer of granular material on the tray bottom and the properties of its material
// (defaults: quartz sand, the seed's values where it gives them).
struct LayerSpec {
  double height_m = 0.0;  // 0: no bottom layer
  double porosity = 0.3;  // alpha_gas of the poured layer
  double grain_diameter_m = 1.0e-3;
  double grain_density_kg_m3 = 2650.0;
  double young_modulus_pa = 1.2e7;          // sand mass (seed, after (1.26))
  double poisson_ratio = 0.3;               // seed: 0.25-0.3
  double grain_young_modulus_pa = 96.4e9;   // quartz grains (seed), for the cohesion modulus (1.25)
  double grain_poisson_ratio = 0.17;        // quartz
  double thermal_expansion_per_k = 3.5e-5;  // volumetric, quartz; (1.24) thermal term
  double specific_heat_j_per_kg_k = 800.0;  // c_2 of quartz sand
  double conductivity_w_per_m_k = 3.0;      // lambda_2 of quartz grains
  double nusselt_solid = 10.0;              // Nu_2 of (1.19), seed: ~10
  double temperature_k = 293.0;
  double friction_angle_deg = 30.0;  // internal friction of the dry sand: caps shear stress
  double restitution = 0.6;          // particle model: normal restitution, quartz sand

  // Particle model: Coulomb friction of the contacts with rotation (Walton's rough spheres,
  // sim/particles/collisions.hpp), grain-grain and grain-wall. 0: smooth spheres, no rotation.
  double particle_friction = 0.0;
  // beta0 in [-1, 1] of sticking contacts: -1 smooth, 0 the contact points stop, 1 they reverse;
  // 0.35 after Foerster et al., Phys. Fluids 6 (1994) 1108 (glass 0.33, cellulose acetate 0.43).
  double particle_tangential_restitution = 0.35;
  // mu_r of the contacts' rolling resistance, a couple of at most mu_r R_r F_n against the
  // relative rotation (the constant-torque model; collisions.hpp): the grains' shape, which
  // spheres lack. Unset or 0: none (Walton's spheres roll freely). Needs particle_friction > 0.
  // Written to a resolved scene only when given, so that every earlier scene keeps its text (and
  // a campaign's runs their ids).
  std::optional<double> particle_rolling_friction;
  // Friction of the continuum's skeleton (physics.friction, physics.wall_friction;
  // docs/model-continuum.md "Friction"): the Johnson-Jackson frictional pressure
  //   p_f = p_poured ((a - a_min) / (a_ref - a_min))^n ((a_max - a_ref) / (a_max - a))^p
  // of touching grains looser than the poured packing a_ref, and the Coulomb friction of the
  // tray's front and back walls.
  double frictional_packing_min = 0.55;   // a_min: loosest touching packing, quartz sand e_max 0.8
  double frictional_pressure_pa = 1.0;    // p_f at the poured packing (docs: why so small)
  double frictional_exponent_n = 2.0;     // Johnson & Jackson (1987)
  double frictional_exponent_p = 5.0;     // Johnson & Jackson (1987)
  double wall_friction_angle_deg = 22.0;  // sand on smooth steel (EN 1991-4 Table E.1: 0.38-0.45)
  // The tray floor's Coulomb friction on the grains touching it (physics.friction not none):
  // sand on smooth steel, as the walls (EN 1991-4 Table E.1).
  double floor_friction_angle_deg = 22.0;

  bool operator==(const LayerSpec&) const = default;
};

// How the particle model's particles give their mass to the grid and read its fields
// (sim/particles/remap.hpp, docs/model-particles.md "Representation").
enum class ParticleRepresentation {
  cellular,  // the seed's cellular-continuous lumps: a cell-sized box over up to 4 cells
  pic,       // classic particle-in-cell: per_cell particles a cell, nearest grid point (NGP)
};

struct ParticlesSpec {
  ParticleRepresentation representation = ParticleRepresentation::cellular;
  // pic: particles per cell of the initial packing, a perfect square n^2 on an n x n sub-lattice
  // of each cell, each of the cell's mass / n^2; cellular: 1 (the packing's about one a cell).
  int per_cell = 1;
  // Gauss-Seidel sweeps of the contacts a step (detection, pairs, walls; alternate sweeps in
  // reverse order), 2 unless given: a resting pile's weight reaches the floor through its
  // contacts, and each sweep carries it further, so a heap at rest needs more (docs/
  // model-particles.md). Written to a resolved scene only when given, as rolling friction.
  std::optional<int> collision_sweeps;

  bool operator==(const ParticlesSpec&) const = default;
};

enum class FiringOrder { forward, reverse };

// Gas sources at the bottom of the layer, fired as a travelling wave.
struct SourcesSpec {
  std::vector<double> x_m;     // centres along the tray bottom; empty: no sources
  double pressure_pa = 5.0e5;  // charge pressure
  double energy_j = 40.0;      // total energy of the charge with allowance for expansion
  double delay_s = 0.03;       // between successive sources
  double first_fire_s = 0.0;
  FiringOrder order = FiringOrder::forward;  // forward: increasing x
  double T_k = 293.0;                        // charge temperature

  // Continuous operation: the whole sequence fires `cycles` times, each source again every
  // len(x_m) * delay_s.
  int cycles = 1;

  // A plant's charge chamber has a fixed volume, so its energy follows its pressure: when given,
  // the loader sets energy_j to the isentropic work of this volume's expansion from pressure_pa
  // to the ambient, (P V / (gamma - 1)) [1 - (p0 / P)^((gamma - 1) / gamma)] (docs/model-continuum.md
  // "Sources"; 87 cm3 at 5 bar is the paper's 40 J).
  std::optional<double> chamber_volume_m3;

  bool operator==(const SourcesSpec&) const = default;
};

// The time of the last firing of a scene's sources (first_fire_s without sources).
inline double last_firing_s(const SourcesSpec& s) {
  const double n = static_cast<double>(s.x_m.size()) * s.cycles;
  return s.first_fire_s + (n > 0 ? (n - 1.0) * s.delay_s : 0.0);
}

// The energy of a charge of `volume` at `pressure` expanded isentropically to the ambient p0.
inline double chamber_energy_j(double volume, double pressure, double p0, double gamma) {
  return pressure * volume / (gamma - 1.0) *
         (1.0 - std::pow(p0 / pressure, (gamma - 1.0) / gamma));
}

enum class DragLaw {
  seed,   // (1.6)-(1.10), blended regimes, Re* of (1.9) in the dilute regime
          // (docs/model-continuum.md)
  ergun,  // the dense-regime law (1.8) at every concentration
};

// Physics switches: each removes its work from the step when false.
// The skeleton's friction (sim/continuum/mohr_coulomb_plastic.hpp): none, the seed's elastic
// stress alone; mohr_coulomb, the Johnson-Jackson frictional pressure below the poured packing and
// an elastic-perfectly-plastic shear stress on the Mohr-Coulomb cap.
enum class Friction { none, mohr_coulomb };

struct PhysicsSpec {
  bool added_mass = true;        // (1.5)
  bool heat_exchange = true;     // (1.16)-(1.22)
  bool effective_stress = true;  // (1.23)-(1.26)
  DragLaw drag = DragLaw::seed;
  double gravity_m_s2 = 9.81;
  double added_mass_coefficient = 0.5;  // chi_m

  // Friction of the continuum's skeleton (docs/model-continuum.md "Friction").
  // Off by default until the heap comes to rest (docs/model-continuum.md "Friction": what fails).
  Friction friction = Friction::none;
  bool wall_friction = false;  // Coulomb friction of the front and back walls (Janssen)

  bool operator==(const PhysicsSpec&) const = default;
};

struct Probe {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;

  bool operator==(const Probe&) const = default;
};

struct OutputSpec {
  bool fields = true;  // write VTK snapshots at every output time
  double probe_every_s = 2.0e-5;
  std::vector<Probe> probes;  // DIR/probes.csv: the cell that holds each point
  double max_mb = 2000.0;     // a run that would write more is refused at load (README)

  bool operator==(const OutputSpec&) const = default;
};

struct Scene {
  Model model = Model::gas;
  Domain domain;
  GridSpec grid;
  TimeSpec time;
  GasProperties gas;
  Boundaries boundaries;
  Initial initial;
  Numerics numerics;
  OutputSpec output;
  LayerSpec layer;
  ParticlesSpec particles;
  SourcesSpec sources;
  PhysicsSpec physics;

  bool operator==(const Scene&) const = default;
};

}  // namespace pinblast
