#!/usr/bin/env bash
# Benchmark: `ratchet snapshot` of a 4000-disk state at 1024x1024, PNG
# encoding included (target: under 1 s). Each view is run REPEATS times; the
# command's own figure (render = OSMesa context + GL + ImGui, then PNG) and the
# whole process's wall time (start, checkpoint load, render, PNG) are
# printed per repeat, then their medians.
#
#   bench/snapshot_4000.sh [BUILD_DIR] [REPEATS]     (default: build, 5)
#
# The state is bench/n4000_state.sh's (made once, cached).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-}"
repeats="${2:-5}"
if [[ -z "$build" ]]; then
  for b in "$root/build" "$root/build-h3" "$root/build-viewer"; do
    [[ -f "$b/build.ninja" || -f "$b/Makefile" ]] && build="$b" && break
  done
fi
[[ -n "$build" ]] || { echo "no build directory" >&2; exit 1; }
build="$(cd "$build" && pwd)"
state="$("$root/bench/n4000_state.sh" "$build")"
cmake --build "$build" --target ratchet >/dev/null
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
echo "state: $state ($(uptime | sed 's/.*load average/load average/'))"
for view in ${VIEWS:-disks contacts dashboard}; do
  : > "$tmp/cmd" ; : > "$tmp/wall"; : > "$tmp/render"; : > "$tmp/png"
  for ((k = 1; k <= repeats; k++)); do
    t0=$(date +%s.%N)
    line="$(env -u DISPLAY "$build/headless/ratchet" snapshot "$state" --view "$view" --size 1024x1024 \
            --out "$tmp/$view.png" 2>&1 | grep '^wrote')"
    t1=$(date +%s.%N)
    wall=$(awk "BEGIN {print $t1 - $t0}")
    # "... 0.412 s = render 0.201 s + PNG 0.211 s, on llvmpipe ..."
    cmd=$(sed -E 's/.* ([0-9.]+) s = render.*/\1/' <<<"$line")
    render=$(sed -E 's/.*render ([0-9.]+) s.*/\1/' <<<"$line")
    png=$(sed -E 's/.*PNG ([0-9.]+) s.*/\1/' <<<"$line")
    echo "$cmd" >> "$tmp/cmd"; echo "$wall" >> "$tmp/wall"; echo "$render" >> "$tmp/render"; echo "$png" >> "$tmp/png"
    printf '%-9s repeat %d: render+PNG %.3f s (render %.3f s, PNG %.3f s), process %.3f s\n' "$view" "$k" "$cmd" "$render" "$png" "$wall"
  done
  printf '%-9s MEDIAN of %d: render+PNG %.3f s (render %.3f s, PNG %.3f s), process %.3f s, PNG %d bytes\n' "$view" "$repeats" \
    "$(median < "$tmp/cmd")" "$(median < "$tmp/render")" "$(median < "$tmp/png")" "$(median < "$tmp/wall")" \
    "$(stat -c %s "$tmp/$view.png")"
done
