#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job: the richest scene so far, with pictures.
# Usage: tools/demo.sh [SCENE]   (default scenes/paper-fig2.yaml; output in out/<scene name>/)
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:-scenes/paper-fig2.yaml}
name=$(basename "$scene" .yaml)
tools/install-deps.sh
tools/build.sh build
./build/interfaces/pinblast run "$scene" --out "out/$name"
/usr/bin/python3 tools/plot_fields.py "out/$name"
