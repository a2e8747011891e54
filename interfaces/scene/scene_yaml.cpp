// Scene files: YAML -> Scene, validated once at load, and Scene -> YAML.
//
// Each struct's keys are written down once, in a `describe(visitor, object)` function: name,
// member, allowed range. Reading, emitting, listing the valid keys (for "did you mean") and
// checking a --set path are four visitors over that one description, so a new key is one line and
// the reader and the writer cannot drift apart.
//
// yaml-cpp's nodes are first copied into a small Tree of our own: yaml-cpp 0.7 keeps duplicate keys
// silently and its nodes alias each other on assignment, so finding duplicates and splicing --set
// values in are both simpler on plain values that carry their own file and position.

#include "interfaces/scene/scene_yaml.hpp"

#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <utility>

#include "interfaces/campaign/design.hpp"
#include "sim/continuum/sources.hpp"

namespace pinblast {

namespace {

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

}  // namespace

SceneError::SceneError(std::string file, int line, int column, std::string key, std::string message)
    : std::runtime_error(one_line(
          file + (line > 0 ? ":" + std::to_string(line) + ":" + std::to_string(column) : "") +
          ": " + key + ": " + message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)) {}

namespace {

// --- the document tree -------------------------------------------------------------------------

// A value given on the command line is placed by the override itself, "--set grid.nx=0": it has
// no line or column.
std::string set_name(std::string_view arg);

struct Pos {
  std::string_view file;  // outlives the tree: the caller's name or a set_name()
  int line = 0;           // 1-based; 0 when unknown
  int column = 0;
};

struct Tree {
  enum class Kind { null, scalar, map, list };
  Kind kind = Kind::null;
  Pos pos;
  std::string text;                               // a scalar's text
  bool quoted = false;                            // a quoted scalar is a string, never a number
  std::vector<std::pair<std::string, Pos>> keys;  // a map's keys, parallel to items
  std::vector<Tree> items;                        // a map's values or a list's items

  static Tree empty(Kind k, Pos at) {
    Tree t;
    t.kind = k;
    t.pos = at;
    return t;
  }

  const Tree* find(std::string_view key) const {
    for (std::size_t k = 0; k < keys.size(); ++k)
      if (keys[k].first == key) return &items[k];
    return nullptr;
  }
  Tree* find(std::string_view key) {
    return const_cast<Tree*>(static_cast<const Tree*>(this)->find(key));
  }
  // Of two keys, the one given last: --set keys are appended, so this also prefers the override.
  std::string_view later_of(std::string_view a, std::string_view b) const {
    for (const auto& k : keys)
      if (k.first == a || k.first == b) return k.first == a ? b : a;
    return b;
  }
  Pos key_pos(std::string_view key) const {
    for (const auto& [name, at] : keys)
      if (name == key) return at;
    return pos;
  }
};

[[noreturn]] void fail(const Pos& at, const std::string& key, const std::string& message) {
  throw SceneError(std::string(at.file), at.line, at.column, key.empty() ? "(document)" : key,
                   message);
}

std::string at_key(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string at_item(const std::string& path, std::size_t k) {
  return path + "[" + std::to_string(k) + "]";
}

// The shortest text that reads back to the same value: exact round trips without 17-digit noise.
// Plain notation in the range people write by hand (100000, not 1e+05), exponents outside it.
template <class T>
std::string number_text(T x) {
  std::array<char, 64> buf{};
  std::to_chars_result r{};
  if constexpr (std::is_floating_point_v<T>) {
    const bool plain = x == 0 || (std::abs(x) >= 1e-4 && std::abs(x) < 1e15);
    r = std::to_chars(buf.data(), buf.data() + buf.size(), x,
                      plain ? std::chars_format::fixed : std::chars_format::scientific);
  } else {
    r = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  }
  return std::string(buf.data(), r.ptr);
}

template <class Items, class Text>
std::string joined(const Items& xs, Text text) {
  std::string out;
  for (const auto& x : xs) out += (out.empty() ? "" : ", ") + std::string(text(x));
  return out;
}

std::string shown(const Tree& t) {
  switch (t.kind) {
    case Tree::Kind::null:
      return "nothing";
    case Tree::Kind::map:
      return "a mapping";
    case Tree::Kind::list:
      return "a list of " + std::to_string(t.items.size()) + " items";
    case Tree::Kind::scalar:
      break;
  }
  const std::string s = t.text.size() > 40 ? t.text.substr(0, 37) + "..." : t.text;
  return t.quoted ? "\"" + s + "\"" : s;
}

Pos position(std::string_view file, const YAML::Mark& mark) {
  if (mark.line < 0) return {file};
  return {file, mark.line + 1, mark.column + 1};
}

// Aliases let a few lines name a cyclic or exponentially large tree; real scenes are far below
// these.
constexpr int kMaxDepth = 32;
constexpr std::size_t kMaxNodes = 100000;

struct TreeBuilder {
  std::string_view file;
  bool with_marks;
  std::size_t nodes = 0;

  Pos at(const YAML::Mark& mark) const { return with_marks ? position(file, mark) : Pos{file}; }

  Tree build(const YAML::Node& n, const std::string& path, int depth) {
    Tree t;
    t.pos = at(n.Mark());
    if (depth > kMaxDepth || ++nodes > kMaxNodes)
      fail(t.pos, path,
           "document too deep or too large, e.g. through aliases (allowed: depth " +
               std::to_string(kMaxDepth) + ", " + std::to_string(kMaxNodes) + " nodes)");
    switch (n.Type()) {
      case YAML::NodeType::Scalar:
        t.kind = Tree::Kind::scalar;
        t.text = n.Scalar();
        t.quoted = n.Tag() == "!";
        break;
      case YAML::NodeType::Sequence:
        t.kind = Tree::Kind::list;
        for (const auto& x : n)
          t.items.push_back(build(x, at_item(path, t.items.size()), depth + 1));
        break;
      case YAML::NodeType::Map:
        t.kind = Tree::Kind::map;
        for (const auto& kv : n) add_entry(t, kv.first, kv.second, path, depth);
        break;
      case YAML::NodeType::Null:
      case YAML::NodeType::Undefined:
        break;
    }
    return t;
  }

  void add_entry(Tree& t, const YAML::Node& key, const YAML::Node& value, const std::string& path,
                 int depth) {
    const Pos key_at = at(key.Mark());
    if (!key.IsScalar()) fail(key_at, path, "keys must be plain names (got a complex key)");
    const std::string& name = key.Scalar();
    const std::string key_path = at_key(path, name);
    if (t.find(name)) {
      const Pos first = t.key_pos(name);
      fail(key_at, key_path,
           first.line > 0 ? "duplicate key (first given at line " + std::to_string(first.line) +
                                ", column " + std::to_string(first.column) + ")"
                          : std::string("duplicate key"));
    }
    Tree v = build(value, key_path, depth + 1);
    // yaml-cpp marks an empty value at the token after it, often on the next line; the key is where
    // the reader should look.
    if (v.kind == Tree::Kind::null) v.pos = key_at;
    t.keys.emplace_back(name, key_at);
    t.items.push_back(std::move(v));
  }
};

// The documents of a YAML text, counted by yaml-cpp's own parser. Its LoadAll never returns on a
// ',' outside brackets (yaml-cpp 0.7, issue 1040 there: the parser hands out the same empty
// document again and again without reading on, each one a node more in memory); a document that
// begins where the one before it began is that stall, and ends the count.
struct Documents {
  std::size_t count = 0;
  YAML::Mark second;                  // the second's root node, when count > 1
  std::optional<YAML::Mark> stalled;  // where the parser stopped reading on
};

// Where each document begins, and where its root node is (LoadAll's node marks).
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts, roots;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& mark) {
    if (roots.size() < starts.size()) roots.push_back(mark);
  }
};

// Throws YAML::Exception on a syntax error, as LoadAll would.
Documents count_documents(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts h;
  Documents docs;
  while (parser.HandleNextDocument(h)) {
    const auto& s = h.starts;
    if (s.size() > 1 && s[s.size() - 1].pos == s[s.size() - 2].pos) {
      docs.stalled = s.back();
      break;
    }
  }
  docs.count = h.starts.size();
  if (docs.count > 1) docs.second = h.roots.size() > 1 ? h.roots[1] : h.starts[1];
  return docs;
}

Tree parse_tree(const std::string& text, std::string_view file) {
  Documents docs;
  YAML::Node first;
  try {
    docs = count_documents(text);
    if (docs.count > 0 && !docs.stalled) first = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(position(file, e.mark), "(syntax)", e.msg);
  }
  if (docs.stalled) {
    const std::size_t at = static_cast<std::size_t>(docs.stalled->pos);
    fail(position(file, *docs.stalled), "(syntax)",
         at < text.size() && text[at] == ','
             ? std::string("a ',' outside [ ] or { } (a list in a line needs brackets)")
             : std::string("not YAML from here on"));
  }
  if (docs.count > 1)
    fail(position(file, docs.second), "(document)",
         "only one YAML document is allowed (got " + std::to_string(docs.count) + ")");
  Tree root;
  if (docs.count > 0) root = TreeBuilder{file, true}.build(first, "", 0);
  // An empty file is a scene of defaults.
  if (root.kind == Tree::Kind::null) root = Tree::empty(Tree::Kind::map, {file, 1, 1});
  return root;
}

// --- rules -------------------------------------------------------------------------------------

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double x) const {
    return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string text(bool integer) const {
    const std::string noun = integer ? "an integer" : "a number";
    if (std::isfinite(lo) && std::isfinite(hi))
      return noun + " in " + (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) +
             (hi_open ? ")" : "]");
    const std::string finite = integer ? noun : "a finite number";
    if (std::isfinite(lo)) return finite + (lo_open ? " > " : " >= ") + number_text(lo);
    if (std::isfinite(hi)) return finite + (hi_open ? " < " : " <= ") + number_text(hi);
    return finite;
  }
};

