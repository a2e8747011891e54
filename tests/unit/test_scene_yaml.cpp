// Scene files: every key read, every range enforced with a one-line positioned message, overrides
// validated like the file, and emit_scene an exact inverse of parse_scene.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "interfaces/scene/scene_yaml.hpp"

namespace pinblast {
namespace {

constexpr const char* kParsed = "(parsed without error)";

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "x.yaml", overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return kParsed;
}

// Whole scenes: the defaulted operator== compares every member, so none can be left out of the
// comparison. It takes -0.0 for 0.0, so the emitted text (every key, shortest exact digits, sign
// included) must match too: together a bitwise comparison of everything a scene file can say.
void expect_same(const Scene& a, const Scene& b) {
  EXPECT_TRUE(a == b) << "the scenes differ; first:\n"
                      << emit_scene(a) << "second:\n"
                      << emit_scene(b);
  EXPECT_EQ(emit_scene(a), emit_scene(b)) << "equal members, different signs of zero";
}

// The number of members of an aggregate: the most initialisers T{...} accepts.
struct AnyValue {
  template <class T>
  operator T() const;  // never defined: only asked about in unevaluated contexts
};
template <class T, class... Given>
consteval std::size_t member_count() {
  if constexpr (requires { T{Given{}..., AnyValue{}}; })
    return member_count<T, Given..., AnyValue>();
  else
    return sizeof...(Given);
}

// A new member fails here first: give it a non-default value in kFull and full_scene() (every key
// read) and in emitted_scene_round_trips_exactly, then count it.
static_assert(member_count<Scene>() == 13);
static_assert(member_count<Domain>() == 3);
static_assert(member_count<GridSpec>() == 2);
static_assert(member_count<TimeSpec>() == 8);
static_assert(member_count<GasProperties>() == 4);
static_assert(member_count<Boundaries>() == 4);
static_assert(member_count<BoundarySpec>() == 4);
static_assert(member_count<Initial>() == 2);
static_assert(member_count<GasStateSpec>() == 5);
static_assert(member_count<Region>() == 3);
static_assert(member_count<SolidStateSpec>() == 1);
static_assert(member_count<Numerics>() == 6);
static_assert(member_count<OutputSpec>() == 4);
static_assert(member_count<Probe>() == 3);
static_assert(member_count<LayerSpec>() == 24);
static_assert(member_count<ParticlesSpec>() == 3);
static_assert(member_count<SourcesSpec>() == 9);
static_assert(member_count<PhysicsSpec>() == 8);

// A scene in which every key differs from its default.
constexpr const char* kFull = R"(model: particles
domain: {length_m: 2.5, height_m: 0.75, thickness_m: 0.03}
grid: {nx: 120, ny: 40}
time: {end_s: 0.5, courant: 0.3, output_every_s: 0.01, max_steps: 1000, stop_when_settled: true,
       settle_fraction: 5.0e-5, settle_hold_s: 0.1, end_after_last_firing_s: 0.39}
gas: {gamma: 1.3, R_j_per_kg_k: 296.8, mu_pa_s: 1.8e-5, conductivity_w_per_m_k: 0.03}
boundaries: {left: wall, right: wall, bottom: {inflow_superficial_m_s: 0.1, T_k: 310.0, ramp_s: 0.05}, top: wall}
initial:
  gas: {rho_kg_m3: 1.2, p_pa: 2.0e5, u_m_s: 3.0, v_m_s: -4.0}
  regions:
    - {box_m: [0.0, 0.0, 0.5, 0.5], gas: {rho_kg_m3: 1.0, u_m_s: 0.5, v_m_s: 0.25, p_pa: 1.0}}
    - box_m: [0.1, 0.2, 0.3, 0.4]
      gas: {T_k: 600, p_pa: 5.0e5}
      solid: {alpha_solid: 0.5}
    - {box_m: [0.0, 0.0, 2.5, 0.17], solid: {alpha_solid: 0.65}}
numerics:
  {face_interpolation: donor, viscosity_quadratic: 1.5, viscosity_linear: 0.2, viscosity_solid: 0.3,
   stress_correction_solid: 0.5, threads: 4}
layer:
  height_m: 0.17
  porosity: 0.35
  grain_diameter_m: 5.0e-4
  grain_density_kg_m3: 2500.0
  young_modulus_pa: 2.0e7
  poisson_ratio: 0.25
  grain_young_modulus_pa: 7.0e10
  grain_poisson_ratio: 0.2
  thermal_expansion_per_k: 1.0e-5
  specific_heat_j_per_kg_k: 830.0
  conductivity_w_per_m_k: 2.5
  nusselt_solid: 12.0
  temperature_k: 300.0
  friction_angle_deg: 33.0
  restitution: 0.8
  particle_friction: 0.45
  particle_tangential_restitution: 0.2
  particle_rolling_friction: 0.15
  frictional_packing_min: 0.5
  frictional_pressure_pa: 2.0
  frictional_exponent_n: 3.0
  frictional_exponent_p: 4.0
  wall_friction_angle_deg: 20.0
  floor_friction_angle_deg: 25.0
particles: {representation: pic, per_cell: 16, collision_sweeps: 4}
sources:
  {x_m: [0.425, 0.575], pressure_pa: 6.0e5, energy_j: 50.0, delay_s: 0.02, first_fire_s: 0.01,
   order: reverse, T_k: 400.0, cycles: 3, chamber_volume_m3: 1.0e-4}
physics:
  added_mass: false
  heat_exchange: false
  effective_stress: false
  drag: ergun
  gravity_m_s2: 0.0
  added_mass_coefficient: 0.25
  friction: mohr_coulomb
  wall_friction: true
output:
  fields: false
  probe_every_s: 1.0e-4
  probes:
    - {name: upstream, x_m: 1.24, y_m: 0.001}
    - {name: Top-2_b, x_m: 2.5, y_m: 0.75}
  max_mb: 5000
)";

TEST(SceneYaml, defaults_fill_missing_keys) {
  expect_same(parse_scene("", "x.yaml"), Scene{});
  const Scene s = parse_scene("grid: {nx: 10}\ninitial:\n  gas: {p_pa: 2.0e5}\n", "x.yaml");
  EXPECT_EQ(s.grid.nx, 10);
  EXPECT_EQ(s.grid.ny, 50);
  EXPECT_EQ(s.domain.length_m, 1.0);
  EXPECT_EQ(s.boundaries.bottom.kind, BoundaryKind::wall);
  EXPECT_EQ(s.boundaries.top.kind, BoundaryKind::outflow);
  EXPECT_EQ(s.initial.gas.p_pa, 2.0e5);
  ASSERT_TRUE(s.initial.gas.T_k.has_value());
  EXPECT_EQ(*s.initial.gas.T_k, 293.0);
  EXPECT_FALSE(s.initial.gas.rho_kg_m3.has_value());
  EXPECT_TRUE(s.output.fields);
  EXPECT_FALSE(s.boundaries.bottom.inflow_superficial_m_s.has_value());
  EXPECT_EQ(s.layer.height_m, 0.0);
  EXPECT_TRUE(s.sources.x_m.empty());
  EXPECT_TRUE(s.output.probes.empty());
}

// kFull as a struct, written out member by member.
Scene full_scene() {
  Scene s;
  s.model = Model::particles;
  s.domain = {.length_m = 2.5, .height_m = 0.75, .thickness_m = 0.03};
  s.grid = {.nx = 120, .ny = 40};
  s.time = {.end_s = 0.5,
            .courant = 0.3,
            .output_every_s = 0.01,
            .max_steps = 1000,
            .stop_when_settled = true,
            .settle_fraction = 5.0e-5,
            .settle_hold_s = 0.1,
            .end_after_last_firing_s = 0.39};
  s.gas = {.gamma = 1.3, .R_j_per_kg_k = 296.8, .mu_pa_s = 1.8e-5, .conductivity_w_per_m_k = 0.03};
  s.boundaries.left = {BoundaryKind::wall, std::nullopt, 293.0, 0.0};
  s.boundaries.right = {BoundaryKind::wall, std::nullopt, 293.0, 0.0};
  // A distributor is a wall for the solid.
  s.boundaries.bottom = {BoundaryKind::wall, 0.1, 310.0, 0.05};
  s.boundaries.top = {BoundaryKind::wall, std::nullopt, 293.0, 0.0};
  // rho_kg_m3 replaces the default T_k.
  s.initial.gas = {std::nullopt, 1.2, 2.0e5, 3.0, -4.0};
  s.initial.regions = {
      {{0.0, 0.0, 0.5, 0.5}, GasStateSpec{std::nullopt, 1.0, 1.0, 0.5, 0.25}, std::nullopt},
      {{0.1, 0.2, 0.3, 0.4},
       GasStateSpec{600.0, std::nullopt, 5.0e5, 0.0, 0.0},
       SolidStateSpec{0.5}},
      {{0.0, 0.0, 2.5, 0.17}, std::nullopt, SolidStateSpec{0.65}}};
  s.numerics = {.face_interpolation = FaceInterpolation::donor,
                .viscosity_quadratic = 1.5,
                .viscosity_linear = 0.2,
                .viscosity_solid = 0.3,
                .stress_correction_solid = 0.5,
                .threads = 4};
  s.layer = {.height_m = 0.17,
             .porosity = 0.35,
             .grain_diameter_m = 5.0e-4,
             .grain_density_kg_m3 = 2500.0,
             .young_modulus_pa = 2.0e7,
             .poisson_ratio = 0.25,
             .grain_young_modulus_pa = 7.0e10,
             .grain_poisson_ratio = 0.2,
             .thermal_expansion_per_k = 1.0e-5,
             .specific_heat_j_per_kg_k = 830.0,
             .conductivity_w_per_m_k = 2.5,
             .nusselt_solid = 12.0,
             .temperature_k = 300.0,
             .friction_angle_deg = 33.0,
             .restitution = 0.8,
             .particle_friction = 0.45,
             .particle_tangential_restitution = 0.2,
             .particle_rolling_friction = 0.15,
             .frictional_packing_min = 0.5,
             .frictional_pressure_pa = 2.0,
             .frictional_exponent_n = 3.0,
             .frictional_exponent_p = 4.0,
             .wall_friction_angle_deg = 20.0,
             .floor_friction_angle_deg = 25.0};
  s.particles = {
      .representation = ParticleRepresentation::pic, .per_cell = 16, .collision_sweeps = 4};
  s.sources = {.x_m = {0.425, 0.575},
               .pressure_pa = 6.0e5,
               .energy_j = 50.0,
               .delay_s = 0.02,
               .first_fire_s = 0.01,
               .order = FiringOrder::reverse,
               .T_k = 400.0,
               .cycles = 3,
               .chamber_volume_m3 = 1.0e-4};
  // Both are resolved by the loader: the chamber's energy at 6 bar over the 2 bar ambient, and
  // the end 0.39 s after the last of the 3 x 2 firings (0.01 + 5 x 0.02 s).
  s.sources.energy_j = chamber_energy_j(1.0e-4, 6.0e5, 2.0e5, 1.3);
  s.time.end_s = last_firing_s(s.sources) + 0.39;
  s.physics = {.added_mass = false,
               .heat_exchange = false,
               .effective_stress = false,
               .drag = DragLaw::ergun,
               .gravity_m_s2 = 0.0,
               .added_mass_coefficient = 0.25,
               .friction = Friction::mohr_coulomb,
               .wall_friction = true};
  // The second probe sits on the domain's corner: allowed.
  s.output = {.fields = false,
              .probe_every_s = 1.0e-4,
              .probes = {{"upstream", 1.24, 0.001}, {"Top-2_b", 2.5, 0.75}},
              .max_mb = 5000.0};
  return s;
}

