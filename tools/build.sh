#!/usr/bin/env bash
# Configures and builds one build tree. Usage: tools/build.sh DIR [extra cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$1
shift
cmake -S . -B "$dir" -DPINBLAST_WERROR=ON "$@" >/dev/null
cmake --build "$dir" -j "$(nproc)"