constexpr Range kLength{0, 1e3, true};
constexpr Range kCellsPerSide{1, 1e5};
constexpr long long kMaxCells = 50'000'000;
constexpr Range kEndTime{0, 1e4, true};
// Far past the method's stability limit on purpose: the solver must be seen to fail cleanly there.
constexpr Range kCourant{0, 10, true};
constexpr Range kPositive{0, kInf, true};
constexpr Range kNonNegative{0, kInf};
constexpr Range kGamma{1, 3, true};
constexpr Range kVelocity{-1e4, 1e4};
constexpr Range kCoordinate{};
constexpr Range kViscosity{0, 10};
constexpr Range kThreads{1, 256};
constexpr Range kInflowVelocity{0, 100, true};
constexpr Range kAlphaSolid{0, 0.9, true};
constexpr Range kLayerHeight{0, 1e3};  // 0: no layer; below the top: a rule across sections
constexpr Range kOpenUnit{0, 1, true, true};
constexpr Range kUnit{0, 1};
constexpr Range kSignedUnit{-1, 1};
constexpr Range kFrictionCoefficient{0, 10};
constexpr Range kGrainDiameter{0, 0.1, true};
constexpr Range kGrainDensity{0, 3e4, true};
constexpr Range kPoissonRatio{0, 0.5, false, true};
constexpr Range kThermalExpansion{0, 1e-3};
constexpr Range kChargePressure{0, 1e9, true};
constexpr Range kGravity{0, 100};
constexpr Range kFrictionAngle{0, 60};
constexpr Range kCycles{1, 1e6};
constexpr Range kFrictionalExponent{0, 20};
constexpr Range kPerCell{1, 1024};  // perfect squares: a rule of the mapping
constexpr Range kCollisionSweeps{1, 16};

struct Flag {};
constexpr Flag kFlag;

// A name that is safe in file names and CSV headers: [A-Za-z0-9_-]+.
struct Name {};
constexpr Name kName;

// A side of the tray: wall or outflow; the bottom may instead be a gas distributor, a mapping
// described by describe(v, BoundarySpec, Distributor).
struct Side {
  bool distributor = false;
};
constexpr Side kSide{false};
constexpr Side kBottom{true};
struct Distributor {};
constexpr Distributor kDistributor;
constexpr std::string_view kDistributorText =
    "a gas distributor {inflow_superficial_m_s, T_k, ramp_s}";

template <class E>
using Names = std::pair<std::string_view, E>;

// The models: the full solvers run_scene runs, and the reduced predictor `pinblast run` asks.
constexpr Names<Model> kModels[] = {{"gas", Model::gas},
                                    {"continuum", Model::continuum},
                                    {"particles", Model::particles},
                                    {"reduced", Model::reduced}};
constexpr Names<BoundaryKind> kBoundaryKinds[] = {{"wall", BoundaryKind::wall},
                                                  {"outflow", BoundaryKind::outflow}};
constexpr Names<FaceInterpolation> kFaceInterpolations[] = {{"donor", FaceInterpolation::donor},
                                                            {"minmod", FaceInterpolation::minmod}};
constexpr Names<FiringOrder> kFiringOrders[] = {{"forward", FiringOrder::forward},
                                                {"reverse", FiringOrder::reverse}};
constexpr Names<DragLaw> kDragLaws[] = {{"seed", DragLaw::seed}, {"ergun", DragLaw::ergun}};
constexpr Names<Friction> kFrictions[] = {{"none", Friction::none},
                                          {"mohr_coulomb", Friction::mohr_coulomb}};
constexpr Names<ParticleRepresentation> kRepresentations[] = {
    {"cellular", ParticleRepresentation::cellular}, {"pic", ParticleRepresentation::pic}};

enum class Need { optional, required };

// --- the schema: one line per key --------------------------------------------------------------
//
// v.field(key, member, rule[, need]): a value. v.section(key, member, args...): a mapping, an
// optional mapping or a list of mappings, described by describe(v, element, args...).
// v.one_of / v.require / v.unique: rules across keys, checked once the mapping's keys are read;
// require's key may be a path below the mapping ("layer.height_m", "probes[1].x_m"), so that a rule
// across sections is reported where the offending value was given.

template <class V>
void describe(V& v, Domain& d) {
  v.field("length_m", d.length_m, kLength);
  v.field("height_m", d.height_m, kLength);
  v.field("thickness_m", d.thickness_m, kLength);
}

template <class V>
void describe(V& v, GridSpec& g) {
  v.field("nx", g.nx, kCellsPerSide);
  v.field("ny", g.ny, kCellsPerSide);
  // Checked at load so that a few extra zeros are refused before the solver allocates for them.
  const long long cells = static_cast<long long>(g.nx) * g.ny;
  v.require("", cells <= kMaxCells, [&] {
    return "too many cells: nx * ny = " + number_text(cells) +
           " (allowed: nx * ny <= " + number_text(kMaxCells) + ")";
  });
}

template <class V>
void describe(V& v, TimeSpec& t) {
  v.field("end_s", t.end_s, kEndTime);
  v.field("courant", t.courant, kCourant);
  v.field("output_every_s", t.output_every_s, kPositive);
  v.field("max_steps", t.max_steps, kNonNegative);
  // Settled transport.
  v.field("stop_when_settled", t.stop_when_settled, kFlag);
  v.field("settle_fraction", t.settle_fraction, kOpenUnit);
  v.field("settle_hold_s", t.settle_hold_s, kPositive);
  v.field("end_after_last_firing_s", t.end_after_last_firing_s, kNonNegative);
}

template <class V>
void describe(V& v, GasProperties& g) {
  v.field("gamma", g.gamma, kGamma);
  v.field("R_j_per_kg_k", g.R_j_per_kg_k, kPositive);
  v.field("mu_pa_s", g.mu_pa_s, kNonNegative);
  v.field("conductivity_w_per_m_k", g.conductivity_w_per_m_k, kPositive);
}

// The mapping form of a side; a side given as a mapping is a wall for the solid.
template <class V>
void describe(V& v, BoundarySpec& b, Distributor) {
  v.field("inflow_superficial_m_s", b.inflow_superficial_m_s, kInflowVelocity, Need::required);
  v.field("T_k", b.inflow_T_k, kPositive);
  v.field("ramp_s", b.inflow_ramp_s, kNonNegative);
}

