#!/usr/bin/env bash
# Renders the README's gallery, docs/img/{disks,contacts,embedded,vortex,loop,energy,dashboard}.png,
# from the committed 150-disk checkpoint of the image tests (assets/golden/input:
# 2 loading cycles, displacement field and contact picture on), with `ratchet snapshot` (OSMesa, no
# display; llvmpipe is bit-exact run to run, so the same build gives the same files).
#
#   scripts/gallery.sh [BUILD_DIR]     (default: build, then build-h3, build-viewer)
#
# Sizes are kept small for the README: about 1 MB for the seven pictures.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-}"
if [[ -z "$build" ]]; then
  for b in "$root/build" "$root/build-h3" "$root/build-viewer"; do
    [[ -f "$b/build.ninja" || -f "$b/Makefile" ]] && build="$b" && break
  done
fi
[[ -n "$build" ]] || { echo "no build directory; configure one: cmake -S $root -B $root/build -G Ninja" >&2; exit 1; }
cmake --build "$build" --target ratchet >/dev/null
input="$root/assets/golden/input"
out="$root/docs/img"
mkdir -p "$out"
# view size
while read -r view size; do
  env -u DISPLAY "$build/headless/ratchet" snapshot "$input" --view "$view" --size "$size" \
    --out "$out/$view.png" --quiet
  echo "wrote docs/img/$view.png ($size, $(stat -c %s "$out/$view.png") bytes)"
done <<'VIEWS'
disks 480x480
contacts 480x480
embedded 480x480
vortex 480x480
loop 640x400
energy 640x400
dashboard 960x600
VIEWS
