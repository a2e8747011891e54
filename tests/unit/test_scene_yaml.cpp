// Scene files: every key read, every range enforced with a one-line positioned message, overrides
// validated like the file, and emit_scene an exact inverse of parse_scene.
#include "interfaces/scene/scene_yaml.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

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

// Bits, not ==, so that -0.0 against 0.0 or a last-digit difference counts as a difference.
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_same(const std::optional<double>& a, const std::optional<double>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) {
    EXPECT_EQ(bits(*a), bits(*b));
  }
}

void expect_same(const GasStateSpec& a, const GasStateSpec& b) {
  expect_same(a.T_k, b.T_k);
  expect_same(a.rho_kg_m3, b.rho_kg_m3);
  EXPECT_EQ(bits(a.p_pa), bits(b.p_pa));
  EXPECT_EQ(bits(a.u_m_s), bits(b.u_m_s));
  EXPECT_EQ(bits(a.v_m_s), bits(b.v_m_s));
}

void expect_same(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(bits(a.domain.length_m), bits(b.domain.length_m));
  EXPECT_EQ(bits(a.domain.height_m), bits(b.domain.height_m));
  EXPECT_EQ(bits(a.domain.thickness_m), bits(b.domain.thickness_m));
  EXPECT_EQ(a.grid.nx, b.grid.nx);
  EXPECT_EQ(a.grid.ny, b.grid.ny);
  EXPECT_EQ(bits(a.time.end_s), bits(b.time.end_s));
  EXPECT_EQ(bits(a.time.courant), bits(b.time.courant));
  EXPECT_EQ(bits(a.time.output_every_s), bits(b.time.output_every_s));
  EXPECT_EQ(a.time.max_steps, b.time.max_steps);
  EXPECT_EQ(bits(a.gas.gamma), bits(b.gas.gamma));
  EXPECT_EQ(bits(a.gas.R_j_per_kg_k), bits(b.gas.R_j_per_kg_k));
  EXPECT_EQ(bits(a.gas.mu_pa_s), bits(b.gas.mu_pa_s));
  EXPECT_EQ(a.boundaries.left.kind, b.boundaries.left.kind);
  EXPECT_EQ(a.boundaries.right.kind, b.boundaries.right.kind);
  EXPECT_EQ(a.boundaries.bottom.kind, b.boundaries.bottom.kind);
  EXPECT_EQ(a.boundaries.top.kind, b.boundaries.top.kind);
  expect_same(a.initial.gas, b.initial.gas);
  ASSERT_EQ(a.initial.regions.size(), b.initial.regions.size());
  for (std::size_t k = 0; k < a.initial.regions.size(); ++k) {
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(bits(a.initial.regions[k].box_m[c]), bits(b.initial.regions[k].box_m[c]));
    ASSERT_EQ(a.initial.regions[k].gas.has_value(), b.initial.regions[k].gas.has_value());
    if (a.initial.regions[k].gas) {
      expect_same(*a.initial.regions[k].gas, *b.initial.regions[k].gas);
    }
  }
  EXPECT_EQ(a.numerics.face_interpolation, b.numerics.face_interpolation);
  EXPECT_EQ(bits(a.numerics.viscosity_quadratic), bits(b.numerics.viscosity_quadratic));
  EXPECT_EQ(bits(a.numerics.viscosity_linear), bits(b.numerics.viscosity_linear));
  EXPECT_EQ(a.numerics.threads, b.numerics.threads);
  EXPECT_EQ(a.output.fields, b.output.fields);
}

// A scene in which every key differs from its default.
constexpr const char* kFull = R"(model: particles
domain: {length_m: 2.5, height_m: 0.75, thickness_m: 0.03}
grid: {nx: 120, ny: 40}
time: {end_s: 0.5, courant: 0.3, output_every_s: 0.01, max_steps: 1000}
gas: {gamma: 1.3, R_j_per_kg_k: 296.8, mu_pa_s: 1.8e-5}
boundaries: {left: wall, right: wall, bottom: outflow, top: wall}
initial:
  gas: {rho_kg_m3: 1.2, p_pa: 2.0e5, u_m_s: 3.0, v_m_s: -4.0}
  regions:
    - {box_m: [0.0, 0.0, 0.5, 0.5], gas: {rho_kg_m3: 1.0, u_m_s: 0.5, v_m_s: 0.25, p_pa: 1.0}}
    - box_m: [0.1, 0.2, 0.3, 0.4]
      gas: {T_k: 600, p_pa: 5.0e5}
