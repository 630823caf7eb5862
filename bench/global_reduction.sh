#!/usr/bin/env bash
# parallel domain against pkdgrav's scheme (one global reduction per collision) on the same
# scenes (bench/in.domain_bed, the strong-scaling sizes of domain_scaling.sh). pkdgrav's
# scheme is not run event by event: its communication is measured (bench/global_reduction.cpp:
# per event one MPI_Allreduce MINLOC and one MPI_Bcast of the outcome, on P ranks), and its run
# time is bounded from below by T1 / P + E c(P): T1 the replicated engine's time on one rank, E
# the events (pair collisions and wall contacts) of the run, c(P) the measured cost per event
# (perfect division of the computation, no waiting: the bound favours pkdgrav's scheme).
# Beyond 2 ranks the 2 cores here are oversubscribed (context switches inflate c(P) and the
# domain times: marked). Writes bench/out/global_reduction.md. Not a test.
source "$(dirname "$0")/mpi_env.sh"
steps=${STEPS:-1000}
mpicxx -O2 -o "$here/bench/out/global_reduction" "$here/bench/global_reduction.cpp"
declare -A cost
for np in 1 2 4 8; do
  cost[$np]=$("${mpi[@]}" -np "$np" "$here/bench/out/global_reduction" 200000 |
    sed 's/.*us_per_event=\([0-9.]*\).*/\1/')
done
log=$(mktemp)
run() { # scene m mode np -> "seconds events"
  "${mpi[@]}" -np "$4" "$LAMMPS_PREFIX/bin/lmp" -in in.domain_bed -log "$log" -screen none \
    -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" -var scene "$1" -var m "$2" \
    -var steps "$steps" -var every 100 -var mode "$3" > /dev/null
  local secs b
  secs=$(grep 'Loop time' "$log" | tail -1 | awk '{print $4}')
  b=$(grep '^BENCH' "$log")
  echo "$secs $(echo "$b" | sed 's/.* collisions=\([0-9]*\).* walls=\([0-9]*\).*/\1 \2/')"
}
{
  echo "cost per event of the global scheme's communication, c(P) in microseconds:" \
    "$(for np in 1 2 4 8; do printf '%s ranks %s; ' "$np" "${cost[$np]}"; done)"
  echo
  echo "| scene | N | ranks | events per step | domain (s) | global, lower bound (s) | of which reductions (s) | global / domain |"
  echo "|---|---|---|---|---|---|---|---|"
  for scene in bed gas; do
    m=$([ "$scene" = bed ] && echo 70 || echo 24)
    read -r t1 c w < <(run "$scene" "$m" replicated 1)
    n=$(grep '^BENCH' "$log" | sed 's/.* n=\([0-9]*\).*/\1/')
    for np in 1 2 4 8; do
      read -r td _ _ < <(run "$scene" "$m" domain "$np")
      /usr/bin/python3 - "$scene" "$n" "$np" "$t1" "$c" "$w" "${cost[$np]}" "$td" "$steps" <<'PY'
import sys
scene, n, np, t1, c, w, cost, td, steps = sys.argv[1:]
np, t1, e, cost, td = int(np), float(t1), int(c) + int(w), float(cost), float(td)
red = e * cost * 1e-6
low = t1 / np + red
mark = lambda s: f"({s})" if np > 2 else s
print(f"| {scene} | {n} | {np} | {e / int(steps):.1f} | {mark(f'{td:.2f}')} | "
      f"{mark(f'{low:.2f}')} | {mark(f'{red:.2f}')} | {mark(f'{low / td:.2f}')} |")
PY
    done
  done
} | tee "$here/bench/out/global_reduction.md"
rm -f "$log"
