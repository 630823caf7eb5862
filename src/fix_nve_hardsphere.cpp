/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// fix nve/hardsphere: kick-drift-kick integration of spheres whose drift resolves predicted
// hard-sphere collisions exactly and in time order (the pkdgrav scheme), with an optional
// uniform acceleration taken into the drift analytically.
//
// Parallel scheme (for now): every rank gathers the group's spheres, sorted by atom ID, and runs
// the same deterministic event loop; each rank keeps the result for its own atoms. Results do not
// depend on the number of ranks. The cost of a drift is that of a serial run.

#include "fix_nve_hardsphere.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pair_hardsphere.h"
#include "update.h"

#include "hs_event_engine.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int NPACK = 15;    // tag type x3 v3 w3 radius rmass lastcoll mask
static constexpr int NWARN_MAX = 10;
static constexpr double NEVER = -1e300;

static const char cite_hardsphere[] =
    "fix nve/hardsphere command (HARDSPHERE plugin): doi:10.1006/icar.1999.6245\n\n"
    "@Article{Richardson2000,\n"
    " author = {D. C. Richardson and T. Quinn and J. Stadel and G. Lake},\n"
    " title = {Direct large-scale N-body simulations of planetesimal dynamics},\n"
    " journal = {Icarus}, year = 2000, volume = 143, pages = {45--59}\n}\n\n";

/* ---------------------------------------------------------------------- */

FixNVEHardsphere::FixNVEHardsphere(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), drift_mode(BALLISTIC), overlap_mode(OVERLAP_ERROR), vmin(0.0), tc(0.0),
    maxevents(1000), shell(0.5), dtv(0.0), dtf(0.0), spin(false), nwarn(0), lastcoll(nullptr), pair(nullptr),
    engine(new HardSphere::EventEngine)
{
  if (lmp->citeme) lmp->citeme->add(cite_hardsphere);
  gravity[0] = gravity[1] = gravity[2] = 0.0;
  gdrift[0] = gdrift[1] = gdrift[2] = 0.0;

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "drift") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere drift", error);
      if (strcmp(arg[iarg + 1], "linear") == 0)
        drift_mode = LINEAR;
      else if (strcmp(arg[iarg + 1], "ballistic") == 0)
        drift_mode = BALLISTIC;
      else
        error->all(FLERR, iarg + 1,
                   "Unknown fix nve/hardsphere drift mode {}: use linear or "
                   "ballistic",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "gravity") == 0) {
      if (iarg + 4 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere gravity", error);
      for (int d = 0; d < 3; d++) gravity[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      iarg += 4;
    } else if (strcmp(arg[iarg], "vmin") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere vmin", error);
      vmin = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (vmin < 0.0)
        error->all(FLERR, iarg + 1, "Fix nve/hardsphere vmin = {} must be >= 0", vmin);
      iarg += 2;
    } else if (strcmp(arg[iarg], "tc") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere tc", error);
      tc = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (tc < 0.0) error->all(FLERR, iarg + 1, "Fix nve/hardsphere tc = {} must be >= 0", tc);
      iarg += 2;
    } else if (strcmp(arg[iarg], "maxevents") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere maxevents", error);
      maxevents = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (maxevents < 1)
        error->all(FLERR, iarg + 1, "Fix nve/hardsphere maxevents = {} must be >= 1", maxevents);
      iarg += 2;
    } else if (strcmp(arg[iarg], "shell") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere shell", error);
      shell = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(shell > 0.0) || shell > 100.0)
        error->all(FLERR, iarg + 1, "Fix nve/hardsphere shell = {} must be > 0 and <= 100",
                   shell);
      iarg += 2;
    } else if (strcmp(arg[iarg], "overlap") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere overlap", error);
      if (strcmp(arg[iarg + 1], "error") == 0)
        overlap_mode = OVERLAP_ERROR;
      else if (strcmp(arg[iarg + 1], "warn") == 0)
        overlap_mode = OVERLAP_WARN;
      else if (strcmp(arg[iarg + 1], "ignore") == 0)
        overlap_mode = OVERLAP_IGNORE;
      else
        error->all(FLERR, iarg + 1,
                   "Unknown fix nve/hardsphere overlap mode {}: use error, warn "
                   "or ignore",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, iarg, "Unknown fix nve/hardsphere keyword: {}", arg[iarg]);
    }
  }

  time_integrate = 1;
  dynamic_group_allow = 0;
  vector_flag = 1;
  size_vector = 10;
  global_freq = 1;
  extvector = 0;
  virial_global_flag = 1;
  thermo_virial = 1;
  restart_global = 1;
  restart_peratom = 1;
  maxexchange = 1;

  for (double &s : step_stats) s = 0.0;
  for (double &s : totals) s = 0.0;

  FixNVEHardsphere::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) lastcoll[i] = NEVER;
}

