/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// pair_style hardsphere: per type pair collision model (normal and tangential restitution) for
// the hard-sphere integrator fix nve/hardsphere. Adds no force; the collisions are resolved by
// the fix. Sets the cutoff from the per-type maximum radius so that neighbor lists and ghost
// atoms cover contact range.

#include "pair_hardsphere.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "memory.h"
#include "modify.h"
#include "potential_file_reader.h"
#include "tokenizer.h"

#include "hs_event_engine.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

using namespace LAMMPS_NS;

static constexpr double INF = std::numeric_limits<double>::infinity();

/* ---------------------------------------------------------------------- */

PairHardsphere::PairHardsphere(LAMMPS *lmp) :
    Pair(lmp), e_n(nullptr), e_t(nullptr), mu(nullptr), roll(nullptr), twist(nullptr),
    maxrad(nullptr), maxrad_all(0.0), table_(new HardSphere::CoeffTable)
{
  single_enable = 0;
  restartinfo = 1;
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
}

PairHardsphere::~PairHardsphere()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(e_n);
    memory->destroy(e_t);
    memory->destroy(mu);
    memory->destroy(roll);
    memory->destroy(twist);
    delete[] maxrad;
  }
  delete table_;
}

/* ----------------------------------------------------------------------
   no forces: collisions are impulsive and resolved by fix nve/hardsphere
------------------------------------------------------------------------- */

void PairHardsphere::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
}

void PairHardsphere::allocate()
{
  allocated = 1;
  const int np1 = atom->ntypes + 1;
  memory->create(setflag, np1, np1, "pair:setflag");
  for (int i = 1; i < np1; i++)
    for (int j = i; j < np1; j++) setflag[i][j] = 0;
  memory->create(cutsq, np1, np1, "pair:cutsq");
  memory->create(e_n, np1, np1, "pair:e_n");
  memory->create(e_t, np1, np1, "pair:e_t");
  memory->create(mu, np1, np1, "pair:mu");
  memory->create(roll, np1, np1, "pair:roll");
  memory->create(twist, np1, np1, "pair:twist");
  for (int i = 0; i < np1; i++)
    for (int j = 0; j < np1; j++) {
      mu[i][j] = INF;
      roll[i][j] = twist[i][j] = 0.0;
    }
  maxrad = new double[np1];
  for (int i = 0; i < np1; i++) maxrad[i] = 0.0;
}

void PairHardsphere::settings(int narg, char **arg)
{
  if (narg > 0)
    error->all(FLERR, 1, "Illegal pair_style hardsphere command: unexpected argument {}", arg[0]);
}

/* ----------------------------------------------------------------------
   pair_coeff I J e_n e_t [mu] [roll mu_r] [twist mu_w]
   pair_coeff * * file.hardsphere name_1 ... name_ntypes
------------------------------------------------------------------------- */