TEST(SceneYaml, every_documented_key_is_read) {
  const Scene expected = full_scene();
  expect_same(parse_scene(kFull, "x.yaml"), expected);
  // kFull must give every section something other than its default, or a key could go unread.
  const Scene d;
  EXPECT_FALSE(expected.domain == d.domain || expected.grid == d.grid || expected.time == d.time ||
               expected.gas == d.gas || expected.boundaries == d.boundaries ||
               expected.initial == d.initial || expected.numerics == d.numerics ||
               expected.output == d.output || expected.layer == d.layer ||
               expected.sources == d.sources || expected.physics == d.physics ||
               expected.particles == d.particles);
}

TEST(SceneYaml, every_model_name_is_accepted) {
  EXPECT_EQ(parse_scene("model: gas\n", "x.yaml").model, Model::gas);
  EXPECT_EQ(parse_scene("model: continuum\n", "x.yaml").model, Model::continuum);
  EXPECT_EQ(parse_scene("model: particles\n", "x.yaml").model, Model::particles);
  // The reduced model predicts a layer fired by sources, and nothing else.
  EXPECT_EQ(parse_scene("model: reduced\nlayer: {height_m: 0.1}\nsources: {x_m: [0.4, 0.6]}\n",
                        "x.yaml")
                .model,
            Model::reduced);
  EXPECT_EQ(error_of("model: reduced\n"),
            "x.yaml:1:1: sources.x_m: the reduced model predicts the transport of a layer fired by "
            "sources (give layer.height_m > 0 and sources.x_m)");
}

TEST(SceneYaml, unknown_key_names_nearest_valid_key) {
  EXPECT_EQ(error_of("grid: {nxx: 4}\n"), "x.yaml:1:8: grid.nxx: unknown key; did you mean 'nx'?");
  EXPECT_EQ(error_of("tmie: {end_s: 1}\n"), "x.yaml:1:1: tmie: unknown key; did you mean 'time'?");
  EXPECT_EQ(error_of("initial:\n  regions:\n    - {box_m: [0, 0, 1, 1], gas: {p_pa: 1, T: 300}}\n"),
            "x.yaml:3:44: initial.regions[0].gas.T: unknown key; did you mean 'T_k'?");
  EXPECT_EQ(error_of("grid: {resolution: 4}\n"),
            "x.yaml:1:8: grid.resolution: unknown key; valid keys: nx, ny");
}

TEST(SceneYaml, misspelt_required_key_is_reported_as_unknown_not_missing) {
  EXPECT_EQ(error_of("initial: {regions: [{box: [0, 0, 1, 1]}]}\n"),
            "x.yaml:1:22: initial.regions[0].box: unknown key; did you mean 'box_m'?");
}

TEST(SceneYaml, duplicate_key_is_rejected_at_second_occurrence) {
  try {
    parse_scene("grid:\n  nx: 10\n  ny: 20\n  nx: 30\n", "x.yaml");
    FAIL() << "a duplicate key was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.yaml:4:3: grid.nx: duplicate key (first given at line 2, column 3)");
  }
  EXPECT_EQ(error_of("time: {end_s: 1}\ntime: {end_s: 2}\n"),
            "x.yaml:2:1: time: duplicate key (first given at line 1, column 1)");
}

TEST(SceneYaml, error_reports_file_line_column_and_key) {
  try {
    parse_scene("# a comment\ngrid:\n  nx: 80\ntime:\n    end_s: -1\n", "scenes/x.yaml");
    FAIL() << "a negative end time was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "scenes/x.yaml");
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.column(), 12);
    EXPECT_EQ(e.key(), "time.end_s");
    EXPECT_EQ(std::string(e.what()),
              "scenes/x.yaml:5:12: time.end_s: must be a number in (0, 10000] (got -1)");
  }
}

TEST(SceneYaml, missing_key_is_reported_at_its_parent) {
  EXPECT_EQ(error_of("initial:\n  regions:\n    - box_m: [0, 0, 1, 1]\n      gas: {T_k: 300}\n"),
            "x.yaml:4:12: initial.regions[0].gas.p_pa: required key is missing");
  EXPECT_EQ(error_of("initial:\n  regions:\n    - gas: {T_k: 300, p_pa: 1}\n"),
            "x.yaml:3:7: initial.regions[0].box_m: required key is missing");
}

TEST(SceneYaml, particle_representation_is_validated) {
  const Scene pic =
      parse_scene("model: particles\nparticles: {representation: pic, per_cell: 64}\n", "x.yaml");
  EXPECT_EQ(pic.particles.representation, ParticleRepresentation::pic);
  EXPECT_EQ(pic.particles.per_cell, 64);
  EXPECT_EQ(error_of("model: particles\nparticles: {representation: pic, per_cell: 8}\n"),
            "x.yaml:2:44: particles.per_cell: must be a perfect square n^2 (1, 4, 9, 16, ...: an n "
            "x n sub-lattice of each cell; got 8)");
  EXPECT_EQ(error_of("model: particles\nparticles:\n  representation: pic\n  per_cell: 0\n"),
            "x.yaml:4:13: particles.per_cell: must be an integer in [1, 1024] (got 0)");
  EXPECT_EQ(error_of("model: particles\nparticles: {representation: pic, per_cell: 2048}\n"),
            "x.yaml:2:44: particles.per_cell: must be an integer in [1, 1024] (got 2048)");
  EXPECT_EQ(error_of("model: particles\nparticles: {representation: ngp}\n"),
            "x.yaml:2:29: particles.representation: must be one of cellular, pic (got ngp)");
  EXPECT_EQ(error_of("model: particles\nparticles: {per_cell: 4}\n"),
            "x.yaml:2:23: particles.per_cell: the cellular representation has one lump a cell: "
            "must be 1 (got 4; set representation: pic for more)");
  EXPECT_EQ(error_of("model: continuum\nparticles: {representation: pic, per_cell: 4}\n"),
            "x.yaml:2:29: particles.representation: only the particle model has particles (set "
            "model: particles, or remove it)");
  EXPECT_FALSE(pic.particles.collision_sweeps);  // 2 sweeps, not written
  EXPECT_EQ(parse_scene("model: particles\nparticles: {collision_sweeps: 16}\n", "x.yaml")
                .particles.collision_sweeps,
            16);
  EXPECT_EQ(error_of("model: particles\nparticles: {collision_sweeps: 0}\n"),
            "x.yaml:2:31: particles.collision_sweeps: must be an integer in [1, 16] (got 0)");
  EXPECT_EQ(error_of("model: continuum\nparticles: {collision_sweeps: 4}\n"),
            "x.yaml:2:31: particles.collision_sweeps: only the particle model has contacts to "
            "sweep (set model: particles, or remove it)");
  EXPECT_EQ(error_of("model: particles\nparticles: {per_cel: 4}\n"),
            "x.yaml:2:13: particles.per_cel: unknown key; did you mean 'per_cell'?");
  EXPECT_EQ(error_of("model: particles\n", {"particles.per_cell=3"}),
            "--set particles.per_cell=3: particles.per_cell: must be a perfect square n^2 (1, 4, "
            "9, 16, ...: an n x n sub-lattice of each cell; got 3)");
}

TEST(SceneYaml, zero_grid_is_rejected) {
  EXPECT_EQ(error_of("grid:\n  nx: 0\n"),
            "x.yaml:2:7: grid.nx: must be an integer in [1, 100000] (got 0)");
  EXPECT_EQ(error_of("grid: {ny: -5}\n"),
            "x.yaml:1:12: grid.ny: must be an integer in [1, 100000] (got -5)");
}

TEST(SceneYaml, huge_grid_is_rejected_before_allocation) {
  // Parsing allocates nothing per cell, so a refusal here comes before any solver allocation.
  EXPECT_EQ(error_of("grid: {nx: 100000, ny: 100000}\n"),
            "x.yaml:1:7: grid: too many cells: nx * ny = 10000000000 (allowed: nx * ny <= "
            "50000000)");
  // At the limit: not too many cells (the memory estimate, 15 GB, may still refuse it).
  const std::string at_limit = error_of("grid: {nx: 100000, ny: 500}\noutput: {fields: false}\n");
  EXPECT_EQ(at_limit.find("too many cells"), std::string::npos) << at_limit;
  EXPECT_EQ(error_of("grid: {nx: 100001}\n"),
            "x.yaml:1:12: grid.nx: must be an integer in [1, 100000] (got 100001)");
  EXPECT_EQ(error_of("grid: {nx: 99999999999999999999}\n"),
            "x.yaml:1:12: grid.nx: must be an integer in [1, 100000] (got 99999999999999999999)");
}

