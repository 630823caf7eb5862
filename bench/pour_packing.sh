#!/usr/bin/env bash
# The packing fraction of a settled pour (bench/in.pour_rest, 1000 spheres in a 13 x 13 box by
# default) with hard spheres on enduring contacts against LAMMPS GRANULAR Hertz-Mindlin soft
# spheres (bench/in.pour_rest_granular, E = 1e6 and 1e7 m g/D^2) on the same scene:
# tools/packing.py over the middle of each bed (from a fifth of its height to a fifth below its
# top), compared against the issue's 0.01. SIZE: "n layers side settle" (default "10 10 13
# 4000"). Writes bench/out/pour_packing.md with the wall times. Not a test: about 15 minutes.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
read -r n layers side settle <<< "${SIZE:-10 10 13 4000}"
work="$here/bench/out/pour_packing"
mkdir -p "$work"
cd "$work"
rm -f ./*.dump ./*.txt
common=(-log none -var n "$n" -var layers "$layers" -var side "$side" -var settle "$settle")
run() {    # name, deck, extra args
  local name=$1 deck=$2 start
  shift 2
  start=$(date +%s%N)
  "$LAMMPS_PREFIX/bin/lmp" -in "$here/bench/$deck" "${common[@]}" -var out "$name.dump" "$@" \
    > "$name.txt" 2>&1
  echo "$name $(( ($(date +%s%N) - start) / 1000000 ))" >> times.txt
}
run hardsphere in.pour_rest -var rest 0 -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" &
run granular_E1e6 in.pour_rest_granular -var E 1e6 -var dt 4e-4
run granular_E1e7 in.pour_rest_granular -var E 1e7 -var dt 1.6e-4
wait
out=$here/bench/out/pour_packing.md
{
  echo "Pour of $(grep -o 'BENCH n=[0-9]*' hardsphere.txt | cut -d= -f2) spheres into a $side x $side box (bench/in.pour_rest), settled for $settle steps of 0.02:"
  echo
  echo '```'
  for g in granular_E1e6 granular_E1e7; do
    /usr/bin/python3 "$here/tools/packing.py" --bulk 0.2 --within 0.01 --box 0 "$side" 0 "$side" \
      --set hardsphere hardsphere.dump --set "$g" "$g.dump"
  done
  grep -h "^BENCH" ./*.txt
  echo '```'
  echo
  awk '{ printf "%s: %.1f s on one core\n", $1, $2 / 1000 }' times.txt
} > "$out"
cat "$out"
