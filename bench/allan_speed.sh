#!/usr/bin/env bash
# End-to-end speed of `gyrocal allan` (read, octave Allan deviation with
# confidence, noise-term fit, write) on a 10-million-row rate CSV
# (time_s,rate_deg_h, 276 MB), against pandas.read_csv followed by
# allantools.oadev(taus="octave") on the same file (bench/allan_baseline.py)
# when a python3 has pandas.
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
# The baseline: the first python3 with pandas (allantools is called where it
# is installed; bench/allan_baseline.py says which ran).
py=""
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c "import pandas" 2> /dev/null; then py="$candidate"; break; fi
done
if [ -n "$py" ]; then
  for i in 1 2 3; do
    /usr/bin/time -f "baseline: %e s wall" "$py" "$root/bench/allan_baseline.py" "$tmp/rate.csv"
  done
else
  echo "(no python3 with pandas: baseline not run; apt-get install python3-pandas)"
fi