TEST(SceneYaml, non_number_is_rejected) {
  EXPECT_EQ(error_of("time: {end_s: fast}\n"),
            "x.yaml:1:15: time.end_s: must be a number in (0, 10000] (got fast)");
  EXPECT_EQ(error_of("grid: {nx: 2.5}\n"),
            "x.yaml:1:12: grid.nx: must be an integer in [1, 100000] (got 2.5)");
  EXPECT_EQ(error_of("grid: {nx: \"80\"}\n"),
            "x.yaml:1:12: grid.nx: must be an integer in [1, 100000] (got \"80\")");
  EXPECT_EQ(error_of("time: {end_s: [1]}\n"),
            "x.yaml:1:15: time.end_s: must be a number in (0, 10000] (got a list of 1 items)");
  EXPECT_EQ(error_of("time: {end_s: }\n"),
            "x.yaml:1:8: time.end_s: must be a number in (0, 10000] (got nothing)");
  EXPECT_EQ(error_of("output: {fields: 1}\n"),
            "x.yaml:1:18: output.fields: must be true or false (got 1)");
  EXPECT_EQ(error_of("boundaries: {left: open}\n"),
            "x.yaml:1:20: boundaries.left: must be one of wall, outflow (got open)");
  EXPECT_EQ(error_of("model: plasma\n"),
            "x.yaml:1:8: model: must be one of gas, continuum, particles, reduced (got plasma)");
}

TEST(SceneYaml, every_number_must_be_finite) {
  EXPECT_EQ(error_of("time: {output_every_s: .inf}\n"),
            "x.yaml:1:24: time.output_every_s: must be a finite number > 0 (got .inf)");
  EXPECT_EQ(error_of("time: {output_every_s: inf}\n"),
            "x.yaml:1:24: time.output_every_s: must be a finite number > 0 (got inf)");
  EXPECT_EQ(error_of("gas: {mu_pa_s: nan}\n"),
            "x.yaml:1:16: gas.mu_pa_s: must be a finite number >= 0 (got nan)");
  EXPECT_EQ(error_of("initial: {regions: [{box_m: [0, 0, .inf, 1]}]}\n"),
            "x.yaml:1:36: initial.regions[0].box_m[2]: must be a finite number (got .inf)");
}

// One value just inside and one just outside each documented bound.
TEST(SceneYaml, each_range_is_enforced_at_its_bounds) {
  struct Case {
    const char* yaml;
    const char* message;  // empty: must be accepted
  };
  const Case cases[] = {
      {"domain: {length_m: 1000}", ""},
      {"domain: {length_m: 1000.001}",
       "domain.length_m: must be a number in (0, 1000] (got 1000.001)"},
      {"domain: {height_m: 0}", "domain.height_m: must be a number in (0, 1000] (got 0)"},
      {"domain: {thickness_m: -0.01}", "domain.thickness_m: must be a number in (0, 1000]"},
      {"time: {end_s: 10000, output_every_s: 100}", ""},
      {"time: {end_s: 0}", "time.end_s: must be a number in (0, 10000] (got 0)"},
      {"time: {courant: 10}", ""},
      {"time: {courant: 2.5}", ""},  // past stability on purpose: the solver must fail cleanly
      {"time: {courant: 10.5}", "time.courant: must be a number in (0, 10] (got 10.5)"},
      {"time: {courant: 0}", "time.courant: must be a number in (0, 10] (got 0)"},
      {"time: {output_every_s: 0}", "time.output_every_s: must be a finite number > 0 (got 0)"},
      {"time: {max_steps: 0}", ""},
      {"time: {max_steps: -1}", "time.max_steps: must be an integer >= 0 (got -1)"},
      {"gas: {gamma: 3}", ""},
      {"gas: {gamma: 1}", "gas.gamma: must be a number in (1, 3] (got 1)"},
      {"gas: {R_j_per_kg_k: 0}", "gas.R_j_per_kg_k: must be a finite number > 0 (got 0)"},
      {"gas: {mu_pa_s: 0}", ""},
      {"gas: {mu_pa_s: -1e-9}", "gas.mu_pa_s: must be a finite number >= 0 (got -1e-9)"},
      {"initial: {gas: {T_k: 0}}", "initial.gas.T_k: must be a finite number > 0 (got 0)"},
      {"initial: {gas: {rho_kg_m3: -1}}",
       "initial.gas.rho_kg_m3: must be a finite number > 0 (got -1)"},
      {"initial: {gas: {p_pa: 0}}", "initial.gas.p_pa: must be a finite number > 0 (got 0)"},
      {"initial: {gas: {u_m_s: -1e4, v_m_s: 1e4}}", ""},
      {"initial: {gas: {u_m_s: 10000.5}}",
       "initial.gas.u_m_s: must be a number in [-10000, 10000] (got 10000.5)"},
      {"initial: {gas: {v_m_s: -2e4}}",
       "initial.gas.v_m_s: must be a number in [-10000, 10000] (got -2e4)"},
      {"initial: {regions: [{box_m: [0.5, 0, 0.5, 1]}]}",
       "initial.regions[0].box_m: must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1 (got [0.5, 0, "
       "0.5, 1])"},
      {"initial: {regions: [{box_m: [0, 1, 1, 0.5]}]}",
       "initial.regions[0].box_m: must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1"},
      {"initial: {regions: [{box_m: [0, 0, 1]}]}",
       "initial.regions[0].box_m: must be a list of 4 numbers, each a finite number (got a list "
       "of 3 items)"},
      {"numerics: {viscosity_quadratic: 10, viscosity_linear: 0}", ""},
      {"numerics: {viscosity_quadratic: 10.1}",
       "numerics.viscosity_quadratic: must be a number in [0, 10] (got 10.1)"},
      {"numerics: {viscosity_linear: -0.1}",
       "numerics.viscosity_linear: must be a number in [0, 10] (got -0.1)"},
      {"numerics: {threads: 256}", ""},
      {"numerics: {face_interpolation: upwind}",
       "numerics.face_interpolation: must be one of donor, minmod (got upwind)"},
      {"numerics: {threads: 0}", "numerics.threads: must be an integer in [1, 256] (got 0)"},
      {"numerics: {threads: 257}", "numerics.threads: must be an integer in [1, 256] (got 257)"},
      {"gas: {conductivity_w_per_m_k: 0}",
       "gas.conductivity_w_per_m_k: must be a finite number > 0 (got 0)"},
      {"initial: {regions: [{box_m: [0, 0, 1, 1], solid: {alpha_solid: 0.9}}]}", ""},
      {"initial: {regions: [{box_m: [0, 0, 1, 1], solid: {alpha_solid: 0.91}}]}",
       "initial.regions[0].solid.alpha_solid: must be a number in (0, 0.9] (got 0.91)"},
      {"initial: {regions: [{box_m: [0, 0, 1, 1], solid: {alpha_solid: 0}}]}",
       "initial.regions[0].solid.alpha_solid: must be a number in (0, 0.9] (got 0)"},
      {"layer: {height_m: 0}", ""},
      {"layer: {height_m: -0.01}", "layer.height_m: must be a number in [0, 1000] (got -0.01)"},
      {"layer: {grain_diameter_m: 0.1}", ""},
      {"layer: {grain_diameter_m: 0}",
       "layer.grain_diameter_m: must be a number in (0, 0.1] (got 0)"},
      {"layer: {grain_diameter_m: 0.11}",
       "layer.grain_diameter_m: must be a number in (0, 0.1] (got 0.11)"},
      {"layer: {grain_density_kg_m3: 3e4}", ""},
      {"layer: {grain_density_kg_m3: 3.1e4}",
       "layer.grain_density_kg_m3: must be a number in (0, 30000] (got 3.1e4)"},
      {"layer: {grain_density_kg_m3: 0}",
       "layer.grain_density_kg_m3: must be a number in (0, 30000] (got 0)"},
      {"layer: {young_modulus_pa: 0}",
       "layer.young_modulus_pa: must be a finite number > 0 (got 0)"},
      {"layer: {grain_young_modulus_pa: -1}",
       "layer.grain_young_modulus_pa: must be a finite number > 0 (got -1)"},
      {"layer: {poisson_ratio: 0, grain_poisson_ratio: 0.499}", ""},
      {"layer: {poisson_ratio: 0.5}",
       "layer.poisson_ratio: must be a number in [0, 0.5) (got 0.5)"},
      {"layer: {grain_poisson_ratio: -0.1}",
       "layer.grain_poisson_ratio: must be a number in [0, 0.5) (got -0.1)"},
      {"layer: {thermal_expansion_per_k: 0}", ""},
      {"layer: {thermal_expansion_per_k: 1e-3}", ""},
      {"layer: {thermal_expansion_per_k: 1.1e-3}",
       "layer.thermal_expansion_per_k: must be a number in [0, 0.001] (got 1.1e-3)"},
      {"layer: {specific_heat_j_per_kg_k: 0}",
       "layer.specific_heat_j_per_kg_k: must be a finite number > 0 (got 0)"},
      {"layer: {conductivity_w_per_m_k: 0}",
       "layer.conductivity_w_per_m_k: must be a finite number > 0 (got 0)"},
      {"layer: {nusselt_solid: 0}", "layer.nusselt_solid: must be a finite number > 0 (got 0)"},
      {"layer: {temperature_k: 0}", "layer.temperature_k: must be a finite number > 0 (got 0)"},
      {"layer: {friction_angle_deg: 60}", ""},
      {"layer: {friction_angle_deg: 60.5}",
       "layer.friction_angle_deg: must be a number in [0, 60] (got 60.5)"},
      {"layer: {friction_angle_deg: -1}",
       "layer.friction_angle_deg: must be a number in [0, 60] (got -1)"},
      {"layer: {restitution: 0}", ""},
      {"layer: {restitution: 1}", ""},
      {"layer: {restitution: 1.01}", "layer.restitution: must be a number in [0, 1] (got 1.01)"},
      {"layer: {particle_friction: 0}", ""},
      {"layer: {particle_friction: 10}", ""},
      {"layer: {particle_friction: -0.1}",
       "layer.particle_friction: must be a number in [0, 10] (got -0.1)"},
      {"layer: {particle_friction: 11}",
       "layer.particle_friction: must be a number in [0, 10] (got 11)"},
      {"layer: {particle_tangential_restitution: -1}", ""},
      {"layer: {particle_tangential_restitution: 1}", ""},
      {"layer: {particle_tangential_restitution: 1.2}",
       "layer.particle_tangential_restitution: must be a number in [-1, 1] (got 1.2)"},
      {"layer: {particle_tangential_restitution: -1.5}",
       "layer.particle_tangential_restitution: must be a number in [-1, 1] (got -1.5)"},
      {"layer: {particle_friction: 0.5, particle_rolling_friction: 1}", ""},
      {"layer: {particle_friction: 0.5, particle_rolling_friction: 1.5}",
       "layer.particle_rolling_friction: must be a number in [0, 1] (got 1.5)"},
      {"layer: {particle_rolling_friction: 0.1}",
       "layer.particle_rolling_friction: needs layer.particle_friction > 0: smooth grains never "
       "turn (got 0.1 with particle_friction 0)"},
      {"sources: {x_m: []}", ""},
      {"sources: {x_m: 0.5}",
       "sources.x_m: must be a list of numbers, each a finite number (got 0.5)"},
      {"sources: {x_m: [fast]}", "sources.x_m[0]: must be a finite number (got fast)"},
      {"sources: {pressure_pa: 1e9}", ""},
      {"sources: {pressure_pa: 1.5e9}",
       "sources.pressure_pa: must be a number in (0, 1000000000] (got 1.5e9)"},
      {"sources: {pressure_pa: 0}",
       "sources.pressure_pa: must be a number in (0, 1000000000] (got 0)"},
      {"sources: {first_fire_s: 0, delay_s: 0}", ""},
      {"sources: {first_fire_s: -1e-3}",
       "sources.first_fire_s: must be a finite number >= 0 (got -1e-3)"},
      {"sources: {T_k: 0}", "sources.T_k: must be a finite number > 0 (got 0)"},
      {"sources: {order: backward}",
       "sources.order: must be one of forward, reverse (got backward)"},
      {"physics: {drag: stokes}", "physics.drag: must be one of seed, ergun (got stokes)"},
      {"physics: {added_mass: yes}", "physics.added_mass: must be true or false (got yes)"},
      {"physics: {gravity_m_s2: 0}", ""},
      {"physics: {gravity_m_s2: 100}", ""},
      {"physics: {gravity_m_s2: -9.81}",
       "physics.gravity_m_s2: must be a number in [0, 100] (got -9.81)"},
      {"physics: {gravity_m_s2: 101}",
       "physics.gravity_m_s2: must be a number in [0, 100] (got 101)"},
      {"physics: {added_mass_coefficient: 0}", ""},
      {"physics: {added_mass_coefficient: 1}", ""},
      {"physics: {added_mass_coefficient: 1.5}",
       "physics.added_mass_coefficient: must be a number in [0, 1] (got 1.5)"},
      {"output: {probe_every_s: 0}", "output.probe_every_s: must be a finite number > 0 (got 0)"},
      {"output: {probes: []}", ""},
      {"model: continuum\noutput: {probes: [{name: a, x_m: 0, y_m: 0}, {name: b, x_m: 1, y_m: "
       "0.5}]}",
       ""},
      {"output: {probes: [{name: a, x_m: 0}]}", "output.probes[0].y_m: required key is missing"},
      {"output: {probes: [{x_m: 0, y_m: 0}]}", "output.probes[0].name: required key is missing"},
  };
  for (const Case& c : cases) {
    const std::string error = error_of(c.yaml);
    if (*c.message == '\0') {
      EXPECT_EQ(error, kParsed) << c.yaml;
    } else {
      EXPECT_NE(error.find(c.message), std::string::npos) << c.yaml << "\n  gave: " << error;
    }
  }
}

