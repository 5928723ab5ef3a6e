#!/usr/bin/env bash
# The paper's rows at their captions' conditions (docs/reproduction.md, "At the
# captions' conditions"): every paper_* sweep, in the order the page needs
# them, into out/<sweep name>. Resumable: run it again and each sweep skips
# its finished runs and resumes the others from their checkpoints. About 45
# CPU-hours in all (the page's table gives each sweep's share).
#   scripts/paper_campaign.sh [JOBS]    # JOBS runs at a time (default 2)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
JOBS=${1:-2}
RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
for s in paper_rate_vs_ds paper_vortex_lifetime paper_stiffness_small_ds paper_rate_vs_p0 paper_rate_vs_mu \
         paper_rate_vs_kt paper_resilient_vs_ds paper_resilient_vs_n; do
  "$RATCHET" sweep "$ROOT/assets/sweeps/$s.json" --out "$ROOT/out/$s" --jobs "$JOBS" --quiet
done
