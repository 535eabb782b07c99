#!/usr/bin/env bash
# Honesty, efficiency and the term test of the fit over 100 seeds each
# (results in docs/validation.md, "Honest sigmas"). Usage: bench/fit_honesty.sh [BUILD]
set -euo pipefail
build="${1:-build}"
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$build/bench/gyrocal_fit_honesty"
for noise in white markov flicker; do
  for nominal in 1 0; do "$bin" 100 "$noise" "$nominal"; echo; done
done
# The term test: a gyro without optional terms (false alarms), then one with
# them at two sizes (power, beside each term's true z).
"$bin" 100 white 1 "$src/testplans/acceptance_campaign.yaml" "$src/data/specs/table1_fog.yaml"
for scale in 0.01 0.02; do
  echo "optional terms of all_terms_fog.yaml times $scale:"
  "$bin" 100 white 1 "$src/testplans/acceptance_campaign.yaml" "$src/data/specs/all_terms_fog.yaml" "$scale"
done