TEST(SceneYaml, both_T_and_rho_rejected) {
  EXPECT_EQ(error_of("initial:\n  gas: {T_k: 300, rho_kg_m3: 1.2}\n"),
            "x.yaml:2:19: initial.gas: give T_k or rho_kg_m3, not both");
  EXPECT_EQ(error_of("initial:\n  regions:\n    - box_m: [0, 0, 1, 1]\n"
                     "      gas: {rho_kg_m3: 1, p_pa: 1, T_k: 300}\n"),
            "x.yaml:4:36: initial.regions[0].gas: give T_k or rho_kg_m3, not both");
}

TEST(SceneYaml, region_state_needs_temperature_or_density) {
  EXPECT_EQ(error_of("initial:\n  regions:\n    - box_m: [0, 0, 1, 1]\n      gas: {p_pa: 1}\n"),
            "x.yaml:4:12: initial.regions[0].gas: give T_k or rho_kg_m3 (neither given)");
}

TEST(SceneYaml, region_needs_gas_or_solid) {
  EXPECT_EQ(error_of("initial: {regions: [{box_m: [0, 0, 1, 1]}]}\n"),
            "x.yaml:1:21: initial.regions[0]: give gas, solid or both (neither given)");
  const Scene s =
      parse_scene("initial:\n  regions:\n    - {box_m: [0, 0, 1, 0.1], solid: {}}\n", "x.yaml");
  ASSERT_EQ(s.initial.regions.size(), 1u);
  EXPECT_FALSE(s.initial.regions[0].gas.has_value());
  ASSERT_TRUE(s.initial.regions[0].solid.has_value());
  EXPECT_EQ(s.initial.regions[0].solid->alpha_solid, SolidStateSpec{}.alpha_solid);
  EXPECT_EQ(error_of("initial: {regions: [{box_m: [0, 0, 1, 1], solid: {alpha_sloid: 0.5}}]}\n"),
            "x.yaml:1:51: initial.regions[0].solid.alpha_sloid: unknown key; did you mean "
            "'alpha_solid'?");
}

TEST(SceneYaml, distributor_only_at_the_bottom) {
  const std::string kinds = "must be one of wall, outflow";
  const std::string only_bottom =
      "only the bottom takes a gas distributor {inflow_superficial_m_s, T_k, ramp_s}";
  EXPECT_EQ(error_of("boundaries: {left: {inflow_superficial_m_s: 0.1}}\n"),
            "x.yaml:1:20: boundaries.left: " + kinds + " (got a mapping); " + only_bottom);
  EXPECT_EQ(error_of("boundaries: {bottom: open}\n"),
            "x.yaml:1:22: boundaries.bottom: " + kinds +
                ", or a gas distributor {inflow_superficial_m_s, T_k, ramp_s} (got open)");

  const Scene s = parse_scene("boundaries:\n  bottom: {inflow_superficial_m_s: 0.25}\n", "x.yaml");
  EXPECT_EQ(s.boundaries.bottom.kind, BoundaryKind::wall);
  EXPECT_EQ(s.boundaries.bottom.inflow_superficial_m_s, 0.25);
  EXPECT_EQ(s.boundaries.bottom.inflow_T_k, 293.0);
  EXPECT_EQ(parse_scene("boundaries: {bottom: {inflow_superficial_m_s: 100, T_k: 350}}\n", "x.yaml")
                .boundaries.bottom.inflow_T_k,
            350.0);

  EXPECT_EQ(error_of("boundaries: {bottom: {T_k: 300}}\n"),
            "x.yaml:1:22: boundaries.bottom.inflow_superficial_m_s: required key is missing");
  EXPECT_EQ(error_of("boundaries: {bottom: {inflow_superficial_m_s: 0.1, Tk: 300}}\n"),
            "x.yaml:1:52: boundaries.bottom.Tk: unknown key; did you mean 'T_k'?");
  EXPECT_EQ(error_of("boundaries: {bottom: {inflow_superficial_m_s: 0}}\n"),
            "x.yaml:1:47: boundaries.bottom.inflow_superficial_m_s: must be a number in (0, 100] "
            "(got 0)");
  EXPECT_EQ(error_of("boundaries: {bottom: {inflow_superficial_m_s: 100.5}}\n"),
            "x.yaml:1:47: boundaries.bottom.inflow_superficial_m_s: must be a number in (0, 100] "
            "(got 100.5)");
  EXPECT_EQ(error_of("boundaries: {bottom: {inflow_superficial_m_s: 1, T_k: 0}}\n"),
            "x.yaml:1:55: boundaries.bottom.T_k: must be a finite number > 0 (got 0)");

  // Overrides: the same rule, and a distributor can be made, changed or removed.
  EXPECT_EQ(error_of("", {"boundaries.left.T_k=300"}),
            "--set boundaries.left.T_k=300: boundaries.left: is wall or outflow; " + only_bottom);
  EXPECT_EQ(error_of("", {"boundaries.right={inflow_superficial_m_s: 0.1}"}),
            "--set boundaries.right={inflow_superficial_m_s: 0.1}: boundaries.right: " + kinds +
                " (got a mapping); " + only_bottom);
  EXPECT_EQ(error_of("", {"boundaries.bottom.T_k=300"}),
            "--set boundaries.bottom.T_k=300: boundaries.bottom.inflow_superficial_m_s: required "
            "key is missing");
  EXPECT_EQ(error_of("", {"boundaries.bottom.inflow_superficial=1"}),
            "--set boundaries.bottom.inflow_superficial=1: boundaries.bottom.inflow_superficial: "
            "unknown key; did you mean "
            "'inflow_superficial_m_s'?");
  EXPECT_EQ(parse_scene("", "x.yaml", {"boundaries.bottom.inflow_superficial_m_s=0.2"})
                .boundaries.bottom.inflow_superficial_m_s,
            0.2);
  const Scene warmer = parse_scene(kFull, "x.yaml", {"boundaries.bottom.T_k=350"});
  EXPECT_EQ(warmer.boundaries.bottom.inflow_superficial_m_s, 0.1);
  EXPECT_EQ(warmer.boundaries.bottom.inflow_T_k, 350.0);
  const Scene plain = parse_scene(kFull, "x.yaml", {"boundaries.bottom=outflow"});
  EXPECT_EQ(plain.boundaries.bottom.kind, BoundaryKind::outflow);
  EXPECT_FALSE(plain.boundaries.bottom.inflow_superficial_m_s.has_value());
}

