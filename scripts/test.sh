#!/usr/bin/env bash
# The whole test suite: a Release build with every ctest (physics, CLI, images,
# viewer under xvfb, the handoff under ThreadSanitizer, crash and full-disk
# tests), then the engine and CLI tests again in an optimised build with
# AddressSanitizer + UBSan, the OpenMP force loops under ThreadSanitizer, and
# the fuzz targets for a bounded time (FUZZ_SECONDS each, default 40).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
"$ROOT/scripts/setup.sh"
unset DISPLAY
(cd "$ROOT/build" && ctest --output-on-failure -j 2 --timeout 900)
echo "== ASan + UBSan (RelWithDebInfo: -O2 -g, so the physics tests run in minutes) =="
BUILD_DIR="$ROOT/build-asan" BUILD_TYPE=RelWithDebInfo CMAKE_ARGS="-DRATCHET_SANITIZE=ON -DRATCHET_BUILD_BENCH=OFF -DRATCHET_BUILD_GL=OFF" \
  "$ROOT/scripts/setup.sh"
(cd "$ROOT/build-asan" && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j 2 --timeout 1800 -L "engine|cli|determinism")
echo "== ThreadSanitizer: the threaded step (clang) =="
"$ROOT/scripts/tsan.sh"
echo "== libFuzzer: scene, override, packing and checkpoint readers, ${FUZZ_SECONDS:-40} s each =="
FUZZ_SECONDS=${FUZZ_SECONDS:-40} "$ROOT/scripts/fuzz.sh"
