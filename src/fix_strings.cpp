/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// fix strings: Donati strings of mobile particles over a lag t*, evaluated every N steps with
// the origin sliding over the run (kernel hs_strings.*): per-atom string number, global counts
// and mean lengths.

#include "fix_strings.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "gather_group.h"
#include "memory.h"
#include "update.h"

#include "hs_strings.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <unordered_map>

using namespace LAMMPS_NS;
using namespace FixConst;

FixStrings::FixStrings(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), lag(0), dim(3), axis(-1), rstar(0.0), fraction(0.0), delta(0.0),
    string_id(nullptr), nsamples(0), rstar_auto(false), nbins(50)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "fix strings", error);
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery < 1) error->all(FLERR, 3, "Fix strings Nevery = {} must be >= 1", nevery);
  lag = utils::inumeric(FLERR, arg[4], false, lmp);
  if (lag < 1) error->all(FLERR, 4, "Fix strings lag = {} samples must be >= 1", lag);
  dim = domain->dimension;
  int iarg = 5;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix strings " + kw, error);
    if (kw == "rstar") {
      if (strcmp(arg[iarg + 1], "auto") == 0)
        rstar_auto = true;
      else {
        rstar = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (rstar <= 0.0)
          error->all(FLERR, iarg + 1, "Fix strings rstar = {} must be > 0 or auto", rstar);
      }
    } else if (kw == "fraction") {
      fraction = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (fraction <= 0.0 || fraction > 1.0)
        error->all(FLERR, iarg + 1, "Fix strings fraction = {} must be in (0, 1]", fraction);
    } else if (kw == "file") {
      file = arg[iarg + 1];
    } else if (kw == "bins") {
      nbins = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (nbins < 2) error->all(FLERR, iarg + 1, "Fix strings bins = {} must be >= 2", nbins);
    } else if (kw == "delta") {
      delta = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (delta <= 0.0) error->all(FLERR, iarg + 1, "Fix strings delta = {} must be > 0", delta);
    } else if (kw == "plane") {
      const std::string v = arg[iarg + 1];
      if (v != "x" && v != "y" && v != "z")
        error->all(FLERR, iarg + 1, "Fix strings plane {} must be x, y or z (its normal)", v);
      axis = v[0] - 'x';
      dim = 2;
    } else
      error->all(FLERR, iarg, "Unknown fix strings keyword: {}", kw);
    iarg += 2;
  }
  if ((rstar > 0.0 || rstar_auto) && fraction > 0.0)
    error->all(FLERR, "Fix strings takes one of rstar or fraction, not both");
  if (rstar <= 0.0 && fraction <= 0.0)
    rstar_auto = true;    // default: r* from the van Hove function
  if (domain->dimension == 2 && axis >= 0 && axis != 2)
    error->all(FLERR, "Fix strings in 2d: the plane is xy (plane z)");

  peratom_flag = 1;
  size_peratom_cols = 0;
  peratom_freq = nevery;
  vector_flag = 1;
  size_vector = 8;
  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = 3;
  extarray = 0;
  vanhove.assign(3 * nbins, 0.0);
  extvector = 0;
  global_freq = nevery;
  maxexchange = 1;
  for (double &s : stats) s = 0.0;
  FixStrings::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nlocal; i++) string_id[i] = 0.0;
}

FixStrings::~FixStrings()
{
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(string_id);
}

int FixStrings::setmask()
{
  return END_OF_STEP | POST_RUN;
}

// the string-length distribution pooled over all origins so far
void FixStrings::post_run()
{
  if (file.empty() || comm->me != 0) return;
  FILE *fp = fopen(file.c_str(), "w");
  if (!fp) error->one(FLERR, "Fix strings: cannot open file {}: {}", file, utils::getsyserror());
  fmt::print(fp, "# fix strings {}: string lengths pooled over {} origins\n# length strings\n", id,
             norigins);
  for (size_t L = 1; L < pooled.size(); L++) fmt::print(fp, "{} {}\n", L, pooled[L]);
  fclose(fp);
}

void FixStrings::init()
{
  if (delta == 0.0) {
    // 0.6 of the largest diameter in the group
    double dmax = 0.0;
    if (atom->radius_flag)
      for (int i = 0; i < atom->nlocal; i++)
        if (atom->mask[i] & groupbit) dmax = std::max(dmax, 2.0 * atom->radius[i]);
    double all;
    MPI_Allreduce(&dmax, &all, 1, MPI_DOUBLE, MPI_MAX, world);
    if (all == 0.0) error->all(FLERR, "Fix strings: no atom radius to set delta from: give delta");
    delta = 0.6 * all;
  }
}

void FixStrings::setup(int)
{
  if (nsamples == 0) sample();
}

void FixStrings::end_of_step()
{
  sample();
}