template <class V>
void describe(V& v, Boundaries& b) {
  v.field("left", b.left, kSide);
  v.field("right", b.right, kSide);
  v.field("bottom", b.bottom, kBottom);
  v.field("top", b.top, kSide);
}

// `need` is required for a region's state: it has no background state to inherit from.
template <class V>
void describe(V& v, GasStateSpec& s, Need need) {
  v.field("T_k", s.T_k, kPositive);
  v.field("rho_kg_m3", s.rho_kg_m3, kPositive);
  v.field("p_pa", s.p_pa, kPositive, need);
  v.field("u_m_s", s.u_m_s, kVelocity);
  v.field("v_m_s", s.v_m_s, kVelocity);
  v.one_of("T_k", s.T_k, "rho_kg_m3", s.rho_kg_m3, need);
}

template <class V>
void describe(V& v, Region& r) {
  v.field("box_m", r.box_m, kCoordinate, Need::required);
  const auto& b = r.box_m;
  v.require("box_m", b[0] < b[2] && b[1] < b[3], [&] {
    return "must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1 (got [" +
           joined(b, number_text<double>) + "])";
  });
  v.section("gas", r.gas, Need::required);
  v.section("solid", r.solid);
  v.require("", r.gas || r.solid, [] { return "give gas, solid or both (neither given)"; });
}

template <class V>
void describe(V& v, SolidStateSpec& s) {
  v.field("alpha_solid", s.alpha_solid, kAlphaSolid);
}

template <class V>
void describe(V& v, Initial& i) {
  v.section("gas", i.gas, Need::optional);
  v.section("regions", i.regions);
}

template <class V>
void describe(V& v, Numerics& n) {
  v.field("face_interpolation", n.face_interpolation, kFaceInterpolations);
  v.field("viscosity_quadratic", n.viscosity_quadratic, kViscosity);
  v.field("viscosity_linear", n.viscosity_linear, kViscosity);
  v.field("viscosity_solid", n.viscosity_solid, kViscosity);
  v.field("stress_correction_solid", n.stress_correction_solid, kViscosity);
  v.field("threads", n.threads, kThreads);
}

template <class V>
void describe(V& v, LayerSpec& l) {
  v.field("height_m", l.height_m, kLayerHeight);
  v.field("porosity", l.porosity, kOpenUnit);
  v.field("grain_diameter_m", l.grain_diameter_m, kGrainDiameter);
  v.field("grain_density_kg_m3", l.grain_density_kg_m3, kGrainDensity);
  v.field("young_modulus_pa", l.young_modulus_pa, kPositive);
  v.field("poisson_ratio", l.poisson_ratio, kPoissonRatio);
  v.field("grain_young_modulus_pa", l.grain_young_modulus_pa, kPositive);
  v.field("grain_poisson_ratio", l.grain_poisson_ratio, kPoissonRatio);
  v.field("thermal_expansion_per_k", l.thermal_expansion_per_k, kThermalExpansion);
  v.field("specific_heat_j_per_kg_k", l.specific_heat_j_per_kg_k, kPositive);
  v.field("conductivity_w_per_m_k", l.conductivity_w_per_m_k, kPositive);
  v.field("nusselt_solid", l.nusselt_solid, kPositive);
  v.field("temperature_k", l.temperature_k, kPositive);
  v.field("friction_angle_deg", l.friction_angle_deg, kFrictionAngle);
  v.field("restitution", l.restitution, kUnit);
  v.field("particle_friction", l.particle_friction, kFrictionCoefficient);
  v.field("particle_tangential_restitution", l.particle_tangential_restitution, kSignedUnit);
  v.field("particle_rolling_friction", l.particle_rolling_friction, kUnit);
  v.require("particle_rolling_friction",
            l.particle_rolling_friction.value_or(0.0) == 0.0 || l.particle_friction > 0.0, [&] {
              return "needs layer.particle_friction > 0: smooth grains never turn (got " +
                     number_text(*l.particle_rolling_friction) + " with particle_friction 0)";
            });

  v.field("frictional_packing_min", l.frictional_packing_min, kOpenUnit);
  v.field("frictional_pressure_pa", l.frictional_pressure_pa, kNonNegative);
  v.field("frictional_exponent_n", l.frictional_exponent_n, kFrictionalExponent);
  v.field("frictional_exponent_p", l.frictional_exponent_p, kFrictionalExponent);
  v.field("wall_friction_angle_deg", l.wall_friction_angle_deg, kFrictionAngle);
  v.field("floor_friction_angle_deg", l.floor_friction_angle_deg, kFrictionAngle);
}

template <class V>
void describe(V& v, ParticlesSpec& p) {
  v.field("representation", p.representation, kRepresentations);
  v.field("per_cell", p.per_cell, kPerCell);
  v.field("collision_sweeps", p.collision_sweeps, kCollisionSweeps);
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(p.per_cell))));
  v.require("per_cell", n * n == p.per_cell, [&] {
    return "must be a perfect square n^2 (1, 4, 9, 16, ...: an n x n sub-lattice of each cell; "
           "got " + number_text(p.per_cell) + ")";
  });
  v.require("per_cell", p.representation == ParticleRepresentation::pic || p.per_cell == 1, [&] {
    return "the cellular representation has one lump a cell: must be 1 (got " +
           number_text(p.per_cell) + "; set representation: pic for more)";
  });
}

template <class V>
void describe(V& v, SourcesSpec& s) {
  v.field("x_m", s.x_m, kCoordinate);  // inside the tray: a rule across sections
  v.field("pressure_pa", s.pressure_pa, kChargePressure);
  v.field("energy_j", s.energy_j, kPositive);
  v.field("delay_s", s.delay_s, kNonNegative);
  v.field("first_fire_s", s.first_fire_s, kNonNegative);
  v.field("order", s.order, kFiringOrders);
  v.field("T_k", s.T_k, kPositive);
  // Continuous operation.
  v.field("cycles", s.cycles, kCycles);
  // A fixed chamber: the energy follows the pressure (a rule across sections: the ambient).
  v.field("chamber_volume_m3", s.chamber_volume_m3, kPositive);
}

template <class V>
void describe(V& v, PhysicsSpec& p) {
  v.field("added_mass", p.added_mass, kFlag);
  v.field("heat_exchange", p.heat_exchange, kFlag);
  v.field("effective_stress", p.effective_stress, kFlag);
  v.field("drag", p.drag, kDragLaws);
  v.field("gravity_m_s2", p.gravity_m_s2, kGravity);
  v.field("added_mass_coefficient", p.added_mass_coefficient, kUnit);

  v.field("friction", p.friction, kFrictions);
  v.field("wall_friction", p.wall_friction, kFlag);
}

template <class V>
void describe(V& v, Probe& p) {
  v.field("name", p.name, kName, Need::required);
  v.field("x_m", p.x_m, kCoordinate, Need::required);  // inside the domain: a rule across sections
  v.field("y_m", p.y_m, kCoordinate, Need::required);
}

template <class V>
void describe(V& v, OutputSpec& o) {
  v.field("fields", o.fields, kFlag);
  v.field("probe_every_s", o.probe_every_s, kPositive);
  v.section("probes", o.probes);
  v.unique("probes", o.probes, "name", &Probe::name);
  v.field("max_mb", o.max_mb, kPositive);
}

// What a run costs, estimated before it starts so that a slip of the fingers is refused at once.
// Measured on the shipped scenes: peak resident memory over the cell count between 100^2 and 400^2
// cells (gas 240, continuum 730, particles with a third of the height poured 850 bytes a cell), and
// the bytes written per frame (a series row about 200; an ASCII VTK snapshot up to 200 a cell, the
// continuum's; a probe row 200), each rounded up. particles.csv, unknown before the packing, is
// left out.
// Particle-in-cell's extra particles (particles.per_cell) add about 150 bytes each (their arrays,
// the contact list and the collision cell list: an estimate, not measured), over every cell.
double bytes_per_cell(const Scene& s) {
  switch (s.model) {
    case Model::gas:
      return 300.0;
    case Model::continuum:
      return 1000.0;
    default:
      return 1200.0 + 150.0 * (s.particles.per_cell - 1);
  }
}
constexpr double kSeriesRowBytes = 250.0;
constexpr double kSnapshotBytesPerCell = 250.0;
constexpr double kProbeRowBytes = 250.0;

