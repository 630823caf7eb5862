#!/usr/bin/env bash
# Collision throughput of the elastic hard-sphere fluid (packing fraction 0.25, N = 4000,
# periodic, one core) over a sweep of time steps. Writes bench/out/elastic_fluid.md.
# Not a test: numbers depend on the machine.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
mkdir -p "$here/bench/out"
out=$here/bench/out/elastic_fluid.md
cd "$here/bench"
# BASELINE=dir: a second build's hardsphereplugin.so run right after each row, for a ratio
# each row: the fastest of REPEAT runs (default 3; this build and the baseline alternating),
# since a shared machine's speed swings by tens of percent within seconds
best() {    # the BENCH line with the highest rate
  /usr/bin/python3 -c '
import re,sys
rows=[l for l in sys.stdin.read().splitlines() if l.startswith("BENCH")]
print(max(rows, key=lambda l: float(re.search(r"rate=([0-9.e+-]+)", l).group(1))))'
}
rate() {
  "$LAMMPS_PREFIX/bin/lmp" -in in.elastic_fluid -log none -var hsplugin "$1/hardsphereplugin.so" \
    -var dt "$2" -var nsteps "$(/usr/bin/python3 -c "print(max(50, int(10/$2)))")" | grep BENCH
}

{
  if [ -n "${BASELINE:-}" ]; then
    echo "| dt (sigma sqrt(m/kT)) | collisions per sphere per step | collisions | seconds | collisions/s | baseline collisions/s | ratio |"
    echo "|---|---|---|---|---|---|---|"
  else
    echo "| dt (sigma sqrt(m/kT)) | collisions per sphere per step | collisions | seconds | collisions/s |"
    echo "|---|---|---|---|---|"
  fi
  for dt in ${DTS:-0.01 0.02 0.05 0.1 0.2 0.3 0.5 1 2}; do
    lines="" bases=""
    for r in $(seq "${REPEAT:-3}"); do
      lines+=$(rate "$HARDSPHERE_BUILD" "$dt")$'\n'
      [ -n "${BASELINE:-}" ] && bases+=$(rate "$BASELINE" "$dt")$'\n'
    done
    line=$(printf '%s' "$lines" | best)
    base=""
    [ -n "${BASELINE:-}" ] && base=$(printf '%s' "$bases" | best)
    printf '%s\n%s\n' "$line" "$base" | /usr/bin/python3 -c '
import re,sys
rows=[dict(re.findall(r"(\w+)=([0-9.e+-]+)",l)) for l in sys.stdin.read().splitlines()]
d=rows[0]
out="| %s | %s | %s | %s | %.3g |"%(d["dt"],d["per_particle_per_step"],d["collisions"],d["seconds"],float(d["rate"]))
if len(rows) > 1 and rows[1]:
    b=float(rows[1]["rate"])
    out+=" %.3g | %.2f |"%(b, float(d["rate"])/b)
print(out)'
  done
} | tee "$out"
