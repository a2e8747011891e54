// Every input under tests/fuzz/regressions/<target>/ once made a loader crash, hang or break a
// promise under the fuzzer; each must now be read or refused with the loader's own error, in every
// build (optimised, sanitizers), not only under the fuzzer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/fuzz/checks.hpp"

namespace pinblast::fuzz {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressions, inputs_that_once_broke_a_loader_are_read_or_refused) {
  const fs::path root = fs::path(PINBLAST_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
  int inputs = 0;
  for (const char* target : {"scene", "set", "calibration"}) {
    const Check check = check_named(target);
    for (const auto& entry : fs::directory_iterator(root / target)) {
      if (!entry.is_regular_file() || entry.path().filename() == ".gitkeep") continue;
      std::ifstream in(entry.path(), std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      SCOPED_TRACE(entry.path().string());
      EXPECT_NO_THROW(check(text.str()));
      ++inputs;
    }
  }
  std::printf("[fuzz] %d regression inputs replayed\n", inputs);
  EXPECT_GT(inputs, 0);
}

}  // namespace
}  // namespace pinblast::fuzz
