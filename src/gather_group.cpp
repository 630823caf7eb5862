/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "gather_group.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "lammps.h"

#include <algorithm>
#include <mpi.h>
#include <numeric>

namespace LAMMPS_NS {

void gather_group_unwrapped(LAMMPS *lmp, int groupbit, bool all, std::vector<tagint> &tags,
                            std::vector<double> &xyz)
{
  Atom *atom = lmp->atom;
  Comm *comm = lmp->comm;
  std::vector<double> send;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    double u[3];
    lmp->domain->unmap(atom->x[i], atom->image[i], u);
    send.insert(send.end(), {(double) atom->tag[i], u[0], u[1], u[2]});
  }
  int nsend = static_cast<int>(send.size());
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs);
  if (all)
    MPI_Allgather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, lmp->world);
  else
    MPI_Gather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, lmp->world);
  int ntot = 0;
  if (all || comm->me == 0)
    for (int p = 0; p < comm->nprocs; p++) {
      displs[p] = ntot;
      ntot += counts[p];
    }
  std::vector<double> recv(ntot);
  if (all)
    MPI_Allgatherv(send.data(), nsend, MPI_DOUBLE, recv.data(), counts.data(), displs.data(),
                   MPI_DOUBLE, lmp->world);
  else
    MPI_Gatherv(send.data(), nsend, MPI_DOUBLE, recv.data(), counts.data(), displs.data(),
                MPI_DOUBLE, 0, lmp->world);
  const int n = ntot / 4;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return recv[4 * a] < recv[4 * b];
  });
  tags.resize(n);
  xyz.resize(3 * static_cast<size_t>(n));
  for (int s = 0; s < n; s++) {
    const double *r = &recv[4 * order[s]];
    tags[s] = static_cast<tagint>(r[0]);
    for (int a = 0; a < 3; a++) xyz[3 * s + a] = r[1 + a];
  }
}

}    // namespace LAMMPS_NS
