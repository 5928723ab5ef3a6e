#!/usr/bin/env bash
# The solid fraction and coordination each preparation reaches
# (docs/model.md#preparation): `ratchet prepare` of fresh samples of N disks
# (default 1000) for each friction during the compression (prep.mu), seed
# and confining stress, then a markdown table of the means and ranges.
#
#   scripts/prep_table.sh [BUILD_DIR]     (env: N, SEEDS, MUS, P0S, SETS: extra --set options)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$ROOT/build}
N=${N:-1000}
SEEDS=${SEEDS:-"1 2 3"}
MUS=${MUS:-"0 0.02 0.05 0.1 0.2 0.5 1"}
P0S=${P0S:-"6e-4"}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
echo "p0,prep_mu,seed,phi,phi_net,z,z_nr,rattler_fraction,overlap_mean" > "$TMP/rows.csv"
for p0 in $P0S; do
  for mu in $MUS; do
    for seed in $SEEDS; do
      line=$("$BUILD/headless/ratchet" prepare n400 --set particles.packing= --set particles.count="$N" \
        --set particles.seed="$seed" --set loading.p0="$p0" --set prep.mu="$mu" ${SETS:-} \
        --out "$TMP/p.xyr" --quiet 2>/dev/null)
      eval "$line"  # phi=... phi_net=... z=... z_nr=... rattler_fraction=... overlap_mean=... prep_mu=...
      echo "$p0,$mu,$seed,$phi,$phi_net,$z,$z_nr,$rattler_fraction,$overlap_mean" >> "$TMP/rows.csv"
    done
  done
done
/usr/bin/python3 - "$TMP/rows.csv" "$N" <<'PY'
import csv, sys, collections
rows = list(csv.DictReader(open(sys.argv[1])))
g = collections.OrderedDict()
for r in rows:
    g.setdefault((r["p0"], r["prep_mu"]), []).append(r)
print(f"| P0 / k_n | prep.mu | samples | Φ | Φ, overlaps once | z | z without rattlers | rattlers | mean overlap / R̄ |")
print("|---|---|---|---|---|---|---|---|---|")
for (p0, mu), rs in g.items():
    def col(k, f="{:.4f}"):
        v = [float(r[k]) for r in rs]
        m = sum(v) / len(v)
        return f.format(m) + (f" ({f.format(min(v))}–{f.format(max(v))})" if len(v) > 1 else "")
    print(f"| {p0} | {mu} | {len(rs)} | {col('phi')} | {col('phi_net')} | {col('z', '{:.3f}')} | {col('z_nr', '{:.3f}')} | "
          f"{col('rattler_fraction', '{:.3f}')} | {col('overlap_mean', '{:.4f}')} |")
print(f"\n{len(rows)} samples of {sys.argv[2]} disks.")
PY
