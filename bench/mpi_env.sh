# Sourced by the bench scripts that run LAMMPS on several MPI ranks: builds (or finds) the
# plugin and LAMMPS, sets here (the project root), LAMMPS_PREFIX, HARDSPHERE_BUILD and mpi (the
# mpirun command line), makes bench/out and changes to bench/.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
mkdir -p "$here/bench/out"
mpi=(mpirun --oversubscribe)
if [ "$(id -u)" = 0 ]; then mpi+=(--allow-run-as-root); fi
cd "$here/bench"
