/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// fix msd/origins: samples unwrapped positions of a group every N steps and computes the
// mean-squared displacement over all time origins, its fourth moment and the non-Gaussian
// parameter alpha2 with the prefactor of the chosen dimension (kernel hs_msd.*).

#include "fix_msd_origins.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "gather_group.h"
#include "group.h"
#include "update.h"

#include "hs_msd.h"

#include <algorithm>
#include <cstring>
#include <numeric>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int NCOLS = 5;

FixMSDOrigins::FixMSDOrigins(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nframes_max(0), dim(3), axis(-1), per_decade(10), all_lags(false),
    nsample_atoms(-1), nframes(0), full_warned(false), result_frames(-1)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "fix msd/origins", error);
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery < 1) error->all(FLERR, 3, "Fix msd/origins Nevery = {} must be >= 1", nevery);
  nframes_max = utils::inumeric(FLERR, arg[4], false, lmp);
  if (nframes_max < 2)
    error->all(FLERR, 4, "Fix msd/origins Nframes = {} must be >= 2", nframes_max);
  dim = domain->dimension;
  int iarg = 5;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix msd/origins " + kw, error);
    const std::string val = arg[iarg + 1];
    if (kw == "plane") {
      // displacements in the plane normal to this axis (2d analysis of a monolayer)
      if (val == "x")
        axis = 0;
      else if (val == "y")
        axis = 1;
      else if (val == "z")
        axis = 2;
      else
        error->all(FLERR, iarg + 1, "Fix msd/origins plane {} must be x, y or z (its normal)", val);
      dim = 2;
    } else if (kw == "lags") {
      if (val == "all")
        all_lags = true;
      else {
        all_lags = false;
        per_decade = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
        if (per_decade < 1)
          error->all(FLERR, iarg + 1, "Fix msd/origins lags {} must be all or >= 1 per decade",
                     val);
      }
    } else if (kw == "file") {
      file = val;
    } else
      error->all(FLERR, iarg, "Unknown fix msd/origins keyword: {}", kw);
    iarg += 2;
  }
  if (domain->dimension == 2 && axis >= 0 && axis != 2)
    error->all(FLERR, "Fix msd/origins in 2d: the plane is xy (plane z)");

  array_flag = 1;
  size_array_cols = NCOLS;
  size_array_rows = 1;
  size_array_rows_variable = 1;
  extarray = 0;
  global_freq = nevery;
}

int FixMSDOrigins::setmask()
{
  return END_OF_STEP | POST_RUN;
}

void FixMSDOrigins::init()
{
  if (!atom->tag_enable) error->all(FLERR, "Fix msd/origins requires atom IDs");
}

void FixMSDOrigins::setup(int)
{
  if (nframes == 0) sample();
}

void FixMSDOrigins::end_of_step()
{
  sample();
}

// gather unwrapped positions of the group by atom ID onto rank 0
void FixMSDOrigins::sample()
{
  // one sample per time step: under rerun, setup() and end_of_step() both see the first frame
  if (update->ntimestep == last_sample_step) return;
  last_sample_step = update->ntimestep;
  const bigint count = group->count(igroup);
  if (nsample_atoms >= 0 && count != nsample_atoms)
    error->all(FLERR, "Fix msd/origins: the group changed from {} to {} atoms", nsample_atoms,
               count);
  nsample_atoms = count;
  if (nframes >= nframes_max) {
    if (!full_warned && comm->me == 0)
      error->warning(FLERR,
                     "Fix msd/origins {}: {} frames stored, the limit; later samples are "
                     "not used (raise Nframes)",
                     id, nframes);
    full_warned = true;
    return;
  }
  std::vector<tagint> tags;
  std::vector<double> xyz;
  gather_group_unwrapped(lmp, groupbit, false, tags, xyz);
  if (comm->me == 0) {
    for (size_t s = 0; s < tags.size(); s++) {
      const double *r = &xyz[3 * s];
      if (dim == 3)
        frames.insert(frames.end(), {r[0], r[1], r[2]});
      else {
        const int a = axis < 0 ? 2 : axis;
        frames.push_back(r[(a + 1) % 3]);
        frames.push_back(r[(a + 2) % 3]);
      }
    }
  }
  nframes++;
}

