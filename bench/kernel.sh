#!/usr/bin/env bash
# Build a kernel benchmark (bench/NAME.cpp) against the hskernels library and run it.
# Usage: bench/kernel.sh NAME [args...]; writes bench/out/NAME.txt. Not a test.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
name=$1
shift
bash "$here/tools/build.sh" "$here/build" > /dev/null
mkdir -p "$here/bench/out"
g++ -O2 -I"$here/src" "$here/bench/$name.cpp" "$here/build/libhskernels.a" -lfftw3 \
  -o "$here/bench/out/$name"
"$here/bench/out/$name" "$@" | tee "$here/bench/out/$name.txt"
