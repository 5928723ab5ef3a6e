#!/usr/bin/env bash
# Regenerates the golden images of the image tests (tests/images) in
# assets/golden/ from the committed small run in assets/golden/input/.
#
#   scripts/regen_goldens.sh [--input] [BUILD_DIR]
#
#   --input     first re-run the input (assets/golden/input/scene.json, 150 disks,
#               2 cycles, ~10 s) and replace checkpoint.bin and series.csv: needed
#               when the checkpoint format or the physics changed.
#   BUILD_DIR   a configured build tree (default: build-viewer, then build).
#
# Renders with the OSMesa path (no display; llvmpipe is bit-exact run to run,
# docs/building.md §12), so the pictures are what `ctest -R images` compares
# against. Look at the new PNGs before committing them: a golden is a claim
# that the picture is right.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
regen_input=0
build=""
for a in "$@"; do
  case "$a" in
    --input) regen_input=1 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) build="$a" ;;
  esac
done
if [[ -z "$build" ]]; then
  for b in "$root/build-viewer" "$root/build"; do [[ -f "$b/build.ninja" || -f "$b/Makefile" ]] && build="$b" && break; done
fi
[[ -n "$build" ]] || { echo "no build directory; configure one: cmake -S $root -B $root/build-viewer -G Ninja" >&2; exit 1; }
cmake --build "$build" --target ratchet ratchet-snapshot
golden="$root/assets/golden"
input="$golden/input"
if [[ $regen_input == 1 ]]; then
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' EXIT
  "$build/headless/ratchet" run "$input/scene.json" --out "$tmp/run" --force --quiet
  cp "$tmp/run/checkpoint.bin" "$tmp/run/series.csv" "$input/"
fi
# The views and sizes are listed in assets/golden/manifest.txt (the tests read it too).
while read -r view size; do
  [[ -z "$view" || "$view" == \#* ]] && continue
  env -u DISPLAY "$build/headless/ratchet-snapshot" "$input" --view "$view" --size "$size" --out "$golden/$view.png" --quiet
  echo "wrote $golden/$view.png ($size)"
done < "$golden/manifest.txt"
# The pair of `ratchet snapshot --compare` (tests/images/test_compare_view.cpp):
# the input's scene prepared once, two cycles under each law, side by side.
env -u DISPLAY "$build/headless/ratchet-snapshot" "$input/scene.json" --compare contact.tangential=objective --cycles 2 \
  --view ratchet --size 960x480 --out "$golden/compare_ratchet.png" --quiet
echo "wrote $golden/compare_ratchet.png (960x480)"
