#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job: the closed loop (the controller with the
# default calibration and the simulated valves, two processes over loopback DDS, the controller
# killed at 5 s and restarted at 7 s), printed converging and drawn in out/hil/loop.png; or, given a
# scene, that scene's full solver run with pictures.
# Usage: tools/demo.sh [SCENE]   (no SCENE: the closed loop; output in out/hil/ or out/<scene name>/)
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh build
if [ $# -eq 0 ]; then
  rm -rf out/hil
  ./build/interfaces/pinblast hil scenes/hil.yaml --seconds 10 --out out/hil \
    --kill-controller-at 5 --restart-controller-at 7 | grep -v '^ready$'
  /usr/bin/python3 tools/plot_loop.py out/hil 5
  exit 0
fi
scene=$1
name=$(basename "$scene" .yaml)
./build/interfaces/pinblast run "$scene" --out "out/$name"
/usr/bin/python3 tools/plot_fields.py "out/$name"
