#!/usr/bin/env bash
# Janssen's saturation mass of the silo (examples/silo) with hard spheres on enduring contacts
# (in.silo) against LAMMPS GRANULAR Hertz-Mindlin soft spheres (in.silo_granular, E = 1e5, 1e6
# and 1e7 m g/D^2: the rigid limit is reached from 1e6 on) on the same scene, REPLICAS seeds
# each (default 8; SEEDS overrides the list 4928 1001 1002 ...), two runs at a time;
# tools/janssen.py fits each fill sequence and compares the replica means on twice their
# combined standard error. Writes bench/out/janssen.md with the wall time of each model. Not a
# test: about 20 minutes on two cores with the defaults (a hard-sphere silo about 4 minutes, a
# GRANULAR one 5 to 30 s).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
REPLICAS=${REPLICAS:-8}
work="$here/bench/out/janssen"
mkdir -p "$work"
seeds=${SEEDS:-"4928 $(seq 1001 $((1000 + REPLICAS - 1)))"}
export LAMMPS_PREFIX HARDSPHERE_BUILD here work
run_one() {
  local model=$1 seed=$2 input=in.silo extra=()
  case $model in
    granular) input=in.silo_granular ;;                                      # E 1e5, dt 1e-3
    granular_E1e6) input=in.silo_granular extra=(-var E 1e6 -var dt 4e-4) ;;
    granular_E1e7) input=in.silo_granular extra=(-var E 1e7 -var dt 1.6e-4) ;;
  esac
  local start=$(date +%s%N)
  (cd "$work" && "$LAMMPS_PREFIX/bin/lmp" -in "$here/examples/silo/$input" -log none \
    -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" -var seed "$seed" "${extra[@]}" \
    > "${model}_$seed.txt" 2>&1)
  echo "$model $seed $(( ($(date +%s%N) - start) / 1000000 ))" >> "$work/times.txt"
}
export -f run_one
rm -f "$work"/*.txt    # (only this run's replicas in the summary)
for m in granular granular_E1e6 granular_E1e7; do
  for s in $seeds; do echo "$m $s"; done
done | xargs -P 2 -n 2 bash -c 'run_one "$@"' _
for s in $seeds; do echo "hardsphere $s"; done | xargs -P 2 -n 2 bash -c 'run_one "$@"' _
out=$here/bench/out/janssen.md
{
  echo "Silo (examples/silo defaults: radius 3 D, 6 batches of 54 spheres, mu 0.5, wall mu 0.5,"
  echo "rolling and twisting 0.05, floor sinking at 0.002 D per unit time), $REPLICAS replicas each:"
  echo
  echo '```'
  for g in granular granular_E1e6 granular_E1e7; do
    /usr/bin/python3 "$here/tools/janssen.py" --set "$g" "$work"/${g}_[0-9]*.txt \
      --set hardsphere "$work"/hardsphere_*.txt
  done
  echo '```'
  echo
  awk '{ t[$1] += $3; n[$1]++ } END { for (m in t) printf "%s: %.1f s per silo on one core (mean of %d)\n", m, t[m] / n[m] / 1000, n[m] }' \
    "$work/times.txt" | sort
} > "$out"
cat "$out"