TEST(SceneYaml, layer_taller_than_domain_is_rejected) {
  EXPECT_EQ(error_of("domain: {height_m: 0.5}\nlayer: {height_m: 0.5}\n"),
            "x.yaml:2:19: layer.height_m: must be a number in [0, 0.5) = [0, domain.height_m) "
            "(got 0.5)");
  EXPECT_EQ(error_of("layer: {height_m: 0.6}\n"),
            "x.yaml:1:19: layer.height_m: must be a number in [0, 0.5) = [0, domain.height_m) "
            "(got 0.6)");
  EXPECT_EQ(error_of("model: continuum\nlayer: {height_m: 0.49}\n"), kParsed);
  EXPECT_EQ(error_of("layer: {height_m: 0}\n"), kParsed);
}

TEST(SceneYaml, frictional_packing_min_at_or_above_the_poured_packing_is_rejected) {
  EXPECT_EQ(error_of("model: continuum\nlayer: {porosity: 0.3, frictional_packing_min: 0.7}\n"
                     "physics: {friction: mohr_coulomb}\n"),
            "x.yaml:2:48: layer.frictional_packing_min: must lie below the poured packing 1 - "
            "porosity = 0.7 (got 0.7)");
  EXPECT_EQ(error_of("model: continuum\nlayer: {porosity: 0.3, frictional_packing_min: 0.7}\n"
                     "physics: {friction: none}\n"),
            kParsed);
  EXPECT_NE(
      error_of("layer: {wall_friction_angle_deg: -1}\n").find("layer.wall_friction_angle_deg"),
      std::string::npos);
}

TEST(SceneYaml, porosity_outside_unit_interval_is_rejected) {
  for (const char* bad : {"0", "1", "1.5", "-0.1"})
    EXPECT_EQ(
        error_of(std::string("layer: {porosity: ") + bad + "}\n"),
        std::string("x.yaml:1:19: layer.porosity: must be a number in (0, 1) (got ") + bad + ")");
  // (a poured packing of 0.001 lies below the frictional one: without friction)
  EXPECT_EQ(error_of("layer: {porosity: 0.999}\nphysics: {friction: none}\n"), kParsed);
  EXPECT_EQ(error_of("layer: {porosity: 1e-3}\n"), kParsed);
}

TEST(SceneYaml, source_outside_tray_is_rejected) {
  const std::string tray =
      "a source outside the tray: must be a number in (0, 1) = (0, domain.length_m)";
  EXPECT_EQ(error_of("layer: {height_m: 0.1}\nsources:\n  x_m: [0.5, 1.0]\n"),
            "x.yaml:3:14: sources.x_m[1]: " + tray + " (got 1)");
  EXPECT_EQ(error_of("layer: {height_m: 0.1}\nsources: {x_m: [0]}\n"),
            "x.yaml:2:17: sources.x_m[0]: " + tray + " (got 0)");
  EXPECT_EQ(error_of("layer: {height_m: 0.1}\nsources: {x_m: [-0.1]}\n"),
            "x.yaml:2:17: sources.x_m[0]: " + tray + " (got -0.1)");
  // A charge small enough for its footprint to fit next to the walls.
  EXPECT_EQ(error_of("model: particles\nlayer: {height_m: 0.1}\n"
                     "sources: {x_m: [1e-9, 0.999], energy_j: 1e-14}\n"),
            kParsed);
}

TEST(SceneYaml, cycles_below_one_are_rejected) {
  const std::string with =
      "model: continuum\nlayer: {height_m: 0.1}\nsources: {x_m: [0.5], cycles: ";
  EXPECT_EQ(error_of(with + "0}\n"),
            "x.yaml:3:31: sources.cycles: must be an integer in [1, 1000000] (got 0)");
  EXPECT_EQ(error_of(with + "1.5}\n"),
            "x.yaml:3:31: sources.cycles: must be an integer in [1, 1000000] (got 1.5)");
  EXPECT_EQ(error_of(with + "1}\n"), kParsed);
  EXPECT_EQ(error_of(with + "12}\n"), kParsed);
}

// A fixed read time after the last firing: runs of different delays are read alike.
TEST(SceneYaml, end_after_last_firing_sets_the_end_time_from_the_firings) {
  const std::string base = "model: continuum\nlayer: {height_m: 0.1}\n";
  const Scene s = parse_scene(base +
                                  "time: {end_s: 9, end_after_last_firing_s: 0.12}\n"
                                  "sources: {x_m: [0.4, 0.6], delay_s: 0.05, first_fire_s: 0.01, "
                                  "cycles: 2}\n",
                              "x.yaml");
  // Four firings, the last at 0.01 + 3 x 0.05 s.
  EXPECT_DOUBLE_EQ(s.time.end_s, 0.01 + 3 * 0.05 + 0.12);
  EXPECT_EQ(error_of(base + "time: {end_after_last_firing_s: 0.1}\n"),
            "x.yaml:3:33: time.end_after_last_firing_s: a read time after the last firing needs "
            "sources (set it 0, or add sources.x_m)");
  EXPECT_EQ(error_of(base + "time: {end_after_last_firing_s: -0.1}\n"),
            "x.yaml:3:33: time.end_after_last_firing_s: must be a finite number >= 0 (got -0.1)");
}

// A fixed chamber: 87 cm3 at 5 bar holds the paper's 40 J; the energy grows with the pressure.
TEST(SceneYaml, chamber_volume_sets_the_energy_from_the_pressure) {
  const std::string base = "model: continuum\nlayer: {height_m: 0.17}\nsources: {x_m: [0.5], ";
  const auto energy = [&](double p) {
    return parse_scene(base + "chamber_volume_m3: 8.7e-5, pressure_pa: " + std::to_string(p) +
                           "}\n",
                       "x.yaml")
        .sources.energy_j;
  };
  EXPECT_NEAR(energy(5e5), 40.0, 0.2);
  // (P V / 0.4) (1 - (1e5 / P)^(2/7)) at 2 and 8 bar.
  EXPECT_NEAR(energy(2e5), 2e5 * 8.7e-5 / 0.4 * (1 - std::pow(0.5, 2.0 / 7.0)), 1e-12);
  EXPECT_NEAR(energy(8e5), 8e5 * 8.7e-5 / 0.4 * (1 - std::pow(0.125, 2.0 / 7.0)), 1e-12);
  EXPECT_LT(energy(2e5), energy(5e5));
  EXPECT_EQ(error_of(base + "chamber_volume_m3: 8.7e-5, pressure_pa: 9e4}\n"),
            "x.yaml:3:42: sources.chamber_volume_m3: a chamber's charge must be above the ambient "
            "pressure: sources.pressure_pa = 90000 <= initial.gas.p_pa = 100000");
}

// Below the ambient a charge has no volume: once accepted here and refused by the run (exit 1),
// found by the random scenes (tests/slow/test_random_scenes.cpp).
TEST(SceneYaml, charge_at_or_below_the_ambient_pressure_is_refused) {
  const std::string base = "model: continuum\nlayer: {height_m: 0.17}\nsources: {x_m: [0.5], ";
  EXPECT_EQ(error_of(base + "pressure_pa: 1e5}\n"),
            "x.yaml:3:36: sources.pressure_pa: a charge must be above the ambient pressure: "
            "sources.pressure_pa = 100000 <= initial.gas.p_pa = 100000");
  EXPECT_EQ(error_of(base + "pressure_pa: 3e5}\ninitial: {gas: {p_pa: 4e5, T_k: 293}}\n"),
            "x.yaml:3:36: sources.pressure_pa: a charge must be above the ambient pressure: "
            "sources.pressure_pa = 300000 <= initial.gas.p_pa = 400000");
  EXPECT_EQ(error_of("model: continuum\nlayer: {height_m: 0.17}\nsources: {pressure_pa: 9e4}\n"),
            kParsed);  // no sources: nothing is fired
}

// Nothing would move: the run would stop at once with the state it started from as its answer.
TEST(SceneYaml, stop_when_settled_needs_something_that_moves) {
  const std::string still =
      "x.yaml:2:27: time.stop_when_settled: nothing sets this scene's solid moving (no sources, no "
      "distributor, no moving gas, no solid regions): it would stop at once (set it false, or add "
      "sources)";
  const std::string layer =
      "model: continuum\ntime: {stop_when_settled: true}\nlayer: {height_m: 0.1}\n";
  EXPECT_EQ(error_of(layer), still);
  EXPECT_EQ(error_of(layer + "sources: {x_m: [0.5]}\n"), kParsed);
  EXPECT_EQ(error_of(layer + "initial:\n  regions:\n    - {box_m: [0.4, 0.1, 0.6, 0.3], solid: "
                             "{alpha_solid: 0.6}}\n"),
            kParsed);  // a column that falls
  EXPECT_EQ(error_of(layer + "initial: {gas: {T_k: 293, u_m_s: 1}}\n"), kParsed);
  EXPECT_EQ(error_of(layer + "boundaries: {bottom: {inflow_superficial_m_s: 0.1}}\n"), kParsed);
  EXPECT_EQ(
      error_of("time: {stop_when_settled: true}\n"),
      "x.yaml:1:27: time.stop_when_settled: the gas model has no solid to come to rest (set it "
      "false, or add sources)");
  EXPECT_EQ(
      error_of("model: continuum\ntime: {stop_when_settled: false}\nlayer: {height_m: 0.1}\n"),
      kParsed);
}

