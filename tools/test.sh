#!/usr/bin/env bash
# Installs the dependencies, builds, and runs every test: an optimised build (all labels) and an
# AddressSanitizer + UndefinedBehaviorSanitizer build (all labels).
# Usage: tools/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh build
tools/build.sh build-asan -DPINBLAST_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPINBLAST_BENCHMARKS=OFF
echo "== tests, optimised build"
ctest --test-dir build --output-on-failure -j 2
echo "== tests, sanitizer build"
ctest --test-dir build-asan --output-on-failure -j 2
