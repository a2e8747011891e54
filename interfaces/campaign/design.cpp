// A design's points: grid or Latin hypercube over the varied keys, each resolved by the scene
// loader before any run starts.
#include "interfaces/campaign/design.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include "interfaces/scene/scene_yaml.hpp"

namespace pinblast {

namespace {

// The shortest text that reads back to x.
std::string shortest(double x) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), r.ptr);
}

struct Override {
  DesignText key;
  DesignText value;
  std::string arg() const { return key.text + "=" + value.text; }
};

// The value of axis `a` at the k-th of n strata, u in [0, 1) inside it; a grid takes u = 0 and
// n = levels, so its points run from lo to hi inclusive.
DesignText range_value(const VaryAxis& a, double position) {
  const double lo = a.range[0], hi = a.range[1];
  const double x = position >= 1.0 ? hi : lo + (hi - lo) * position;
  return {shortest(x), a.key.line, a.key.column};
}

// Every combination, the first axis varying slowest.
std::vector<std::vector<Override>> grid_points(const CampaignDesign& d) {
  std::vector<std::vector<Override>> points(1);
  for (const VaryAxis& a : d.vary) {
    std::vector<DesignText> values = a.values;
    if (!a.range.empty())
      for (long k = 0; k < a.levels; ++k)
        values.push_back(
            range_value(a, static_cast<double>(k) / static_cast<double>(a.levels - 1)));
    std::vector<std::vector<Override>> next;
    for (const auto& p : points)
      for (const DesignText& v : values) {
        next.push_back(p);
        next.back().push_back({a.key, v});
      }
    points = std::move(next);
  }
  return points;
}

// A uniform number in [0, 1) from the generator's 64 bits: the same on every platform, which
// std::uniform_real_distribution does not promise.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// samples points; on every axis each of the samples strata holds one point (McKay et al. 1979).
// A list of values is split into the same strata, each stratum taking the value under it.
std::vector<std::vector<Override>> latin_hypercube_points(const CampaignDesign& d) {
  const auto n = static_cast<std::size_t>(d.samples);
  std::mt19937_64 rng(d.seed);
  std::vector<std::vector<Override>> points(n);
  for (const VaryAxis& a : d.vary) {
    std::vector<std::size_t> strata(n);
    std::iota(strata.begin(), strata.end(), std::size_t{0});
    for (std::size_t i = n; i > 1; --i)
      std::swap(strata[i - 1],
                strata[static_cast<std::size_t>(unit(rng) * static_cast<double>(i))]);
    for (std::size_t k = 0; k < n; ++k) {
      const double position = (static_cast<double>(strata[k]) + unit(rng)) / static_cast<double>(n);
      if (a.range.empty()) {
        const auto m = a.values.size();
        points[k].push_back(
            {a.key, a.values[std::min(
                        m - 1, static_cast<std::size_t>(position * static_cast<double>(m)))]});
      } else {
        points[k].push_back({a.key, range_value(a, position)});
      }
    }
  }
  return points;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The part of a SceneError's message after "FILE[:LINE:COL]: KEY: ".
std::string message_of(const SceneError& e) {
  std::string prefix = e.file();
  if (e.line() > 0) prefix += ":" + std::to_string(e.line()) + ":" + std::to_string(e.column());
  prefix += ": " + e.key() + ": ";
  const std::string all = e.what();
  return all.rfind(prefix, 0) == 0 ? all.substr(prefix.size()) : all;
}

std::string described(const std::vector<Override>& point) {
  std::string out;
  for (const Override& o : point) out += (out.empty() ? "" : ", ") + o.arg();
  return out.empty() ? "the base scene" : out;
}

}  // namespace

