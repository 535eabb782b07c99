#!/usr/bin/env bash
# The include graph has no upward arrows: each library folder includes only
# itself and the layers below it,
#   calib <- io <- estimators <- report <- cli, python
# fleet (the registry) over io and estimators, under cli, and pipeline (a
# calibration run from files) over io and estimators, under cli and python; with estimators resting on calib alone (a fit in memory needs no file
# format). Reads the #include "folder/..." lines of every source (one awk
# pass: a process per line was minutes on a loaded machine).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
allowed='
calib=calib
io=calib io
estimators=calib estimators gyrocal
report=calib io estimators report gyrocal
fleet=calib io estimators fleet gyrocal
pipeline=calib io estimators pipeline gyrocal
cli=calib io estimators report fleet pipeline cli gyrocal
python=calib io estimators report pipeline
'
files=()
for folder in calib io estimators report fleet pipeline cli python; do
  for f in "$folder"/*.h "$folder"/*.cpp; do [ -e "$f" ] && files+=("$f"); done
done
awk -v allowed="$allowed" '
  BEGIN {
    n = split(allowed, lines, "\n")
    for (i = 1; i <= n; i++) if (split(lines[i], kv, "=") == 2) ok[kv[1]] = " " kv[2] " "
  }
  /^#include "[a-z_]+\// {
    folder = FILENAME; sub(/\/.*/, "", folder)
    dep = $0; sub(/^#include "/, "", dep); sub(/\/.*/, "", dep)
    if (index(ok[folder], " " dep " ") == 0) {
      printf "%s:%d: %s includes %s/ (allowed:%s)\n", FILENAME, FNR, folder, dep, ok[folder]
      bad = 1
    }
  }
  END { if (!bad) print "layers: no upward includes"; exit bad }
' "${files[@]}"
