#!/usr/bin/env bash
# In-process A/B of the collision engine: two versions of src/ (A: a git revision or a source
# directory; B: the working tree, or a second one) linked into one program and run in
# alternating rounds (bench/engine_ab.cpp). On a shared machine whose speed changes within
# seconds this is the comparison to trust; separate runs are not.
# Usage: bash bench/engine_ab.sh A [B] [rounds]      e.g. bash bench/engine_ab.sh HEAD
# Not a test. Kernel files get the flags CMakeLists.txt gives them (-O2 -funroll-loops).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
srcdir() {    # a source directory, or a revision's src/ extracted
  if [ -d "$1" ]; then
    cd "$1" && pwd
  else
    mkdir -p "$work/rev_$2"
    git -C "$here" archive "$1" src | tar -x -C "$work/rev_$2"
    echo "$work/rev_$2/src"
  fi
}
A=$(srcdir "$1" A)
B=$(srcdir "${2:-$here/src}" B)
rounds=${3:-200}
kernels="hs_shell_grid hs_event_queue hs_collision hs_contact hs_event_engine hs_root hs_wall
  hs_wall_motion hs_trajectory"
for v in A B; do
  src=$A
  [ "$v" = B ] && src=$B
  for f in $kernels; do
    g++ -O2 -funroll-loops -DNDEBUG -DHardSphere=HS_$v -I"$src" -c "$src/$f.cpp" \
      -o "$work/${v}_$f.o" &
  done
  g++ -O2 -DNDEBUG -DHardSphere=HS_$v -DAB_RUN=run_$v -I"$src" -I"$here/bench" -c "$here/bench/engine_ab.cpp" \
    -o "$work/${v}_run.o" &
  wait
done
g++ -O2 -DAB_MAIN "$here/bench/engine_ab.cpp" "$work"/*.o -o "$work/ab"
"$work/ab" "$rounds"
