#!/usr/bin/env bash
# Build HARDSPHERE (plugin and tests) against the LAMMPS that tools/bootstrap.sh provides.
# Usage: tools/build.sh [build-dir]   (default: build). Extra CMake options in HARDSPHERE_CMAKE_ARGS.
# To use your own LAMMPS 4Feb2025 instead, set LAMMPS_PREFIX and LAMMPS_SOURCE_DIR.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
if [ -z "${LAMMPS_PREFIX:-}" ] || [ -z "${LAMMPS_SOURCE_DIR:-}" ]; then
  eval "$(bash "$here/tools/bootstrap.sh" | grep -E '^LAMMPS_(PREFIX|SOURCE_DIR)=')"
fi
# shellcheck disable=SC2086
cmake -S "$here" -B "$build" -DCMAKE_PREFIX_PATH="$LAMMPS_PREFIX" \
  -DLAMMPS_SOURCE_DIR="$LAMMPS_SOURCE_DIR" ${HARDSPHERE_CMAKE_ARGS:-} >&2
cmake --build "$build" -j "$(nproc)" >&2
echo "LAMMPS_PREFIX=$LAMMPS_PREFIX"
echo "LAMMPS_SOURCE_DIR=$LAMMPS_SOURCE_DIR"
echo "HARDSPHERE_BUILD=$build"
