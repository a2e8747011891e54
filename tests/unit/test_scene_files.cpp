// Every scene the project ships loads, validates and round-trips through emit_scene.
#include <gtest/gtest.h>

#include <filesystem>

#include "interfaces/scene/scene_yaml.hpp"

namespace fs = std::filesystem;

TEST(SceneFiles, every_shipped_scene_loads_and_round_trips) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(PINBLAST_SOURCE_DIR) / "scenes")) {
    if (e.path().extension() != ".yaml") continue;
    // The controller and valves' configuration, read and run by the hil tests.
    if (e.path().filename() == "hil.yaml") continue;
    ++n;
    SCOPED_TRACE(e.path().string());
    pinblast::Scene s;
    ASSERT_NO_THROW(s = pinblast::load_scene(e.path().string()));
    const std::string text = pinblast::emit_scene(s);
    EXPECT_EQ(pinblast::emit_scene(pinblast::parse_scene(text, "emitted")), text);
  }
  EXPECT_GE(n, 4);
}
