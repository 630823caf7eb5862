#!/usr/bin/env bash
# Main job: build what is needed (first run only) and run an example with the plugin.
# Usage: tools/run-example.sh [--out DIR] [example] [extra args...]   (--help for the list)
# An example with a run.sh is run through it; otherwise its input deck runs with the extra
# lmp args (HS_DECK_ONLY=1: the deck even when there is a run.sh, as run.sh itself does).
# Set NP=2 to run a deck on 2 MPI ranks.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

usage() {
  cat <<EOF
Usage: bash tools/run-example.sh [--out DIR] [EXAMPLE] [ARGS...]

Builds LAMMPS and the plugin on the first run (tools/bootstrap.sh), then runs EXAMPLE
(default: seed_monolayer, the seed study's short default run).

Examples (examples/<name>/):
  seed_monolayer  the seed study (Murdoch et al. 2012): ARGS go to its study.py
                  (--full for the whole study; 'tools/run-example.sh seed_monolayer --help')
  analysis        a dense bidisperse hard-disk layer and the plots of its analyses
  cooling         a cooling granular gas against Haff's law
  elastic_fluid   pressure against Carnahan-Starling, collision rate against Enskog
  vibrated_ball   a ball on a vibrated plate locks onto the period-1 orbit
  drum            a rotating rough drum
  rubble_pile     a self-gravitating cloud collapsing into a rubble pile
  pour            36 spheres poured into a box come to rest on enduring contacts (contact yes)
  silo            a silo filled in batches: the floor's share of the weight saturates (Janssen)
  heap            a heap poured onto a rough floor; tools/repose.py measures its angle of repose
For an example run from its input deck ARGS are passed to lmp (e.g. -var name value).

Options:
  --out DIR   write the example's output (logs, dumps, plots) into DIR instead of the
              example's own folder (examples/<name>/, or examples/seed_monolayer/out/), so
              that the checkout stays clean or a copy of it can be used
  -h, --help  this help

Environment: NP=2 runs a deck on 2 MPI ranks (the seed study takes --np); HARDSPHERE_CACHE
puts the LAMMPS build elsewhere (default ~/.cache/hardsphere).
EOF
}

out=""
while [ $# -gt 0 ]; do
  case "$1" in
    -h | --help)
      usage
      exit 0
      ;;
    --out)
      [ $# -ge 2 ] || { echo "run-example.sh: --out needs a folder (see --help)" >&2; exit 2; }
      out=$2
      shift 2
      ;;
    --out=*)
      out=${1#--out=}
      shift
      ;;
    *) break ;;
  esac
done
name=${1:-seed_monolayer}
[ $# -gt 0 ] && shift
dir=$here/examples/$name
if [ ! -d "$dir" ] || [ -z "$name" ] || [[ "$name" == -* ]]; then
  echo "run-example.sh: no example '$name' (the examples: $(ls "$here/examples" | tr '\n' ' '))" >&2
  echo "see: bash tools/run-example.sh --help" >&2
  exit 2
fi
if [ -n "$out" ]; then
  mkdir -p "$out"
  out=$(cd "$out" && pwd)
fi
# the build first: on a fresh machine it also installs what the examples need (python3 and its
# numpy and matplotlib included)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
if [ -f "$dir/run.sh" ] && [ -z "${HS_DECK_ONLY:-}" ]; then
  if [ -n "$out" ]; then
    if [ "$name" = seed_monolayer ]; then set -- --out "$out" "$@"; else export HS_OUT=$out; fi
  fi
  exec bash "$dir/run.sh" "$@"
fi
input=$(ls "$dir"/in.* 2> /dev/null | head -n 1)
[ -n "$input" ] && [ -f "$input" ] || { echo "no input deck in $dir" >&2; exit 1; }
mpi=()
if [ "${NP:-1}" -gt 1 ]; then
  mpi=(mpirun -np "$NP" --oversubscribe)
  [ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
fi
cd "${out:-$dir}"
echo "Running $input with $LAMMPS_PREFIX/bin/lmp in $(pwd)" >&2
"${mpi[@]}" "$LAMMPS_PREFIX/bin/lmp" -in "$input" -log "log.$name" \
  -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" "$@"
