#!/usr/bin/env bash
# Runs the pandas example of docs/outputs.md ("Reading them") on a fresh
# two-cycle run: the documented columns and keys must be there and read as
# the page says. Exit 77 (ctest SKIP) only when pandas is missing.
#   usage: outputs_example.sh RATCHET_EXECUTABLE SOURCE_DIR WORK_DIR
set -euo pipefail
RATCHET=$1; SRC=$2; WORK=$3
PY=${PYTHON:-/usr/bin/python3}
"$PY" -c 'import pandas' 2> /dev/null || { echo "SKIP: python3-pandas is not installed"; exit 77; }
rm -rf "$WORK"; mkdir -p "$WORK"
"$RATCHET" run n400 --cycles 2 --set loading.t0=2000 --out "$WORK/run" --quiet
# The first ```python block after the outputs-example marker.
awk '/<!-- outputs-example/ {m = 1; next} m && /^```python/ {p = 1; next} p && /^```/ {exit} p {print}' \
  "$SRC/docs/outputs.md" > "$WORK/example.py"
[ -s "$WORK/example.py" ] || { echo "FAIL: no example found in docs/outputs.md"; exit 1; }
"$PY" "$WORK/example.py" "$WORK/run"