FixNVEHardsphere::~FixNVEHardsphere()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(lastcoll);
  delete engine;
}

int FixNVEHardsphere::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE;
}

/* ---------------------------------------------------------------------- */

void FixNVEHardsphere::init()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR,
               "Fix nve/hardsphere requires atom attributes radius and rmass "
               "(use atom_style sphere)");
  pair = dynamic_cast<PairHardsphere *>(force->pair_match("hardsphere", 1));
  if (!pair)
    error->all(FLERR,
               "Fix nve/hardsphere requires pair_style hardsphere for its collision "
               "coefficients");
  for (auto &ifix : modify->get_fix_by_style("^gravity")) {
    if (gravity[0] != 0.0 || gravity[1] != 0.0 || gravity[2] != 0.0)
      error->all(FLERR,
                 "Fix nve/hardsphere gravity keyword and fix {} ({}) would count gravity "
                 "twice: use only one of them",
                 ifix->id, ifix->style);
  }
  if (domain->dimension == 2 && gravity[2] != 0.0)
    error->all(FLERR, "Fix nve/hardsphere gravity must have no z component in 2d");

  spin = pair->table().any_rough();
  if (spin && !atom->omega_flag)
    error->all(FLERR, "Fix nve/hardsphere needs atom attribute omega when some e_t != 1");

  HardSphere::EngineParams p;
  p.vmin = vmin;
  p.tc = tc;
  p.max_events_particle = maxevents;
  p.spin = spin;
  p.shell = shell;
  engine->set_params(p);
  engine->set_coeffs(&pair->table());
  reset_dt();
}

void FixNVEHardsphere::reset_dt()
{
  engine->invalidate();
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
  for (int d = 0; d < 3; d++) gdrift[d] = (drift_mode == BALLISTIC) ? gravity[d] : 0.0;
}

double FixNVEHardsphere::current_time() const
{
  return update->atime + (update->ntimestep - update->atimestep) * update->dt;
}

void FixNVEHardsphere::setup(int /*vflag*/)
{
  // each run starts its predictions afresh (so that a run continued from a restart file
  // repeats the uninterrupted one exactly)
  engine->invalidate();
  check_overlaps();
}

/* ----------------------------------------------------------------------
   gather the group's spheres on every rank, in atom ID order
------------------------------------------------------------------------- */

