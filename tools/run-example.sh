#!/usr/bin/env bash
# Main job: build what is needed (first run only) and run an example with the plugin.
# Usage: tools/run-example.sh [example] [extra args...]   (default: seed_monolayer, the seed
# study; its extra args go to examples/seed_monolayer/study.py, e.g. --full)
# An example with a run.sh is run through it; otherwise its input deck runs with the extra
# lmp args (HS_DECK_ONLY=1: the deck even when there is a run.sh, as run.sh itself does).
# Set NP=2 to run a deck on 2 MPI ranks.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
name=${1:-seed_monolayer}
[ $# -gt 0 ] && shift
# the build first: on a fresh machine it also installs what the examples need (python3 and its
# numpy and matplotlib included)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
if [ -f "$here/examples/$name/run.sh" ] && [ -z "${HS_DECK_ONLY:-}" ]; then
  exec bash "$here/examples/$name/run.sh" "$@"
fi
dir=$here/examples/$name
input=$(ls "$dir"/in.* | head -n 1)
[ -f "$input" ] || { echo "no input deck in $dir" >&2; exit 1; }
mpi=()
if [ "${NP:-1}" -gt 1 ]; then
  mpi=(mpirun -np "$NP" --oversubscribe)
  [ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
fi
cd "$dir"
echo "Running $input with $LAMMPS_PREFIX/bin/lmp" >&2
"${mpi[@]}" "$LAMMPS_PREFIX/bin/lmp" -in "$(basename "$input")" -log "log.$name" \
  -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" "$@"
