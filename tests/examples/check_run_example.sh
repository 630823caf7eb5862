#!/usr/bin/env bash
# tools/run-example.sh as a user meets it: --help prints the usage (and builds nothing), an
# unknown example is an error naming the examples, and --out DIR runs an example deck in DIR
# (its log there, nothing new in the checkout). Usage: check_run_example.sh <source dir>
set -uo pipefail
src=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
out=$(bash "$src/tools/run-example.sh" --help 2>&1); rc=$?
if [ $rc -ne 0 ] || ! grep -q "^Usage: bash tools/run-example.sh" <<< "$out" ||
   ! grep -q -- "--out DIR" <<< "$out"; then
  echo "FAIL: --help -> status $rc: $out"; fails=$((fails + 1))
fi
out=$(bash "$src/tools/run-example.sh" nosuchexample 2>&1); rc=$?
if [ $rc -ne 2 ] || ! grep -q "no example 'nosuchexample'" <<< "$out"; then
  echo "FAIL: an unknown example -> status $rc: $out"; fails=$((fails + 1))
fi
before=$(cd "$src" && git status --porcelain --ignored examples/vibrated_ball 2> /dev/null)
out=$(bash "$src/tools/run-example.sh" --out "$work/vb" vibrated_ball 2>&1); rc=$?
after=$(cd "$src" && git status --porcelain --ignored examples/vibrated_ball 2> /dev/null)
if [ $rc -ne 0 ] || [ ! -s "$work/vb/log.vibrated_ball" ] || [ "$before" != "$after" ]; then
  echo "FAIL: --out -> status $rc, log: $(ls "$work/vb" 2>&1), checkout before/after:" \
    "'$before' '$after'"; echo "$out" | tail -5; fails=$((fails + 1))
fi
[ $fails -eq 0 ] || exit 1
echo "run-example.sh: --help, unknown example and --out work"
