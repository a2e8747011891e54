#!/usr/bin/env bash
# Installs the dependencies, builds, and runs every test (docs/testing.md has what each part costs):
#   build       optimised (GCC): every label, `slow` included
#   build-asan  AddressSanitizer + UndefinedBehaviorSanitizer (GCC): every label but `slow` (its
#               whole runs of a minute or more would take the sanitizer build several times as
#               long and the command past 30 min)
#   build-fuzz  clang, libFuzzer + ASan + UBSan, the fuzz targets only (label `fuzz`): the scene
#               loader, the --set parser and the calibration loader, 20 s each, and the committed
#               regression inputs
#   build-tsan  clang, ThreadSanitizer, the thread tests only (label `tsan`): the solvers' row loops,
#               the reduced model and the C ABI on threads, the DDS topics; zero reports
# Prints the seconds each part took at the end.
# Usage: tools/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

timings=()
# part NAME COMMAND...: runs COMMAND and records how long it took.
part() {
  local name=$1 start=$SECONDS
  shift
  echo "== $name"
  "$@"
  timings+=("$(printf '%-28s %5d s' "$name" $((SECONDS - start)))")
}

clang=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
       -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPINBLAST_BENCHMARKS=OFF)

part "install-deps" tools/install-deps.sh
part "build, optimised" tools/build.sh build
part "build, sanitizers" tools/build.sh build-asan -DPINBLAST_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPINBLAST_BENCHMARKS=OFF
part "build, fuzz" tools/build.sh build-fuzz -DPINBLAST_FUZZ=ON "${clang[@]}"
part "build, thread sanitizer" tools/build.sh build-tsan -DPINBLAST_TSAN=ON "${clang[@]}"
part "tests, optimised" ctest --test-dir build --output-on-failure -j 2
part "tests, sanitizers" ctest --test-dir build-asan --output-on-failure -j 2 -LE slow
part "tests, fuzz" ctest --test-dir build-fuzz --output-on-failure -j 2 -L fuzz
part "tests, thread sanitizer" ctest --test-dir build-tsan --output-on-failure -j 2 -L tsan

echo "== seconds per part"
printf '%s\n' "${timings[@]}"
echo "total $SECONDS s"