void FixMSDOrigins::analyse()
{
  if (result_frames == nframes) return;
  result_frames = nframes;
  result.clear();
  const int n = static_cast<int>(nsample_atoms);
  if (comm->me == 0 && nframes >= 1 && n > 0) {
    HardSphere::MsdResult r;
    if (all_lags)
      r = HardSphere::msd_fft(frames.data(), nframes, n, dim);
    else
      r = HardSphere::msd_direct(frames.data(), nframes, n, dim,
                                 HardSphere::log_lags(nframes, per_decade));
    const double tstep = nevery * update->dt;
    for (size_t q = 0; q < r.lag.size(); q++)
      result.insert(result.end(),
                    {(double) r.lag[q], r.lag[q] * tstep, r.msd[q], r.m4[q], r.alpha2[q]});
  }
  int nres = static_cast<int>(result.size());
  MPI_Bcast(&nres, 1, MPI_INT, 0, world);
  result.resize(nres);
  MPI_Bcast(result.data(), nres, MPI_DOUBLE, 0, world);
  size_array_rows = nres / NCOLS;
}

void FixMSDOrigins::write_file()
{
  if (file.empty() || comm->me != 0) return;
  FILE *fp = fopen(file.c_str(), "w");
  if (!fp)
    error->one(FLERR, "Fix msd/origins: cannot open file {}: {}", file, utils::getsyserror());
  fmt::print(fp, "# fix msd/origins {}: {} atoms, {} frames every {} steps, {}d\n", id,
             nsample_atoms, nframes, nevery, dim);
  fmt::print(fp, "# lag(frames) time msd <dr^4> alpha2\n");
  for (size_t q = 0; q + NCOLS <= result.size(); q += NCOLS)
    fmt::print(fp, "{:.0f} {:.17g} {:.17g} {:.17g} {:.17g}\n", result[q], result[q + 1],
               result[q + 2], result[q + 3], result[q + 4]);
  fclose(fp);
}

void FixMSDOrigins::post_run()
{
  analyse();
  write_file();
  report_peak();
}

// t* at the end of each run: the lag of alpha2's peak over lags 1 .. a third of the samples,
// only when it is an interior maximum; otherwise said as such (no endpoint is taken for it)
void FixMSDOrigins::report_peak()
{
  if (comm->me != 0 || nframes < 4) return;
  HardSphere::MsdResult r;
  for (size_t q = 0; q + NCOLS <= result.size(); q += NCOLS) {
    r.lag.push_back(static_cast<int>(result[q]));
    r.msd.push_back(result[q + 2]);
    r.m4.push_back(result[q + 3]);
    r.alpha2.push_back(result[q + 4]);
  }
  const int hi = std::max(2, nframes / 3);
  const int k = HardSphere::alpha2_peak(r, 1, hi);
  if (k >= 0)
    utils::logmesg(lmp, "Fix msd/origins {}: alpha2 peaks at lag {} samples (time {:.6g}), "
                   "alpha2 = {:.6g}\n",
                   id, r.lag[k], result[NCOLS * k + 1], r.alpha2[k]);
  else
    utils::logmesg(lmp,
                   "Fix msd/origins {}: alpha2 has no interior maximum over lags 1 .. {} "
                   "samples (it falls or rises throughout): no t*\n",
                   id, hi);
}

/* ----------------------------------------------------------------------
   row = lag index, columns: 1 lag in frames, 2 lag time, 3 msd, 4 <dr^4>, 5 alpha2
------------------------------------------------------------------------- */

double FixMSDOrigins::compute_array(int i, int j)
{
  analyse();
  if (i < 0 || j < 0 || j >= NCOLS || (size_t) (i * NCOLS + j) >= result.size()) return 0.0;
  return result[(size_t) i * NCOLS + j];
}

double FixMSDOrigins::memory_usage()
{
  return (double) frames.capacity() * sizeof(double);
}