void FixNVEHardsphere::gather()
{
  const int nlocal = atom->nlocal;
  int *mask = atom->mask;
  int nmine = 0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) nmine++;
  sendbuf.resize((size_t) NPACK * nmine);
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double *radius = atom->radius, *rmass = atom->rmass;
  int m = 0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double *b = &sendbuf[(size_t) NPACK * m++];
    b[0] = (double) atom->tag[i];
    b[1] = atom->type[i];
    for (int d = 0; d < 3; d++) {
      b[2 + d] = x[i][d];
      b[5 + d] = v[i][d];
      b[8 + d] = omega ? omega[i][d] : 0.0;
    }
    b[11] = radius[i];
    b[12] = rmass[i];
    b[13] = lastcoll[i];
    b[14] = mask[i];
  }
  const int nprocs = comm->nprocs;
  counts.resize(nprocs);
  displs.resize(nprocs);
  int nsend = NPACK * nmine;
  MPI_Allgather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int ntot = 0;
  for (int p = 0; p < nprocs; p++) {
    displs[p] = ntot;
    ntot += counts[p];
  }
  recvbuf.resize(ntot);
  MPI_Allgatherv(sendbuf.data(), nsend, MPI_DOUBLE, recvbuf.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, world);
  const int n = ntot / NPACK;

  // order by atom ID (the last step's order is usually still right: atoms move between ranks
  // or in LAMMPS's arrays only on reneighboring steps)
  bool sorted = (int) order.size() == n && (int) engine_tags.size() == n;
  for (int s = 0; sorted && s < n; s++)
    sorted = (tagint) recvbuf[(size_t) NPACK * order[s]] == engine_tags[s];
  if (!sorted) {
    order.resize(n);
    for (int k = 0; k < n; k++) order[k] = k;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return recvbuf[(size_t) NPACK * a] < recvbuf[(size_t) NPACK * b];
    });
  }
  engine->resize(n);
  if (engine_tags.size() != (size_t) n) {
    engine_tags.assign(n, -1);
    engine->invalidate();
  }
  const int mystart = displs[comm->me] / NPACK, myend = mystart + nmine;
  slot_of.resize(nmine);
  for (int s = 0; s < n; s++) {
    const int k = order[s];
    const double *b = &recvbuf[(size_t) NPACK * k];
    const auto tag = (tagint) b[0];
    if (engine_tags[s] != tag) {
      engine_tags[s] = tag;
      engine->invalidate();
    }
    engine->type[s] = (int) b[1];
    for (int d = 0; d < 3; d++) {
      engine->x[3 * s + d] = b[2 + d];
      engine->v[3 * s + d] = b[5 + d];
      engine->w[3 * s + d] = b[8 + d];
    }
    engine->radius[s] = b[11];
    engine->mass[s] = b[12];
    engine->last_collision[s] = b[13];
    engine->mask[s] = static_cast<int>(b[14]);
    engine->owned[s] = (k >= mystart && k < myend) ? 1 : 0;
    if (k >= mystart && k < myend) slot_of[k - mystart] = s;
  }

  double lo[3], hi[3];
  bool per[3];
  for (int d = 0; d < 3; d++) {
    lo[d] = domain->boxlo[d];
    hi[d] = domain->boxhi[d];
    per[d] = domain->periodicity[d] != 0;
  }
  if (domain->dimension == 2) per[2] = false;
  engine->set_box(lo, hi, per);
}

void FixNVEHardsphere::scatter()
{
  const int nlocal = atom->nlocal;
  int *mask = atom->mask;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  int m = 0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int s = slot_of[m++];
    for (int d = 0; d < 3; d++) {
      x[i][d] = engine->x[3 * s + d];
      v[i][d] = engine->v[3 * s + d];
      if (spin) omega[i][d] = engine->w[3 * s + d];
    }
    lastcoll[i] = engine->last_collision[s];
  }
}