std::string text_hash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<CampaignPoint> resolve_points(const CampaignDesign& d) {
  const DesignText& base = d.base_scene;
  const std::filesystem::path base_path = std::filesystem::path(d.file).parent_path() / base.text;
  Scene base_scene;
  try {
    base_scene = load_scene(base_path.string());
  } catch (const SceneError& e) {
    throw SceneError(d.file, base.line, base.column, "base_scene", e.what());
  }
  const std::string base_text = read_text(base_path);

  // Campaign runs keep no snapshots: their folders are removed once the metrics are stored.
  std::vector<Override> fixed = {
      {{"output.fields"}, {"false"}},
      {{"model"}, {d.model == Model::particles ? "particles" : "continuum"}}};
  for (const auto& [key, value] : d.set) fixed.push_back({key, value});

  const auto design_points =
      d.sampling == Sampling::grid ? grid_points(d) : latin_hypercube_points(d);
  // The runs: each design point once, or its replicates one after another, the key shifted by
  // (j - (count - 1) / 2) step.
  struct Run {
    std::size_t point;
    long replicate;  // -1 without replicates
    std::vector<Override> overrides;
  };
  std::vector<Run> runs;
  const Replicates& rep = d.replicates;
  for (std::size_t k = 0; k < design_points.size(); ++k) {
    if (rep.count <= 1) {
      runs.push_back({k, -1, design_points[k]});
      continue;
    }
    for (long j = 0; j < rep.count; ++j) {
      std::vector<Override> shifted = design_points[k];
      for (Override& o : shifted) {
        if (!(o.key == rep.key)) continue;
        char* end = nullptr;
        const double x = std::strtod(o.value.text.c_str(), &end);
        if (end == o.value.text.c_str() || *end != '\0' || !std::isfinite(x))
          throw SceneError(d.file, o.value.line, o.value.column, "replicates.key",
                           "replicates shift a number; " + rep.key.text + " is '" + o.value.text +
                               "' at the point " + described(design_points[k]));
        o.value.text = shortest(
            x + (static_cast<double>(j) - 0.5 * static_cast<double>(rep.count - 1)) * rep.step);
      }
      runs.push_back({k, j, std::move(shifted)});
    }
  }
  std::vector<CampaignPoint> out;
  std::set<std::string> seen;
  std::size_t last_point = 0;
  long group = -1;
  for (const Run& run : runs) {
    const std::vector<Override>& point = run.overrides;
    std::vector<Override> all = fixed;
    all.insert(all.end(), point.begin(), point.end());
    std::vector<std::string> args;
    for (const Override& o : all) args.push_back(o.arg());
    CampaignPoint p;
    try {
      p.scene = parse_scene(base_text, base_path.string(), args);
    } catch (const SceneError& e) {
      // An override's errors name the override ("--set KEY=VALUE"): report the design's line.
      for (const Override& o : all)
        if (e.file() == "--set " + o.arg() && o.key.line > 0)
          throw SceneError(d.file, o.value.line > 0 ? o.value.line : o.key.line,
                           o.value.line > 0 ? o.value.column : o.key.column, e.key(),
                           message_of(e) + " (at the point " + described(point) + ")");
      throw SceneError(d.file, 0, 0, "vary",
                       "the point " + described(point) + " is refused: " + e.what());
    }
    p.model = fixed[1].value.text;
    for (const Override& o : point) p.parameters.emplace_back(o.key.text, o.value.text);
    if (run.replicate >= 0) p.parameters.emplace_back("replicate", std::to_string(run.replicate));
    p.scene_yaml = emit_scene(p.scene);
    p.run_id = text_hash(p.scene_yaml);
    if (!seen.insert(p.run_id).second) continue;
    if (group < 0 || run.point != last_point) ++group;
    last_point = run.point;
    p.point = group;
    out.push_back(std::move(p));
  }
  return out;
}

std::string campaign_hash(const std::vector<CampaignPoint>& points) {
  std::string all;
  for (const CampaignPoint& p : points) all += p.run_id + "\n";
  return text_hash(all);
}

}  // namespace pinblast
