#!/usr/bin/env bash
# `gyrocal allan` on a 10-million-row rate CSV (octave taus), this build
# against an earlier one, alternating runs so that the machine's drift
# falls on both alike; prints each run and the medians.
#   bench/allan_vs_build.sh REV [build-dir] [runs=9]
# REV (a commit, e.g. a7b8232) is built in a temporary worktree (Release,
# the gyrocal target only).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
rev="${1:?usage: bench/allan_vs_build.sh REV [build-dir] [runs]}"
build="${2:-$root/build}"
runs="${3:-9}"
tmp="$(mktemp -d)"
trap 'git -C "$root" worktree remove --force "$tmp/wt" 2>/dev/null || true; rm -rf "$tmp"' EXIT
git -C "$root" worktree add --detach "$tmp/wt" "$rev" > /dev/null
cmake -S "$tmp/wt" -B "$tmp/wt/build" -DCMAKE_BUILD_TYPE=Release -DGYROCAL_BUILD_BENCH=OFF > /dev/null
cmake --build "$tmp/wt/build" -j2 --target gyrocal > /dev/null
"$build/cli/gyrocal" simulate --spec "$root/data/specs/table1_fog.yaml" \
  --plan "$root/bench/plans/static_1e7.yaml" --out "$tmp/sim.csv" --seed 1 2> /dev/null
grep -v '^#' "$tmp/sim.csv" | cut -d, -f1,3 > "$tmp/rate.csv"
rm "$tmp/sim.csv"
cat "$tmp/rate.csv" > /dev/null  # the page cache warm for both
run() { /usr/bin/time -f "%e" "$1" allan --data "$tmp/rate.csv" --out "$tmp/adev.csv" 2>&1 > /dev/null | tail -1; }
run "$build/cli/gyrocal" > /dev/null; run "$tmp/wt/build/cli/gyrocal" > /dev/null  # one warm-up each
now=(); then=()
for i in $(seq 1 "$runs"); do
  now+=("$(run "$build/cli/gyrocal")")
  then+=("$(run "$tmp/wt/build/cli/gyrocal")")
  echo "run $i: this build ${now[-1]} s, $rev ${then[-1]} s"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "median: this build $(median "${now[@]}") s, $rev $(median "${then[@]}") s"
