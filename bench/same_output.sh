#!/usr/bin/env bash
# Proves a change of structure changed no result: runs every subcommand of two
# gyrocal binaries on the shipped campaign (and on a simulated static run of
# the benchmark plan when --bench is given) and compares what they write,
# byte for byte. Only the provenance lines that differ by nature (time of the
# run, and the command line with its output path) are left out.
#
#   bench/same_output.sh OLD_GYROCAL NEW_GYROCAL [--bench]
#   bench/same_output.sh REV [--bench]   builds REV in a temporary worktree
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

if [ $# -ge 1 ] && [ -x "$1" ]; then
  old="$1"; new="$2"; shift 2
else
  rev="$1"; shift
  git worktree add -q --detach "$tmp/src" "$rev"
  cmake -S "$tmp/src" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release -DGYROCAL_BUILD_BENCH=OFF \
    -DGYROCAL_BUILD_TESTS=OFF >/dev/null
  cmake --build "$tmp/build" -j2 --target gyrocal -- --no-print-directory >/dev/null
  old="$tmp/build/cli/gyrocal"
  new="$root/build/cli/gyrocal"
  trap 'git worktree remove --force "$tmp/src"; rm -rf "$tmp"' EXIT
fi
bench=0
[ "${1:-}" = "--bench" ] && bench=1

plan=testplans/acceptance_campaign.yaml
data=data/campaign/table1_campaign.csv
nominal=data/specs/table1_fog.yaml

# Runs the whole command set with one binary into one folder.
run_all() {
  local g="$1" o="$2"
  mkdir -p "$o"
  # Each command's exit code is part of its output.
  r() { "$@" || echo "exit $?"; }
  {
    r "$g" simulate --spec "$nominal" --plan testplans/rate_table_scale_factor.yaml --out "$o/sim.csv" --seed 7
    r "$g" simulate --spec "$nominal" --plan testplans/six_position.yaml --out "$o/sim_pulses.csv" \
      --seed 3 --output dtheta_deg
    r "$g" fit --plan "$plan" --data "$data" --out "$o/fit.yaml"
    r "$g" fit --plan "$plan" --data "$data" --out "$o/fit.json" --format json --nominal "$nominal" \
      --reference "$nominal"
    r "$g" fit --plan testplans/rate_table_scale_factor.yaml --data "$o/sim.csv" --out "$o/fit_rt.yaml"
    r "$g" plan check --plan "$plan" --spec "$nominal"
    r "$g" plan check --plan "$plan" --spec "$nominal" --format json
    r "$g" allan --data "$data" --station drift --out "$o/allan.csv" --spec-out "$o/allan_spec.yaml"
    r "$g" allan --data "$data" --station drift --out "$o/allan_decade.csv" --taus decade
    r "$g" compensate --spec "$o/fit.yaml" --data "$data" --out "$o/comp.csv" --plan "$plan"
    r "$g" report --spec "$o/fit.yaml" --allan "$o/allan.csv" --out "$o/sheet.html"
    r "$g" export --spec "$nominal" --to kalibr --out "$o/imu.yaml" --update-rate-hz 20
    r "$g" export --spec "$o/fit.yaml" --to matlab --out "$o/gyro.m"
    r "$g" export --spec "$o/fit.yaml" --to json --out "$o/spec.json"
    r "$g" accept --spec "$o/fit.yaml" --limits testplans/limits_table1.yaml --report "$o/accept.md"
    # A triad: simulated over the MEMS acceptance plan, fitted, reported, exported, judged.
    r "$g" simulate --spec data/specs/mems_gyro_nominal.yaml --plan testplans/mems_imu_acceptance.yaml \
      --out "$o/triad.csv" --seed 5
    r "$g" fit --plan testplans/mems_imu_acceptance.yaml --data "$o/triad.csv" --out "$o/triad_fit.yaml"
    r "$g" compensate --spec "$o/triad_fit.yaml" --data "$o/triad.csv" --out "$o/triad_comp.csv" \
      --plan testplans/mems_imu_acceptance.yaml
    r "$g" report --spec "$o/triad_fit.yaml" --out "$o/triad_sheet.html"
    r "$g" export --spec "$o/triad_fit.yaml" --to matlab --out "$o/triad.m"
    r "$g" accept --spec "$o/triad_fit.yaml" --limits testplans/limits_mems_imu.yaml --report "$o/triad_accept.md"
    rm -f "$o/triad.csv"
    # The IMU without a table: both shipped sessions.
    r "$g" fit --plan testplans/imu_free_rotation.yaml --data data/imu/hand_session.csv --out "$o/imu_fit.yaml"
    r "$g" fit --plan testplans/imu_ferraris.yaml --data data/imu/ferraris_session.csv --out "$o/imu_ferraris.yaml"
    r "$g" compensate --spec "$o/imu_fit.yaml" --data data/imu/hand_session.csv --out "$o/imu_comp.csv"
    r "$g" report --spec "$o/imu_fit.yaml" --out "$o/imu_sheet.html"
    r "$g" export --spec "$o/imu_fit.yaml" --to kalibr --update-rate-hz 100 --out "$o/imu_kalibr.yaml"
    if [ "$bench" = 1 ]; then
      r "$g" simulate --spec "$nominal" --plan bench/plans/static_1e7.yaml --out "$o/static.csv" --seed 1
      r "$g" allan --data "$o/static.csv" --out "$o/static_allan.csv" --spec-out "$o/static_spec.yaml"
      r "$g" fit --plan bench/plans/static_1e7.yaml --data "$o/static.csv" --out "$o/static_fit.yaml"
      rm -f "$o/static.csv"
    fi
  } >"$o/stdout.txt" 2>"$o/stderr.txt"
  sed -i -E -e '/time_utc|"command"|^  command:|generated|Generated/d' "$o"/*.yaml "$o"/*.json "$o"/*.md \
    "$o"/*.html "$o"/*.m
}

# Both runs write to the same folder, so paths in the outputs agree.
run_all "$old" "$tmp/run" && mv "$tmp/run" "$tmp/old"
run_all "$new" "$tmp/run" && mv "$tmp/run" "$tmp/new"
if diff -r "$tmp/old" "$tmp/new" >"$tmp/diff.txt"; then
  echo "same output: $(ls "$tmp/new" | wc -l) files byte for byte"; grep -h "^exit\|gyrocal:" "$tmp/new/stdout.txt" "$tmp/new/stderr.txt" | head -20
else
  head -${SAME_OUTPUT_DIFF_LINES:-60} "$tmp/diff.txt"
  echo "OUTPUT DIFFERS" >&2
  exit 1
fi
