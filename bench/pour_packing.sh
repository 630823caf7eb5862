#!/usr/bin/env bash
# The packing fraction of a settled pour (bench/in.pour_rest, 1000 spheres in a 13 x 13 box by
# default) with hard spheres on enduring contacts against LAMMPS GRANULAR Hertz-Mindlin soft
# spheres (bench/in.pour_rest_granular, E = 1e6 and 1e7 m g/D^2) on the same scene, SEEDS
# replicas each (default "4928 1001 1002": the lattice's random velocities), two runs at a time:
# tools/packing.py over the middle of each bed (from a fifth of its height to a fifth below its
# top), the replica means compared on twice their combined standard error and against the
# issue's 0.01. SIZE: "n layers side settle" (default "10 10 13 4000"). Writes
# bench/out/pour_packing.md with the wall times. Not a test: about 40 minutes on two cores.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
read -r n layers side settle <<< "${SIZE:-10 10 13 4000}"
seeds=${SEEDS:-"4928 1001 1002"}
work="$here/bench/out/pour_packing"
mkdir -p "$work"
cd "$work"
rm -f ./*.dump ./*.txt
export LAMMPS_PREFIX HARDSPHERE_BUILD here n layers side settle
run_one() {    # model, seed
  local model=$1 seed=$2 deck=in.pour_rest_granular extra start
  case $model in
    hardsphere) deck=in.pour_rest extra=(-var rest 0 -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so") ;;
    granular_E1e6) extra=(-var E 1e6 -var dt 4e-4) ;;
    granular_E1e7) extra=(-var E 1e7 -var dt 1.6e-4) ;;
  esac
  start=$(date +%s%N)
  "$LAMMPS_PREFIX/bin/lmp" -in "$here/bench/$deck" -log none -var n "$n" -var layers "$layers" \
    -var side "$side" -var settle "$settle" -var seed "$seed" -var out "${model}_$seed.dump" \
    "${extra[@]}" > "${model}_$seed.txt" 2>&1
  echo "$model $seed $(( ($(date +%s%N) - start) / 1000000 ))" >> times.txt
}
export -f run_one
for m in hardsphere granular_E1e6 granular_E1e7; do
  for s in $seeds; do echo "$m $s"; done
done | xargs -P 2 -n 2 bash -c 'run_one "$@"' _
out=$here/bench/out/pour_packing.md
{
  echo "Pour of $n x $n x $layers spheres into a $side x $side box (bench/in.pour_rest), settled for $settle steps of 0.02:"
  echo
  echo '```'
  for g in granular_E1e6 granular_E1e7; do
    /usr/bin/python3 "$here/tools/packing.py" --bulk 0.2 --within 0.01 --box 0 "$side" 0 "$side" \
      --set hardsphere hardsphere_[0-9]*.dump --set "$g" "${g}"_[0-9]*.dump
  done
  echo '```'
  echo
  awk '{ t[$1] += $3; k[$1]++ } END { for (m in t) printf "%s: %.1f s per pour on one core (mean of %d)\n", m, t[m] / k[m] / 1000, k[m] }' \
    times.txt | sort
} > "$out"
cat "$out"