// The machine's physical memory; 0 when it cannot tell.
double machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string short_number(double x) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.3g", x);
  return buf.data();
}

// A bound that another key sets: "must be a number in [0, 0.5) = [0, domain.height_m) (got 0.6)".
std::string outside(const Range& range, std::string_view symbolic, double got) {
  return "must be " + range.text(false) + " = " + std::string(symbolic) + " (got " +
         number_text(got) + ")";
}

template <class V>
void describe(V& v, Scene& s) {
  v.field("model", s.model, kModels);
  v.section("domain", s.domain);
  v.section("grid", s.grid);
  v.section("time", s.time);
  v.section("gas", s.gas);
  v.section("boundaries", s.boundaries);
  v.section("layer", s.layer);
  v.section("particles", s.particles);
  v.section("sources", s.sources);
  v.section("initial", s.initial);
  v.section("physics", s.physics);
  v.section("numerics", s.numerics);
  v.section("output", s.output);

  // Rules across sections, each reported at the key that places something.
  const Domain& d = s.domain;
  const Range below_top{0, d.height_m, false, true};
  v.require("layer.height_m", below_top.contains(s.layer.height_m),
            [&] { return outside(below_top, "[0, domain.height_m)", s.layer.height_m); });
  const LayerSpec& l = s.layer;
  v.require(
      "layer.frictional_packing_min",
      s.physics.friction == Friction::none || l.frictional_packing_min < 1.0 - l.porosity, [&] {
        return "must lie below the poured packing 1 - porosity = " + number_text(1.0 - l.porosity) +
               " (got " + number_text(l.frictional_packing_min) + ")";
      });
  const Range in_tray{0, d.length_m, true, true};
  for (std::size_t k = 0; k < s.sources.x_m.size(); ++k)
    v.require(at_item("sources.x_m", k), in_tray.contains(s.sources.x_m[k]), [&] {
      return "a source outside the tray: " +
             outside(in_tray, "(0, domain.length_m)", s.sources.x_m[k]);
    });
  v.require("sources.x_m", s.sources.x_m.empty() || s.layer.height_m > 0, [&] {
    return "sources sit at the bottom of the layer: layer.height_m must be > 0 (got " +
           number_text(s.layer.height_m) + ")";
  });
  // A charge expands into the pores only from above the ambient pressure: below it the charge
  // has no volume (charge_volume), and the run could not fire it.
  const bool above_ambient = s.sources.pressure_pa > s.initial.gas.p_pa;
  const auto below_ambient = [&](std::string_view charge) {
    return std::string(charge) + " must be above the ambient pressure: sources.pressure_pa = " +
           number_text(s.sources.pressure_pa) + " <= initial.gas.p_pa = " +
           number_text(s.initial.gas.p_pa);
  };
  // A fixed chamber gives the charge's energy; a fixed read time gives the end time.
  if (s.sources.chamber_volume_m3) {
    v.require("sources.chamber_volume_m3", above_ambient,
              [&] { return below_ambient("a chamber's charge"); });
    s.sources.energy_j = chamber_energy_j(*s.sources.chamber_volume_m3, s.sources.pressure_pa,
                                          s.initial.gas.p_pa, s.gas.gamma);
  }
  v.require("sources.pressure_pa", s.sources.x_m.empty() || above_ambient,
            [&] { return below_ambient("a charge"); });
  if (s.time.end_after_last_firing_s > 0) {
    v.require("time.end_after_last_firing_s", !s.sources.x_m.empty(), [&] {
      return std::string("a read time after the last firing needs sources (set it 0, or add "
                         "sources.x_m)");
    });
    s.time.end_s = last_firing_s(s.sources) + s.time.end_after_last_firing_s;
  }
  // A charge's footprint (its volume in the layer's pores) must lie inside the tray, or part of
  // its gas would be lost at the wall.
  if (s.layer.height_m > 0 && s.sources.pressure_pa > s.initial.gas.p_pa) {
    const double half = 0.5 * charge_footprint(s).width_m;
    const Range fits{half, d.length_m - half};
    for (std::size_t k = 0; k < s.sources.x_m.size(); ++k) {
      if (!in_tray.contains(s.sources.x_m[k])) continue;
      v.require(at_item("sources.x_m", k), fits.contains(s.sources.x_m[k]), [&] {
        return "the charge's footprint, " + number_text(2.0 * half) +
               " m wide (its volume in the layer's pores), must lie inside the tray: " +
               outside(fits, "[width / 2, domain.length_m - width / 2]", s.sources.x_m[k]);
      });
    }
  }
  const Range across{0, d.length_m}, up{0, d.height_m};
  for (std::size_t k = 0; k < s.output.probes.size(); ++k) {
    const Probe& p = s.output.probes[k];
    const std::string at = at_item("output.probes", k);
    v.require(at + ".x_m", across.contains(p.x_m), [&] {
      return "a probe outside the domain: " + outside(across, "[0, domain.length_m]", p.x_m);
    });
    v.require(at + ".y_m", up.contains(p.y_m), [&] {
      return "a probe outside the domain: " + outside(up, "[0, domain.height_m]", p.y_m);
    });
  }
  // Checked last, so that a value wrong for every model is reported as such first.
  // The gas model has no granular material: a layer, sources or probes would go unseen.
  const bool gas = s.model == Model::gas;
  const auto ignored = [](std::string_view what) {
    return "the gas model has no " + std::string(what) +
           "; it would be ignored (set model: continuum or particles, or remove it)";
  };
  v.require("layer.height_m", !gas || s.layer.height_m == 0, [&] { return ignored("layer"); });
  v.require("sources.x_m", !gas || s.sources.x_m.empty(), [&] { return ignored("sources"); });
  v.require("output.probes", !gas || s.output.probes.empty(), [&] { return ignored("probes"); });
  // Only the particle model has particles to represent.
  v.require("particles.representation",
            s.model == Model::particles ||
                s.particles.representation == ParticleRepresentation::cellular,
            [] {
              return std::string("only the particle model has particles (set model: particles, "
                                 "or remove it)");
            });
  v.require("particles.collision_sweeps",
            s.model == Model::particles || !s.particles.collision_sweeps, [] {
              return std::string(
                  "only the particle model has contacts to sweep (set model: "
                  "particles, or remove it)");
            });
  // The reduced model predicts a layer's transport by its sources: nothing else to predict.
  const bool reduced = s.model == Model::reduced;
  v.require("sources.x_m", !reduced || (s.layer.height_m > 0 && !s.sources.x_m.empty()), [&] {
    return std::string("the reduced model predicts the transport of a layer fired by sources "
                       "(give layer.height_m > 0 and sources.x_m)");
  });
  // Settled transport: a run that nothing sets moving would stop at once, its answer the state it
  // started from. Motion comes from a source, a distributor, a moving initial gas, or solid regions
  // painted over the poured layer (a column or drop that falls).
  const auto moving_gas = [](const GasStateSpec& g) { return g.u_m_s != 0 || g.v_m_s != 0; };
  bool moves = !s.sources.x_m.empty() || s.boundaries.bottom.inflow_superficial_m_s.has_value() ||
               moving_gas(s.initial.gas);
  for (const Region& r : s.initial.regions)
    moves = moves || r.solid || (r.gas && moving_gas(*r.gas));
  v.require("time.stop_when_settled", !s.time.stop_when_settled || (!gas && moves), [&] {
    return std::string(gas ? "the gas model has no solid to come to rest"
                           : "nothing sets this scene's solid moving (no sources, no distributor, "
                             "no moving gas, no solid regions): it would stop at once") +
           " (set it false, or add sources)";
  });

  const double cells = static_cast<double>(s.grid.nx) * s.grid.ny;
  const double need = bytes_per_cell(s) * cells, have = machine_memory_bytes();
  v.require("grid", have <= 0 || need <= have, [&] {
    return "the run needs about " + short_number(need / 1e9) + " GB of memory (" +
           short_number(cells) + " cells, about " + short_number(bytes_per_cell(s)) +
           " bytes each), more than this machine's " + short_number(have / 1e9) + " GB";
  });
  const TimeSpec& t = s.time;
  const double frames = std::floor(t.end_s / t.output_every_s) + 2;
  const double frame_bytes =
      kSeriesRowBytes + (s.output.fields ? kSnapshotBytesPerCell * cells : 0);
  const double probe_rows = std::floor(t.end_s / s.output.probe_every_s) + 1;
  const double written_mb =
      (frames * frame_bytes +
       probe_rows * kProbeRowBytes * static_cast<double>(s.output.probes.size())) /
      1e6;
  v.require("time.output_every_s", written_mb <= s.output.max_mb, [&] {
    return "the run would write about " + short_number(written_mb) + " MB (" +
           short_number(frames) + " frames to time.end_s = " + number_text(t.end_s) +
           " s), more than output.max_mb = " + number_text(s.output.max_mb) +
           " (raise it to allow this)";
  });
}