void PairHardsphere::coeff(int narg, char **arg)
{
  if (narg < 3) utils::missing_cmd_args(FLERR, "pair_coeff hardsphere", error);
  if (!allocated) allocate();

  // a parameter file comes as "* * file names...": anything else (or a fourth argument that is
  // a number) is the numeric form, whose values utils::numeric checks
  const bool stars = strcmp(arg[0], "*") == 0 && strcmp(arg[1], "*") == 0;
  const bool file_form =
      stars && !utils::is_double(arg[2]) && !(narg >= 4 && utils::is_double(arg[3]));
  if (file_form) {
    if (narg != 3 + atom->ntypes)
      error->all(FLERR,
                 "Pair_coeff hardsphere with a parameter file needs one material name per atom "
                 "type: expected {} names, got {}",
                 atom->ntypes, narg - 3);
    read_file(arg[2], narg - 3, &arg[3]);
    return;
  }

  if (narg < 4)
    error->all(FLERR,
               "Incorrect number of args for pair_coeff hardsphere: expected I J e_n e_t [mu] "
               "[roll mu_r] [twist mu_w], got {} arguments",
               narg);
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  if (!utils::is_double(arg[2]))
    error->all(FLERR, 2, "Pair_coeff hardsphere e_n = {} is not a number: it must be in [0, 1]",
               arg[2]);
  if (!utils::is_double(arg[3]))
    error->all(FLERR, 3, "Pair_coeff hardsphere e_t = {} is not a number: it must be in [-1, 1]",
               arg[3]);
  const double en = utils::numeric(FLERR, arg[2], false, lmp);
  const double et = utils::numeric(FLERR, arg[3], false, lmp);
  double fr = INF, rr = 0.0, tw = 0.0;
  int iarg = 4;
  if (narg > 4 && strcmp(arg[4], "roll") != 0 && strcmp(arg[4], "twist") != 0) {
    if (!utils::is_double(arg[4]))
      error->all(FLERR, 4, "Pair_coeff hardsphere mu = {} is not a number: it must be >= 0",
                 arg[4]);
    fr = utils::numeric(FLERR, arg[4], false, lmp);
    if (!(fr >= 0.0) || !std::isfinite(fr))
      error->all(FLERR, 4, "Pair_coeff hardsphere mu = {} is out of range: it must be >= 0", fr);
    iarg = 5;
  }
  while (iarg < narg) {
    const bool isroll = strcmp(arg[iarg], "roll") == 0;
    if (!isroll && strcmp(arg[iarg], "twist") != 0)
      error->all(FLERR, iarg, "Unknown pair_coeff hardsphere keyword {}: expected roll or twist",
                 arg[iarg]);
    if (iarg + 2 > narg)
      utils::missing_cmd_args(FLERR, std::string("pair_coeff hardsphere ") + arg[iarg], error);
    if (!utils::is_double(arg[iarg + 1]))
      error->all(FLERR, iarg + 1,
                 "Pair_coeff hardsphere {} = {} is not a number: it must be >= 0 and finite",
                 arg[iarg], arg[iarg + 1]);
    const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (!(v >= 0.0) || !std::isfinite(v))
      error->all(FLERR, iarg + 1,
                 "Pair_coeff hardsphere {} = {} is out of range: it must be >= 0 and finite",
                 arg[iarg], v);
    (isroll ? rr : tw) = v;
    iarg += 2;
  }
  if (en < 0.0 || en > 1.0)
    error->all(FLERR, 2, "Pair_coeff hardsphere e_n = {} is out of range: it must be in [0, 1]",
               en);
  if (et < -1.0 || et > 1.0)
    error->all(FLERR, 3, "Pair_coeff hardsphere e_t = {} is out of range: it must be in [-1, 1]",
               et);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      e_n[i][j] = en;
      e_t[i][j] = et;
      mu[i][j] = fr;
      roll[i][j] = rr;
      twist[i][j] = tw;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients (no type pair set)");
}

/* ----------------------------------------------------------------------
   parameter file: lines "material1 material2 e_n e_t [mu] [roll x] [twist y]"; '#' starts a comment
------------------------------------------------------------------------- */

void PairHardsphere::read_entries(
    LAMMPS *lmp, const char *file,
    std::map<std::pair<std::string, std::string>, std::array<double, NFILE>> &entries,
    std::string &errmsg)
{
  try {
    PotentialFileReader reader(lmp, file, "hardsphere");
    char *line;
    while (errmsg.empty() && (line = reader.next_line(4))) {
      ValueTokenizer values(line);
      std::string m1 = values.next_string();
      std::string m2 = values.next_string();
      const double en = values.next_double();
      const double et = values.next_double();
      // optional mu column, then optional "roll x" and "twist y" pairs
      double fr = INF, rr = 0.0, tw = 0.0;
      if (values.has_next()) {
        std::string tok = values.next_string();
        if (tok != "roll" && tok != "twist") {
          fr = ValueTokenizer(tok).next_double();
          tok = values.has_next() ? values.next_string() : std::string();
        }
        while (!tok.empty() && errmsg.empty()) {
          if (tok != "roll" && tok != "twist") {
            errmsg = fmt::format("Hardsphere parameter file {}: unknown keyword {} for {} {}: "
                                 "expected roll or twist",
                                 file, tok, m1, m2);
            break;
          }
          if (!values.has_next()) {
            errmsg = fmt::format("Hardsphere parameter file {}: {} needs a value for {} {}", file,
                                 tok, m1, m2);
            break;
          }
          const double v = values.next_double();
          if (!(v >= 0.0))
            errmsg = fmt::format("Hardsphere parameter file {}: {} = {} must be >= 0 for {} {}",
                                 file, tok, v, m1, m2);
          (tok == "roll" ? rr : tw) = v;
          tok = values.has_next() ? values.next_string() : std::string();
        }
      }
      if (en < 0.0 || en > 1.0 || et < -1.0 || et > 1.0)
        errmsg = fmt::format("Hardsphere parameter file {}: e_n = {} must be in [0, 1] and "
                             "e_t = {} in [-1, 1] for {} {}",
                             file, en, et, m1, m2);
      if (!(fr >= 0.0))
        errmsg = fmt::format("Hardsphere parameter file {}: mu = {} must be >= 0 for {} {}", file,
                             fr, m1, m2);
      entries[{m1, m2}] = {en, et, fr, rr, tw};
      entries[{m2, m1}] = {en, et, fr, rr, tw};
    }
  } catch (std::exception &e) {
    errmsg = fmt::format("Cannot read hardsphere parameter file {}: {}", file, e.what());
  }
}

