#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan) in
# build-fuzz/ and runs each for a bounded time from the seed corpus in
# fuzz/corpus/<target>/ (new inputs go to build-fuzz/corpus/, the repository's
# corpus is only read). Any crash, sanitizer report, leak, uncaught exception
# or hang (> 30 s for one input) fails the script and leaves the input in
# build-fuzz/artifacts/; make it a regression test (tests/test_reliability.cpp)
# and fix the engine.
#   FUZZ_SECONDS=40 scripts/fuzz.sh [target...]   (targets: scene override packing checkpoint)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
SECONDS_EACH=${FUZZ_SECONDS:-40}
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(scene override packing checkpoint)
CXX_FUZZ=${CXX_FUZZ:-clang++-14}
command -v "$CXX_FUZZ" >/dev/null || { echo "error: $CXX_FUZZ not found (scripts/setup.sh installs clang-14)" >&2; exit 1; }

mkdir -p "$BUILD"
CXX=$CXX_FUZZ cmake -S "$ROOT/fuzz" -B "$BUILD" -G Ninja > "$BUILD/configure.log" 2>&1 || { cat "$BUILD/configure.log"; exit 1; }
cmake --build "$BUILD" -j "$(nproc)"
mkdir -p "$BUILD/artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in "${TARGETS[@]}"; do
  work=$BUILD/corpus/$t
  mkdir -p "$work"
  dict=()
  case $t in scene | override) dict=(-dict="$ROOT/fuzz/scene.dict") ;; esac
  echo "== fuzz_$t: ${SECONDS_EACH} s from $(ls "$ROOT/fuzz/corpus/$t" | wc -l) seeds =="
  if ! "$BUILD/fuzz_$t" -max_total_time="$SECONDS_EACH" -timeout=30 -rss_limit_mb=2048 -max_len=16384 \
        -print_final_stats=1 "${dict[@]}" -artifact_prefix="$BUILD/artifacts/${t}-" \
        "$work" "$ROOT/fuzz/corpus/$t" > "$BUILD/fuzz_$t.log" 2>&1; then
    echo "error: fuzz_$t failed; the input is in $BUILD/artifacts/, the report:" >&2
    grep -v '^#[0-9]' "$BUILD/fuzz_$t.log" | tail -40 >&2
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$BUILD/fuzz_$t.log" | tr '\n' ' '
  echo "corpus: $(ls "$work" | wc -l) inputs"
done
exit $status
