#!/usr/bin/env bash
# The paper's rows at their captions' conditions (docs/reproduction.md, "At the
# captions' conditions"): every paper_* sweep into out/<sweep name>, with the
# branches that compare the two tangential laws on the same late states
# (scripts/branch_sweep.sh) into out/<sweep name>_branches, in the order the
# page needs them. Resumable: run it again and each step skips what is done
# and resumes the rest from its checkpoints. About 41 CPU-hours in all (the
# page's table gives each step's share).
#   scripts/paper_campaign.sh [JOBS]    # JOBS runs at a time (default 2)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
JOBS=${1:-2}
export RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
sweep() { "$RATCHET" sweep "$ROOT/assets/sweeps/$1.json" --out "$ROOT/out/$1" --jobs "$JOBS" --quiet; }
# both_laws SWEEP AT TO [RUNS]: the sweep's runs branched at cycle AT into the
# objective law, run and branch taken to TO.
both_laws() {
  "$ROOT/scripts/branch_sweep.sh" --at "$2" --to "$3" --set contact.tangential=objective --suffix _objective \
    ${4:+--runs "$4"} --jobs "$JOBS" "$ROOT/out/$1" "$ROOT/out/$1_branches"
}
sweep paper_rate_vs_ds
# One pair per delta sigma (three at 0.1) branched at cycle 60; the other
# runs, continued to 160 under the classic law first, branched there.
both_laws paper_rate_vs_ds 60 160 0000,0001,0002,0003,0004,0006,0011
both_laws paper_rate_vs_ds 160 210 0005,0007,0008,0009,0010,0012,0013,0014,0015,0016,0017,0018,0019
sweep paper_vortex_lifetime
both_laws paper_vortex_lifetime 300 500
sweep paper_stiffness_tangent
sweep paper_rate_vs_p0
both_laws paper_rate_vs_p0 100 150 0000,0001,0002,0003,0004,0005,0006,0007,0008,0009   # seeds 1 and 2
sweep paper_rate_vs_mu
both_laws paper_rate_vs_mu 100 150 0000,0001,0002,0003,0004,0005,0006,0007,0008,0009   # seeds 1 and 2
sweep paper_rate_vs_mu_ds03
both_laws paper_rate_vs_mu_ds03 100 150 0000,0001,0002,0003,0004,0005,0006,0007,0008,0009
sweep paper_rate_vs_kt
both_laws paper_rate_vs_kt 100 150 0000,0004,0008   # seed 1 at k_t/k_n = 0.0136, 0.136, 1
sweep paper_resilient_vs_ds
sweep paper_resilient_vs_ds_r
sweep paper_resilient_vs_n
sweep paper_stiffness_small_ds
# The limit loop at N = 1000 (Figs. 1, 8), classic law.
for r in "$ROOT"/out/paper_vortex_lifetime/runs/*/; do
  n=$(tail -n 1 "$r/cycles.csv" | cut -d, -f1)
  if [ "$n" -lt 1000 ]; then "$RATCHET" resume "$r" --cycles $((1000 - n)) --quiet; fi
done
