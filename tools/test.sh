#!/usr/bin/env bash
# Installs the dependencies, builds, and runs every test: an optimised build (all labels) and an
# AddressSanitizer + UndefinedBehaviorSanitizer build (every label but `slow`: its whole runs of a
# minute or more would take the sanitizer build several times as long and the command past 30 min).
# Usage: tools/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh build
tools/build.sh build-asan -DPINBLAST_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPINBLAST_BENCHMARKS=OFF
echo "== tests, optimised build"
ctest --test-dir build --output-on-failure -j 2
echo "== tests, sanitizer build"
ctest --test-dir build-asan --output-on-failure -j 2 -LE slow