numerics: {face_interpolation: donor, viscosity_quadratic: 1.5, viscosity_linear: 0.2, threads: 4}
output: {fields: false}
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
}

TEST(SceneYaml, every_documented_key_is_read) {
  const Scene s = parse_scene(kFull, "x.yaml");
  EXPECT_EQ(s.model, Model::particles);
  EXPECT_EQ(s.domain.length_m, 2.5);
  EXPECT_EQ(s.domain.height_m, 0.75);
  EXPECT_EQ(s.domain.thickness_m, 0.03);
  EXPECT_EQ(s.grid.nx, 120);
  EXPECT_EQ(s.grid.ny, 40);
  EXPECT_EQ(s.time.end_s, 0.5);
  EXPECT_EQ(s.time.courant, 0.3);
  EXPECT_EQ(s.time.output_every_s, 0.01);
  EXPECT_EQ(s.time.max_steps, 1000);
  EXPECT_EQ(s.gas.gamma, 1.3);
  EXPECT_EQ(s.gas.R_j_per_kg_k, 296.8);
  EXPECT_EQ(s.gas.mu_pa_s, 1.8e-5);
  EXPECT_EQ(s.boundaries.left.kind, BoundaryKind::wall);
  EXPECT_EQ(s.boundaries.right.kind, BoundaryKind::wall);
  EXPECT_EQ(s.boundaries.bottom.kind, BoundaryKind::outflow);
  EXPECT_EQ(s.boundaries.top.kind, BoundaryKind::wall);
  EXPECT_EQ(s.initial.gas.rho_kg_m3, 1.2);
  EXPECT_FALSE(s.initial.gas.T_k.has_value()) << "rho_kg_m3 must replace the default T_k";
  EXPECT_EQ(s.initial.gas.p_pa, 2.0e5);
  EXPECT_EQ(s.initial.gas.u_m_s, 3.0);
  EXPECT_EQ(s.initial.gas.v_m_s, -4.0);
  ASSERT_EQ(s.initial.regions.size(), 2u);
  EXPECT_EQ(s.initial.regions[0].box_m, (std::array<double, 4>{0.0, 0.0, 0.5, 0.5}));
  ASSERT_TRUE(s.initial.regions[0].gas.has_value());
  EXPECT_EQ(s.initial.regions[0].gas->rho_kg_m3, 1.0);
  EXPECT_EQ(s.initial.regions[0].gas->u_m_s, 0.5);
  EXPECT_EQ(s.initial.regions[0].gas->v_m_s, 0.25);
  EXPECT_EQ(s.initial.regions[0].gas->p_pa, 1.0);
  EXPECT_EQ(s.initial.regions[1].box_m, (std::array<double, 4>{0.1, 0.2, 0.3, 0.4}));
  ASSERT_TRUE(s.initial.regions[1].gas.has_value());
  EXPECT_EQ(s.initial.regions[1].gas->T_k, 600.0);
  EXPECT_FALSE(s.initial.regions[1].gas->rho_kg_m3.has_value());
  EXPECT_EQ(s.initial.regions[1].gas->u_m_s, 0.0);
  EXPECT_EQ(s.numerics.face_interpolation, FaceInterpolation::donor);
  EXPECT_EQ(s.numerics.viscosity_quadratic, 1.5);
  EXPECT_EQ(s.numerics.viscosity_linear, 0.2);
  EXPECT_EQ(s.numerics.threads, 4);
  EXPECT_FALSE(s.output.fields);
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
  EXPECT_EQ(parse_scene("grid: {nx: 100000, ny: 500}\n", "x.yaml").grid.ny, 500);  // at the limit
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
      {"domain: {length_m: 1000.001}", "domain.length_m: must be a number in (0, 1000] (got 1000.001)"},
      {"domain: {height_m: 0}", "domain.height_m: must be a number in (0, 1000] (got 0)"},
      {"domain: {thickness_m: -0.01}", "domain.thickness_m: must be a number in (0, 1000]"},
      {"time: {end_s: 10000}", ""},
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

TEST(SceneYaml, wrong_node_kind_is_rejected) {
  EXPECT_EQ(error_of("grid: [1, 2]\n"),
            "x.yaml:1:7: grid: must be a mapping (got a list of 2 items)");
  EXPECT_EQ(error_of("initial: {regions: {box_m: [0, 0, 1, 1]}}\n"),
            "x.yaml:1:20: initial.regions: must be a list (got a mapping)");
  EXPECT_EQ(error_of("- grid\n"), "x.yaml:1:1: (document): must be a mapping (got a list of 1 items)");
  EXPECT_EQ(error_of("grid: {nx: 4}\n---\ngrid: {nx: 5}\n"),
            "x.yaml:3:1: (document): only one YAML document is allowed (got 2)");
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
  const Scene t = parse_scene("", "x.yaml",
                              {"time.end_s=1", "initial.regions[0]={box_m: [0, 0, 1, 1]}",
                               "initial.regions[0].gas={rho_kg_m3: 2, p_pa: 3}",
                               "initial.regions[0].box_m[2]=0.5"});
  EXPECT_EQ(t.time.end_s, 1.0);
  ASSERT_EQ(t.initial.regions.size(), 1u);
  EXPECT_EQ(t.initial.regions[0].box_m, (std::array<double, 4>{0.0, 0.0, 0.5, 1.0}));
  EXPECT_EQ(t.initial.regions[0].gas->rho_kg_m3, 2.0);

  EXPECT_EQ(error_of(kFull, {"grid.nx=0"}),
            "--set:0:0: grid.nx: must be an integer in [1, 100000] (got 0)");
  EXPECT_EQ(error_of(kFull, {"grid.nx=fast"}),
            "--set:0:0: grid.nx: must be an integer in [1, 100000] (got fast)");
  EXPECT_EQ(error_of(kFull, {"grid.nx=100000", "grid.ny=100000"}),
            "x.yaml:3:7: grid: too many cells: nx * ny = 10000000000 (allowed: nx * ny <= 50000000)");
  EXPECT_EQ(error_of(kFull, {"initial.gas.T_k=300"}),
            "--set:0:0: initial.gas: give T_k or rho_kg_m3, not both");
  EXPECT_EQ(error_of(kFull, {"grid={nx: 4, nq: 5}"}),
            "--set:0:0: grid.nq: unknown key; did you mean 'nx'?");
}

TEST(SceneYaml, override_of_unknown_key_is_rejected) {
  EXPECT_EQ(error_of("", {"grid.nxx=4"}), "--set:0:0: grid.nxx: unknown key; did you mean 'nx'?");
  EXPECT_EQ(error_of("", {"gird.nx=4"}), "--set:0:0: gird: unknown key; did you mean 'grid'?");
  EXPECT_EQ(error_of("", {"initial.regions[0].gass.p_pa=4"}),
            "--set:0:0: initial.regions[0].gass: unknown key; did you mean 'gas'?");
  EXPECT_EQ(error_of("", {"grid.nx"}),
            "--set:0:0: grid.nx: an override must be key.path=value (got no '=')");
  EXPECT_EQ(error_of("", {"grid..nx=4"}),
            "--set:0:0: grid..nx: not a key path (expected e.g. grid.nx or "
            "initial.regions[0].box_m)");
  EXPECT_EQ(error_of("", {"grid.nx.value=4"}),
            "--set:0:0: grid.nx: is a single value; nothing can be set inside it");
  EXPECT_EQ(error_of("", {"initial.regions.gas=4"}),
            "--set:0:0: initial.regions: is a list; pick an item with [k]");
  EXPECT_EQ(error_of("", {"initial.regions[1].box_m=[0, 0, 1, 1]"}),
            "--set:0:0: initial.regions[1]: no such item (the list has 0; [0] appends one)");
  EXPECT_EQ(error_of("", {"grid.nx=[1"}).rfind("--set:0:0: grid.nx: the value is not valid YAML: ", 0),
            0u);
}

TEST(SceneYaml, emitted_scene_round_trips_exactly) {
  Scene s;
  s.model = Model::continuum;
  s.domain.length_m = 1.0 / 3.0;
  s.domain.height_m = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  s.domain.thickness_m = 5e-324;  // the smallest subnormal
  s.grid = {7, 9};
  s.time.end_s = 2.0 / 7.0;
  s.time.courant = 0.9999999999999999;
  s.time.output_every_s = 1e-300;
  s.time.max_steps = 123456789012;
  s.gas.gamma = 5.0 / 3.0;
  s.gas.R_j_per_kg_k = 8314.462618 / 28.9647;
  s.gas.mu_pa_s = 0.0;
  s.boundaries.left.kind = BoundaryKind::wall;
  s.boundaries.bottom.kind = BoundaryKind::outflow;
  s.initial.gas = GasStateSpec{std::nullopt, 1.225, 101325.0, -0.0, 1e4};
  s.initial.regions.push_back({{-1.0 / 7.0, 0.0, 0.25, 1e3}, GasStateSpec{350.5, std::nullopt, 3e5, 1.0 / 9.0, -1e4}});
  s.initial.regions.push_back({{0.0, 0.0, 1e-9, 2e-9}, std::nullopt});
  s.numerics.face_interpolation = FaceInterpolation::donor;
  s.numerics.viscosity_quadratic = std::nextafter(10.0, 0.0);
  s.numerics.viscosity_linear = 1e-17;
  s.numerics.threads = 3;
  s.output.fields = false;

  const std::string text = emit_scene(s);
  const Scene back = parse_scene(text, "emitted");
  expect_same(back, s);
  EXPECT_EQ(emit_scene(back), text);

  expect_same(parse_scene(emit_scene(Scene{}), "emitted"), Scene{});
}

TEST(SceneYaml, emitted_scene_names_every_key) {
  const std::string text = emit_scene(Scene{});
  for (const char* key :
       {"model: gas", "length_m: 1\n", "height_m: 0.5", "thickness_m: 0.02", "nx: 80", "ny: 50",
        "end_s: 0.2", "courant: 0.4", "output_every_s: 0.005", "max_steps: 0", "gamma: 1.4",
        "R_j_per_kg_k: 287", "mu_pa_s: 1.7e-05", "left: outflow", "right: outflow",
        "bottom: wall", "top: outflow", "T_k: 293", "p_pa: 100000", "u_m_s: 0", "v_m_s: 0",
        "regions:", "face_interpolation: minmod", "viscosity_quadratic: 0", "viscosity_linear: 0", "threads: 1",
        "fields: true"})
    EXPECT_NE(text.find(key), std::string::npos) << "no '" << key << "' in\n" << text;
  EXPECT_EQ(text.find("rho_kg_m3"), std::string::npos) << "an unset state variable was emitted";

  Scene with_region;
  with_region.initial.regions.push_back({{0, 0, 1, 1}, GasStateSpec{300.0, std::nullopt, 1.0, 0, 0}});
  EXPECT_NE(emit_scene(with_region).find("- box_m: [0, 0, 1, 1]"), std::string::npos)
      << emit_scene(with_region);
}

TEST(SceneYaml, missing_file_is_an_error) {
  const std::string path = "/nonexistent-pinblast-dir/none.yaml";
  try {
    load_scene(path);
    FAIL() << "a missing file was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":0:0: (file): cannot open file");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.column(), 0);
  }
}

TEST(SceneYaml, load_scene_reads_file_and_applies_overrides) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("pinblast-scene-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "s.yaml").string();
  std::ofstream(path) << "grid: {nx: 12}\ntime: {end_s: -1}\n";
  EXPECT_EQ(load_scene(path, {"time.end_s=0.5"}).grid.nx, 12);
  try {
    load_scene(path);
    ADD_FAILURE() << "a negative end time was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":2:15: time.end_s: must be a number in (0, 10000] (got -1)");
  }
  try {
    load_scene(dir.string());
    ADD_FAILURE() << "a directory was read as a scene";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), dir.string() + ":0:0: (file): cannot open file");
  }
  std::filesystem::remove_all(dir);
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
  EXPECT_NE(error.find("boundaries.left: must be one of wall, outflow"), std::string::npos) << error;
}

}  // namespace
}  // namespace pinblast
