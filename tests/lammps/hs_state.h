// Helpers: the global state of all atoms, indexed by atom ID, on every rank.

#ifndef HS_STATE_H
#define HS_STATE_H

#include "atom.h"
#include "domain.h"
#include "lammps.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <vector>

// 9 values per atom: x, v, omega (omega zero when absent); index (tag - 1).
inline std::vector<double> global_state(LAMMPS_NS::LAMMPS *lmp)
{
  auto *atom = lmp->atom;
  const int n = static_cast<int>(atom->natoms);
  std::vector<double> local(9 * n, 0.0), all(9 * n, 0.0);
  for (int i = 0; i < atom->nlocal; i++) {
    const int k = static_cast<int>(atom->tag[i]) - 1;
    double x[3] = {atom->x[i][0], atom->x[i][1], atom->x[i][2]};
    lmp->domain->unmap(atom->x[i], atom->image[i], x);
    for (int d = 0; d < 3; d++) {
      local[9 * k + d] = x[d];
      local[9 * k + 3 + d] = atom->v[i][d];
      local[9 * k + 6 + d] = atom->omega ? atom->omega[i][d] : 0.0;
    }
  }
  MPI_Allreduce(local.data(), all.data(), 9 * n, MPI_DOUBLE, MPI_SUM, lmp->world);
  return all;
}

inline double max_abs_diff(const std::vector<double> &a, const std::vector<double> &b)
{
  double m = a.size() == b.size() ? 0.0 : 1e300;
  for (size_t i = 0; i < a.size() && i < b.size(); i++) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

#endif
