#!/usr/bin/env bash
# Installs every Debian package pinblast needs. Idempotent, non-interactive.
# Usage: tools/install-deps.sh     (as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev
  cyclonedds-dev cyclonedds-tools
  libnlopt-cxx-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsqlite3-dev sqlite3 openssl
  libopenmpi-dev openmpi-bin
  python3 python3-matplotlib python3-numpy python3-vtk9
  # The fuzz and ThreadSanitizer builds (docs/testing.md): clang, its sanitizer and libFuzzer
  # runtimes, and its OpenMP runtime with the Archer tool.
  clang-14 libclang-rt-14-dev libomp-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
