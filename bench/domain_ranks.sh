#!/usr/bin/env bash
# fix nve/hardsphere parallel replicated against parallel domain, on 1 and 2 MPI ranks, side by
# side in one run (bench/in.domain_bed): a dense vibrated monolayer and an inelastic gas. Prints
# seconds of the timed run, collisions and the most rounds of one step; domain mode must give
# the same number of collisions on every rank count. Writes bench/out/domain_ranks.md.
# Not a test: numbers depend on the machine.
source "$(dirname "$0")/mpi_env.sh"
log=$(mktemp)
{
  echo "| scene | N | mode | ranks | seconds | collisions | most rounds of a step |"
  echo "|---|---|---|---|---|---|---|"
  for case in "bed 36 2000" "gas 16 500"; do
    set -- $case
    for mode in replicated domain; do
      for np in 1 2; do
        "${mpi[@]}" -np "$np" "$LAMMPS_PREFIX/bin/lmp" -in in.domain_bed -log "$log" -screen none \
          -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" -var scene "$1" -var m "$2" \
          -var steps "$3" -var mode "$mode" > /dev/null
        b=$(grep '^BENCH' "$log")
        secs=$(grep 'Loop time' "$log" | tail -1 | awk '{print $4}')
        n=$(echo "$b" | sed 's/.* n=\([0-9]*\).*/\1/')
        c=$(echo "$b" | sed 's/.*collisions=\([0-9]*\).*/\1/')
        r=$(echo "$b" | sed 's/.*most_rounds=\([0-9]*\).*/\1/')
        echo "| $1 | $n | $mode | $np | $secs | $c | $r |"
      done
    done
  done
} | tee "$here/bench/out/domain_ranks.md"
rm -f "$log"