bool PairHardsphere::lookup(LAMMPS *lmp, const char *file, const std::string &m1,
                            const std::string &m2, double &en, double &et, double *mu, double *roll,
                            double *twist)
{
  std::string errmsg;
  double v[NFILE] = {0.0, 0.0, INF, 0.0, 0.0};
  if (lmp->comm->me == 0) {
    std::map<std::pair<std::string, std::string>, std::array<double, NFILE>> entries;
    read_entries(lmp, file, entries, errmsg);
    if (errmsg.empty()) {
      auto it = entries.find({m1, m2});
      if (it == entries.end())
        errmsg = fmt::format("Hardsphere parameter file {} has no entry for materials {} {}", file,
                             m1, m2);
      else
        for (int k = 0; k < NFILE; k++) v[k] = it->second[k];
    }
  }
  int len = errmsg.size();
  MPI_Bcast(&len, 1, MPI_INT, 0, lmp->world);
  if (len > 0) {
    errmsg.resize(len);
    MPI_Bcast(&errmsg[0], len, MPI_CHAR, 0, lmp->world);
    lmp->error->all(FLERR, errmsg);
  }
  MPI_Bcast(v, NFILE, MPI_DOUBLE, 0, lmp->world);
  en = v[0];
  et = v[1];
  if (mu && v[2] < INF) *mu = v[2];
  if (roll) *roll = v[3];
  if (twist) *twist = v[4];
  return true;
}

void PairHardsphere::read_file(const char *file, int /*nnames*/, char **names)
{
  // rank 0 reads and looks up; errors are broadcast so that every rank stops cleanly
  const int ntypes = atom->ntypes;
  std::vector<double> vals(NFILE * (ntypes + 1) * (ntypes + 1), -2.0);
  std::string errmsg;
  if (comm->me == 0) {
    std::map<std::pair<std::string, std::string>, std::array<double, NFILE>> entries;
    read_entries(lmp, file, entries, errmsg);
    for (int i = 1; i <= ntypes && errmsg.empty(); i++)
      for (int j = i; j <= ntypes && errmsg.empty(); j++) {
        if (strcmp(names[i - 1], "NULL") == 0 || strcmp(names[j - 1], "NULL") == 0) continue;
        auto it = entries.find({names[i - 1], names[j - 1]});
        if (it == entries.end()) {
          errmsg = fmt::format("Hardsphere parameter file {} has no entry for materials {} {}",
                               file, names[i - 1], names[j - 1]);
          break;
        }
        for (int k = 0; k < NFILE; k++) vals[NFILE * (i * (ntypes + 1) + j) + k] = it->second[k];
      }
  }
  int len = errmsg.size();
  MPI_Bcast(&len, 1, MPI_INT, 0, world);
  if (len > 0) {
    errmsg.resize(len);
    MPI_Bcast(&errmsg[0], len, MPI_CHAR, 0, world);
    error->all(FLERR, errmsg);
  }
  MPI_Bcast(vals.data(), vals.size(), MPI_DOUBLE, 0, world);
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      const double *v = &vals[NFILE * (i * (ntypes + 1) + j)];
      if (v[0] < -1.0) continue;
      e_n[i][j] = v[0];
      e_t[i][j] = v[1];
      mu[i][j] = v[2];
      roll[i][j] = v[3];
      twist[i][j] = v[4];
      setflag[i][j] = 1;
    }
}

