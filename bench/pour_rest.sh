#!/usr/bin/env bash
# Pours that come to rest on enduring contacts (bench/in.pour_rest) against free flight of as
# many spheres (bench/in.free_flight), side by side: the time to settle, what is left moving,
# the floor force, overlaps at rest, and the cost of a step at rest as a ratio to a free-flight
# step. Writes bench/out/pour_rest.md. Not a test: the times depend on the machine.
# SIZES: "n layers side settle" quadruples (default: 36, 304 and 1000 spheres).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
mkdir -p "$here/bench/out"
out=$here/bench/out/pour_rest.md
cd "$here/bench/out"
SIZES=${SIZES:-"3 4 4 1500;4 19 6 3000;10 10 13 4000"}
{
  echo "| spheres | settle steps | settle seconds | KE per sphere at rest (m g D) | rotational | floor force - weight | overlaps > 1e-9 D at rest | sweeps per step at rest | spheres asleep | seconds per step at rest | free flight | ratio |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  IFS=';' read -ra rows <<< "$SIZES"
  for row in "${rows[@]}"; do
    read -r n layers side settle <<< "$row"
    pour=$("$LAMMPS_PREFIX/bin/lmp" -in ../in.pour_rest -log none -var n "$n" -var layers "$layers" \
      -var side "$side" -var settle "$settle" -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" 2>&1)
    nfree=$(/usr/bin/python3 -c "import re,sys; print(round(int(re.search(r'BENCH n=(\d+)', sys.argv[1]).group(1)) ** (1/3)))" "$pour")
    free=$("$LAMMPS_PREFIX/bin/lmp" -in ../in.free_flight -log none -var n "$nfree" \
      -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" 2>&1)
    /usr/bin/python3 - "$pour" "$free" "$settle" <<'PY'
import re, sys
pour, free, settle = sys.argv[1], sys.argv[2], int(sys.argv[3])
d = dict(re.findall(r"(\w+)=(\S+)", [l for l in pour.splitlines() if l.startswith("BENCH")][0]))
loops = [float(x) for x in re.findall(r"Loop time of ([0-9.e+-]+)", pour)]
rest_steps = int(re.findall(r"Loop time of [0-9.e+-]+ on \d+ procs for (\d+) steps", pour)[-1])
rest = pour.split("REST RUN", 1)[1]
setup = rest.split("Loop time", 1)[0]
warned = len(re.findall(r"overlap|behind", setup))
fl = re.findall(r"Loop time of ([0-9.e+-]+) on \d+ procs for (\d+) steps with (\d+)", free)[0]
nf = int(fl[2])
rest_step = loops[-1] / rest_steps
free_step = float(fl[0]) / int(fl[1]) * int(d["n"]) / nf    # (scaled to as many spheres)
print(f"| {d['n']} | {settle} | {loops[0]:.3g} | {float(d['ke_per_sphere']):.2g} | "
      f"{float(d['rot_per_sphere']):.2g} | {float(d['floor_minus_weight']):.2g} | "
      f"{'none' if warned == 0 else 'warned'} | {d['sweeps_at_rest']} | {float(d['asleep']):.0f} | {rest_step:.3g} | "
      f"{free_step:.3g} | {rest_step / free_step:.3g} |")
PY
  done
} | tee "$out"
