// What a fuzzed input may do to pinblast's input loaders: be read, or be refused with the loader's
// own bad-input exception (SceneError, CalibrationFileError: exit 2 at the command line). Anything
// else fails: another exception escapes, and a broken promise of the loaders aborts. The fuzz
// targets (fuzz_main.cpp, clang's libFuzzer) and the replay of tests/fuzz/regressions/ in every
// build (test_fuzz_regressions.cpp) run the same checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pinblast::fuzz {

// The scene loader on a YAML text. A scene it returns must come back from its own emit_scene
// unchanged (scene_yaml.hpp promises parse_scene(emit_scene(s)) == s).
void scene_text(const std::string& text);

// The --set parser: each line of the text is one KEY=VALUE override, applied in order to the
// shipped scenes/paper-fig2.yaml; a scene that comes out must round-trip as above.
void set_overrides(const std::string& text);

// The calibration-file loader on a YAML text. A calibration it returns, emitted again, must be
// read back to the same text.
void calibration_text(const std::string& text);

// The check of a target by its name: scene, set or calibration (the regression folders' names).
using Check = void (*)(const std::string&);
Check check_named(const std::string& name);

}  // namespace pinblast::fuzz
