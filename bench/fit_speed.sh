#!/usr/bin/env bash
# End-to-end fit speed and memory on a 10-million-row campaign at 1 kHz:
# read, segment, solve, covariance, write. Run after a Release build:
#   bench/fit_speed.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$build/cli/gyrocal" simulate --spec "$root/data/specs/table1_fog.yaml" \
  --plan "$root/bench/plans/campaign_1khz.yaml" --out "$tmp/campaign.csv" --seed 1
echo "data: $(wc -l < "$tmp/campaign.csv") lines, $(du -m "$tmp/campaign.csv" | cut -f1) MB"
cat "$tmp/campaign.csv" > /dev/null  # warm the page cache, as for any repeated run
/usr/bin/time -f "fit: %e s wall, %M kB peak resident" \
  "$build/cli/gyrocal" fit --plan "$root/bench/plans/campaign_1khz.yaml" --data "$tmp/campaign.csv" \
  --out "$tmp/spec.yaml" > /dev/null