/* ---------------------------------------------------------------------- */

void PairHardsphere::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR,
               "Pair style hardsphere requires atom attributes radius and rmass "
               "(use atom_style sphere)");

  // per-type maximum radius from existing atoms and from insertion fixes
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, 0.0), global(ntypes + 1, 0.0);
  for (auto &ifix : modify->get_fix_list()) {
    if (!utils::strmatch(ifix->style, "^pour") && !utils::strmatch(ifix->style, "^deposit"))
      continue;
    for (int i = 1; i <= ntypes; i++) {
      int itype = i;    // extract() overwrites its second argument (the data's dimension)
      auto *r = (double *) ifix->extract("radius", itype);
      if (r && *r > 0.0) local[i] = MAX(local[i], *r);
    }
  }
  double *radius = atom->radius;
  int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) local[type[i]] = MAX(local[type[i]], radius[i]);
  MPI_Allreduce(local.data(), global.data(), ntypes + 1, MPI_DOUBLE, MPI_MAX, world);
  maxrad_all = 0.0;
  for (int i = 1; i <= ntypes; i++) {
    maxrad[i] = global[i];
    maxrad_all = MAX(maxrad_all, maxrad[i]);
  }
  // no neighbor list is requested: the collision engine finds its own candidate pairs

  // the type pairs this style owns are those init_one() is called for (all of them, unless a
  // pair_style hybrid gives some to other styles): the others never collide as hard spheres
  if (table_->ntypes != ntypes) table_->resize(ntypes);
  std::fill(table_->hard.begin(), table_->hard.end(), 0);
}

/* ----------------------------------------------------------------------
   mixing: e_n geometric (default) or arithmetic; e_t geometric with sign when both have the
   same sign, else arithmetic
------------------------------------------------------------------------- */

double PairHardsphere::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    if (mix_flag == SIXTHPOWER)
      error->all(FLERR, "Pair style hardsphere does not support pair_modify mix sixthpower");
    if (setflag[i][i] == 0 || setflag[j][j] == 0)
      error->all(FLERR,
                 "Pair hardsphere coefficients for types {} {} are not set and cannot be "
                 "mixed: set {} {} and {} {} or the pair itself",
                 i, j, i, i, j, j);
    const double ni = e_n[i][i], nj = e_n[j][j], ti = e_t[i][i], tj = e_t[j][j];
    const double fi = mu[i][i], fj = mu[j][j];
    if (mix_flag == ARITHMETIC) {
      e_n[i][j] = 0.5 * (ni + nj);
      e_t[i][j] = 0.5 * (ti + tj);
    } else {
      e_n[i][j] = sqrt(ni * nj);
      e_t[i][j] = (ti * tj >= 0.0) ? ((ti < 0.0 || tj < 0.0) ? -1.0 : 1.0) * sqrt(ti * tj)
                                   : 0.5 * (ti + tj);
    }
    // friction: mixed like e_n when both types give one, the one given otherwise (none given:
    // no cap)
    if (fi < INF && fj < INF)
      mu[i][j] = mix_flag == ARITHMETIC ? 0.5 * (fi + fj) : sqrt(fi * fj);
    else
      mu[i][j] = fi < INF ? fi : fj;
    // rolling and twisting resistance: mixed like e_n (none on either type: none)
    for (double **c : {roll, twist})
      c[i][j] = mix_flag == ARITHMETIC ? 0.5 * (c[i][i] + c[j][j]) : sqrt(c[i][i] * c[j][j]);
  }
  e_n[j][i] = e_n[i][j];
  e_t[j][i] = e_t[i][j];
  mu[j][i] = mu[i][j];
  roll[j][i] = roll[i][j];
  twist[j][i] = twist[i][j];

  // keep the engine's table in sync
  const int ntypes = atom->ntypes;
  if (table_->ntypes != ntypes) table_->resize(ntypes);
  table_->en[i * (ntypes + 1) + j] = table_->en[j * (ntypes + 1) + i] = e_n[i][j];
  table_->et[i * (ntypes + 1) + j] = table_->et[j * (ntypes + 1) + i] = e_t[i][j];
  table_->hard[i * (ntypes + 1) + j] = table_->hard[j * (ntypes + 1) + i] = 1;
  table_->mu[i * (ntypes + 1) + j] = table_->mu[j * (ntypes + 1) + i] = mu[i][j];
  table_->roll[i * (ntypes + 1) + j] = table_->roll[j * (ntypes + 1) + i] = roll[i][j];
  table_->twist[i * (ntypes + 1) + j] = table_->twist[j * (ntypes + 1) + i] = twist[i][j];

  double cut = maxrad[i] + maxrad[j];
  if (cut <= 0.0) cut = 2.0 * maxrad_all;    // type not present yet
  return cut;
}

