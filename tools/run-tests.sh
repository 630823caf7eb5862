#!/usr/bin/env bash
# Whole test suite: build what is needed (first run only), then run all tests with ctest
# (kernel unit tests, style tests through LAMMPS, and the style tests on 2 and 4 MPI ranks).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^HARDSPHERE_BUILD=')"
cd "$HARDSPHERE_BUILD"
# no auto-loaded plugins from the environment: the tests load the freshly built one
unset LAMMPS_PLUGIN_PATH
ctest --output-on-failure -j "${CTEST_JOBS:-1}" "$@"
