#!/usr/bin/env bash
# The main job: builds everything, then opens the viewer on the default scene
# when a display is available; otherwise runs the scene headless, renders its
# dashboard to PNG and says where the results are.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SCENE=${1:-ratcheting}
"$ROOT/scripts/setup.sh"
cd "$ROOT"
if [ -n "${DISPLAY:-}" ] && [ -x build/viewer/app/ratchet-viewer ]; then
  echo "opening the viewer on '$SCENE' (close the window to stop)"
  exec build/viewer/app/ratchet-viewer "$SCENE"
fi
echo "no display: running '$SCENE' headless"
build/headless/ratchet run "$SCENE" --out "out/$SCENE" --force
build/headless/ratchet snapshot "out/$SCENE" --view dashboard --out "out/$SCENE/dashboard.png" --quiet
echo "results: out/$SCENE/ (cycles.csv, series.csv, summary.json, checkpoint.bin, dashboard.png)"
