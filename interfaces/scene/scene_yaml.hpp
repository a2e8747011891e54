// Scene files: YAML in SI units -> a validated pinblast::Scene, and back.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/core/scene.hpp"

namespace pinblast {

// Bad input. what() is one line: "FILE:LINE:COL: key.path: what is wrong (allowed range)", or
// "FILE: key.path: ..." where there is no position: a missing file, or a value from an override,
// whose FILE is the override itself ("--set grid.nx=0"). line/column are 1-based; 0 when unknown.
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, int line, int column, std::string key, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_;
};

// Reads and validates a scene file, applying "key.path=value" overrides (as given to --set) with
// the same validation. Throws SceneError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from text; `name` stands for the file in messages.
Scene parse_scene(const std::string& yaml_text, const std::string& name,
                  const std::vector<std::string>& overrides = {});

// The resolved scene as YAML: every key, defaults filled in. parse_scene(emit_scene(s)) == s for
// every scene parse_scene can return (so e.g. a boundary's inflow_T_k counts only with a
// distributor, which only the bottom takes, and whose kind is wall).
std::string emit_scene(const Scene& scene);

// Campaign designs (interfaces/campaign/design.hpp) are read by the same schema machinery: unknown
// keys with the nearest valid one, file:line:col, and every `vary` and `set` key checked against
// the scene's keys as --set checks them. Throws SceneError naming the design file.
struct CampaignDesign;
CampaignDesign load_design(const std::string& path);
CampaignDesign parse_design(const std::string& yaml_text, const std::string& name);

// The schema's message for a key not among `valid`: "unknown key; did you mean 'x'?" when one is
// a slip of the fingers away, else the list of valid keys. For other strict readers of YAML.
std::string unknown_key_message(std::string_view key, const std::vector<std::string_view>& valid);

}  // namespace pinblast