/* ---------------------------------------------------------------------- */

void PairHardsphere::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&e_n[i][j], sizeof(double), 1, fp);
        fwrite(&e_t[i][j], sizeof(double), 1, fp);
        fwrite(&mu[i][j], sizeof(double), 1, fp);
        fwrite(&roll[i][j], sizeof(double), 1, fp);
        fwrite(&twist[i][j], sizeof(double), 1, fp);
      }
    }
}

void PairHardsphere::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  const bool resist = restart_version >= 1;    // (files of earlier versions: no roll, twist)
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) {
          utils::sfread(FLERR, &e_n[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &e_t[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &mu[i][j], sizeof(double), 1, fp, nullptr, error);
          if (resist) {
            utils::sfread(FLERR, &roll[i][j], sizeof(double), 1, fp, nullptr, error);
            utils::sfread(FLERR, &twist[i][j], sizeof(double), 1, fp, nullptr, error);
          }
        }
        MPI_Bcast(&e_n[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&e_t[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&mu[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&roll[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&twist[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

// (the mixing flag carries the layout's version in its upper bits: 1, with roll and twist)
static constexpr int RESTART_VERSION_SHIFT = 16;

void PairHardsphere::write_restart_settings(FILE *fp)
{
  const int v = mix_flag | (1 << RESTART_VERSION_SHIFT);
  fwrite(&v, sizeof(int), 1, fp);
}

void PairHardsphere::read_restart_settings(FILE *fp)
{
  int v = 0;
  if (comm->me == 0) utils::sfread(FLERR, &v, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&v, 1, MPI_INT, 0, world);
  restart_version = v >> RESTART_VERSION_SHIFT;
  mix_flag = v & ((1 << RESTART_VERSION_SHIFT) - 1);
}

void PairHardsphere::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    fprintf(fp, "%d %g %g", i, e_n[i][i], e_t[i][i]);
    if (mu[i][i] < INF) fprintf(fp, " %g", mu[i][i]);
    if (roll[i][i] > 0.0) fprintf(fp, " roll %g", roll[i][i]);
    if (twist[i][i] > 0.0) fprintf(fp, " twist %g", twist[i][i]);
    fprintf(fp, "\n");
  }
}

void PairHardsphere::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fprintf(fp, "%d %d %g %g", i, j, e_n[i][j], e_t[i][j]);
      if (mu[i][j] < INF) fprintf(fp, " %g", mu[i][j]);
      if (roll[i][j] > 0.0) fprintf(fp, " roll %g", roll[i][j]);
      if (twist[i][j] > 0.0) fprintf(fp, " twist %g", twist[i][j]);
      fprintf(fp, "\n");
    }
}

void *PairHardsphere::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "e_n") == 0) return (void *) e_n;
  if (strcmp(str, "e_t") == 0) return (void *) e_t;
  if (strcmp(str, "mu") == 0) return (void *) mu;
  if (strcmp(str, "roll") == 0) return (void *) roll;
  if (strcmp(str, "twist") == 0) return (void *) twist;
  return nullptr;
}
