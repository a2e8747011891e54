#!/usr/bin/env bash
# Installs the build into a fresh prefix, builds the two consumer programs against that prefix
# only (a CMake project with find_package(pinblast); a plain cc with pkg-config), and compares
# their paper-scene numbers with the installed pinblast predict's on the installed calibration.
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/pinblast_consumer_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

# What the install needs, built first (nothing to do after a full build).
cmake --build "$build" --target pinblast pinblast_predict_c pinblast_controller pinblast_sim \
  pinblast_reduced >/dev/null
cmake --install "$build" --prefix "$prefix" >/dev/null
# (b) C++: find_package(pinblast), pinblast::reduced; nothing of the build tree on its paths.
cmake -S "$src/tests/consumer" -B "$tmp/cxx" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$tmp/cxx" >/dev/null

# (a) C99: the pkg-config file of the prefix alone.
flags=$(PKG_CONFIG_PATH= PKG_CONFIG_LIBDIR="$prefix/lib/pkgconfig" pkg-config --cflags --libs \
  pinblast_predict)
cc -std=c99 -Wall -Wextra -pedantic -Werror "$src/tests/consumer/predict.c" $flags -o "$tmp/predict_c"

# Both installed calibrations, and one with the settings a file may add (the crater's launch,
# the reach stopped at the previous source), which the C++ program must read as the others do.
shipped=$prefix/share/pinblast/calibration
sed 's/^settings:$/settings:\n  launch: crater\n  reach_stops_at_previous_source: true/' \
  "$shipped/particles.yaml" >"$tmp/settings.yaml"
for cal in "$shipped/continuum.yaml" "$shipped/particles.yaml" "$tmp/settings.yaml"; do
  cxx=$("$tmp/cxx/predict" "$cal")
  c=$(LD_LIBRARY_PATH="$prefix/lib" "$tmp/predict_c" "$cal")
  # The installed command on the same calibration: transported mass and rate (columns 6 and 7).
  cli=$("$prefix/bin/pinblast" predict "$src/scenes/paper-fig2.yaml" --calibration "$cal" \
    --format csv | sed -n 2p | cut -d, -f6,7)
  echo "$(basename "$cal")"
  echo "  pinblast predict: $cli"
  echo "  C (pkg-config):   $c"
  echo "  C++ (CMake):      $cxx"
  [[ "$c" == "$cli" && "$cxx" == "$cli" ]] || { echo "the consumers' numbers differ"; exit 1; }
done
echo "equal to the printed precision (%.9g)"