// --- visitors ----------------------------------------------------------------------------------

template <class T>
constexpr bool is_optional = false;
template <class T>
constexpr bool is_optional<std::optional<T>> = true;
template <class T>
constexpr bool is_vector = false;
template <class T>
constexpr bool is_vector<std::vector<T>> = true;
template <class T>
constexpr bool is_array = false;
template <class T, std::size_t N>
constexpr bool is_array<std::array<T, N>> = true;

// Only reading enforces the rules across keys.
struct Visitor {
  void one_of(const char*, std::optional<double>&, const char*, std::optional<double>&, Need) {}
  template <class Message>
  void require(std::string_view, bool, Message&&) {}
  template <class T, class M>
  void unique(const char*, const std::vector<T>&, const char*, M T::*) {}
};

struct KeyNames : Visitor {
  std::vector<std::string_view> names;
  template <class T, class Rule>
  void field(const char* name, T&, const Rule&, Need = Need::optional) {
    names.emplace_back(name);
  }
  template <class T, class... Args>
  void section(const char* name, T&, Args...) {
    names.emplace_back(name);
  }
};

template <class T, class... Args>
std::vector<std::string_view> key_names(const T& obj, Args... args) {
  T scratch = obj;
  KeyNames k;
  describe(k, scratch, args...);
  return k.names;
}

// Optimal string alignment distance: a swapped pair of letters, a common typo, counts as one edit.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

std::string unknown_key(std::string_view key, const std::vector<std::string_view>& valid) {
  std::string_view best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto name : valid) {
    const std::size_t dist = edit_distance(key, name);
    if (dist < best_distance) {
      best = name;
      best_distance = dist;
    }
  }
  // Close means a slip of the fingers, not a different word that happens to be short.
  const bool close =
      best_distance <= std::max<std::size_t>(2, best.size() / 3) && best_distance < best.size();
  if (close) return "unknown key; did you mean '" + std::string(best) + "'?";
  return "unknown key; valid keys: " + joined(valid, [](std::string_view s) { return s; });
}

// Leaf readers, chosen by the member's type and its rule.

template <class T>
bool parse_number(std::string_view s, T& out) {
  // YAML allows an explicit '+', from_chars does not.
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc{} && r.ptr == end;
}

template <class T>
requires std::is_arithmetic_v<T>
void read(const Tree& t, T& out, const Range& range, const std::string& path) {
  constexpr bool integer = std::is_integral_v<T>;
  std::conditional_t<integer, long long, double> x{};
  bool ok = t.kind == Tree::Kind::scalar && !t.quoted && parse_number(t.text, x) &&
            range.contains(static_cast<double>(x));
  if constexpr (integer) ok = ok && std::in_range<T>(x);
  if (!ok) fail(t.pos, path, "must be " + range.text(integer) + " (got " + shown(t) + ")");
  out = static_cast<T>(x);
}

template <class T>
requires std::is_arithmetic_v<T>
void read(const Tree& t, std::optional<T>& out, const Range& range, const std::string& path) {
  T x{};
  read(t, x, range, path);
  out = x;
}

template <std::size_t N>
void read(const Tree& t, std::array<double, N>& out, const Range& range, const std::string& path) {
  if (t.kind != Tree::Kind::list || t.items.size() != N)
    fail(t.pos, path,
         "must be a list of " + std::to_string(N) + " numbers, each " + range.text(false) +
             " (got " + shown(t) + ")");
  for (std::size_t k = 0; k < N; ++k) read(t.items[k], out[k], range, at_item(path, k));
}

void read(const Tree& t, bool& out, Flag, const std::string& path) {
  static constexpr std::string_view yes[] = {"true", "True", "TRUE"};
  static constexpr std::string_view no[] = {"false", "False", "FALSE"};
  const auto among = [&](const auto& words) {
    return std::find(std::begin(words), std::end(words), t.text) != std::end(words);
  };
  if (t.kind == Tree::Kind::scalar && !t.quoted && (among(yes) || among(no))) {
    out = among(yes);
    return;
  }
  fail(t.pos, path, "must be true or false (got " + shown(t) + ")");
}

template <class E, std::size_t N>
const E* named(const Tree& t, const Names<E> (&names)[N]) {
  if (t.kind == Tree::Kind::scalar)
    for (const auto& [name, value] : names)
      if (t.text == name) return &value;
  return nullptr;
}

template <class E, std::size_t N>
std::string name_list(const Names<E> (&names)[N]) {
  return joined(names, [](const auto& n) { return n.first; });
}

template <class E, std::size_t N>
void read(const Tree& t, E& out, const Names<E> (&names)[N], const std::string& path) {
  const E* e = named(t, names);
  if (!e) fail(t.pos, path, "must be one of " + name_list(names) + " (got " + shown(t) + ")");
  out = *e;
}

void read(const Tree& t, std::vector<double>& out, const Range& range, const std::string& path) {
  if (t.kind != Tree::Kind::list)
    fail(t.pos, path,
         "must be a list of numbers, each " + range.text(false) + " (got " + shown(t) + ")");
  out.assign(t.items.size(), 0.0);
  for (std::size_t k = 0; k < out.size(); ++k) read(t.items[k], out[k], range, at_item(path, k));
}

void read(const Tree& t, std::string& out, Name, const std::string& path) {
  const auto allowed = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  };
  if (t.kind != Tree::Kind::scalar || t.text.empty() ||
      !std::all_of(t.text.begin(), t.text.end(), allowed))
    fail(t.pos, path, "must be a name of letters, digits, '_' and '-' (got " + shown(t) + ")");
  out = t.text;
}

template <class T, class... Args>
void read_mapping(const Tree& t, T& obj, const std::string& path, Args... args);

void read(const Tree& t, BoundarySpec& out, Side side, const std::string& path) {
  out = BoundarySpec{};
  if (t.kind == Tree::Kind::map && side.distributor) {
    out.kind = BoundaryKind::wall;
    read_mapping(t, out, path, kDistributor);
    return;
  }
  if (const BoundaryKind* kind = named(t, kBoundaryKinds)) {
    out.kind = *kind;
    return;
  }
  const std::string kinds = "must be one of " + name_list(kBoundaryKinds);
  const std::string got = " (got " + shown(t) + ")";
  if (side.distributor) fail(t.pos, path, kinds + ", or " + std::string(kDistributorText) + got);
  if (t.kind == Tree::Kind::map)
    fail(t.pos, path, kinds + got + "; only the bottom takes " + std::string(kDistributorText));
  fail(t.pos, path, kinds + got);
}

