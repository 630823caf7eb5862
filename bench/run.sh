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
{
  echo "| dt (sigma sqrt(m/kT)) | collisions per sphere per step | collisions | seconds | collisions/s |"
  echo "|---|---|---|---|---|"
  for dt in ${DTS:-0.01 0.02 0.05 0.1 0.2 0.3 0.5}; do
    line=$("$LAMMPS_PREFIX/bin/lmp" -in in.elastic_fluid -log none \
      -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" -var dt "$dt" \
      -var nsteps "$(/usr/bin/python3 -c "print(max(50, int(10/$dt)))")" | grep BENCH)
    echo "$line" | /usr/bin/python3 -c '
import re,sys
s=sys.stdin.read()
d=dict(re.findall(r"(\w+)=([0-9.e+-]+)",s))
print("| %s | %s | %s | %s | %.3g |"%(d["dt"],d["per_particle_per_step"],d["collisions"],d["seconds"],float(d["rate"])))'
  done
} | tee "$out"
