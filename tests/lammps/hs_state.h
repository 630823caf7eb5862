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

// Brute-force smallest pair gap relative to the contact distance R_i + R_j (on every rank).
inline double smallest_pair_gap(LAMMPS_NS::LAMMPS *lmp)
{
  auto s = global_state(lmp);
  const int n = static_cast<int>(lmp->atom->natoms);
  std::vector<double> r(n, 0.0), rall(n, 0.0);
  for (int i = 0; i < lmp->atom->nlocal; i++) r[lmp->atom->tag[i] - 1] = lmp->atom->radius[i];
  MPI_Allreduce(r.data(), rall.data(), n, MPI_DOUBLE, MPI_SUM, lmp->world);
  double worst = 1e300;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      double d2 = 0.0;
      for (int k = 0; k < 3; k++) d2 += std::pow(s[9 * i + k] - s[9 * j + k], 2);
      const double c = rall[i] + rall[j];
      worst = std::min(worst, (std::sqrt(d2) - c) / c);
    }
  return worst;
}

#endif
