#!/usr/bin/env bash
# Benchmark: the viewer's frame rate with 4000 disks and the engine running
# flat out ("unlimited"), in a 1280x800 window under xvfb-run on llvmpipe
# (target: 30 frames/s or more). Each repeat is the viewer's scripted mode:
#
#   xvfb-run -a -s "-screen 0 1280x800x24" BUILD/viewer/app/ratchet-viewer STATE --run \
#       --frames FRAMES --width 1280 --height 800 --report-fps
#
# which prints the median frame time of the FRAMES frames drawn after the
# first snapshot, and its parts (UI and scene submission, ImGui draw, swap).
# The median over the repeats is printed last.
#
#   bench/viewer_fps.sh [BUILD_DIR] [REPEATS] [FRAMES]     (default: build, 3, 300)
#   VIEWER_ARGS="--paused" bench/viewer_fps.sh ...         extra viewer options
#
# The state is bench/n4000_state.sh's (made once, cached).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-}"
repeats="${2:-3}"
frames="${3:-300}"
if [[ -z "$build" ]]; then
  for b in "$root/build" "$root/build-h3" "$root/build-viewer"; do
    [[ -f "$b/build.ninja" || -f "$b/Makefile" ]] && build="$b" && break
  done
fi
[[ -n "$build" ]] || { echo "no build directory" >&2; exit 1; }
build="$(cd "$build" && pwd)"
command -v xvfb-run >/dev/null || { echo "xvfb-run is missing: apt-get install xvfb xauth" >&2; exit 1; }
state="$("$root/bench/n4000_state.sh" "$build")"
cmake --build "$build" --target ratchet-viewer >/dev/null
echo "state: $state ($(uptime | sed 's/.*load average/load average/'))"
ms=()
for ((k = 1; k <= repeats; k++)); do
  # shellcheck disable=SC2086
  out="$(xvfb-run -a -s "-screen 0 1280x800x24" "$build/viewer/app/ratchet-viewer" "$state" --run \
          --frames "$frames" --width 1280 --height 800 --report-fps ${VIEWER_ARGS:-})"
  line="$(grep 'median frame' <<<"$out")"
  echo "repeat $k: ${line#ratchet-viewer: }"
  echo "          $(grep 'CPU per frame' <<<"$out" | sed 's/^ratchet-viewer: //')"
  ms+=("$(sed -E 's/.*median frame ([0-9.]+) ms.*/\1/' <<<"$line")")
done
med="$(printf '%s\n' "${ms[@]}" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')"
awk -v m="$med" -v n="$repeats" 'BEGIN {printf "MEDIAN of %d repeats: %.1f ms per frame, %.1f frames/s\n", n, m, 1000 / m}'
