#!/usr/bin/env bash
# gyrocal import speed and memory on a 10-million-row controller log (';',
# ms, a table counting the other way, ramps and stops, no station column):
# scan, segment, then stream the canonical CSV out. Run after a Release
# build (benchmarks are on by default):
#   bench/import_speed.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
plan="$root/bench/plans/import_10m.yaml"
"$build/bench/gyrocal_make_controller_log" "$plan" "$tmp/controller.csv"
mb=$(du -m "$tmp/controller.csv" | cut -f1)
echo "log: $(wc -l < "$tmp/controller.csv") lines, $mb MB"
sync  # the log on disk, as a lab's log is before it is imported
cat "$tmp/controller.csv" > /dev/null  # warm the page cache, as for any repeated run
# Three runs, each to a new output removed after it: the first pays for the
# fresh memory its 480 MB of page cache takes (slow to hand out on virtual
# machines), the next reuse what the one before freed.
for run in 1 2 3; do
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$build/cli/gyrocal" import --plan "$plan" --in "$tmp/controller.csv" \
    --out "$tmp/canonical.csv" \
    --columns "time_ms=Timestamp [ms],rate_deg_s=Gyro Z [deg/s],table_rate_deg_s=-Table Rate [deg/s],temp_C=Temp [degC]" \
    > /dev/null 2>&1
  rm "$tmp/canonical.csv"
  read -r wall_s peak_kb < "$tmp/time"
  echo "import run $run: $wall_s s wall, $peak_kb kB peak resident, $(awk -v m="$mb" -v s="$wall_s" 'BEGIN{printf "%.0f", m/s}') MB/s of log"
done
