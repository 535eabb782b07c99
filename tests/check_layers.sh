#!/usr/bin/env bash
# The include graph has no upward arrows: each library folder includes only
# itself and the layers below it,
#   calib <- io <- estimators <- report <- cli, python
# and fleet (the registry) over io and estimators, under cli; with estimators resting on calib alone (a fit in memory needs no file
# format). Reads the #include "folder/..." lines of every source.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
declare -A allowed=(
  [calib]="calib"
  [io]="calib io"
  [estimators]="calib estimators gyrocal"
  [report]="calib io estimators report gyrocal"
  [fleet]="calib io estimators fleet gyrocal"
  [cli]="calib io estimators report fleet cli gyrocal"
  [python]="calib io estimators report"
)
bad=0
for folder in "${!allowed[@]}"; do
  while IFS=: read -r file line text; do
    dep=$(sed -E 's/.*#include "([a-z_]+)\/.*/\1/' <<<"$text")
    if ! grep -qw "$dep" <<<"${allowed[$folder]}"; then
      echo "$file:$line: $folder includes $dep/ (allowed: ${allowed[$folder]})"
      bad=1
    fi
  done < <(grep -Hn '^#include "[a-z_]*/' "$folder"/*.h "$folder"/*.cpp 2>/dev/null || true)
done
[ "$bad" = 0 ] && echo "layers: no upward includes"
exit "$bad"