void FixStrings::sample()
{
  // one sample per time step: under rerun, setup() and end_of_step() both see the first frame
  if (update->ntimestep == last_sample_step) return;
  last_sample_step = update->ntimestep;
  // unwrapped positions by atom ID on every rank
  const int nlocal = atom->nlocal;
  std::vector<tagint> t;
  std::vector<double> xyz;
  gather_group_unwrapped(lmp, groupbit, true, t, xyz);
  const int n = static_cast<int>(t.size());
  std::vector<double> pos(static_cast<size_t>(n) * dim);
  const int a0 = axis < 0 ? 2 : axis;
  for (int s = 0; s < n; s++) {
    const double *r = &xyz[3 * s];
    if (dim == 3)
      for (int a = 0; a < 3; a++) pos[3 * s + a] = r[a];
    else {
      pos[2 * s] = r[(a0 + 1) % 3];
      pos[2 * s + 1] = r[(a0 + 2) % 3];
    }
  }
  if (nsamples > 0 && t != tags)
    error->all(FLERR, "Fix strings: the atoms of the group changed between samples");
  tags = t;
  ring.push_back(pos);
  if (static_cast<int>(ring.size()) > lag + 1) ring.erase(ring.begin());
  nsamples++;
  for (int i = 0; i < nlocal; i++) string_id[i] = 0.0;
  if (static_cast<int>(ring.size()) < lag + 1) return;

  const std::vector<double> &x0 = ring.front(), &x1 = ring.back();
  std::vector<double> dr(x0.size());
  for (size_t k = 0; k < dr.size(); k++) dr[k] = x1[k] - x0[k];
  // the self van Hove function over t* against its Gaussian; r* its last crossing
  const HardSphere::VanHove v = HardSphere::van_hove(dr.data(), n, dim, nbins);
  for (int b = 0; b < nbins; b++) {
    vanhove[3 * b] = v.r[b];
    vanhove[3 * b + 1] = v.measured[b];
    vanhove[3 * b + 2] = v.gaussian[b];
  }
  double r_used = rstar;
  if (rstar_auto) r_used = v.rstar > 0.0 ? v.rstar : 1e300;    // no crossing: nothing mobile
  stats[7] = r_used < 1e300 ? r_used : 0.0;
  const auto mob = HardSphere::mobile_particles(dr.data(), n, dim, rstar_auto ? r_used : rstar,
                                                rstar_auto ? 0.0 : fraction);
  // minimum images in the periodic dimensions of the analysis
  double lo[3], hi[3];
  bool per[3];
  for (int a = 0; a < dim; a++) {
    const int d = dim == 3 ? a : (a == 0 ? (a0 + 1) % 3 : (a0 + 2) % 3);
    lo[a] = domain->boxlo[d];
    hi[a] = domain->boxhi[d];
    per[a] = domain->periodicity[d] != 0;
  }
  const auto s = HardSphere::strings(x0.data(), x1.data(), mob.data(), n, dim, delta, lo, hi, per);
  norigins++;
  if (pooled.size() < s.histogram.size()) pooled.resize(s.histogram.size(), 0);
  for (size_t L = 0; L < s.histogram.size(); L++) pooled[L] += s.histogram[L];
  stats[0] = s.nmobile;
  stats[1] = s.nstrings;
  stats[2] = s.nstrings_multi;
  stats[3] = s.mean_number;
  stats[4] = s.mean_weight;
  stats[5] = s.mean_number_multi;
  stats[6] = s.mean_weight_multi;
  std::unordered_map<tagint, int> slot;
  for (int k = 0; k < n; k++) slot[tags[k]] = k;
  for (int i = 0; i < nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    string_id[i] = s.id[slot[atom->tag[i]]] + 1.0;
  }
}

/* ----------------------------------------------------------------------
   1 mobile atoms, 2 strings, 3 strings of 2 or more, 4 number-averaged length, 5 weight-
   averaged length (both with single atoms), 6-7 the same without single atoms, 8 the r* used
------------------------------------------------------------------------- */

double FixStrings::compute_vector(int i)
{
  return (i >= 0 && i < 8) ? stats[i] : 0.0;
}

/* ----------------------------------------------------------------------
   array: the self van Hove function of the last sample, rows = bins: r, measured P(r), P(r) of
   the Gaussian with the same <dr^2>
------------------------------------------------------------------------- */

double FixStrings::compute_array(int i, int j)
{
  if (i < 0 || i >= nbins || j < 0 || j > 2) return 0.0;
  return vanhove[3 * i + j];
}

void FixStrings::grow_arrays(int nmax)
{
  memory->grow(string_id, nmax, "strings:string_id");
  vector_atom = string_id;
}

void FixStrings::copy_arrays(int i, int j, int)
{
  string_id[j] = string_id[i];
}

int FixStrings::pack_exchange(int i, double *buf)
{
  buf[0] = string_id[i];
  return 1;
}

int FixStrings::unpack_exchange(int nlocal, double *buf)
{
  string_id[nlocal] = buf[0];
  return 1;
}

double FixStrings::memory_usage()
{
  double bytes = (double) atom->nmax * sizeof(double);
  for (const auto &r : ring) bytes += (double) r.capacity() * sizeof(double);
  return bytes;
}
