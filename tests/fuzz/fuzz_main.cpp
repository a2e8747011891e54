// A libFuzzer target: PINBLAST_FUZZ_CHECK names one of checks.hpp's checks.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pinblast::fuzz::PINBLAST_FUZZ_CHECK(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
