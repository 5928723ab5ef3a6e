#!/usr/bin/env bash
# The engine's OpenMP force loops under ThreadSanitizer (tests/tsan/): clang,
# LLVM's libomp and its Archer tool, so that OpenMP's own synchronisation is
# known to TSan and only real races in our code are reported. (The viewer's
# thread handoff runs under TSan in the main ctest: viewer.handoff_tsan.)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${TSAN_BUILD_DIR:-$ROOT/build-tsan}
mkdir -p "$BUILD"
CXX=${CXX_TSAN:-clang++-14} cmake -S "$ROOT/tests/tsan" -B "$BUILD" -G Ninja > "$BUILD/configure.log" 2>&1 \
  || { cat "$BUILD/configure.log"; exit 1; }
cmake --build "$BUILD" -j "$(nproc)"
ARCHER=${ARCHER:-/usr/lib/llvm-14/lib/libarcher.so}
[ -f "$ARCHER" ] || { echo "error: $ARCHER missing (apt-get install libomp-14-dev)" >&2; exit 1; }
OMP_TOOL_LIBRARIES=$ARCHER TSAN_OPTIONS="halt_on_error=1 exitcode=66 ignore_noninstrumented_modules=1" "$BUILD/omp_forces_tsan"