TEST(SceneYaml, sources_need_a_layer) {
  EXPECT_EQ(error_of("sources: {x_m: [0.5]}\n"),
            "x.yaml:1:16: sources.x_m: sources sit at the bottom of the layer: layer.height_m must "
            "be > 0 (got 0)");
  EXPECT_EQ(error_of("sources: {x_m: []}\n"), kParsed);  // no sources, no layer: a gas-only scene
}

TEST(SceneYaml, negative_delay_is_rejected) {
  EXPECT_EQ(error_of("sources: {delay_s: -0.01}\n"),
            "x.yaml:1:20: sources.delay_s: must be a finite number >= 0 (got -0.01)");
  EXPECT_EQ(error_of("sources: {delay_s: 0}\n"), kParsed);  // all at once
}

TEST(SceneYaml, negative_energy_is_rejected) {
  EXPECT_EQ(error_of("sources: {energy_j: -40}\n"),
            "x.yaml:1:21: sources.energy_j: must be a finite number > 0 (got -40)");
  EXPECT_EQ(error_of("sources: {energy_j: 0}\n"),
            "x.yaml:1:21: sources.energy_j: must be a finite number > 0 (got 0)");
}

TEST(SceneYaml, probe_outside_domain_is_rejected) {
  EXPECT_EQ(error_of("output: {probes: [{name: a, x_m: 1.24, y_m: 0.001}]}\n"),
            "x.yaml:1:34: output.probes[0].x_m: a probe outside the domain: must be a number in "
            "[0, 1] = [0, domain.length_m] (got 1.24)");
  EXPECT_EQ(error_of("output: {probes: [{name: a, x_m: -0.1, y_m: 0.001}]}\n"),
            "x.yaml:1:34: output.probes[0].x_m: a probe outside the domain: must be a number in "
            "[0, 1] = [0, domain.length_m] (got -0.1)");
  EXPECT_EQ(error_of("output: {probes: [{name: a, x_m: 0.5, y_m: 0.6}]}\n"),
            "x.yaml:1:44: output.probes[0].y_m: a probe outside the domain: must be a number in "
            "[0, 0.5] = [0, domain.height_m] (got 0.6)");
}

TEST(SceneYaml, probe_name_must_be_a_plain_name) {
  const std::string rule = "must be a name of letters, digits, '_' and '-'";
  EXPECT_EQ(error_of("output: {probes: [{name: up stream, x_m: 0, y_m: 0}]}\n"),
            "x.yaml:1:26: output.probes[0].name: " + rule + " (got up stream)");
  EXPECT_EQ(error_of("output: {probes: [{name: \"\", x_m: 0, y_m: 0}]}\n"),
            "x.yaml:1:26: output.probes[0].name: " + rule + " (got \"\")");
  EXPECT_EQ(error_of("output: {probes: [{name: a/b, x_m: 0, y_m: 0}]}\n"),
            "x.yaml:1:26: output.probes[0].name: " + rule + " (got a/b)");
  EXPECT_EQ(error_of("output: {probes: [{name: [a], x_m: 0, y_m: 0}]}\n"),
            "x.yaml:1:26: output.probes[0].name: " + rule + " (got a list of 1 items)");
  EXPECT_EQ(parse_scene("output: {probes: [{name: \"42\", x_m: 0, y_m: 0}]}\nmodel: continuum\n",
                        "x.yaml")
                .output.probes[0]
                .name,
            "42");
}

constexpr const char* kProbes = R"(model: continuum
output:
  probes:
    - {name: upstream, x_m: 0.1, y_m: 0.1}
    - {name: downstream, x_m: 0.2, y_m: 0.1}
)";

TEST(SceneYaml, duplicate_probe_name_is_rejected) {
  EXPECT_EQ(error_of(std::string(kProbes) + "    - {name: upstream, x_m: 0.3, y_m: 0.1}\n"),
            "x.yaml:6:14: output.probes[2].name: duplicate name (first given at "
            "output.probes[0].name, line 4, column 14)");
  EXPECT_EQ(error_of(kProbes, {"output.probes[2]={name: downstream, x_m: 0.5, y_m: 0.1}"}),
            "--set output.probes[2]={name: downstream, x_m: 0.5, y_m: 0.1}: output.probes[2].name: "
            "duplicate name (first given at "
            "output.probes[1].name, line 5, column 14)");
  EXPECT_EQ(error_of(kProbes, {"output.probes[0].name=downstream"}),
            "x.yaml:5:14: output.probes[1].name: duplicate name (first given at "
            "output.probes[0].name)");
  EXPECT_EQ(error_of(kProbes, {"output.probes[0].name=Upstream"}), kParsed);  // case matters
}

// A scene whose layer, sources and probe each fit the domain, but only just a smaller one.
constexpr const char* kPlaced = R"(domain: {length_m: 1.5, height_m: 0.5}
layer: {height_m: 0.17}
sources: {x_m: [0.425, 0.575]}
output:
  probes:
    - {name: upstream, x_m: 1.24, y_m: 0.001}
model: continuum
)";

TEST(SceneYaml, override_reruns_cross_checks) {
  EXPECT_EQ(error_of(kPlaced), kParsed);
  // A --set changes one side of a rule; the error is at the other side, where it was given.
  EXPECT_EQ(error_of(kPlaced, {"domain.height_m=0.1"}),
            "x.yaml:2:19: layer.height_m: must be a number in [0, 0.1) = [0, domain.height_m) "
            "(got 0.17)");
  EXPECT_EQ(error_of(kPlaced, {"domain.height_m=0.17"}),
            "x.yaml:2:19: layer.height_m: must be a number in [0, 0.17) = [0, domain.height_m) "
            "(got 0.17)");
  EXPECT_EQ(error_of(kPlaced, {"domain.length_m=1.0"}),
            "x.yaml:6:29: output.probes[0].x_m: a probe outside the domain: must be a number in "
            "[0, 1] = [0, domain.length_m] (got 1.24)");
  EXPECT_EQ(error_of(kPlaced, {"domain.length_m=0.5"}),
            "x.yaml:3:24: sources.x_m[1]: a source outside the tray: must be a number in (0, 0.5) "
            "= (0, domain.length_m) (got 0.575)");
  EXPECT_EQ(error_of(kPlaced, {"layer.height_m=0"}),
            "x.yaml:3:16: sources.x_m: sources sit at the bottom of the layer: layer.height_m "
            "must be > 0 (got 0)");
  EXPECT_EQ(error_of(kPlaced, {"layer.height_m=0", "sources.x_m=[]"}), kParsed);
  // The value given on the command line is the one out of place.
  EXPECT_EQ(error_of(kPlaced, {"layer.height_m=0.6"}),
            "--set layer.height_m=0.6: layer.height_m: must be a number in [0, 0.5) = [0, "
            "domain.height_m) "
            "(got 0.6)");
  EXPECT_EQ(error_of(kPlaced, {"sources.x_m[2]=1.5"}),
            "--set sources.x_m[2]=1.5: sources.x_m[2]: a source outside the tray: must be a number "
            "in (0, 1.5) "
            "= (0, domain.length_m) (got 1.5)");
  EXPECT_EQ(
      error_of(kPlaced, {"sources.x_m[5]=1"}),
      "--set sources.x_m[5]=1: sources.x_m[5]: no such item (the list has 2; [2] appends one)");
  EXPECT_EQ(error_of(kPlaced, {"output.probes[0].y_m=0.5"}), kParsed);  // on the top edge
  EXPECT_EQ(error_of(kPlaced, {"output.probes[0].y_m=0.51"}),
            "--set output.probes[0].y_m=0.51: output.probes[0].y_m: a probe outside the domain: "
            "must be a number in "
            "[0, 0.5] = [0, domain.height_m] (got 0.51)");
  const Scene s = parse_scene(kPlaced, "x.yaml", {"sources.x_m[1]=0.6", "sources.x_m[2]=0.7"});
  EXPECT_EQ(s.sources.x_m, (std::vector<double>{0.425, 0.6, 0.7}));
}

TEST(SceneYaml, wrong_node_kind_is_rejected) {
  EXPECT_EQ(error_of("grid: [1, 2]\n"),
            "x.yaml:1:7: grid: must be a mapping (got a list of 2 items)");
  EXPECT_EQ(error_of("initial: {regions: {box_m: [0, 0, 1, 1]}}\n"),
            "x.yaml:1:20: initial.regions: must be a list (got a mapping)");
  EXPECT_EQ(error_of("- grid\n"),
            "x.yaml:1:1: (document): must be a mapping (got a list of 1 items)");
  EXPECT_EQ(error_of("grid: {nx: 4}\n---\ngrid: {nx: 5}\n"),
            "x.yaml:3:1: (document): only one YAML document is allowed (got 2)");
}

// yaml-cpp 0.7's LoadAll never returns on these (found by fuzzing: tests/fuzz/regressions/).
TEST(SceneYaml, stray_comma_is_a_syntax_error_not_a_hang) {
  EXPECT_EQ(error_of("\n,f"),
            "x.yaml:2:1: (syntax): a ',' outside [ ] or { } (a list in a line needs brackets)");
  EXPECT_EQ(error_of(","),
            "x.yaml:1:1: (syntax): a ',' outside [ ] or { } (a list in a line needs brackets)");
}

