#!/usr/bin/env bash
# The angle of repose of a heap poured onto a rough floor (examples/heap) with hard spheres on
# enduring contacts (in.heap, contact_iter 100) against LAMMPS GRANULAR Hertz-Mindlin soft
# spheres (in.heap_granular, E = 1e6 and 1e7 m g/D^2), REPLICAS seeds each (default 4; SEEDS
# overrides the list 4928 1001 1002 ...), two runs at a time; tools/repose.py measures each heap
# and compares the replica means (twice their combined standard error, and the issue's 2
# degrees). Run time against error: the first seed also with contact_iter 1000 (the default).
# Writes bench/out/heap.md with the wall time of each model. Not a test (about 1.5 hours on two
# cores). NFEED overrides the batches.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
REPLICAS=${REPLICAS:-4}
NFEED=${NFEED:-40}
work="$here/bench/out/heap"
mkdir -p "$work"
seeds=${SEEDS:-"4928 $(seq 1001 $((1000 + REPLICAS - 1)))"}
export LAMMPS_PREFIX HARDSPHERE_BUILD here work NFEED
run_one() {
  local model=$1 seed=$2 input=in.heap extra=()
  case $model in
    hardsphere) extra=(-var citer 100) ;;
    hardsphere_iter1000) extra=(-var citer 1000) ;;
    granular_E1e6) input=in.heap_granular extra=(-var E 1e6 -var dt 4e-4) ;;
    granular_E1e7) input=in.heap_granular extra=(-var E 1e7 -var dt 1.6e-4) ;;
  esac
  local start=$(date +%s%N)
  (cd "$work" && "$LAMMPS_PREFIX/bin/lmp" -in "$here/examples/heap/$input" -log none \
    -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" -var seed "$seed" -var nfeed "$NFEED" \
    -var out "${model}_$seed.dump" "${extra[@]}" > "${model}_$seed.txt" 2>&1)
  echo "$model $seed $(( ($(date +%s%N) - start) / 1000000 ))" >> "$work/times.txt"
}
export -f run_one
rm -f "$work"/*.txt "$work"/*.dump    # (only this run's replicas in the summary)
{
  echo "hardsphere_iter1000 ${seeds%% *}"    # (run time against error: one seed at the default)
  for m in hardsphere granular_E1e6 granular_E1e7; do
    for s in $seeds; do echo "$m $s"; done
  done
} | xargs -P 2 -n 2 bash -c 'run_one "$@"' _
out=$here/bench/out/heap.md
{
  echo "Heap (examples/heap defaults, $NFEED batches of 10: mu 0.5, rolling and twisting 0.1;"
  echo "floor mu 0.8, rolling and twisting 0.5), $REPLICAS replicas each:"
  echo
  echo '```'
  for g in granular_E1e6 granular_E1e7; do
    /usr/bin/python3 "$here/tools/repose.py" --within 2 \
      --set hardsphere "$work"/hardsphere_[0-9]*.dump --set "$g" "$work"/${g}_[0-9]*.dump
  done
  /usr/bin/python3 "$here/tools/repose.py" --set "hardsphere, contact_iter 100" \
    "$work"/hardsphere_${seeds%% *}.dump --set "hardsphere, contact_iter 1000" \
    "$work"/hardsphere_iter1000_*.dump
  echo '```'
  echo
  awk '{ t[$1] += $3; n[$1]++ } END { for (m in t) printf "%s: %.1f s per heap on one core (mean of %d)\n", m, t[m] / n[m] / 1000, n[m] }' \
    "$work/times.txt" | sort
} > "$out"
cat "$out"
