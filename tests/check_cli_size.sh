#!/usr/bin/env bash
# The program's subcommands parse options, call the library and print: each
# cli/cmd_*.cpp stays under 90 lines, so judgement lands in the library,
# where every path (CLI, library, bindings) gets it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
status=0
for f in "$root"/cli/cmd_*.cpp; do
  n=$(wc -l < "$f")
  if [ "$n" -ge 90 ]; then
    echo "${f#$root/}: $n lines (at most 89): move its judgement into the library" >&2
    status=1
  fi
done
exit $status