TEST(SceneYaml, self_referencing_alias_is_rejected) {
  const std::string error = error_of("initial: {regions: &r [*r]}\n");
  EXPECT_EQ(error.rfind("x.yaml:", 0), 0u) << error;
  EXPECT_NE(error.find("document too deep or too large"), std::string::npos) << error;
}

TEST(SceneYaml, override_applies_with_same_validation) {
  const Scene s = parse_scene(kFull, "x.yaml",
                              {"grid.nx=400", "time.courant=0.3", "boundaries.left=outflow",
                               "initial.regions[1].box_m=[0,0,0.5,0.5]",
                               "initial.regions[0].gas.u_m_s=7", "numerics.threads = 2"});
  EXPECT_EQ(s.grid.nx, 400);
  EXPECT_EQ(s.grid.ny, 40);
  EXPECT_EQ(s.time.courant, 0.3);
  EXPECT_EQ(s.boundaries.left.kind, BoundaryKind::outflow);
  EXPECT_EQ(s.initial.regions[1].box_m, (std::array<double, 4>{0.0, 0.0, 0.5, 0.5}));
  EXPECT_EQ(s.initial.regions[1].gas->T_k, 600.0);
  EXPECT_EQ(s.initial.regions[0].gas->u_m_s, 7.0);
  EXPECT_EQ(s.numerics.threads, 2);

  // Sections and list items the file leaves out are created.
  const Scene t = parse_scene(
      "", "x.yaml",
      {"time.end_s=1", "initial.regions[0]={box_m: [0, 0, 1, 1]}",
       "initial.regions[0].gas={rho_kg_m3: 2, p_pa: 3}", "initial.regions[0].box_m[2]=0.5"});
  EXPECT_EQ(t.time.end_s, 1.0);
  ASSERT_EQ(t.initial.regions.size(), 1u);
  EXPECT_EQ(t.initial.regions[0].box_m, (std::array<double, 4>{0.0, 0.0, 0.5, 1.0}));
  EXPECT_EQ(t.initial.regions[0].gas->rho_kg_m3, 2.0);

  EXPECT_EQ(error_of(kFull, {"grid.nx=0"}),
            "--set grid.nx=0: grid.nx: must be an integer in [1, 100000] (got 0)");
  EXPECT_EQ(error_of(kFull, {"grid.nx=fast"}),
            "--set grid.nx=fast: grid.nx: must be an integer in [1, 100000] (got fast)");
  EXPECT_EQ(
      error_of(kFull, {"grid.nx=100000", "grid.ny=100000"}),
      "x.yaml:3:7: grid: too many cells: nx * ny = 10000000000 (allowed: nx * ny <= 50000000)");
  EXPECT_EQ(error_of(kFull, {"initial.gas.T_k=300"}),
            "--set initial.gas.T_k=300: initial.gas: give T_k or rho_kg_m3, not both");
  EXPECT_EQ(error_of(kFull, {"grid={nx: 4, nq: 5}"}),
            "--set grid={nx: 4, nq: 5}: grid.nq: unknown key; did you mean 'nx'?");
}

TEST(SceneYaml, override_of_unknown_key_is_rejected) {
  EXPECT_EQ(error_of("", {"grid.nxx=4"}),
            "--set grid.nxx=4: grid.nxx: unknown key; did you mean 'nx'?");
  EXPECT_EQ(error_of("", {"gird.nx=4"}),
            "--set gird.nx=4: gird: unknown key; did you mean 'grid'?");
  EXPECT_EQ(error_of("", {"initial.regions[0].gass.p_pa=4"}),
            "--set initial.regions[0].gass.p_pa=4: initial.regions[0].gass: unknown key; did you "
            "mean 'gas'?");
  EXPECT_EQ(error_of("", {"grid.nx"}),
            "--set grid.nx: grid.nx: an override must be key.path=value (got no '=')");
  EXPECT_EQ(error_of("", {"grid..nx=4"}),
            "--set grid..nx=4: grid..nx: not a key path (expected e.g. grid.nx or "
            "initial.regions[0].box_m)");
  EXPECT_EQ(error_of("", {"grid.nx.value=4"}),
            "--set grid.nx.value=4: grid.nx: is a single value; nothing can be set inside it");
  EXPECT_EQ(
      error_of("", {"sources.x_m.first=4"}),
      "--set sources.x_m.first=4: sources.x_m: is a single value; nothing can be set inside it");
  EXPECT_EQ(error_of("", {"layer.heigth_m=0.1"}),
            "--set layer.heigth_m=0.1: layer.heigth_m: unknown key; did you mean 'height_m'?");
  EXPECT_EQ(
      error_of("", {"output.probes[0].nmae=a"}),
      "--set output.probes[0].nmae=a: output.probes[0].nmae: unknown key; did you mean 'name'?");
  EXPECT_EQ(error_of("", {"initial.regions.gas=4"}),
            "--set initial.regions.gas=4: initial.regions: is a list; pick an item with [k]");
  EXPECT_EQ(error_of("", {"initial.regions[1].box_m=[0, 0, 1, 1]"}),
            "--set initial.regions[1].box_m=[0, 0, 1, 1]: initial.regions[1]: no such item (the "
            "list has 0; [0] appends one)");
  EXPECT_EQ(error_of("", {"grid.nx=[1"})
                .rfind("--set grid.nx=[1: grid.nx: the value is not valid YAML: ", 0),
            0u);
}

TEST(SceneYaml, emitted_scene_round_trips_exactly) {
  Scene s;
  s.model = Model::continuum;
  s.domain.length_m = 1.0 / 3.0;
  s.domain.height_m = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  s.domain.thickness_m = 0.02;
  s.grid = {7, 9};
  s.time.end_s = 2.0 / 7.0;
  s.time.courant = 0.9999999999999999;
  s.time.output_every_s = 1e-300;
  s.time.max_steps = 123456789012;
  s.time.stop_when_settled = true;  // the scene has sources
  s.time.settle_fraction = std::nextafter(1.0, 0.0);
  s.time.settle_hold_s = 1.0 / 3.0;
  s.gas.gamma = 5.0 / 3.0;
  s.gas.R_j_per_kg_k = 8314.462618 / 28.9647;
  s.gas.mu_pa_s = 0.0;
  s.gas.conductivity_w_per_m_k = 1.0 / 39.0;
  s.boundaries.left.kind = BoundaryKind::wall;
  s.boundaries.right.kind = BoundaryKind::wall;
  s.boundaries.bottom.inflow_superficial_m_s = 1.0 / 11.0;  // a distributor: kind stays wall
  s.boundaries.bottom.inflow_T_k = 293.15;
  s.initial.gas = GasStateSpec{std::nullopt, 1.225, 101325.0, -0.0, 1e4};
  s.initial.regions.push_back({{-1.0 / 7.0, 0.0, 0.25, 1e3},
                               GasStateSpec{350.5, std::nullopt, 3e5, 1.0 / 9.0, -1e4},
                               SolidStateSpec{0.9}});
  s.initial.regions.push_back({{0.0, 0.0, 1e-9, 2e-9}, std::nullopt, SolidStateSpec{0.1 + 0.2}});
  s.layer = {.height_m = 0.1 + 0.05,  // below the domain's 0.30000000000000004
             .porosity = 1.0 / 3.0,
             .grain_diameter_m = 1e-5,
             .grain_density_kg_m3 = 2650.0 / 3.0,
             .young_modulus_pa = 1.2e7 / 7.0,
             .poisson_ratio = std::nextafter(0.5, 0.0),
             .grain_young_modulus_pa = 96.4e9,
             .grain_poisson_ratio = 0.0,
             .thermal_expansion_per_k = 5e-324,  // the smallest subnormal
             .specific_heat_j_per_kg_k = 810.1,
             .conductivity_w_per_m_k = 2.0 / 3.0,
             .nusselt_solid = 10.5,
             .temperature_k = 293.15,
             .friction_angle_deg = 30.0 + 0.1,
             .restitution = 0.0,
             .particle_friction = 0.1 + 0.2,
             .particle_tangential_restitution = -1.0 / 3.0,
             .particle_rolling_friction = 1.0 / 7.0};
  s.sources = {.x_m = {1.0 / 7.0, 0.2, std::nextafter(0.3, 0.0)},  // footprints inside (0, 1/3)
               .pressure_pa = 1e9,
               .energy_j = 1.0 / 3.0,
               .delay_s = 0.0,
               .first_fire_s = 2.5e-3,
               .order = FiringOrder::reverse,
               .T_k = 1e-3,
               .cycles = 1000000,
               .chamber_volume_m3 = 1e-9 / 7.0};
  s.sources.energy_j = chamber_energy_j(1e-9 / 7.0, 1e9, 101325.0, 5.0 / 3.0);
  s.time.end_after_last_firing_s = 1.0 / 7.0;
  s.time.end_s = last_firing_s(s.sources) + 1.0 / 7.0;
  s.physics = {.added_mass = false,
               .heat_exchange = true,
               .effective_stress = false,
               .drag = DragLaw::ergun,
               .gravity_m_s2 = 9.80665,
               .added_mass_coefficient = 1.0 / 3.0};
  s.numerics.face_interpolation = FaceInterpolation::donor;
  s.numerics.viscosity_quadratic = std::nextafter(10.0, 0.0);
  s.numerics.viscosity_linear = 1e-17;
  s.numerics.viscosity_solid = 1.0 / 7.0;
  s.numerics.stress_correction_solid = 0.0;
  s.numerics.threads = 3;
  s.output.fields = false;
  s.output.probe_every_s = 1e-7 / 3.0;
  s.output.probes = {{"upstream", 1.0 / 3.0, 0.0}, {"7", 0.1, 0.1 + 0.2}, {"-", 0.0, 0.0}};
  s.output.max_mb = 1e308;  // the frames every 1e-300 s are allowed

  const std::string text = emit_scene(s);
  const Scene back = parse_scene(text, "emitted");
  expect_same(back, s);
  EXPECT_EQ(emit_scene(back), text);

  expect_same(parse_scene(emit_scene(Scene{}), "emitted"), Scene{});
}