void FixNVEHardsphere::check_overlaps()
{
  if (overlap_mode == OVERLAP_IGNORE) return;
  gather();
  // spheres behind or inside walls
  auto pen = engine->find_penetrations(1e-9, current_time(), 5);
  if (!pen.empty()) {
    std::string msg =
        fmt::format("Fix nve/hardsphere found spheres behind walls at step {}:", update->ntimestep);
    for (const auto &p : pen) {
      const double *b = &recvbuf[(size_t) NPACK * order[p.i]];
      msg += fmt::format(" atom {} ({:.8g} {:.8g} {:.8g}) is behind fix {} by {:.3g};",
                         (tagint) b[0], b[2], b[3], b[4], source_names[p.source], p.depth);
    }
    if (pen.size() >= 5) msg += " (first 5 shown)";
    msg += " Move the atoms or the walls, or use 'overlap warn' or 'overlap ignore'";
    if (overlap_mode == OVERLAP_ERROR) error->all(FLERR, msg);
    if (comm->me == 0) error->warning(FLERR, msg);
  }
  auto ov = engine->find_overlaps(1e-10, 5);
  if (ov.empty()) return;
  std::string msg =
      fmt::format("Fix nve/hardsphere found overlapping spheres at step {}:", update->ntimestep);
  for (const auto &o : ov) {
    const double *bi = &recvbuf[(size_t) NPACK * order[o.i]];
    const double *bj = &recvbuf[(size_t) NPACK * order[o.j]];
    msg += fmt::format(" atoms {} ({:.6g} {:.6g} {:.6g}) and {} ({:.6g} {:.6g} {:.6g}) overlap by "
                       "{:.3g};",
                       (tagint) bi[0], bi[2], bi[3], bi[4], (tagint) bj[0], bj[2], bj[3], bj[4],
                       o.depth);
  }
  if (ov.size() >= 5) msg += " (first 5 shown)";
  msg += " Use 'overlap warn' or 'overlap ignore' to let approaching overlapping pairs collide "
         "at once and receding ones separate";
  if (overlap_mode == OVERLAP_ERROR) error->all(FLERR, msg);
  if (comm->me == 0) error->warning(FLERR, msg);
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   half kick by the forces (and torques) of other styles, and by gravity in linear drift mode
------------------------------------------------------------------------- */

void FixNVEHardsphere::kick()
{
  double **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  double *rmass = atom->rmass, *radius = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool kick_g = (drift_mode == LINEAR);
  const bool rot = spin && atom->torque_flag;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / rmass[i];
    for (int d = 0; d < 3; d++) {
      v[i][d] += dtfm * f[i][d];
      if (kick_g) v[i][d] += 0.5 * dtv * gravity[d];
    }
    if (rot) {
      const double dtirot = dtf / (0.4 * rmass[i] * radius[i] * radius[i]);
      for (int d = 0; d < 3; d++) omega[i][d] += dtirot * torque[i][d];
    }
  }
}

void FixNVEHardsphere::initial_integrate(int vflag)
{
  kick();

  // drift with collisions; predictions are kept from step to step and started afresh every
  // REFRESH steps (bounding the engine's internal clock) and after every restart file written
  if (update->ntimestep % REFRESH == 0) engine->invalidate();
  gather();
  // the drift covers [t - dt, t]: update->ntimestep is already the step being completed
  HardSphere::StepStats st = engine->step(dtv, gdrift, current_time() - dtv);
  if (st.aborted) {
    const int s = st.max_events_index;
    error->all(FLERR,
               "Fix nve/hardsphere: more than {:.0f} events in one step at step {} "
               "(sphere at {:.6g} {:.6g} {:.6g} had {} events): reduce the time step or raise "
               "vmin/tc",
               engine->params().max_events_factor * (engine->n + 100.0), update->ntimestep,
               s >= 0 ? engine->x[3 * s] : 0.0, s >= 0 ? engine->x[3 * s + 1] : 0.0,
               s >= 0 ? engine->x[3 * s + 2] : 0.0, s >= 0 ? engine->events[s] : 0);
  }
  scatter();

  step_stats[0] = st.collisions;
  step_stats[1] = st.source_events;
  step_stats[2] = st.max_events;
  step_stats[3] = st.dissipated * force->mvv2e;
  totals[0] += st.collisions;
  totals[1] += st.source_events;
  totals[2] += st.dissipated * force->mvv2e;
  totals[3] += st.vmin_hits;
  totals[4] += st.tc_hits;
  totals[5] += st.cap_hits;
  totals[6] += st.expansions;

  if (st.cap_hits > 0 && nwarn < NWARN_MAX && comm->me == 0) {
    const int s = st.max_events_index;
    nwarn++;
    error->warning(FLERR,
                   "Fix nve/hardsphere: {} collisions made elastic at step {} because "
                   "spheres reached maxevents = {} (the busiest had {} events near {:.6g} "
                   "{:.6g} {:.6g}){}",
                   st.cap_hits, update->ntimestep, maxevents, st.max_events, engine->x[3 * s],
                   engine->x[3 * s + 1], engine->x[3 * s + 2],
                   nwarn == NWARN_MAX ? "; further warnings suppressed" : "");
  }

  // collisional virial: impulses averaged over the step (force = impulse / dt)
  v_init(vflag);
  if (vflag_global) {
    const double scale = 1.0 / (dtv * force->ftm2v);
    for (int k = 0; k < 6; k++) virial[k] = st.virial[k] * scale;
  }
}

