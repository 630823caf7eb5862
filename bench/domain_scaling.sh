#!/usr/bin/env bash
# fix nve/hardsphere parallel domain: strong and weak scaling on 1, 2, 4 and 8 MPI ranks
# (bench/in.domain_bed; beyond 2 ranks the 2 cores here are oversubscribed, so only rounds and
# bytes mean anything there). Per run: seconds of the timed run, mean rounds per step, bytes
# sent per step per rank, collisions per step. Writes bench/out/domain_scaling.md.
# Not a test: numbers depend on the machine.
source "$(dirname "$0")/mpi_env.sh"
log=$(mktemp)
steps=${STEPS:-1000}
{
  echo "| scaling | scene | N | ranks | seconds | mean rounds per step | bytes per step per rank | collisions per step |"
  echo "|---|---|---|---|---|---|---|---|"
  for kind in strong weak; do
    for scene in bed gas; do
      for np in 1 2 4 8; do
        if [ "$scene" = bed ]; then
          m=$([ "$kind" = strong ] && echo 70 || /usr/bin/python3 -c "print(round(35 * $np ** 0.5))")
        else
          m=$([ "$kind" = strong ] && echo 24 || /usr/bin/python3 -c "print(round(16 * $np ** (1 / 3)))")
        fi
        "${mpi[@]}" -np "$np" "$LAMMPS_PREFIX/bin/lmp" -in in.domain_bed -log "$log" -screen none \
          -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" -var scene "$scene" -var m "$m" \
          -var steps "$steps" -var every 1 -var mode domain > /dev/null
        secs=$(grep 'Loop time' "$log" | tail -1 | awk '{print $4}')
        n=$(grep '^BENCH' "$log" | sed 's/.* n=\([0-9]*\).*/\1/')
        # the timed run's rows: step, collisions, most rounds, rounds, bytes
        stats=$(awk -v np="$np" '/^ *Step/ {blk++; next} blk == 2 && NF == 5 && $1 ~ /^[0-9]+$/ {
                   if (c0 == "") c0 = $2; k++; r += $4; b += $5; c1 = $2 }
                 END { printf "%.3f | %.0f | %.1f", r / k, b / k / np, (c1 - c0) / (k - 1) }' "$log")
        echo "| $kind | $scene | $n | $np | $secs | $stats |"
      done
    done
  done
} | tee "$here/bench/out/domain_scaling.md"
rm -f "$log"