TEST(SceneYaml, emitted_scene_names_every_key) {
  const std::string text = emit_scene(Scene{});
  for (const char* key : {"model: gas",
                          "length_m: 1\n",
                          "height_m: 0.5",
                          "thickness_m: 0.02",
                          "nx: 80",
                          "ny: 50",
                          "end_s: 0.2",
                          "courant: 0.4",
                          "output_every_s: 0.005",
                          "max_steps: 0",
                          "gamma: 1.4",
                          "R_j_per_kg_k: 287",
                          "mu_pa_s: 1.7e-05",
                          "left: outflow",
                          "right: outflow",
                          "bottom: wall",
                          "top: outflow",
                          "T_k: 293",
                          "p_pa: 100000",
                          "u_m_s: 0",
                          "v_m_s: 0",
                          "regions:",
                          "face_interpolation: minmod",
                          "viscosity_quadratic: 0",
                          "viscosity_linear: 0",
                          "viscosity_solid: 0.1",
                          "stress_correction_solid: 1",
                          "threads: 1",
                          "fields: true",
                          "conductivity_w_per_m_k: 0.0257",
                          "layer:",
                          "height_m: 0\n",
                          "porosity: 0.3",
                          "grain_diameter_m: 0.001",
                          "grain_density_kg_m3: 2650",
                          "young_modulus_pa: 12000000",
                          "poisson_ratio: 0.3",
                          "grain_young_modulus_pa: 96400000000",
                          "grain_poisson_ratio: 0.17",
                          "thermal_expansion_per_k: 3.5e-05",
                          "specific_heat_j_per_kg_k: 800",
                          "conductivity_w_per_m_k: 3",
                          "nusselt_solid: 10",
                          "temperature_k: 293",
                          "friction_angle_deg: 30",
                          "restitution: 0.6",
                          "particle_friction: 0",
                          "particle_tangential_restitution: 0.35",
                          "sources:",
                          "x_m: []",
                          "pressure_pa: 500000",
                          "energy_j: 40",
                          "delay_s: 0.03",
                          "first_fire_s: 0",
                          "order: forward",
                          "physics:",
                          "added_mass: true",
                          "heat_exchange: true",
                          "effective_stress: true",
                          "drag: seed",
                          "gravity_m_s2: 9.81",
                          "added_mass_coefficient: 0.5",
                          "probe_every_s: 2e-05",
                          "probes:",
                          "max_mb: 2000"})
    EXPECT_NE(text.find(key), std::string::npos) << "no '" << key << "' in\n" << text;
  EXPECT_EQ(text.find("rho_kg_m3"), std::string::npos) << "an unset state variable was emitted";
  EXPECT_EQ(text.find("inflow"), std::string::npos) << "a plain bottom emitted as a distributor";
  EXPECT_EQ(text.find(" solid:"), std::string::npos) << "an unset solid state was emitted";

  Scene with_region;
  with_region.initial.regions.push_back(
      {{0, 0, 1, 1}, GasStateSpec{300.0, std::nullopt, 1.0, 0, 0}, std::nullopt});
  EXPECT_NE(emit_scene(with_region).find("- box_m: [0, 0, 1, 1]"), std::string::npos)
      << emit_scene(with_region);

  Scene distributor;
  distributor.boundaries.bottom.inflow_superficial_m_s = 0.1;
  distributor.output.probes = {{"upstream", 0.5, 0.25}};
  const std::string d = emit_scene(distributor);
  EXPECT_NE(d.find("  bottom:\n    inflow_superficial_m_s: 0.1\n    T_k: 293\n"), std::string::npos)
      << d;
  EXPECT_NE(d.find("  probes:\n    - name: upstream\n      x_m: 0.5\n      y_m: 0.25\n"),
            std::string::npos)
      << d;
}

TEST(SceneYaml, missing_file_is_an_error) {
  const std::string path = "/nonexistent-pinblast-dir/none.yaml";
  try {
    load_scene(path);
    FAIL() << "a missing file was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": (file): cannot open file: No such file or directory");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.column(), 0);
  }
}

TEST(SceneYaml, load_scene_reads_file_and_applies_overrides) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("pinblast-scene-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "s.yaml").string();
  std::ofstream(path) << "grid: {nx: 12}\ntime: {end_s: -1}\n";
  EXPECT_EQ(load_scene(path, {"time.end_s=0.5"}).grid.nx, 12);
  try {
    load_scene(path);
    ADD_FAILURE() << "a negative end time was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":2:15: time.end_s: must be a number in (0, 10000] (got -1)");
  }
  try {
    load_scene(dir.string());
    ADD_FAILURE() << "a directory was read as a scene";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.string() + ": (file): cannot open file: it is a directory");
  }
  std::filesystem::remove_all(dir);
}

TEST(SceneYaml, empty_file_is_refused) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("pinblast-scene-empty-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "empty.yaml").string();
  for (const char* text : {"", "\n\n", "# a scene to come\n", "---\n"}) {
    std::ofstream(path) << text;
    try {
      load_scene(path, {"grid.nx=10"});
      ADD_FAILURE() << "an empty file ran the default scene: '" << text << "'";
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()),
                path +
                    ": (document): the file is empty or only comments (a scene gives at least "
                    "its model, e.g. model: gas)");
    }
  }
  std::ofstream(path) << "model: gas\n";
  EXPECT_EQ(load_scene(path).model, Model::gas);
  std::filesystem::remove_all(dir);
}

TEST(SceneYaml, gas_model_refuses_what_it_would_ignore) {
  const std::string why = "; it would be ignored (set model: continuum or particles, or remove it)";
  EXPECT_EQ(error_of("layer: {height_m: 0.1}\n"),
            "x.yaml:1:19: layer.height_m: the gas model has no layer" + why);
  EXPECT_EQ(error_of("model: gas\noutput: {probes: [{name: a, x_m: 0.5, y_m: 0.1}]}\n"),
            "x.yaml:2:18: output.probes: the gas model has no probes" + why);
  const char* tray = "model: continuum\nlayer: {height_m: 0.1}\nsources: {x_m: [0.5]}\n";
  EXPECT_EQ(error_of(tray), kParsed);
  EXPECT_EQ(error_of(tray, {"model=gas"}),
            "x.yaml:2:19: layer.height_m: the gas model has no layer" + why);
  EXPECT_EQ(error_of(tray, {"model=gas", "layer.height_m=0"}),
            "x.yaml:3:16: sources.x_m: sources sit at the bottom of the layer: layer.height_m must "
            "be > 0 (got 0)");
}

TEST(SceneYaml, output_volume_is_refused_before_the_run) {
  // 80 x 50 cells to 0.15 s every 1e-9 s: 1.5e8 frames.
  const std::string fig2 = "model: continuum\ntime: {end_s: 0.15, output_every_s: 1.0e-9}\n";
  const std::string error = error_of(fig2);
  std::printf("[scene] %s\n", error.c_str());
  EXPECT_EQ(
      error,
      "x.yaml:2:37: time.output_every_s: the run would write about 1.5e+08 MB (1.5e+08 frames "
      "to time.end_s = 0.15 s), more than output.max_mb = 2000 (raise it to allow this)");
  EXPECT_EQ(error_of(fig2, {"output.max_mb=2e8"}), kParsed);
  // 32 frames (t = 0 and the end besides 30 between) of 4000 cells: about 32 MB against 20 allowed;
  // without snapshots well under.
  const std::string small = "model: continuum\ntime: {end_s: 0.15, output_every_s: 0.005}\n";
  EXPECT_EQ(error_of(small, {"output.max_mb=20"}),
            "x.yaml:2:37: time.output_every_s: the run would write about 32 MB (32 frames to "
            "time.end_s = 0.15 s), more than output.max_mb = 20 (raise it to allow this)");
  EXPECT_EQ(error_of(small, {"output.max_mb=20", "output.fields=false"}), kParsed);
}

TEST(SceneYaml, grid_larger_than_memory_is_refused_before_allocation) {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double have_gb = static_cast<double>(pages) * static_cast<double>(page) / 1e9;
  // 5e7 cells of the continuum, about 1000 bytes each: 50 GB.
  const std::string error = error_of("model: continuum\ngrid: {nx: 10000, ny: 5000}\n",
                                     {"output.fields=false", "time.output_every_s=0.2"});
  std::printf("[scene] this machine has %.3g GB: %s\n", have_gb, error.c_str());
  if (have_gb < 50.0)
    EXPECT_EQ(
        error.rfind("x.yaml:2:7: grid: the run needs about 50 GB of memory (5e+07 cells, about "
                    "1e+03 bytes each), more than this machine's ",
                    0),
        0u);
  else
    EXPECT_EQ(error, kParsed);
}

TEST(SceneYaml, override_error_names_its_override) {
  EXPECT_EQ(error_of("", {"grid.nx=10", "grid.ny=0", "time.end_s=1"}),
            "--set grid.ny=0: grid.ny: must be an integer in [1, 100000] (got 0)");
  EXPECT_EQ(error_of("", {"grid.nx=10", " grid.nz = 3 "}),
            "--set grid.nz = 3: grid.nz: unknown key; did you mean 'nx'?");
}

TEST(SceneYaml, syntax_error_has_position) {
  try {
    parse_scene("grid: {nx: 4\ntime: {end_s: 1}\n", "x.yaml");
    FAIL() << "broken YAML was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key(), "(syntax)");
    EXPECT_EQ(std::string(e.what()), "x.yaml:2:5: (syntax): end of map flow not found");
  }
  EXPECT_EQ(error_of("grid:\n  nx: 4\n ny: 5\n"), "x.yaml:3:2: (syntax): end of map not found");
}

TEST(SceneYaml, error_message_is_one_line) {
  const std::string error = error_of("boundaries: {left: \"wall\\nwall\"}\n");
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_NE(error.find("boundaries.left: must be one of wall, outflow"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace pinblast
