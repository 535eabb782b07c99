#!/usr/bin/env bash
# Every relative link of README.md and docs/*.md reaches a file of the
# repository (a reader who follows one never lands on nothing).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
status=0
for page in "$root"/README.md "$root"/docs/*.md; do
  dir="$(dirname "$page")"
  # [text](target): targets that are not web addresses or in-page anchors.
  while IFS= read -r target; do
    path="${target%%#*}"
    [ -z "$path" ] && continue
    if [ ! -e "$dir/$path" ]; then
      echo "${page#$root/}: link to '$target' reaches no file" >&2
      status=1
    fi
  done < <(grep -o '\](\([^)]*\))' "$page" | sed 's/^](//; s/)$//' | grep -v '^[a-z]*://' || true)
done
exit $status
