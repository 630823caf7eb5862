#!/usr/bin/env bash
# Time the all-origins MSD kernel (bench/msd_speed.cpp) against the hskernels library.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/tools/build.sh" "$here/build" > /dev/null
mkdir -p "$here/bench/out"
g++ -O2 -I"$here/src" "$here/bench/msd_speed.cpp" "$here/build/libhskernels.a" -lfftw3 \
  -o "$here/bench/out/msd_speed"
"$here/bench/out/msd_speed" | tee "$here/bench/out/msd_speed.txt"
