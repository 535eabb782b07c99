#!/usr/bin/env bash
# End-to-end speed of `gyrocal allan` (read, octave Allan deviation with
# confidence, noise-term fit, write) on a 10-million-row rate CSV
# (time_s,rate_deg_h, 276 MB), against pandas.read_csv followed by
# allantools.oadev(taus="octave") on the same file when python3 has both.
# Run after a Release build:
#   bench/allan_speed.sh [build-dir] [runs=5]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
runs="${2:-5}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$build/cli/gyrocal" simulate --spec "$root/data/specs/table1_fog.yaml" \
  --plan "$root/bench/plans/static_1e7.yaml" --out "$tmp/sim.csv" --seed 1
# Keep time and rate only (the simulator also writes station and temp_C).
grep -v '^#' "$tmp/sim.csv" | cut -d, -f1,3 > "$tmp/rate.csv"
rm "$tmp/sim.csv"
echo "data: $(($(wc -l < "$tmp/rate.csv") - 1)) rows, $(du -m "$tmp/rate.csv" | cut -f1) MB"
cat "$tmp/rate.csv" > /dev/null  # warm the page cache, as for any repeated run
for i in $(seq 1 "$runs"); do
  /usr/bin/time -f "gyrocal allan: %e s wall, %M kB peak resident" \
    "$build/cli/gyrocal" allan --data "$tmp/rate.csv" --out "$tmp/adev.csv" > /dev/null 2> "$tmp/err" || cat "$tmp/err"
  tail -1 "$tmp/err"
done
if python3 -c "import pandas, allantools" 2> /dev/null; then
  for i in 1 2 3; do
    /usr/bin/time -f "pandas.read_csv + allantools.oadev: %e s wall" python3 -c "
import sys, pandas, allantools
df = pandas.read_csv(sys.argv[1])
rate = 1.0 / (df['time_s'].iloc[1] - df['time_s'].iloc[0])
allantools.oadev(df['rate_deg_h'].to_numpy(), rate=rate, data_type='freq', taus='octave')
" "$tmp/rate.csv"
  done
else
  echo "(no pandas and allantools in python3: baseline not run)"
fi