// The node at `key`, a path below `t` such as "layer.height_m" or "probes[1].name"; of a path the
// document leaves partly out, the deepest node it gives.
const Tree& deepest(const Tree& t, std::string_view key) {
  const Tree* node = &t;
  std::size_t i = 0;
  while (i < key.size()) {
    const Tree* next = nullptr;
    if (key[i] == '[') {
      const std::size_t close = key.find(']', i);
      std::size_t k = 0;
      parse_number(key.substr(i + 1, close - i - 1), k);
      if (node->kind == Tree::Kind::list && k < node->items.size()) next = &node->items[k];
      i = close + 1;
    } else {
      if (key[i] == '.') ++i;
      const std::size_t end = std::min(key.find_first_of(".[", i), key.size());
      if (node->kind == Tree::Kind::map) next = node->find(key.substr(i, end - i));
      i = end;
    }
    if (!next) break;
    node = next;
  }
  return *node;
}

struct Reader : Visitor {
  const Tree& map;
  const std::string& path;

  Reader(const Tree& mapping, const std::string& mapping_path) : map(mapping), path(mapping_path) {}

  template <class T, class Rule>
  void field(const char* name, T& member, const Rule& rule, Need need = Need::optional) {
    if (const Tree* t = map.find(name))
      read(*t, member, rule, at_key(path, name));
    else if (need == Need::required)
      fail(map.pos, at_key(path, name), "required key is missing");
  }

  template <class T, class... Args>
  void section(const char* name, T& member, Args... args) {
    const Tree* t = map.find(name);
    if (!t) return;
    const std::string here = at_key(path, name);
    if constexpr (is_vector<T>) {
      if (t->kind != Tree::Kind::list) fail(t->pos, here, "must be a list (got " + shown(*t) + ")");
      member.clear();
      for (std::size_t k = 0; k < t->items.size(); ++k) {
        typename T::value_type fresh{};
        read_mapping(t->items[k], fresh, at_item(here, k), args...);
        member.push_back(std::move(fresh));
      }
    } else if constexpr (is_optional<T>) {
      typename T::value_type fresh{};
      read_mapping(*t, fresh, here, args...);
      member = std::move(fresh);
    } else {
      read_mapping(*t, member, here, args...);
    }
  }

  void one_of(const char* a, std::optional<double>& va, const char* b, std::optional<double>& vb,
              Need need) {
    const bool has_a = map.find(a) != nullptr;
    const bool has_b = map.find(b) != nullptr;
    const std::string choice = std::string("give ") + a + " or " + b;
    if (has_a && has_b) fail(map.key_pos(map.later_of(a, b)), path, choice + ", not both");
    // Giving one replaces whatever default the other had.
    if (has_a) vb.reset();
    if (has_b) va.reset();
    if (!has_a && !has_b && need == Need::required)
      fail(map.pos, path, choice + " (neither given)");
  }

  template <class Message>
  void require(std::string_view key, bool ok, Message&& message) {
    if (ok) return;
    fail(deepest(map, key).pos, key.empty() ? path : at_key(path, key), message());
  }

  template <class T, class M>
  void unique(const char* list, const std::vector<T>& items, const char* key, M T::*member) {
    const auto at = [&](std::size_t k) { return at_key(at_item(list, k), key); };
    for (std::size_t k = 0; k < items.size(); ++k)
      for (std::size_t j = 0; j < k; ++j) {
        if (!(items[j].*member == items[k].*member)) continue;
        const Pos first = deepest(map, at(j)).pos;
        fail(deepest(map, at(k)).pos, at_key(path, at(k)),
             "duplicate " + std::string(key) + " (first given at " + at_key(path, at(j)) +
                 (first.line > 0 ? ", line " + std::to_string(first.line) + ", column " +
                                       std::to_string(first.column)
                                 : std::string()) +
                 ")");
      }
  }
};

template <class T, class... Args>
void read_mapping(const Tree& t, T& obj, const std::string& path, Args... args) {
  if (t.kind != Tree::Kind::map) fail(t.pos, path, "must be a mapping (got " + shown(t) + ")");
  // Keys first: a misspelt key would otherwise surface as a puzzling "required key is missing".
  const auto valid = key_names(obj, args...);
  for (const auto& [name, at] : t.keys)
    if (std::find(valid.begin(), valid.end(), name) == valid.end())
      fail(at, at_key(path, name), unknown_key(name, valid));
  Reader r(t, path);
  describe(r, obj, args...);
}

// Leaf writers, the mirror of the readers.

template <class T>
requires std::is_arithmetic_v<T>
void put(YAML::Emitter& out, T x, const Range&) { out << number_text(x); }

template <class T>
requires std::is_arithmetic_v<T>
void put(YAML::Emitter& out, const std::optional<T>& x, const Range& range) { put(out, *x, range); }

template <std::size_t N>
void put(YAML::Emitter& out, const std::array<double, N>& xs, const Range& range) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const double x : xs) put(out, x, range);
  out << YAML::EndSeq;
}

void put(YAML::Emitter& out, const std::vector<double>& xs, const Range& range) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const double x : xs) put(out, x, range);
  out << YAML::EndSeq;
}

void put(YAML::Emitter& out, bool b, Flag) { out << b; }

void put(YAML::Emitter& out, const std::string& name, Name) { out << name; }

void put(YAML::Emitter& out, BoundarySpec side, Side);  // needs the Writer, below

template <class E, std::size_t N>
void put(YAML::Emitter& out, E e, const Names<E> (&names)[N]) {
  for (const auto& [name, value] : names)
    if (value == e) {
      out << std::string(name);
      return;
    }
  // Not a named value: written as its number so that reading it back fails loudly.
  out << number_text(static_cast<long long>(e));
}

struct Writer : Visitor {
  YAML::Emitter& out;

  explicit Writer(YAML::Emitter& emitter) : out(emitter) {}

  template <class T, class Rule>
  void field(const char* name, T& member, const Rule& rule, Need = Need::optional) {
    if constexpr (is_optional<T>)
      if (!member) return;
    out << YAML::Key << name << YAML::Value;
    put(out, member, rule);
  }

  template <class T, class... Args>
  void section(const char* name, T& member, Args... args) {
    if constexpr (is_optional<T>) {
      if (!member) return;
      out << YAML::Key << name << YAML::Value;
      mapping(*member, args...);
    } else if constexpr (is_vector<T>) {
      out << YAML::Key << name << YAML::Value << YAML::BeginSeq;
      for (auto& x : member) mapping(x, args...);
      out << YAML::EndSeq;
    } else {
      out << YAML::Key << name << YAML::Value;
      mapping(member, args...);
    }
  }

  template <class T, class... Args>
  void mapping(T& obj, Args... args) {
    out << YAML::BeginMap;
    describe(*this, obj, args...);
    out << YAML::EndMap;
  }
};

// The string form unless the side is a distributor. Only the bottom reads the mapping back, so a
// distributor elsewhere fails loudly when read.
void put(YAML::Emitter& out, BoundarySpec side, Side) {
  if (side.inflow_superficial_m_s)
    Writer(out).mapping(side, kDistributor);
  else
    put(out, side.kind, kBoundaryKinds);
}

// --- overrides ---------------------------------------------------------------------------------

struct Segment {
  std::string key;  // empty for a list index
  std::size_t index = 0;
  bool is_index() const { return key.empty(); }
};

template <class T, class... Args>
void check_path(const Pos& set_at, T& obj, std::span<const Segment> rest, const std::string& path,
                Args... args);

// Walks a --set path through the schema, so a typo is reported against the keys that exist rather
// than silently creating a key that the reader would then reject at no useful position.
struct PathCheck : Visitor {
  Pos set_at;                     // the override, for messages
  std::span<const Segment> rest;  // rest[0] names a key of this mapping
  const std::string& path;
  std::vector<std::string_view> seen;
  bool found = false;

  PathCheck(const Pos& set, std::span<const Segment> remaining, const std::string& mapping_path)
      : set_at(set), rest(remaining), path(mapping_path) {}

  bool matches(const char* name) {
    seen.emplace_back(name);
    if (found || rest[0].key != name) return false;
    found = true;
    return true;
  }

