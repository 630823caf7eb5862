/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// compute psi6/atom: bond-orientational order psi6 in a plane from the k nearest neighbours
// (its own neighbour search, independent of the pair cutoff), and the grain-boundary measures
// of the seed paper. The algorithm is the LAMMPS-free kernel hs_psi6.*.

#include "compute_psi6_atom.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include "hs_psi6.h"

#include <algorithm>
#include <cstring>
#include <numeric>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

ComputePsi6Atom::ComputePsi6Atom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), k(6), axis(2), cutoff(0.0), threshold(0.7), nmax(0), values(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute psi6/atom " + kw, error);
    if (kw == "k") {
      k = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (k < 1) error->all(FLERR, iarg + 1, "Compute psi6/atom k = {} must be >= 1", k);
    } else if (kw == "cutoff") {
      cutoff = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (cutoff <= 0.0)
        error->all(FLERR, iarg + 1, "Compute psi6/atom cutoff = {} must be > 0", cutoff);
    } else if (kw == "axis") {
      const std::string a = arg[iarg + 1];
      if (a == "x")
        axis = 0;
      else if (a == "y")
        axis = 1;
      else if (a == "z")
        axis = 2;
      else
        error->all(FLERR, iarg + 1, "Compute psi6/atom axis {} must be x, y or z", a);
    } else if (kw == "threshold") {
      threshold = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (threshold <= 0.0 || threshold > 1.0)
        error->all(FLERR, iarg + 1, "Compute psi6/atom threshold = {} must be in (0, 1]",
                   threshold);
    } else
      error->all(FLERR, iarg, "Unknown compute psi6/atom keyword: {}", kw);
    iarg += 2;
  }
  if (domain->dimension == 2 && axis != 2)
    error->all(FLERR, "Compute psi6/atom in 2d needs axis z (the xy plane)");

  peratom_flag = 1;
  size_peratom_cols = 3;
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  vector = new double[4];
  for (int i = 0; i < 4; i++) vector[i] = 0.0;
}

ComputePsi6Atom::~ComputePsi6Atom()
{
  memory->destroy(values);
  delete[] vector;
}

void ComputePsi6Atom::init()
{
  if (!atom->radius_flag && comm->me == 0)
    error->warning(FLERR,
                   "Compute psi6/atom: no atom radius: grain-boundary areas weight "
                   "every atom equally");
}

/* ----------------------------------------------------------------------
   gather the group in the plane on every rank (ordered by atom ID), evaluate, keep own atoms
------------------------------------------------------------------------- */

void ComputePsi6Atom::evaluate()
{
  if (atom->nmax > nmax) {
    memory->destroy(values);
    nmax = atom->nmax;
    memory->create(values, nmax, 3, "psi6/atom:values");
    array_atom = values;
  }
  const int d0 = (axis + 1) % 3, d1 = (axis + 2) % 3;
  // the in-plane axes in right-handed order: (x, y) for axis z, (y, z) for x, (z, x) for y
  const int nlocal = atom->nlocal;
  int *mask = atom->mask;
  std::vector<double> send;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double x[3] = {atom->x[i][0], atom->x[i][1], atom->x[i][2]};
    domain->remap(x);
    send.insert(send.end(),
                {(double) atom->tag[i], x[d0], x[d1], atom->radius_flag ? atom->radius[i] : 1.0});
  }
  int nsend = static_cast<int>(send.size());
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs);
  MPI_Allgather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int ntot = 0;
  for (int p = 0; p < comm->nprocs; p++) {
    displs[p] = ntot;
    ntot += counts[p];
  }
  std::vector<double> recv(ntot);
  MPI_Allgatherv(send.data(), nsend, MPI_DOUBLE, recv.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, world);
  const int n = ntot / 4;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return recv[4 * a] < recv[4 * b];
  });
  std::vector<double> xy(2 * n), rad(n);
  for (int s = 0; s < n; s++) {
    xy[2 * s] = recv[4 * order[s] + 1];
    xy[2 * s + 1] = recv[4 * order[s] + 2];
    rad[s] = recv[4 * order[s] + 3];
  }
  HardSphere::Psi6Options opt;
  opt.k = k;
  opt.cutoff = cutoff;
  opt.threshold = threshold;
  const int dims[2] = {d0, d1};
  for (int c = 0; c < 2; c++) {
    opt.lo[c] = domain->boxlo[dims[c]];
    opt.hi[c] = domain->boxhi[dims[c]];
    opt.periodic[c] = domain->periodicity[dims[c]] != 0;
  }
  if (n > 0 && cutoff == 0.0 && n <= k)
    error->all(FLERR, "Compute psi6/atom: {} atoms in the group, fewer than k + 1 = {}", n, k + 1);
  const HardSphere::Psi6Result r = HardSphere::psi6(xy.data(), rad.data(), n, opt);

  // own atoms: slot of each of my entries in the sorted order
  std::vector<int> slot(n);
  for (int s = 0; s < n; s++) slot[order[s]] = s;
  const int mine = displs[comm->me] / 4;
  int m = 0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) {
      values[i][0] = values[i][1] = values[i][2] = 0.0;
      continue;
    }
    const int s = slot[mine + m++];
    values[i][0] = r.mag[s];
    values[i][1] = r.re[s];
    values[i][2] = r.im[s];
  }
  vector[0] = r.mean_mag;
  vector[1] = r.gb_area_fraction;
  vector[2] = r.gb_small_fraction;
  vector[3] = r.ngb;
}

void ComputePsi6Atom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  evaluate();
}

void ComputePsi6Atom::compute_vector()
{
  invoked_vector = update->ntimestep;
  evaluate();
}

double ComputePsi6Atom::memory_usage()
{
  return 3.0 * nmax * sizeof(double);
}
