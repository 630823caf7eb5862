/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// The communication that pkdgrav's parallel scheme needs for every single collision, measured
// on this machine: the ranks find the globally earliest event (MPI_Allreduce with MINLOC of
// the local earliest times) and the rank that owns it sends its outcome, the new states of the
// two spheres (ID, x, v, omega each: 20 doubles), to all ranks (MPI_Bcast). Nothing else is
// done, so the time per event is a lower bound of that scheme's cost per collision, whatever
// the computation. Usage: mpirun -np P global_reduction [events]; prints microseconds per event.

#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int me, np;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  MPI_Comm_size(MPI_COMM_WORLD, &np);
  const long events = argc > 1 ? std::atol(argv[1]) : 100000;
  struct {
    double t;
    int rank;
  } local, global;
  std::vector<double> outcome(20, 0.0);
  double check = 0.0;
  // a few rounds to warm up, then the timed ones
  for (int pass = 0; pass < 2; pass++) {
    const long n = pass == 0 ? events / 10 + 1 : events;
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = MPI_Wtime();
    for (long k = 0; k < n; k++) {
      // each rank's earliest event: a different rank wins each time
      local.t = std::fmod(0.618033988749895 * (double) (k * np + me), 1.0);
      local.rank = me;
      MPI_Allreduce(&local, &global, 1, MPI_DOUBLE_INT, MPI_MINLOC, MPI_COMM_WORLD);
      if (me == global.rank)
        for (int q = 0; q < 20; q++) outcome[q] = global.t + q;
      MPI_Bcast(outcome.data(), 20, MPI_DOUBLE, global.rank, MPI_COMM_WORLD);
      check += outcome[19];
    }
    const double secs = MPI_Wtime() - t0;
    if (pass == 1 && me == 0)
      std::printf("ranks=%d events=%ld us_per_event=%.3f (check %.6g)\n", np, n, 1e6 * secs / n,
                  check);
  }
  MPI_Finalize();
  return 0;
}
