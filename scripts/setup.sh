#!/usr/bin/env bash
# Installs the Debian 12 packages Ratchet needs (when missing), then configures
# and builds BUILD_DIR (default build/, Release). Sourced by run.sh and test.sh.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
PACKAGES=(cmake ninja-build g++ pkg-config libeigen3-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev python3 python3-numpy python3-pandas python3-vtk9 python3-matplotlib python3-jsonschema
  libimgui-dev libglfw3-dev libosmesa6-dev libstb-dev python3-glad xvfb xauth
  pybind11-dev python3-dev python3-pytest       # python/ (the Python package) and its tests
  slurm-wlm munge                               # tests/slurm/ (a single-node Slurm)
  clang-14 libclang-rt-14-dev)  # fuzz/ (libFuzzer) and tests/tsan/ (TSan)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  if [ "$(id -u)" = 0 ]; then SUDO=(); elif command -v sudo >/dev/null; then SUDO=(sudo); else
    echo "error: missing Debian packages (${missing[*]}) and neither root nor sudo is available;" >&2
    echo "       install them as root: apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${SUDO[@]}" apt-get update -qq
  "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-Release} ${CMAKE_ARGS:-} > "$BUILD_DIR.configure.log" 2>&1 \
  || { cat "$BUILD_DIR.configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j "$(nproc)" ${BUILD_TARGETS:+--target $BUILD_TARGETS}
