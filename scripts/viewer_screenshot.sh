#!/usr/bin/env bash
# The README's picture of the desktop viewer, docs/img/viewer.png: the viewer's
# scripted mode under a virtual X display, on the image tests' 150-disk
# checkpoint (assets/golden/input), running, 1280x800.
#
#   scripts/viewer_screenshot.sh [BUILD_DIR] [OUT.png]   (default: build, docs/img/viewer.png)
#
# It runs:
#   xvfb-run -a -s "-screen 0 1280x800x24" BUILD/viewer/app/ratchet-viewer assets/golden/input \
#       --run --frames 120 --width 1280 --height 800 --screenshot OUT.png
# Scripted mode parks ImGui's mouse off-screen, so the Xvfb pointer (mid-screen)
# raises no hover tooltip (docs/building.md §5). The engine runs while the frames
# are drawn, so time, step and steps/s in the status bar differ between runs.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-}"
out="${2:-$root/docs/img/viewer.png}"
if [[ -z "$build" ]]; then
  for b in "$root/build" "$root/build-h3" "$root/build-viewer"; do
    [[ -f "$b/build.ninja" || -f "$b/Makefile" ]] && build="$b" && break
  done
fi
[[ -n "$build" ]] || { echo "no build directory; configure one: cmake -S $root -B $root/build -G Ninja" >&2; exit 1; }
command -v xvfb-run >/dev/null || { echo "xvfb-run is missing: apt-get install xvfb xauth" >&2; exit 1; }
cmake --build "$build" --target ratchet-viewer >/dev/null
build="$(cd "$build" && pwd)"
mkdir -p "$(dirname "$out")"
out="$(cd "$(dirname "$out")" && pwd)/$(basename "$out")"
cd "$root"  # the status bar names the input as given: a relative path
xvfb-run -a -s "-screen 0 1280x800x24" "$build/viewer/app/ratchet-viewer" assets/golden/input \
  --run --frames "${FRAMES:-120}" --width 1280 --height 800 --screenshot "$out"
echo "wrote $out ($(stat -c %s "$out") bytes)"
