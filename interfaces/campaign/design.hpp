// A campaign design: which scene, which model, which keys to vary and how to sample them. Plain
// data; interfaces/scene/scene_yaml reads it from YAML with the scenes' own schema machinery, and
// design.cpp expands it into the runs' resolved scenes.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sim/core/scene.hpp"

namespace pinblast {

// A value as the design file gives it, with where it was given (1-based; 0 when unknown), so that
// a point the scene loader refuses is reported at the line that produced it.
struct DesignText {
  std::string text;
  int line = 0;
  int column = 0;
  bool operator==(const DesignText& o) const { return text == o.text; }
};

// One varied key: either `values` (any the key takes) or `range` [lo, hi] with `levels` points.
struct VaryAxis {
  DesignText key;  // a scene key path as --set takes it: sources.delay_s, sources.x_m[1]
  std::vector<DesignText> values;
  std::vector<double> range;  // empty, or {lo, hi} with lo < hi
  long levels = 0;            // points of a range on a grid (a Latin hypercube takes `samples`)
};

enum class Sampling { grid, latin_hypercube };

// Each point of the design run `count` times, one of its varied keys shifted by
// (j - (count - 1) / 2) step in the j-th: the full model's mean over a small spread of that key
// (a delay a fraction of a millisecond either way), where one run's answer is noisy. The runs
// of a point share its number in the database; `pinblast calibrate` takes their mean.
struct Replicates {
  long count = 1;
  DesignText key;  // one of the vary keys, numeric
  double step = 0.0;
};

struct CampaignDesign {
  std::string file;                                    // the design file, for messages
  DesignText base_scene;                               // relative to the design file
  Model model = Model::continuum;                      // replaces the base scene's
  std::vector<std::pair<DesignText, DesignText>> set;  // fixed overrides: key, value
  std::vector<VaryAxis> vary;
  Sampling sampling = Sampling::grid;
  long samples = 0;             // latin_hypercube: the number of points
  std::uint64_t seed = 1;       // latin_hypercube: the stream the strata are shuffled with
  double run_timeout_s = 3600;  // wall time after which a run is stopped and recorded failed
  Replicates replicates;
};

// One run of a campaign: its parameters as the design set them and its resolved scene.
struct CampaignPoint {
  std::vector<std::pair<std::string, std::string>> parameters;  // key path, value text
  std::string scene_yaml;                                       // emit_scene of the resolved scene
  std::string run_id;  // hash of scene_yaml: the same scene is the same run
  std::string model;   // continuum or particles, as the design names it
  long point = 0;      // the design point it runs (its replicates share it), in order
  Scene scene;
};

// The design's points, each resolved by the scene loader with the base scene, the model, `set`
// and its own values. A point the loader refuses throws SceneError naming the design file, the
// line and the key that produced it. Points that resolve to the same scene are one run. With
// replicates, each point's runs follow one another, its replicate index the last parameter.
std::vector<CampaignPoint> resolve_points(const CampaignDesign& design);

// What the campaign is: its model and every run's resolved scene, in order. Comments, layout and
// the design's own path do not count; a changed base scene or value does.
std::string campaign_hash(const std::vector<CampaignPoint>& points);

// 64-bit FNV-1a as 16 hex digits.
std::string text_hash(const std::string& text);

}  // namespace pinblast
