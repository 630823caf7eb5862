#!/usr/bin/env bash
# Run a heap deck (examples/heap) with the built plugin, measure its angle of repose with
# tools/repose.py, and check the HEAP: and REPOSE: lines with an awk program.
# Usage: check_heap.sh <lmp> <plugin.so> <project dir> <input> <awk program> [lmp args...]
set -euo pipefail
lmp=$1 plugin=$2 root=$3 input=$4 check=$5
shift 5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$root/examples/heap/$input" "$work"/
cd "$work"
"$lmp" -in "$input" -log none -var hsplugin "$plugin" -var out heap.dump "$@" > out.txt 2>&1 ||
  { cat out.txt; exit 1; }
/usr/bin/python3 "$root/tools/repose.py" heap.dump >> out.txt || { cat out.txt; exit 1; }
grep -E "^(HEAP|REPOSE):|^WARNING" out.txt || true
awk "$check" out.txt
