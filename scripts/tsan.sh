#!/usr/bin/env bash
# The engine's threaded step under ThreadSanitizer (tests/tsan/): the engine
# built with clang -fsanitize=thread; its team synchronises with std::atomic
# only, which TSan understands, so any report is a real race in our code. (The viewer's
# thread handoff runs under TSan in the main ctest: viewer.handoff_tsan.)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${TSAN_BUILD_DIR:-$ROOT/build-tsan}
mkdir -p "$BUILD"
CXX=${CXX_TSAN:-clang++-14} cmake -S "$ROOT/tests/tsan" -B "$BUILD" -G Ninja > "$BUILD/configure.log" 2>&1 \
  || { cat "$BUILD/configure.log"; exit 1; }
cmake --build "$BUILD" -j "$(nproc)"
TSAN_OPTIONS="halt_on_error=1 exitcode=66" "$BUILD/step_threads_tsan"