  template <class T, class Rule>
  void field(const char* name, T& member, const Rule& rule, Need = Need::optional) {
    if (!matches(name)) return;
    const auto after = rest.subspan(1);
    if (after.empty()) return;
    const std::string here = at_key(path, name);
    const bool one_index = after.size() == 1 && after[0].is_index();
    if constexpr (is_array<T>)
      if (one_index && after[0].index < std::tuple_size_v<T>) return;
    if constexpr (is_vector<T>)
      if (one_index) return;  // past the end: apply() says how long the list is
    if constexpr (std::is_same_v<Rule, Side>) {
      if (!rule.distributor)
        fail(set_at, here,
             "is wall or outflow; only the bottom takes " + std::string(kDistributorText));
      if (after[0].is_index()) fail(set_at, here, "is a value or a mapping, not a list");
      check_path(set_at, member, after, here, kDistributor);
      return;
    }
    fail(set_at, here, "is a single value; nothing can be set inside it");
  }

  template <class T, class... Args>
  void section(const char* name, T& member, Args... args) {
    if (!matches(name)) return;
    auto after = rest.subspan(1);
    std::string here = at_key(path, name);
    if constexpr (is_vector<T>) {
      if (after.empty()) return;
      if (!after[0].is_index()) fail(set_at, here, "is a list; pick an item with [k]");
      here = at_item(here, after[0].index);
      after = after.subspan(1);
    }
    if (after.empty()) return;
    if (after[0].is_index()) fail(set_at, here, "is a mapping, not a list");
    if constexpr (is_optional<T> || is_vector<T>) {
      typename T::value_type scratch{};
      check_path(set_at, scratch, after, here, args...);
    } else {
      check_path(set_at, member, after, here, args...);
    }
  }
};

template <class T, class... Args>
void check_path(const Pos& set_at, T& obj, std::span<const Segment> rest, const std::string& path,
                Args... args) {
  PathCheck c(set_at, rest, path);
  describe(c, obj, args...);
  if (!c.found) fail(set_at, at_key(path, rest[0].key), unknown_key(rest[0].key, c.seen));
}

struct Override {
  Pos at;  // the override itself: set_name(arg)
  std::string path_text;
  std::vector<Segment> path;
  Tree value;
};

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return std::string(s.substr(first, s.find_last_not_of(" \t") - first + 1));
}

std::vector<Segment> parse_path(const std::string& text, const Pos& set_at) {
  const auto is_name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  const auto bad = [&] {
    fail(set_at, text.empty() ? "(override)" : text,
         "not a key path (expected e.g. grid.nx or initial.regions[0].box_m)");
  };
  std::vector<Segment> segments;
  std::size_t i = 0;
  while (true) {
    const std::size_t start = i;
    while (i < text.size() && is_name_char(text[i])) ++i;
    if (i == start) bad();
    segments.push_back({text.substr(start, i - start)});
    while (i < text.size() && text[i] == '[') {
      const std::size_t close = text.find(']', i);
      Segment s;
      if (close == std::string::npos ||
          !parse_number(std::string_view(text).substr(i + 1, close - i - 1), s.index))
        bad();
      segments.push_back(s);
      i = close + 1;
    }
    if (i == text.size()) return segments;
    if (text[i] != '.') bad();
    ++i;
  }
}

std::string set_name(std::string_view arg) { return "--set " + trimmed(arg); }

// `name` is set_name(arg), kept alive by the caller.
Override parse_override(const std::string& arg, std::string_view name) {
  const Pos set_at{name};
  const auto eq = arg.find('=');
  if (eq == std::string::npos)
    fail(set_at, trimmed(arg).empty() ? "(override)" : trimmed(arg),
         "an override must be key.path=value (got no '=')");
  Override o;
  o.at = set_at;
  o.path_text = trimmed(std::string_view(arg).substr(0, eq));
  o.path = parse_path(o.path_text, set_at);
  try {
    o.value = TreeBuilder{name, false}.build(YAML::Load(arg.substr(eq + 1)), o.path_text,
                                             static_cast<int>(o.path.size()));
  } catch (const YAML::Exception& e) {
    fail(set_at, o.path_text, "the value is not valid YAML: " + e.msg);
  }
  return o;
}

// Splices the value into the tree, creating the mappings and list items the file left out.
void apply(Tree& root, Override o) {
  const Pos set_at = o.at;
  Tree* node = &root;
  std::string here;
  for (const Segment& s : o.path) {
    if (s.is_index()) {
      if (node->kind == Tree::Kind::null) node->kind = Tree::Kind::list;
      if (node->kind != Tree::Kind::list)
        fail(node->pos, here, "must be a list (got " + shown(*node) + ")");
      if (s.index > node->items.size())
        fail(set_at, at_item(here, s.index),
             "no such item (the list has " + std::to_string(node->items.size()) + "; [" +
                 std::to_string(node->items.size()) + "] appends one)");
      if (s.index == node->items.size())
        node->items.push_back(Tree::empty(Tree::Kind::null, set_at));
      node = &node->items[s.index];
      here = at_item(here, s.index);
    } else {
      if (node->kind == Tree::Kind::null) node->kind = Tree::Kind::map;
      if (node->kind != Tree::Kind::map)
        fail(node->pos, here, "must be a mapping (got " + shown(*node) + ")");
      Tree* next = node->find(s.key);
      if (!next) {
        node->keys.emplace_back(s.key, set_at);
        node->items.push_back(Tree::empty(Tree::Kind::null, set_at));
        next = &node->items.back();
      }
      node = next;
      here = at_key(here, s.key);
    }
  }
  *node = std::move(o.value);
}

}  // namespace

Scene parse_scene(const std::string& yaml_text, const std::string& name,
                  const std::vector<std::string>& overrides) {
  Tree root = parse_tree(yaml_text, name);
  // Each override's own text names it in messages; the names outlive the tree.
  std::vector<std::string> set_names;
  set_names.reserve(overrides.size());
  for (const std::string& arg : overrides) {
    const std::string& set = set_names.emplace_back(set_name(arg));
    Override o = parse_override(arg, set);
    Scene schema;
    check_path(o.at, schema, o.path, "");
    apply(root, std::move(o));
  }
  Scene scene;
  read_mapping(root, scene, "");
  return scene;
}

namespace {

// No document, or one that is null: empty, or only comments.
bool holds_no_document(const std::string& text) {
  try {
    const Documents docs = count_documents(text);
    if (docs.stalled) return false;  // parse_scene reports it with its position
    return docs.count == 0 || (docs.count == 1 && YAML::Load(text).IsNull());
  } catch (const YAML::Exception&) {
    return false;  // parse_scene reports it with its position
  }
}

}  // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SceneError(path, 0, 0, "(file)", "cannot open file: it is a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SceneError(
        path, 0, 0, "(file)",
        std::string("cannot open file: ") + (errno != 0 ? std::strerror(errno) : "reason unknown"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(path, 0, 0, "(file)", "cannot read file");
  // parse_scene takes empty text for the default scene; a file that says nothing is a mistake.
  if (holds_no_document(text.str()))
    throw SceneError(path, 0, 0, "(document)",
                     "the file is empty or only comments (a scene gives at least its model, e.g. "
                     "model: gas)");
  return parse_scene(text.str(), path, overrides);
}

std::string emit_scene(const Scene& scene) {
  Scene copy = scene;  // the visitors take what they describe by mutable reference
  YAML::Emitter out;
  Writer(out).mapping(copy);
  return std::string(out.c_str()) + "\n";
}

}  // namespace pinblast

// --- campaign designs --------------------------------------------------------------------------
//
// The design's own keys through the same describe()/Reader; the values it gives for scene keys
// stay text with their position, to be applied as --set overrides and reported where given.

