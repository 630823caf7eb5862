#!/usr/bin/env bash
# Run time against error of the enduring-contact solve (fix nve/hardsphere contact yes): the
# frictionless wedge and its statics over a sweep of contact_tol, and the pour of
# examples/pour (36 frictional spheres settling) over contact_tol and contact_iter. Writes
# bench/out/contact_tolerance.md. Not a test: the times depend on the machine.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
mkdir -p "$here/bench/out"
out=$here/bench/out/contact_tolerance.md
cd "$here/bench"
{
  echo "| contact_tol | side-wall force error | floor force error | top sphere drift (D) | sweeps at the end | seconds (2000 steps) |"
  echo "|---|---|---|---|---|---|"
  for tol in 1e-2 1e-4 1e-6 1e-8 1e-10 1e-12; do
    run=$("$LAMMPS_PREFIX/bin/lmp" -in in.contact_wedge -log none -var tol "$tol" \
      -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so")
    /usr/bin/python3 - "$run" <<'PY'
import re, sys
out = sys.argv[1]
d = dict(re.findall(r"(\w+)=(\S+)", [l for l in out.splitlines() if l.startswith("BENCH")][0]))
sec = re.search(r"Loop time of ([0-9.e+-]+)", out).group(1)
print(f"| {d['tol']} | {d['wall_err']} | {d['floor_err']} | {d['top_dz']} | {d['sweeps']} | {sec} |")
PY
  done
  echo
  echo "| pour: contact_tol | contact_iter | floor force - weight | lowest sphere below the floor (D) | translational KE per sphere (m g D) | energy balance drift (m g D) | seconds (1700 steps) |"
  echo "|---|---|---|---|---|---|---|"
  for iter in 100 1000 10000; do
    for tol in 1e-6 1e-10; do
      run=$("$LAMMPS_PREFIX/bin/lmp" -in ../examples/pour/in.pour -log none -var ctol "$tol" \
        -var citer "$iter" -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" 2>&1 || true)
      /usr/bin/python3 - "$run" "$tol" "$iter" <<'PY'
import re, sys
out, tol, it = sys.argv[1:4]
err = re.search(r"ERROR: (.*?) at step (\d+): atom \d+ .*? by ([0-9.e+-]+)", out)
if err:
    print(f"| {tol} | {it} | stopped at step {err.group(2)}: {err.group(1)} (by {err.group(3)} D) | | | | |")
    sys.exit(0)
ff = re.search(r"floor force (\S+) weight (\S+)", out)
low = re.search(r"below the floor by (\S+)", out).group(1)
ke = re.search(r"kinetic energy per sphere (\S+)", out).group(1)
dr = re.search(r"drift over the last 200 steps (\S+)", out).group(1)
sec = sum(float(x) for x in re.findall(r"Loop time of ([0-9.e+-]+)", out))
print(f"| {tol} | {it} | {float(ff.group(1)) - float(ff.group(2)):.3g} | {low} | {ke} | {dr} | {sec:.3g} |")
PY
    done
  done
} | tee "$out"