void FixNVEHardsphere::final_integrate()
{
  kick();
}

/* ----------------------------------------------------------------------
   1 collisions this step, 2 total collisions, 3 wall events this step, 4 total wall events,
   5 max events of one sphere this step, 6 energy dissipated this step, 7 total dissipated,
   8 vmin activations, 9 TC activations, 10 maxevents activations (totals)
------------------------------------------------------------------------- */

double FixNVEHardsphere::compute_vector(int n)
{
  const double values[10] = {step_stats[0], totals[0], step_stats[1], totals[1], step_stats[2],
                             step_stats[3], totals[2], totals[3],     totals[4], totals[5]};
  return (n >= 0 && n < 10) ? values[n] : 0.0;
}

void FixNVEHardsphere::add_source(HardSphere::EventSource *s, const std::string &name)
{
  remove_source(s);
  engine->add_source(s);
  sources.push_back(s);
  source_names.push_back(name);
}

void FixNVEHardsphere::remove_source(HardSphere::EventSource *s)
{
  engine->remove_source(s);
  for (size_t k = 0; k < sources.size(); k++)
    if (sources[k] == s) {
      sources.erase(sources.begin() + k);
      source_names.erase(source_names.begin() + k);
      k--;
    }
}

const std::vector<int> &FixNVEHardsphere::engine_mask() const
{
  return engine->mask;
}

tagint FixNVEHardsphere::tag_of(int s) const
{
  if (s < 0 || s >= static_cast<int>(order.size())) return -1;
  return static_cast<tagint>(recvbuf[(size_t) NPACK * order[s]]);
}

/* ----------------------------------------------------------------------
   restart: global totals; per-atom time of last collision
------------------------------------------------------------------------- */

void FixNVEHardsphere::write_restart(FILE *fp)
{
  // the continued run starts its predictions afresh at this step: so does this one
  engine->invalidate();
  if (comm->me == 0) {
    int size = NTOTALS * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(totals, sizeof(double), NTOTALS, fp);
  }
}

void FixNVEHardsphere::restart(char *buf)
{
  memcpy(totals, buf, NTOTALS * sizeof(double));
}

void FixNVEHardsphere::grow_arrays(int nmax)
{
  memory->grow(lastcoll, nmax, "nve/hardsphere:lastcoll");
}

void FixNVEHardsphere::copy_arrays(int i, int j, int /*delflag*/)
{
  lastcoll[j] = lastcoll[i];
}

void FixNVEHardsphere::set_arrays(int i)
{
  lastcoll[i] = NEVER;
}

int FixNVEHardsphere::pack_exchange(int i, double *buf)
{
  buf[0] = lastcoll[i];
  return 1;
}

int FixNVEHardsphere::unpack_exchange(int nlocal, double *buf)
{
  lastcoll[nlocal] = buf[0];
  return 1;
}

int FixNVEHardsphere::pack_restart(int i, double *buf)
{
  buf[0] = 2;
  buf[1] = lastcoll[i];
  return 2;
}

void FixNVEHardsphere::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  lastcoll[nlocal] = extra[nlocal][m + 1];
}

int FixNVEHardsphere::size_restart(int /*nlocal*/)
{
  return 2;
}

int FixNVEHardsphere::maxsize_restart()
{
  return 2;
}

double FixNVEHardsphere::memory_usage()
{
  return (double) atom->nmax * sizeof(double) + (double) recvbuf.capacity() * sizeof(double) +
      engine->memory_bytes();
}