namespace pinblast {

namespace {

// The models a campaign runs (the gas model has no layer to transport).
constexpr Names<Model> kCampaignModels[] = {{"continuum", Model::continuum},
                                            {"particles", Model::particles}};
constexpr Names<Sampling> kSamplings[] = {{"grid", Sampling::grid},
                                          {"latin_hypercube", Sampling::latin_hypercube}};
constexpr Range kLevels{2, 1e6};
constexpr Range kSamples{1, 1e6};
constexpr Range kSeed{0, 9e18};
constexpr Range kRunTimeout{0, 1e7, true};
constexpr Range kReplicateCount{1, 100};
constexpr Range kReplicateStep{0, kInf, true};
constexpr std::size_t kMaxPoints = 1'000'000;

// A scalar, or a flat list of scalars (a whole sources.x_m), kept as the text --set would take.
struct AnyValue {};
constexpr AnyValue kAnyValue;
// A scene key path, checked against the scene's schema as --set checks it.
struct SceneKey {};
constexpr SceneKey kSceneKey;
// A mapping of scene key paths to values.
struct SceneOverrides {};
constexpr SceneOverrides kSceneOverrides;
// A file path: any non-empty text.
struct FilePath {};
constexpr FilePath kFilePath;

DesignText located(const Tree& t, std::string text) {
  return {std::move(text), t.pos.line, t.pos.column};
}

std::string scalar_text(const Tree& t) { return t.quoted ? "\"" + t.text + "\"" : t.text; }

void read(const Tree& t, DesignText& out, AnyValue, const std::string& path) {
  if (t.kind == Tree::Kind::scalar) {
    out = located(t, scalar_text(t));
    return;
  }
  const bool flat = t.kind == Tree::Kind::list &&
                    std::all_of(t.items.begin(), t.items.end(),
                                [](const Tree& x) { return x.kind == Tree::Kind::scalar; });
  if (!flat) fail(t.pos, path, "must be a value or a list of values (got " + shown(t) + ")");
  out = located(t, "[" + joined(t.items, scalar_text) + "]");
}

void read(const Tree& t, std::vector<DesignText>& out, AnyValue, const std::string& path) {
  if (t.kind != Tree::Kind::list || t.items.empty())
    fail(t.pos, path, "must be a non-empty list of values (got " + shown(t) + ")");
  out.assign(t.items.size(), {});
  for (std::size_t k = 0; k < out.size(); ++k)
    read(t.items[k], out[k], kAnyValue, at_item(path, k));
}

void check_scene_key(const Pos& at, const std::string& text) {
  if (text == "model")
    fail(at, text, "the campaign's model is its own key (model: continuum or particles)");
  const std::vector<Segment> segments = parse_path(text, at);
  Scene schema;
  check_path(at, schema, segments, "");
}

void read(const Tree& t, DesignText& out, SceneKey, const std::string& path) {
  if (t.kind != Tree::Kind::scalar)
    fail(t.pos, path, "must be a scene key such as sources.delay_s (got " + shown(t) + ")");
  check_scene_key(t.pos, t.text);
  out = located(t, t.text);
}

void read(const Tree& t, std::vector<std::pair<DesignText, DesignText>>& out, SceneOverrides,
          const std::string& path) {
  if (t.kind != Tree::Kind::map)
    fail(t.pos, path,
         "must be a mapping of scene keys to values, e.g. grid.nx: 40 (got " + shown(t) + ")");
  out.clear();
  for (std::size_t k = 0; k < t.keys.size(); ++k) {
    const auto& [name, at] = t.keys[k];
    check_scene_key(at, name);
    DesignText value;
    read(t.items[k], value, kAnyValue, at_key(path, name));
    out.emplace_back(DesignText{name, at.line, at.column}, std::move(value));
  }
}

void read(const Tree& t, DesignText& out, FilePath, const std::string& path) {
  if (t.kind != Tree::Kind::scalar || t.text.empty())
    fail(t.pos, path, "must be a file path (got " + shown(t) + ")");
  out = located(t, t.text);
}

template <class V>
void describe(V& v, VaryAxis& a, Sampling sampling) {
  v.field("key", a.key, kSceneKey, Need::required);
  v.field("values", a.values, kAnyValue);
  v.field("range", a.range, kCoordinate);
  v.field("levels", a.levels, kLevels);
  const bool has_values = !a.values.empty(), has_range = !a.range.empty();
  v.require("", has_values != has_range, [&] {
    return std::string(has_values ? "give values or range, not both"
                                  : "give values: [..] or range: [lo, hi]");
  });
  v.require("range", !has_range || (a.range.size() == 2 && a.range[0] < a.range[1]), [&] {
    return a.range.size() == 2 ? "an empty range: lo must be below hi (got [" +
                                     number_text(a.range[0]) + ", " + number_text(a.range[1]) + "])"
                               : std::string("must be [lo, hi]");
  });
  const bool grid = sampling == Sampling::grid;
  v.require("", !grid || !has_range || a.levels > 0, [] {
    return std::string("a range on a grid needs levels (the points from lo to hi)");
  });
  v.require("levels", grid || a.levels == 0, [] {
    return std::string("a Latin hypercube takes `samples` points of every range; remove levels");
  });
  v.require("levels", has_range || a.levels == 0,
            [] { return std::string("levels go with a range, not with values"); });
}

template <class V>
void describe(V& v, Replicates& r) {
  v.field("count", r.count, kReplicateCount, Need::required);
  v.field("key", r.key, kSceneKey, Need::required);
  v.field("step", r.step, kReplicateStep, Need::required);
}

template <class V>
void describe(V& v, CampaignDesign& d) {
  v.field("base_scene", d.base_scene, kFilePath, Need::required);
  v.field("model", d.model, kCampaignModels, Need::required);
  v.field("set", d.set, kSceneOverrides);
  v.field("sampling", d.sampling, kSamplings);
  v.section("vary", d.vary, d.sampling);
  v.unique("vary", d.vary, "key", &VaryAxis::key);
  v.field("samples", d.samples, kSamples);
  v.field("seed", d.seed, kSeed);
  v.field("run_timeout_s", d.run_timeout_s, kRunTimeout);
  v.section("replicates", d.replicates);

  const bool lhs = d.sampling == Sampling::latin_hypercube;
  v.require("samples", !lhs || d.samples > 0,
            [] { return std::string("a Latin hypercube needs samples (the number of runs)"); });
  v.require("samples", lhs || d.samples == 0, [] {
    return std::string("a grid runs every combination; samples go with latin_hypercube");
  });
  for (std::size_t k = 0; k < d.vary.size(); ++k)
    for (const auto& fixed : d.set) {
      // A named reference, not a structured binding: clang 14 (the fuzz and TSan builds) cannot
      // capture a binding in a lambda.
      const DesignText& key = fixed.first;
      v.require(at_key(at_item("vary", k), "key"), !(key == d.vary[k].key), [&] {
        return "is also fixed under set (line " + std::to_string(key.line) + "); give it once";
      });
    }
  const bool replicated = d.replicates.count > 1 || !d.replicates.key.text.empty();
  v.require(
      "replicates.key",
      !replicated || std::any_of(d.vary.begin(), d.vary.end(),
                                 [&](const VaryAxis& a) { return a.key == d.replicates.key; }),
      [&] {
        return "'" + d.replicates.key.text +
               "' is not varied: replicates shift one of the vary keys";
      });
  double points = lhs ? static_cast<double>(d.samples) : 1.0;
  if (!lhs)
    for (const VaryAxis& a : d.vary)
      points *=
          a.range.empty() ? static_cast<double>(a.values.size()) : static_cast<double>(a.levels);
  points *= static_cast<double>(std::max(d.replicates.count, 1L));
  v.require("vary", points <= static_cast<double>(kMaxPoints), [&] {
    return "the design has " + short_number(points) + " points, more than " +
           short_number(static_cast<double>(kMaxPoints));
  });
}

}  // namespace

CampaignDesign parse_design(const std::string& yaml_text, const std::string& name) {
  const Tree root = parse_tree(yaml_text, name);
  CampaignDesign design;
  read_mapping(root, design, "");
  design.file = name;
  return design;
}

CampaignDesign load_design(const std::string& path) {
  std::error_code ec;
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (std::filesystem::is_directory(path, ec) || !in)
    throw SceneError(path, 0, 0, "(file)",
                     std::string("cannot open file: ") +
                         (errno != 0 ? std::strerror(errno) : "it is a directory"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(path, 0, 0, "(file)", "cannot read file");
  return parse_design(text.str(), path);
}

}  // namespace pinblast

namespace pinblast {

std::string unknown_key_message(std::string_view key, const std::vector<std::string_view>& valid) {
  return unknown_key(key, valid);
}

}  // namespace pinblast
