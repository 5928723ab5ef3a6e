#!/usr/bin/env bash
# The 4000-disk state of the rendering benchmarks, made once and cached:
# a run directory with checkpoint.bin (prepared at P0, cycle 0) and an empty
# series.csv, which `ratchet snapshot DIR` and `ratchet-viewer DIR` read.
#
#   bench/n4000_state.sh [BUILD_DIR]        prints the directory on stdout
#
# Where: $RATCHET_BENCH_DATA (default BUILD_DIR/bench-data)/n4000.
# How: `ratchet run bench/n4000.json --cycles 0`, the full isotropic
# compression of 4000 disks, which is most of the cost (see
# docs/performance.md, "Rendering": 8-14 minutes on 2 cores, depending on the load).
# With PACKING=FILE.xyr (e.g. /tmp/lammps-anchor/dense_4000.xyr, a packing of
# 4000 disks) it starts from that packing instead, and the preparation only
# re-establishes rest at P0.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-}"
if [[ -z "$build" ]]; then
  for b in "$root/build" "$root/build-h3" "$root/build-viewer"; do
    [[ -f "$b/build.ninja" || -f "$b/Makefile" ]] && build="$b" && break
  done
fi
[[ -n "$build" ]] || { echo "no build directory; configure one: cmake -S $root -B $root/build -G Ninja" >&2; exit 1; }
build="$(cd "$build" && pwd)"
data="${RATCHET_BENCH_DATA:-$build/bench-data}"
dir="$data/n4000"
if [[ ! -f "$dir/checkpoint.bin" ]]; then
  cmake --build "$build" --target ratchet >/dev/null
  mkdir -p "$data"
  set_packing=()
  [[ -n "${PACKING:-}" ]] && set_packing=(--set "particles.packing=$PACKING")
  echo "making the 4000-disk state in $dir (once; the isotropic compression takes minutes)" >&2
  start=$(date +%s)
  "$build/headless/ratchet" run "$root/bench/n4000.json" --cycles 0 --out "$dir.tmp" --force "${set_packing[@]}" >&2
  rm -rf "$dir"
  mv "$dir.tmp" "$dir"
  echo "made $dir in $(( $(date +%s) - start )) s" >&2
fi
echo "$dir"
