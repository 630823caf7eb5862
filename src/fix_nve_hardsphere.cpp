/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// fix nve/hardsphere: kick-drift-kick integration of spheres whose drift resolves predicted
// hard-sphere collisions exactly and in time order (the pkdgrav scheme), with an optional
// uniform acceleration taken into the drift analytically.
//
// Parallel schemes:
// - replicated: every rank gathers the group's spheres, sorted by atom ID, and runs the same
//   deterministic event loop; each rank keeps the result for its own atoms. The cost of a drift
//   is that of a serial run.
// - domain: each rank runs the event loop on its own spheres and the ghost atoms LAMMPS gives
//   it (their state forwarded by this fix, in their owners' unwrapped frame). After the step the
//   owners' histories of the ghosts (every event with the state after it) are forwarded; where
//   a ghost that met one of this rank's spheres (or whose owner says it met one) moved
//   otherwise than its owner says, the step is replayed with every ghost following its owner's
//   history. Each round settles at least the earliest disagreement, so the rounds end; the
//   event arithmetic is canonical (see hs_event_engine.h), so the agreed result is the same
//   on any number of ranks, to the last bit.

#include "fix_nve_hardsphere.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "output.h"
#include "pair_hardsphere.h"
#include "pair_hybrid.h"
#include "thermo.h"
#include "update.h"

#include "hs_event_engine.h"
#include "hs_vec3.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;

// tag type x3 v3 w3 radius rmass lastcoll mask, and with contact yes accel3 (npack())
static constexpr int NPACK = 15, NPACK_CONTACT = 18;
static constexpr int NWARN_MAX = 10;
static constexpr double NEVER = -1e300;

static const char cite_hardsphere[] =
    "fix nve/hardsphere command (HARDSPHERE plugin): doi:10.1006/icar.1999.6245\n\n"
    "@Article{Richardson2000,\n"
    " author = {D. C. Richardson and T. Quinn and J. Stadel and G. Lake},\n"
    " title = {Direct large-scale N-body simulations of planetesimal dynamics},\n"
    " journal = {Icarus}, year = 2000, volume = 143, pages = {45--59}\n}\n\n";

// Fix styles that change no atom's position, velocity or properties between two steps (they
// read atoms, store values, write output, stop the run, or are this package's walls, which
// move no atom). With only these besides fix nve/hardsphere, and no forces, the one-rank
// hand-over skips comparing the atoms with the engine's copy.
static const char *const READ_ONLY_FIXES[] = {"wall/hardsphere",
                                              "msd/origins",
                                              "strings",
                                              "ave/time",
                                              "ave/atom",
                                              "ave/histo",
                                              "ave/histo/weight",
                                              "ave/chunk",
                                              "ave/correlate",
                                              "ave/correlate/long",
                                              "print",
                                              "halt",
                                              "vector",
                                              "store/state",
                                              "STORE/ATOM",
                                              "STORE/GLOBAL",
                                              "STORE/LOCAL",
                                              "DUMMY"};

static bool read_only_fix(const char *style)
{
  for (const char *name : READ_ONLY_FIXES)
    if (strcmp(style, name) == 0) return true;
  return false;
}

/* ---------------------------------------------------------------------- */

FixNVEHardsphere::FixNVEHardsphere(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), drift_mode(BALLISTIC), overlap_mode(OVERLAP_ERROR), vmin(0.0), tc(0.0),
    maxevents(1000), shell(0.5), contacts(false), contact_gap(1e-3), contact_speed(0.0),
    contact_tol(1e-10), contact_iter(1000), capture(2), captures_total(0.0), contact_warned(false),
    contact_local(nullptr), contact_local_max(0), parallel_mode(REPLICATED), maxrounds(100),
    ghost_depth(4.0), dtv(0.0), dtf(0.0), spin(false), nwarn(0), lastcoll(nullptr), pair(nullptr),
    engine(new HardSphere::EventEngine), fwd(nullptr), anc(nullptr), fwd_mode(FWD_STATE),
    fwd_chunk(0), rbar(0.0), rounds_last(0), rounds_max(0), travel_max(0.0), travel_round(0.0),
    rmax_group(0.0), epoch_time(0.0), tnow(0.0), epoch_reset(true), set_built(-1), set_nlocal(-1),
    comm_doubles(0.0), comm_last(0.0)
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
        error->all(FLERR, iarg + 1, "Fix nve/hardsphere shell = {} must be > 0 and <= 100", shell);
      iarg += 2;
    } else if (strcmp(arg[iarg], "parallel") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere parallel", error);
      if (strcmp(arg[iarg + 1], "replicated") == 0)
        parallel_mode = REPLICATED;
      else if (strcmp(arg[iarg + 1], "domain") == 0)
        parallel_mode = DOMAIN;
      else
        error->all(FLERR, iarg + 1,
                   "Unknown fix nve/hardsphere parallel mode {}: use domain or replicated",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "ghost") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere ghost", error);
      ghost_depth = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (ghost_depth < 0.0 || ghost_depth > 100.0)
        error->all(FLERR, iarg + 1, "Fix nve/hardsphere ghost = {} must be >= 0 and <= 100",
                   ghost_depth);
      iarg += 2;
    } else if (strcmp(arg[iarg], "rounds") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere rounds", error);
      maxrounds = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (maxrounds < 2 || maxrounds > 1000000)
        error->all(FLERR, iarg + 1, "Fix nve/hardsphere rounds = {} must be >= 2 and <= 1000000",
                   maxrounds);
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
    } else if (strcmp(arg[iarg], "contact") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere contact", error);
      contacts = utils::logical(FLERR, arg[iarg + 1], false, lmp) != 0;
      iarg += 2;
    } else if (strcmp(arg[iarg], "contact_gap") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere contact_gap", error);
      contact_gap = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(contact_gap >= 0.0) || contact_gap > 0.1)
        error->all(FLERR, iarg + 1,
                   "Fix nve/hardsphere contact_gap = {} must be >= 0 and <= 0.1 (radii)",
                   contact_gap);
      iarg += 2;
    } else if (strcmp(arg[iarg], "contact_speed") == 0) {
      if (iarg + 2 > narg)
        utils::missing_cmd_args(FLERR, "fix nve/hardsphere contact_speed", error);
      contact_speed = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(contact_speed >= 0.0) || !std::isfinite(contact_speed))
        error->all(FLERR, iarg + 1,
                   "Fix nve/hardsphere contact_speed = {} must be >= 0 (0: automatic)",
                   contact_speed);
      iarg += 2;
    } else if (strcmp(arg[iarg], "contact_tol") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere contact_tol", error);
      contact_tol = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(contact_tol >= 1e-15) || contact_tol > 0.1)
        error->all(FLERR, iarg + 1,
                   "Fix nve/hardsphere contact_tol = {} must be >= 1e-15 and <= 0.1", contact_tol);
      iarg += 2;
    } else if (strcmp(arg[iarg], "contact_iter") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere contact_iter", error);
      contact_iter = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (contact_iter < 1 || contact_iter > 100000000)
        error->all(FLERR, iarg + 1, "Fix nve/hardsphere contact_iter = {} must be >= 1 and <= 1e8",
                   contact_iter);
      iarg += 2;
    } else if (strcmp(arg[iarg], "sleep") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere sleep", error);
      sleep_steps = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (sleep_steps < 0 || sleep_steps > 100000000)
        error->all(FLERR, iarg + 1,
                   "Fix nve/hardsphere sleep = {} must be >= 0 (0: never) and <= 1e8 steps",
                   sleep_steps);
      iarg += 2;
    } else if (strcmp(arg[iarg], "sleep_speed") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere sleep_speed", error);
      sleep_speed = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(sleep_speed >= 0.0) || !std::isfinite(sleep_speed))
        error->all(FLERR, iarg + 1,
                   "Fix nve/hardsphere sleep_speed = {} must be >= 0 (0: automatic)", sleep_speed);
      iarg += 2;
    } else if (strcmp(arg[iarg], "capture") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix nve/hardsphere capture", error);
      capture = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (capture < 1 || capture > 1000000)
        error->all(FLERR, iarg + 1, "Fix nve/hardsphere capture = {} must be >= 1 and <= 1e6",
                   capture);
      iarg += 2;
    } else {
      error->all(FLERR, iarg, "Unknown fix nve/hardsphere keyword: {}", arg[iarg]);
    }
  }

  time_integrate = 1;
  dynamic_group_allow = 0;
  // the potential energy of the uniform 'gravity' keyword, in thermo's pe and etotal (as fix
  // gravity/tree's; fix_modify energy no leaves it out)
  scalar_flag = 1;
  extscalar = 1;
  energy_global_flag = 1;
  thermo_energy = 1;
  vector_flag = 1;
  size_vector = 19;
  global_freq = 1;
  extvector = 0;
  virial_global_flag = 1;
  thermo_virial = 1;
  restart_global = 1;
  restart_peratom = 1;
  if (contacts) {
    // the enduring contacts of the last step, for dump local (listed by rank 0)
    local_flag = 1;
    local_freq = 1;
    size_local_cols = 9;
    size_local_rows = 0;
  }
  create_attribute = 1;    // set_arrays() for atoms created later
  maxexchange = 1 + NANC;
  comm_forward = std::max(NFWD, 1 + HCHUNK * NHIST);

  for (double &s : step_stats) s = 0.0;
  for (double &s : contact_stats) s = 0.0;
  if (contacts && parallel_mode == DOMAIN)
    error->all(FLERR,
               "Fix nve/hardsphere contact yes works with parallel replicated only (parallel "
               "domain does not hold enduring contacts yet)");
  for (double &s : totals) s = 0.0;
  for (double &s : virial) s = 0.0;    // thermo may read it before the first step sets it

  FixNVEHardsphere::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) FixNVEHardsphere::set_arrays(i);
}

FixNVEHardsphere::~FixNVEHardsphere()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(lastcoll);
  memory->destroy(fwd);
  memory->destroy(anc);
  memory->destroy(contact_local);
  delete engine;
}

int FixNVEHardsphere::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE | PRE_EXCHANGE | PRE_NEIGHBOR;
}

/* ---------------------------------------------------------------------- */

void FixNVEHardsphere::init()
{
  engine_synced = false;
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR,
               "Fix nve/hardsphere requires atom attributes radius and rmass "
               "(use atom_style sphere)");
  pair = dynamic_cast<PairHardsphere *>(force->pair_match("hardsphere", 1));
  if (!pair)
    error->all(FLERR,
               "Fix nve/hardsphere requires pair_style hardsphere for its collision "
               "coefficients");
  check_hybrid();
  // LAMMPS's uniform fix gravity (and its accelerated variants), not this package's
  // self-gravity between the spheres (gravity/tree), which the keyword adds to
  for (auto &ifix : modify->get_fix_by_style("^gravity")) {
    if (utils::strmatch(ifix->style, "^gravity/tree")) continue;
    if (gravity[0] != 0.0 || gravity[1] != 0.0 || gravity[2] != 0.0)
      error->all(FLERR,
                 "Fix nve/hardsphere gravity keyword and fix {} ({}) would count gravity "
                 "twice: use only one of them",
                 ifix->id, ifix->style);
  }
  if (domain->dimension == 2 && gravity[2] != 0.0)
    error->all(FLERR, "Fix nve/hardsphere gravity must have no z component in 2d");
  if (!(update->dt > 0.0))
    error->all(FLERR,
               "Fix nve/hardsphere needs a positive time step (timestep = {}): collisions are "
               "predicted forward in time",
               update->dt);
  check_integrators();
  check_sizes();

  // spins from the pair table here; setup() adds the walls (they join in their own init())
  spin = pair->table().any_rough();
  if (spin && !atom->omega_flag)
    error->all(FLERR,
               "Fix nve/hardsphere needs atom attribute omega when some pair e_t != 1 "
               "(use atom_style sphere)");

  HardSphere::EngineParams p;
  p.vmin = vmin;
  p.tc = tc;
  p.max_events_particle = maxevents;
  p.spin = spin;
  p.shell = shell;
  p.contacts = contacts;
  p.contact_gap = contact_gap;
  p.contact_speed = contact_speed;
  p.contact_tol = contact_tol;
  p.contact_iter = contact_iter;
  p.capture = capture;
  p.sleep_steps = sleep_steps;
  p.sleep_speed = sleep_speed;
  engine->set_params(p);
  contact_warned = false;
  engine->set_coeffs(&pair->table());
  reset_dt();

  if (parallel_mode == DOMAIN) {
    if (domain->triclinic)
      error->all(FLERR, "Fix nve/hardsphere parallel domain needs an orthogonal box");
    // ghost atoms far enough out that no sphere of another rank that is not a ghost here can
    // reach one of ours within a step: twice the largest radius plus twice the travel
    double rmax = 0.0, vmax = 0.0;
    double *radius = atom->radius, **v = atom->v;
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit) {
        rmax = std::max(rmax, radius[i]);
        vmax = std::max(vmax, std::sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]));
      }
    double in[2] = {rmax, vmax}, out[2];
    MPI_Allreduce(in, out, 2, MPI_DOUBLE, MPI_MAX, world);
    const double g =
        std::sqrt(gravity[0] * gravity[0] + gravity[1] * gravity[1] + gravity[2] * gravity[2]);
    const double travel = std::max(out[0], 4.0 * out[1] * update->dt + g * update->dt * update->dt);
    // deeper ghost layers let a rank's own view of its ghosts be right more often (fewer
    // replays): at least ghost_depth largest diameters
    const double need =
        std::max(2.0 * out[0] + 2.0 * std::max(travel, travel_max), ghost_depth * 2.0 * out[0]) +
        neighbor->skin;
    if (need > comm->cutghostuser) {
      comm->cutghostuser = need;
      if (comm->me == 0)
        utils::logmesg(lmp,
                       "Fix nve/hardsphere {}: ghost atoms out to {:.6g} (comm_modify "
                       "cutoff) so that spheres of other ranks within reach of a step are "
                       "seen\n",
                       id, need);
    }
    // the positions as they are before the run's setup (which may balance the ranks): the
    // reference that restore_positions() sets back to
    for (int i = 0; i < atom->nlocal; i++)
      for (int d = 0; d < 3; d++) anc[i][7 + d] = atom->x[i][d];
  }
}

namespace {
// The type-pair map of a pair_style hybrid (protected there), through a member pointer
struct HybridMap : PairHybrid {
  static int count(PairHybrid *p, int i, int j)
  {
    int **PairHybrid::*nmap = &HybridMap::nmap;
    return (p->*nmap)[i][j];
  }
};
}    // namespace

// Under pair_style hybrid the type pairs of other sub-styles meet through those styles' forces
// only (pair_hardsphere's init_one() marks the pairs it owns). A pair that hardsphere shares
// with another style (hybrid/overlay, hybrid/scaled) cannot work: an impulsive collision and a
// contact force on the same contact.
void FixNVEHardsphere::check_hybrid()
{
  auto *hybrid = dynamic_cast<PairHybrid *>(force->pair);
  if (!hybrid) return;
  const auto &t = pair->table();
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (t.collides(i, j) && HybridMap::count(hybrid, i, j) > 1)
        error->all(FLERR,
                   "Fix nve/hardsphere: pair_style {} gives type pair {} {} to hardsphere and to "
                   "another style; a pair must either collide as hard spheres or feel forces, "
                   "not both (use pair_style hybrid, one style per pair)",
                   force->pair_style, i, j);
}

// No other fix may integrate this fix's atoms (they would move through each other), and the
// engine holds all the group's spheres: a second fix nve/hardsphere would not see this one's.
void FixNVEHardsphere::check_integrators()
{
  for (auto &ifix : modify->get_fix_list()) {
    if (ifix == this || !ifix->time_integrate) continue;
    if (utils::strmatch(ifix->style, "^nve/hardsphere"))
      error->all(FLERR,
                 "Fix nve/hardsphere {}: fix {} is a second fix nve/hardsphere; use one for all "
                 "the spheres (their collisions are resolved in one event loop)",
                 id, ifix->id);
    bigint both = 0, nboth = 0;
    for (int i = 0; i < atom->nlocal; i++)
      if ((atom->mask[i] & groupbit) && (atom->mask[i] & ifix->groupbit)) both++;
    MPI_Allreduce(&both, &nboth, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    if (nboth > 0)
      error->all(FLERR,
                 "Fix nve/hardsphere {}: {} of its atoms are also integrated by fix {} ({}); an "
                 "atom may have only one integrator",
                 id, nboth, ifix->id, ifix->style);
  }
}

// Sizes against the box and the neighbor settings: a sphere wider than a periodic box would
// overlap its own image; a skin or ghost cutoff far larger than the spheres makes LAMMPS build
// huge neighbor bins and ghost layers (a slow or seemingly hung set-up).
void FixNVEHardsphere::check_sizes()
{
  double rmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) rmax = std::max(rmax, atom->radius[i]);
  double all;
  MPI_Allreduce(&rmax, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  rmax = all;
  for (int d = 0; d < domain->dimension; d++)
    if (domain->periodicity[d] && 2.0 * rmax > domain->prd[d])
      error->all(FLERR,
                 "Fix nve/hardsphere {}: the largest sphere (diameter {:.6g}) is wider than the "
                 "periodic box in {} ({:.6g}): it would overlap its own image",
                 id, 2.0 * rmax, "xyz"[d], domain -> prd[d]);
  if (rmax > 0.0 && comm->me == 0) {
    const double dmax = 2.0 * rmax;
    if (neighbor->skin > 20.0 * dmax)
      error->warning(FLERR,
                     "Fix nve/hardsphere {}: the neighbor skin {:.6g} is {:.3g} times the largest "
                     "sphere diameter {:.6g}; LAMMPS's bins and ghost layers will be very large "
                     "(slow set-up): use for example 'neighbor {:.3g} bin'",
                     id, neighbor->skin, neighbor->skin / dmax, dmax, 0.5 * dmax);
    if (comm->cutghostuser > 20.0 * dmax + neighbor->skin)
      error->warning(FLERR,
                     "Fix nve/hardsphere {}: the ghost cutoff {:.6g} (comm_modify cutoff) is "
                     "{:.3g} times the largest sphere diameter {:.6g}: ghost layers will be "
                     "very large (slow set-up)",
                     id, comm->cutghostuser, comm->cutghostuser / dmax, dmax);
  }
}

// A sphere beyond a fixed ('f') boundary of the box after a drift (a wall moved it out, or
// nothing held it in): said here, with the atom and where, instead of LAMMPS's later "Lost
// atoms" (unless thermo_modify lost says otherwise).
void FixNVEHardsphere::check_containment()
{
  if (!any_fixed_bound || output->thermo->lostflag != Thermo::ERROR) return;
  double **x = atom->x;
  const int dims = domain->dimension;
  int out = -1, wdim = 0;    // this rank's first atom outside, and the dimension
  for (int i = 0; i < atom->nlocal && out < 0; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    for (int d = 0; d < dims; d++)
      if ((domain->boundary[d][0] == 1 && x[i][d] < domain->boxlo[d]) ||
          (domain->boundary[d][1] == 1 && x[i][d] >= domain->boxhi[d])) {
        out = i;
        wdim = d;
        break;
      }
  }
  const tagint mine = out >= 0 ? atom->tag[out] : MAXTAGINT;
  tagint first = mine;
  MPI_Allreduce(&mine, &first, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (first == MAXTAGINT) return;
  double where[4] = {0.0, 0.0, 0.0, 0.0}, w[4];
  if (mine == first) {
    for (int d = 0; d < 3; d++) where[d] = x[out][d];
    where[3] = wdim;
  }
  MPI_Allreduce(where, w, 4, MPI_DOUBLE, MPI_SUM, world);
  const int d = static_cast<int>(w[3]);
  const char axis = "xyz"[d];
  error->all(FLERR,
             "Fix nve/hardsphere {}: atom {} left the box through its fixed {} boundary at step "
             "{} (at {:.6g} {:.6g} {:.6g}; the box is {:.6g} to {:.6g} in {}): a moving wall took "
             "it beyond the box, or nothing holds it in (a wall, or boundary s or m)",
             id, first, axis, update->ntimestep, w[0], w[1], w[2], domain->boxlo[d],
             domain->boxhi[d], axis);
}

// Only at reneighboring does LAMMPS drop atoms outside a fixed boundary: the check runs just
// before (no reduction on the other steps).
void FixNVEHardsphere::pre_exchange()
{
  check_containment();
}

void FixNVEHardsphere::reset_dt()
{
  if (!(update->dt > 0.0))
    error->all(FLERR,
               "Fix nve/hardsphere needs a positive time step (timestep = {}): collisions are "
               "predicted forward in time",
               update->dt);
  engine->wake_all();
  engine->invalidate();
  epoch_reset = true;
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
  for (int d = 0; d < 3; d++) gdrift[d] = (drift_mode == BALLISTIC) ? gravity[d] : 0.0;
}

double FixNVEHardsphere::current_time() const
{
  return update->atime + (update->ntimestep - update->atimestep) * update->dt;
}

void FixNVEHardsphere::setup(int vflag)
{
  engine_synced = false;
  // no collision before the first step: a zero collisional virial at step 0
  v_init(vflag);
  for (double &s : virial) s = 0.0;
  // spins follow from every source of rough contacts: the pairs and the walls, which have
  // joined by now
  bool rough = pair->table().any_rough();
  for (size_t k = 0; k < sources.size(); k++)
    if (sources[k]->rough()) {
      if (!atom->omega_flag)
        error->all(FLERR,
                   "Fix nve/hardsphere needs atom attribute omega: wall {} has e_t != 1 (use "
                   "atom_style sphere)",
                   source_names[k]);
      rough = true;
    }
  if (rough != spin) {
    spin = rough;
    HardSphere::EngineParams p = engine->params();
    p.spin = spin;
    engine->set_params(p);
  }
  if (contacts && spin && !friction_warned && comm->me == 0) {
    // rough enduring contacts without mu stick with unbounded friction: a sphere wedged by a
    // moving wall against another surface then has no solution
    std::vector<std::string> sticky;
    const auto &table = pair->table();
    for (int i = 1; i <= atom->ntypes; i++)
      for (int j = i; j <= atom->ntypes; j++)
        if (table.collides(i, j) && table.e_t(i, j) != 1.0 && std::isinf(table.friction(i, j)))
          sticky.push_back(fmt::format("type pair {} {}", i, j));
    for (size_t k = 0; k < sources.size(); k++)
      if (sources[k]->rough() && std::isinf(sources[k]->friction()))
        sticky.push_back("wall " + source_names[k]);
    if (!sticky.empty()) {
      friction_warned = true;
      error->warning(FLERR,
                     "Fix nve/hardsphere contact yes: {}{} {} e_t != 1 and no friction "
                     "coefficient: {} enduring contacts stick with unbounded friction, which has "
                     "no solution where a moving wall wedges a sphere against another surface "
                     "(the solve then fails and spheres enter the walls); give mu (pair_coeff, "
                     "fix wall/hardsphere mu)",
                     sticky[0],
                     sticky.size() > 1 ? fmt::format(" and {} more", sticky.size() - 1) : "",
                     sticky.size() > 1 ? "have" : "has", sticky.size() > 1 ? "their" : "its");
    }
  }
  // each run starts its predictions afresh (so that a run continued from a restart file
  // repeats the uninterrupted one exactly), with every group of enduring contacts awake
  engine->wake_all();
  engine->invalidate();
  epoch_reset = true;
  if (parallel_mode == DOMAIN) {
    // the shell margin from the smallest and largest radius (exact on any number of ranks)
    double in[2] = {-1e300, -1e300}, out[2];
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit) {
        in[0] = std::max(in[0], -atom->radius[i]);
        in[1] = std::max(in[1], atom->radius[i]);
      }
    MPI_Allreduce(in, out, 2, MPI_DOUBLE, MPI_MAX, world);
    rbar = out[1] > -1e300 ? 0.5 * (out[1] - out[0]) : 0.0;
    rmax_group = std::max(out[1], 0.0);
    check_reach(true);
  }
  check_overlaps();
  const auto adapts = modify->get_fix_by_style("^adapt");
  adapt_id = adapts.empty() ? std::string() : std::string(adapts[0]->id);
  any_fixed_bound = false;
  for (int d = 0; d < domain->dimension; d++)
    if (domain->boundary[d][0] == 1 || domain->boundary[d][1] == 1) any_fixed_bound = true;
  // nothing but this pair style (which adds no force between events) and no fix that adds
  // forces: every force and torque is zero, and the kicks are skipped (they would change
  // nothing)
  forces_zero = force->pair && utils::strmatch(force->pair_style, "^hardsphere$") && !force->bond &&
      !force->angle && !force->dihedral && !force->improper && !force->kspace &&
      modify->n_pre_force == 0 && modify->n_pre_reverse == 0 && modify->n_post_force_any == 0;
  // no kicks, and every other fix one that only reads atoms (or walls, which move no atom):
  // between two steps without reneighboring nothing but this fix changes an atom, and the
  // hand-over need not compare them (one rank; see gather_same_atoms())
  outside_still = forces_zero && drift_mode != LINEAR;
  for (const auto &f : modify->get_fix_list())
    if (f != this && !read_only_fix(f->style)) outside_still = false;
}

/* ----------------------------------------------------------------------
   gather the group's spheres on every rank, in atom ID order
------------------------------------------------------------------------- */

// Sphere s takes atom i's position and velocity where they differ from its own (true then), and
// its properties (true when one differed).
static inline bool take_motion(const double *xa, const double *va, double *xs, double *vs)
{
  if ((xa[0] != xs[0]) | (xa[1] != xs[1]) | (xa[2] != xs[2]) | (va[0] != vs[0]) | (va[1] != vs[1]) |
      (va[2] != vs[2])) {
    HardSphere::copy3(xa, xs);
    HardSphere::copy3(va, vs);
    return true;
  }
  return false;
}

static inline bool take_props(int type, double radius, double mass, int mask, int &etype,
                              double &eradius, double &emass, int &emask)
{
  if ((type != etype) | (radius != eradius) | (mass != emass) | (mask != emask)) {
    etype = type;
    eradius = radius;
    emass = mass;
    emask = mask;
    return true;
  }
  return false;
}

// The engine's spheres in atom-ID order: on one rank straight from the atom arrays, on several
// from every rank's packed atoms.
void FixNVEHardsphere::gather(bool synced)
{
  engine_synced = false;
  if (synced && comm->nprocs == 1 && gather_same_atoms()) return;
  const int nlocal = atom->nlocal;
  int *mask = atom->mask;
  tagint *atag = atom->tag;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double *radius = atom->radius, *rmass = atom->rmass;
  mine.clear();
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) mine.push_back(i);
  const int nmine = static_cast<int>(mine.size());
  const bool one = comm->nprocs == 1;
  int n = nmine, mystart = 0;
  const int NP = npack();
  if (!one) {
    sendbuf.resize((size_t) NP * nmine);
    for (int m = 0; m < nmine; m++) {
      const int i = mine[m];
      double *b = &sendbuf[(size_t) NP * m];
      b[0] = (double) atag[i];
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
      if (contacts)
        for (int d = 0; d < 3; d++)
          b[15 + d] = forces_zero ? 0.0 : atom->f[i][d] * force->ftm2v / rmass[i];
    }
    const int nprocs = comm->nprocs;
    counts.resize(nprocs);
    displs.resize(nprocs);
    int nsend = NP * nmine;
    MPI_Allgather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
    int ntot = 0;
    for (int p = 0; p < nprocs; p++) {
      displs[p] = ntot;
      ntot += counts[p];
    }
    recvbuf.resize(ntot);
    MPI_Allgatherv(sendbuf.data(), nsend, MPI_DOUBLE, recvbuf.data(), counts.data(), displs.data(),
                   MPI_DOUBLE, world);
    n = ntot / NP;
    mystart = displs[comm->me] / NP;
  }
  // the atom ID of the k-th atom in the packed order
  auto tag_of = [&](int k) {
    return one ? atag[mine[k]] : (tagint) recvbuf[(size_t) NP * k];
  };

  // order by atom ID (the last step's order is usually still right: atoms move between ranks
  // or in LAMMPS's arrays only on reneighboring steps)
  bool sorted = (int) order.size() == n && (int) engine_tags.size() == n;
  for (int s = 0; sorted && s < n; s++) sorted = tag_of(order[s]) == engine_tags[s];
  if (!sorted) {
    order.resize(n);
    for (int k = 0; k < n; k++) order[k] = k;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return tag_of(a) < tag_of(b);
    });
  }
  engine->resize(n);
  if (engine_tags.size() != (size_t) n) {
    engine_tags.assign(n, -1);
    engine->invalidate();
  }
  const int myend = mystart + nmine;
  slot_of.resize(nmine);
  // sphere s takes the state of one atom (through raw pointers: the stores into the engine's
  // arrays would otherwise reload their addresses); a new atom ID in a slot starts the
  // engine's predictions afresh
  int *etype = engine->type.data(), *emask = engine->mask.data();
  double *ex = engine->x.data(), *ev = engine->v.data(), *ew = engine->w.data();
  double *erad = engine->radius.data(), *emass = engine->mass.data();
  double *elast = engine->last_collision.data();
  char *eown = engine->owned.data();
  tagint *etag = engine_tags.data();
  bool fresh = false, props = false;
  const bool track = synced && one;
  changed.clear();
  int *atype = atom->type;
  if (one) {
    // straight from the atom arrays; what equals the engine's copy (on a step after a step:
    // nearly everything) is not stored again, and what differs is noted for the engine
    for (int s = 0; s < n; s++) {
      const int k = order[s];
      slot_of[k] = s;
      const int i = mine[k];
      if (etag[s] != atag[i]) {
        etag[s] = atag[i];
        fresh = true;
      }
      if (take_motion(x[i], v[i], ex + 3 * s, ev + 3 * s) && track) changed.push_back(s);
      double *ws = ew + 3 * s;
      if (omega)
        HardSphere::copy3(omega[i], ws);
      else
        ws[0] = ws[1] = ws[2] = 0.0;
      if (take_props(atype[i], radius[i], rmass[i], mask[i], etype[s], erad[s], emass[s], emask[s]))
        props = true;
      elast[s] = lastcoll[i];
      eown[s] = 1;
    }
    atom_of_slot.resize(n);
    for (int s = 0; s < n; s++) atom_of_slot[s] = mine[order[s]];
    gathered_nlocal = nlocal;
  } else
    for (int s = 0; s < n; s++) {
      const int k = order[s];
      const bool own = k >= mystart && k < myend;
      if (own) slot_of[k - mystart] = s;
      const double *b = &recvbuf[(size_t) NP * k];
      if (etag[s] != (tagint) b[0]) {
        etag[s] = (tagint) b[0];
        fresh = true;
      }
      etype[s] = (int) b[1];
      HardSphere::copy3(b + 2, ex + 3 * s);
      HardSphere::copy3(b + 5, ev + 3 * s);
      HardSphere::copy3(b + 8, ew + 3 * s);
      erad[s] = b[11];
      emass[s] = b[12];
      elast[s] = b[13];
      emask[s] = static_cast<int>(b[14]);
      eown[s] = own ? 1 : 0;
    }
  if (contacts)    // (the keys of the contact solve's memory)
    for (int s = 0; s < n; s++) engine->tag[s] = etag[s];
  if (fresh) engine->invalidate();
  if (track && !fresh) engine->promise_changes(changed, props);
  engine_box();
}

void FixNVEHardsphere::engine_box()
{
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

// One rank, on a step after the engine's own step with no reneighboring in between (the atoms
// kept their places in LAMMPS's arrays and their IDs; the group is not dynamic): only what
// differs from the engine's copy is handed over (the same as gather() would do, without
// finding the atoms again). False when that cannot be assumed: gather() does it all.
bool FixNVEHardsphere::gather_same_atoms()
{
  const int n = static_cast<int>(atom_of_slot.size());
  if (neighbor->ago <= 0 || group->dynamic[igroup] || atom->nlocal != gathered_nlocal ||
      engine->n != n)
    return false;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const int *mask = atom->mask, *atype = atom->type;
  const double *radius = atom->radius, *rmass = atom->rmass;
  int *etype = engine->type.data(), *emask = engine->mask.data();
  double *ex = engine->x.data(), *ev = engine->v.data(), *ew = engine->w.data();
  double *erad = engine->radius.data(), *emass = engine->mass.data();
  const int *aos = atom_of_slot.data();
  bool props = false;
  changed.clear();
  if (!outside_still)    // (else nothing but this fix has touched an atom since its last step)
    for (int s = 0; s < n; s++) {
      const int i = aos[s];
      if (take_motion(x[i], v[i], ex + 3 * s, ev + 3 * s)) changed.push_back(s);
      if (omega) HardSphere::copy3(omega[i], ew + 3 * s);
      if (take_props(atype[i], radius[i], rmass[i], mask[i], etype[s], erad[s], emass[s], emask[s]))
        props = true;
    }
  engine->promise_changes(changed, props);
  engine_box();
  return true;
}

void FixNVEHardsphere::scatter()
{
  const int nlocal = atom->nlocal;
  int *mask = atom->mask;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  if (parallel_mode == DOMAIN) {
    for (int e = 0; e < static_cast<int>(eng_atom.size()); e++) {
      const int i = eng_atom[e];
      if (i >= nlocal) continue;    // a ghost
      double *a = anc[i];
      engine->anchor(e, a[0], &a[1], &a[4]);
      for (int d = 0; d < 3; d++) {
        x[i][d] = a[7 + d] = engine->x[3 * e + d] - a[13 + d] * domain->prd[d];
        v[i][d] = a[10 + d] = engine->v[3 * e + d];
        if (spin) omega[i][d] = engine->w[3 * e + d];
      }
      lastcoll[i] = engine->last_collision[e];
    }
    return;
  }
  const double *ex = engine->x.data(), *ev = engine->v.data(), *ew = engine->w.data();
  const double *elast = engine->last_collision.data();
  const bool sp = spin;
  double *lc = lastcoll;
  auto hand_back = [&](int i, int s) {
    HardSphere::copy3(ex + 3 * s, x[i]);
    HardSphere::copy3(ev + 3 * s, v[i]);
    if (sp) HardSphere::copy3(ew + 3 * s, omega[i]);
    lc[i] = elast[s];
  };
  const int n = engine->n;
  if (comm->nprocs == 1 && static_cast<int>(atom_of_slot.size()) == n &&
      gathered_nlocal == nlocal) {
    // one rank: straight to the atom of each sphere (gather() noted them)
    const int *aos = atom_of_slot.data();
    for (int s = 0; s < n; s++) hand_back(aos[s], s);
    return;
  }
  int m = 0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) hand_back(i, slot_of[m++]);
}

/* ----------------------------------------------------------------------
   domain mode: this rank's spheres and its ghost atoms
------------------------------------------------------------------------- */

void FixNVEHardsphere::gather_local()
{
  const int nlocal = atom->nlocal;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  int *mask = atom->mask;
  // each sphere's anchor (its state after its last change, which predictions start from): the
  // engine's from the last step, unless something outside changed the sphere (a kick, a move)
  // or the epoch starts anew; LAMMPS's periodic wraps shift it
  const double t0 = current_time() - dtv;
  if (epoch_reset) epoch_time = t0;
  tnow = epoch_reset ? 0.0 : t0 - epoch_time;
  // A periodic wrap by LAMMPS does not move the anchor (which would change the round-off of
  // every prediction made with it): the atom's wrap count a[13..15] goes into its image
  // instead, so that anchor + image * L is where LAMMPS has the atom.
  for (int i = 0; i < nlocal; i++) {
    double *a = anc[i];
    bool fresh = epoch_reset || std::isnan(a[0]) || !(mask[i] & groupbit);
    for (int d = 0; d < 3 && !fresh; d++) {
      if (v[i][d] != a[10 + d]) fresh = true;
      if (x[i][d] == a[7 + d]) continue;
      const double L = domain->periodicity[d] ? domain->prd[d] : 0.0;
      if (L > 0.0 && x[i][d] == a[7 + d] - L) {
        a[7 + d] -= L;
        a[13 + d] += 1.0;
      } else if (L > 0.0 && x[i][d] == a[7 + d] + L) {
        a[7 + d] += L;
        a[13 + d] -= 1.0;
      } else
        fresh = true;
    }
    if (fresh) {
      a[0] = tnow;
      for (int d = 0; d < 3; d++) {
        // a fresh anchor lies in the periodic box, wrapped as LAMMPS wraps atoms (and as the
        // replicated engine wraps its positions when it starts afresh: one rank then gives the
        // same bits in both modes); the wrap goes into the atom's image
        double c = x[i][d], k = 0.0;
        if (domain->periodicity[d]) {
          if (c < domain->boxlo[d]) {
            c += domain->prd[d];
            k = -1.0;
          }
          if (c >= domain->boxhi[d]) {
            c -= domain->prd[d];
            c = std::max(c, domain->boxlo[d]);
            k = 1.0;
          }
        }
        a[1 + d] = c;
        a[4 + d] = v[i][d];
        a[13 + d] = -k;
      }
    }
    double *f = fwd[i];
    for (int d = 0; d < 3; d++) {
      f[d] = a[1 + d];
      f[3 + d] = -a[13 + d];
      f[6 + d] = a[4 + d];
      f[9 + d] = omega ? omega[i][d] : 0.0;
      f[14 + d] = 0.0;
    }
    f[12] = lastcoll[i];
    f[13] = a[0];
  }
  // (one rank of a brick decomposition uses no ghost atoms: the engine finds the periodic
  // images itself)
  fwd_mode = FWD_STATE;
  if (uses_ghosts()) comm->forward_comm(this, NFWD);

  const int nall = nlocal + atom->nghost;
  // the engine's spheres (this rank's and its ghosts, in atom-ID order) change only when LAMMPS
  // rebuilds its neighbor lists and ghosts
  const bool same_set = neighbor->lastcall == set_built && nall == (int) atom_eng.size() &&
      nlocal == set_nlocal && !epoch_reset;
  if (!same_set) {
    eng_atom.clear();
    atom_eng.assign(nall, -1);
    owned_tags.clear();
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) {
        eng_atom.push_back(i);
        owned_tags.push_back(atom->tag[i]);
      }
    // in periodic dimensions that one rank spans the engine finds the periodic images itself:
    // the ghosts that are such images are left out
    for (int i = nlocal; i < nall; i++) {
      if (!(mask[i] & groupbit) || !uses_ghosts()) continue;
      bool image_copy = false;
      for (int d = 0; d < 3; d++)
        if (internal_dim(d) && fwd[i][14 + d] != 0.0) image_copy = true;
      if (!image_copy) eng_atom.push_back(i);
    }
    // engine order: by atom ID, then image (so that simultaneous events are taken in the same
    // order on every rank)
    auto img = [&](int i, int d) {
      return static_cast<int>(fwd[i][3 + d]);
    };
    std::sort(eng_atom.begin(), eng_atom.end(), [&](int a, int b) {
      if (atom->tag[a] != atom->tag[b]) return atom->tag[a] < atom->tag[b];
      for (int d = 0; d < 3; d++)
        if (img(a, d) != img(b, d)) return img(a, d) < img(b, d);
      return false;
    });
    for (int e = 0; e < static_cast<int>(eng_atom.size()); e++) atom_eng[eng_atom[e]] = e;
    std::sort(owned_tags.begin(), owned_tags.end());
    set_built = neighbor->lastcall;
    set_nlocal = nlocal;
  }
  for (int d = 0; d < 3; d++) {
    own_lo[d] = 1e300;
    own_hi[d] = -1e300;
  }
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit)
      for (int d = 0; d < 3; d++) {
        own_lo[d] = std::min(own_lo[d], x[i][d]);
        own_hi[d] = std::max(own_hi[d], x[i][d]);
      }
  const int n = static_cast<int>(eng_atom.size());
  engine->resize(n);
  const bool new_images = fill_engine(true);
  // where each sphere is at the start of the step (for the ghosts' relevance)
  xs0.resize(uses_ghosts() ? 3 * (size_t) n : 0);
  for (int e = 0; e < n && uses_ghosts(); e++) {
    const double h = tnow - engine->anchor_t[e];
    for (int d = 0; d < 3; d++)
      xs0[3 * e + d] = engine->x[3 * e + d] + engine->v[3 * e + d] * h + 0.5 * gdrift[d] * h * h;
  }
  // the set of spheres (or their order) changed: the engine maps its old spheres onto the new
  // (a fresh anchor resets its atom's wrap count, so the images of a set can change too)
  if (!same_set || new_images) {
    std::vector<tagint> sig(2 * (size_t) n);
    for (int e = 0; e < n; e++) {
      sig[2 * e] = engine->tag[e];
      sig[2 * e + 1] =
          (tagint) ((engine->image[3 * e] + 512) * 1048576 +
                    (engine->image[3 * e + 1] + 512) * 1024 + engine->image[3 * e + 2] + 512);
    }
    if (epoch_reset)
      engine->invalidate();
    else if (sig != engine_sig) {
      // both lists are in engine order (atom ID, then image): match them in one pass
      std::vector<int> old_of_new(n, -1);
      const size_t nold = engine_sig.size() / 2;
      size_t j = 0;
      for (int k = 0; k < n; k++) {
        const tagint a = sig[2 * k], b = sig[2 * k + 1];
        while (j < nold &&
               (engine_sig[2 * j] < a || (engine_sig[2 * j] == a && engine_sig[2 * j + 1] < b)))
          j++;
        if (j < nold && engine_sig[2 * j] == a && engine_sig[2 * j + 1] == b)
          old_of_new[k] = (int) j++;
      }
      engine->remap(old_of_new);
    }
    engine_sig.swap(sig);
  }
  double lo[3], hi[3], len[3];
  bool per[3] = {false, false, false};
  for (int d = 0; d < 3; d++) {
    lo[d] = domain->boxlo[d];
    hi[d] = domain->boxhi[d];
    len[d] = domain->periodicity[d] ? domain->prd[d] : 0.0;
    per[d] = internal_dim(d);
  }
  engine->set_box(lo, hi, per);
  engine->set_local(true, len);
  engine->set_record(uses_ghosts());
  engine->set_mean_radius(rbar);
}

// The engine's input from the anchors in fwd (this rank's spheres and the ghosts'); with all,
// also their other attributes. Returns whether an image differs from the engine's last.
bool FixNVEHardsphere::fill_engine(bool all)
{
  bool changed = false;
  const int nlocal = atom->nlocal, n = static_cast<int>(eng_atom.size());
  const bool internal[3] = {internal_dim(0), internal_dim(1), internal_dim(2)};
  for (int e = 0; e < n; e++) {
    const int i = eng_atom[e];
    const double *f = fwd[i];
    for (int d = 0; d < 3; d++) {
      engine->x[3 * e + d] = f[d];
      // (in periodic dimensions that the engine handles itself a sphere keeps its anchor's
      // frame through LAMMPS's wraps: the engine finds the nearest images by itself)
      const int img = internal[d] ? 0 : static_cast<int>(f[3 + d]);
      if (engine->image[3 * e + d] != img) changed = true;
      engine->image[3 * e + d] = img;
      engine->v[3 * e + d] = f[6 + d];
      engine->w[3 * e + d] = f[9 + d];
    }
    engine->anchor_t[e] = f[13];
    engine->last_collision[e] = f[12];
    if (!all) continue;
    engine->tag[e] = atom->tag[i];
    engine->type[e] = atom->type[i];
    engine->radius[e] = atom->radius[i];
    engine->mass[e] = atom->rmass[i];
    engine->mask[e] = atom->mask[i];
    engine->owned[e] = i < nlocal ? 1 : 0;
  }
  return changed;
}

static void pack_event(const HardSphere::EventEngine::HistoryEvent &e, double *b)
{
  b[0] = e.t;
  for (int d = 0; d < 3; d++) {
    b[1 + d] = e.x[d];
    b[4 + d] = e.v[d];
    b[7 + d] = e.w[d];
    b[11 + d] = e.pimg[d];
  }
  b[10] = static_cast<double>(e.partner);
}

static HardSphere::EventEngine::HistoryEvent unpack_event(const double *b)
{
  HardSphere::EventEngine::HistoryEvent e;
  e.t = b[0];
  for (int d = 0; d < 3; d++) {
    e.x[d] = b[1 + d];
    e.v[d] = b[4 + d];
    e.w[d] = b[7 + d];
    e.pimg[d] = static_cast<int>(b[11 + d]);
  }
  e.partner = static_cast<int64_t>(b[10]);
  return e;
}

int FixNVEHardsphere::pack_forward_comm(int n, int *list, double *buf, int pbc_flag, int *pbc)
{
  int m = 0;
  if (fwd_mode == FWD_STATE) {
    for (int k = 0; k < n; k++) {
      const double *f = fwd[list[k]];
      for (int q = 0; q < NFWD; q++) buf[m + q] = f[q];
      if (pbc_flag)
        for (int d = 0; d < 3; d++) {
          buf[m + 3 + d] += pbc[d];
          buf[m + 14 + d] += pbc[d];
        }
      m += NFWD;
    }
    comm_doubles += m;
    return m;
  }
  const int nlocal = atom->nlocal;
  static const std::vector<HardSphere::EventEngine::HistoryEvent> none;
  for (int k = 0; k < n; k++) {
    const int j = list[k];
    const int lo = fwd_chunk * HCHUNK;
    if (j < nlocal) {
      const auto &h = atom_eng[j] >= 0 ? engine->history(atom_eng[j]) : none;
      const int cnt = static_cast<int>(h.size());
      buf[m++] = cnt;
      for (int q = lo; q < std::min(cnt, lo + HCHUNK); q++) {
        pack_event(h[q], &buf[m]);
        m += NHIST;
      }
    } else {
      const std::vector<double> &h = auth[j];
      const int cnt = static_cast<int>(h.size()) / NHIST;
      buf[m++] = cnt;
      for (int q = lo; q < std::min(cnt, lo + HCHUNK); q++) {
        for (int r = 0; r < NHIST; r++) buf[m + r] = h[(size_t) NHIST * q + r];
        m += NHIST;
      }
    }
  }
  comm_doubles += m;
  return m;
}

void FixNVEHardsphere::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  if (fwd_mode == FWD_STATE) {
    for (int i = first; i < first + n; i++) {
      for (int q = 0; q < NFWD; q++) fwd[i][q] = buf[m + q];
      m += NFWD;
    }
    return;
  }
  const int lo = fwd_chunk * HCHUNK;
  for (int i = first; i < first + n; i++) {
    const int cnt = static_cast<int>(buf[m++]);
    const int mk = std::max(0, std::min(cnt, lo + HCHUNK) - lo);
    std::vector<double> &h = auth[i];
    if (fwd_chunk == 0) h.clear();
    h.insert(h.end(), buf + m, buf + m + (size_t) mk * NHIST);
    m += mk * NHIST;
  }
}

// Every ghost gets its owner's history of this step.
void FixNVEHardsphere::exchange_histories()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  int kmax = 0;
  for (int e = 0; e < static_cast<int>(eng_atom.size()); e++)
    if (engine->owned[e]) kmax = std::max(kmax, static_cast<int>(engine->history(e).size()));
  double in[2] = {(double) kmax, own_travel()}, out[2];
  MPI_Allreduce(in, out, 2, MPI_DOUBLE, MPI_MAX, world);
  const int kall = static_cast<int>(out[0]);
  travel_round = out[1];
  if ((int) auth.size() < nall) auth.resize(nall);
  for (int i = nlocal; i < nall; i++) auth[i].clear();
  fwd_mode = FWD_HISTORY;
  if (uses_ghosts())
    for (fwd_chunk = 0; fwd_chunk * HCHUNK < kall; fwd_chunk++)
      comm->forward_comm(this, 1 + HCHUNK * NHIST);
}

// The earliest time, over all ranks, at which a ghost that could have touched one of a
// rank's spheres in this step moved otherwise than its owner says (1e300: the ranks agree).
// Those ghosts are the ones that started within 2 Rmax + 2 s of the rank's spheres (s the
// farthest any sphere went in the step, by the owners' histories). Why that suffices: at the
// earliest event that any owner got wrong, its sphere's state was right and so were those of
// its own spheres; a wrong partner can only have been a ghost within that range, whose
// trajectory until then agreed with its owner's, which was right until then. For the same
// reason every owner's history is right up to and including the time returned.
double FixNVEHardsphere::first_disagreement(double conflict)
{
  double first = conflict;
  const int n = static_cast<int>(eng_atom.size());
  const double range = 2.0 * rmax_group + 2.0 * travel_round;
  for (int e = 0; e < n; e++) {
    if (engine->owned[e]) continue;
    const std::vector<double> &au = auth[eng_atom[e]];
    const int na = static_cast<int>(au.size()) / NHIST;
    bool relevant = engine->met_owned(e);
    if (!relevant) {
      // distance of the ghost's start (in its image) from the box of our spheres
      double d2 = 0.0;
      for (int d = 0; d < 3; d++) {
        if (internal_dim(d)) continue;    // this rank spans the dimension
        const double c = xs0[3 * e + d] + engine->image[3 * e + d] * domain->prd[d];
        const double g = std::max(0.0, std::max(own_lo[d] - c, c - own_hi[d]));
        d2 += g * g;
      }
      relevant = d2 < range * range;
    }
    if (!relevant) continue;
    const auto &h = engine->history(e);
    const int nh = static_cast<int>(h.size());
    for (int q = 0; q < std::max(nh, na); q++) {
      const double ta = q < na ? au[(size_t) NHIST * q] : 1e300;
      const double tl = q < nh ? h[q].t : 1e300;
      if (q < na && q < nh && h[q] == unpack_event(&au[(size_t) NHIST * q])) continue;
      first = std::min(first, std::min(ta, tl));
      break;
    }
  }
  double all = first;
  MPI_Allreduce(&first, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  return all;
}

// Every ghost follows its owner's history up to and including time tau, then moves on its own.
void FixNVEHardsphere::set_ghost_scripts(double tau)
{
  std::vector<HardSphere::EventEngine::HistoryEvent> ev;
  const int n = static_cast<int>(eng_atom.size());
  for (int e = 0; e < n; e++) {
    if (engine->owned[e]) continue;
    const std::vector<double> &au = auth[eng_atom[e]];
    const int na = static_cast<int>(au.size()) / NHIST;
    ev.clear();
    for (int q = 0; q < na && au[(size_t) NHIST * q] <= tau; q++)
      ev.push_back(unpack_event(&au[(size_t) NHIST * q]));
    engine->set_script(e, ev.data(), static_cast<int>(ev.size()), tau);
  }
}

// How far a sphere of ours went in this step, at most (path length bound from its history).
double FixNVEHardsphere::own_travel() const
{
  const double g = std::sqrt(gdrift[0] * gdrift[0] + gdrift[1] * gdrift[1] + gdrift[2] * gdrift[2]);
  double travel = 0.0;
  for (int e = 0; e < static_cast<int>(eng_atom.size()); e++) {
    if (!engine->owned[e]) continue;
    double tp = tnow, s = 0.0;
    double vs[3];
    const double *f = fwd[eng_atom[e]];    // the anchor: v at f[6..8], t at f[13]
    for (int d = 0; d < 3; d++) vs[d] = f[6 + d] + gdrift[d] * (tnow - f[13]);
    const double *vp = vs;
    for (const auto &ev : engine->history(e)) {
      const double h = ev.t - tp;
      s += std::sqrt(vp[0] * vp[0] + vp[1] * vp[1] + vp[2] * vp[2]) * h + 0.5 * g * h * h;
      tp = ev.t;
      vp = ev.v;
    }
    const double h = tnow + dtv - tp;
    s += std::sqrt(vp[0] * vp[0] + vp[1] * vp[1] + vp[2] * vp[2]) * h + 0.5 * g * h * h;
    travel = std::max(travel, s);
  }
  return travel;
}

// One step in domain mode: rounds until the ranks agree; statistics summed over the ranks.
void FixNVEHardsphere::domain_step(HardSphere::StepStats &st)
{
  gather_local();
  const double t0 = current_time() - dtv;
  // round 1: ghosts move on their own; later rounds: ghosts follow their owners' histories up
  // to the earliest disagreement of the round before, and on their own after it
  int rounds = 0;
  double tau = -1.0;
  for (;;) {
    rounds++;
    if (rounds > 1) {
      fill_engine(false);
      engine->refresh();
      set_ghost_scripts(tau);
    }
    st = engine->step(dtv, gdrift, t0);
    int ab = st.aborted ? 1 : 0, aball = 0;
    MPI_Allreduce(&ab, &aball, 1, MPI_INT, MPI_MAX, world);
    if (aball) abort_step(st);
    if (!uses_ghosts()) break;    // nothing to agree on
    exchange_histories();
    // (a collision with a ghost that its owner did not see is a disagreement too)
    const double first = first_disagreement(st.first_conflict);
    if (first >= 1e300) break;
    if (rounds >= maxrounds)
      error->all(FLERR,
                 "Fix nve/hardsphere: the ranks did not agree on the events of step {} after {} "
                 "rounds (the last disagreement at {:.6g} of the step): raise rounds, reduce the "
                 "time step, or use parallel replicated",
                 update->ntimestep, rounds, (first - tnow) / dtv);
    // settled up to tau: each round moves it later (if it does not, the ghosts follow their
    // owners' whole histories, which settles at least one more event per round)
    tau = first > tau ? first : 1e300;
  }
  rounds_last = rounds;
  rounds_max = std::max(rounds_max, rounds);
  epoch_reset = false;

  double sums[9] = {(double) st.collisions, (double) st.source_events, st.dissipated,
                    (double) st.vmin_hits,  (double) st.tc_hits,       (double) st.cap_hits,
                    (double) st.expansions, (double) st.script_events, comm_doubles};
  double all[9];
  MPI_Allreduce(sums, all, 9, MPI_DOUBLE, MPI_SUM, world);
  comm_last = all[8];
  comm_doubles = 0.0;
  double mx[2] = {(double) st.max_events, travel_round}, mxall[2];
  MPI_Allreduce(mx, mxall, 2, MPI_DOUBLE, MPI_MAX, world);
  st.collisions = (int64_t) all[0];
  st.source_events = (int64_t) all[1];
  st.dissipated = all[2];
  st.vmin_hits = (int64_t) all[3];
  st.tc_hits = (int64_t) all[4];
  st.cap_hits = (int64_t) all[5];
  st.expansions = (int64_t) all[6];
  st.script_events = (int64_t) all[7];
  st.max_events = (int) mxall[0];
  travel_max = std::max(travel_max, mxall[1]);
  if (uses_ghosts()) check_reach(false);
}

// Ghost atoms must reach twice the largest radius plus twice the farthest travel in a step.
void FixNVEHardsphere::check_reach(bool at_setup)
{
  const double r = rmax_group;
  double cut = 1e300;
  const int dims = domain->dimension;
  for (int d = 0; d < dims; d++) cut = std::min(cut, comm->cutghost[d]);
  const double reach = cut - neighbor->skin;
  const double need = 2.0 * r + 2.0 * travel_max;
  if (need > reach)
    error->all(FLERR,
               "Fix nve/hardsphere parallel domain: {} spheres of other ranks may be missed: "
               "ghost atoms reach {:.6g} beyond the skin but twice the largest radius plus "
               "twice the farthest travel in a step is {:.6g}; use comm_modify cutoff {:.6g} or "
               "more, or a shorter time step",
               at_setup ? "at setup," : fmt::format("at step {},", update->ntimestep), reach, need,
               need + neighbor->skin);
}

// At setup (overlap error, warn or ignore), and during a run while fix adapt changes sizes
// (mid_run: a warning, at most NWARN_MAX in a run, naming the pairs; approaching overlapping
// pairs then collide at once and receding ones separate).
void FixNVEHardsphere::check_overlaps(bool mid_run)
{
  if (overlap_mode == OVERLAP_IGNORE) return;
  if (mid_run && nwarn >= NWARN_MAX) return;
  const int mode = mid_run ? OVERLAP_WARN : overlap_mode;
  const bool dom = parallel_mode == DOMAIN;
  if (dom)
    gather_local();
  else
    gather();
  // atom ID and position of the sphere at engine index s (domain mode: a rank's own spheres)
  auto tag = [&](int s) -> tagint {
    return dom ? engine->tag[s] : engine_tags[s];
  };
  auto pos = [&](int s, int d) {
    return dom ? engine->x[3 * s + d] + engine->image[3 * s + d] * domain->prd[d]
               : engine->x[3 * s + d];
  };
  // in domain mode every rank reports what it found and all stop together
  auto report = [&](const std::string &msg, bool found) {
    int f = found ? 1 : 0, any = f;
    if (dom) MPI_Allreduce(&f, &any, 1, MPI_INT, MPI_MAX, world);
    if (!any) return;
    if (mid_run) nwarn++;
    if (mode == OVERLAP_ERROR) {
      if (dom) {
        if (found) error->warning(FLERR, msg);
        error->all(FLERR, "Fix nve/hardsphere found overlaps at step {} (see the warnings)",
                   update->ntimestep);
      }
      error->all(FLERR, msg);
    }
    if (found && (dom || comm->me == 0)) error->warning(FLERR, msg);
  };

  // spheres behind or inside walls (with contact yes, within contact_gap: the solve holds such
  // contacts and pushes the spheres out, as it does after a step it did not solve to its
  // tolerance; said once in the log, not an error)
  const double tol = std::max(1e-9, held_overlap());
  if (!mid_run && contacts && comm->me == 0) {
    const auto small_pen = engine->find_penetrations(1e-9, current_time(), 1);
    const auto small_ov = engine->find_overlaps(1e-9, 1);
    if (!small_pen.empty() || !small_ov.empty())
      utils::logmesg(lmp,
                     "Fix nve/hardsphere: spheres overlap each other or walls at step {} by less "
                     "than contact_gap = {} radii (first: atom {}, {:.3g}); the contact solve "
                     "pushes them out\n",
                     update->ntimestep, contact_gap,
                     small_pen.empty() ? tag(small_ov[0].i) : tag(small_pen[0].i),
                     small_pen.empty() ? small_ov[0].depth : small_pen[0].depth);
  }
  auto pen = engine->find_penetrations(tol, current_time(), 5);
  if (dom) {
    std::vector<HardSphere::EventEngine::Penetration> mine;
    for (const auto &p : pen)
      if (engine->owned[p.i]) mine.push_back(p);
    pen = mine;
  }
  std::string msg =
      fmt::format("Fix nve/hardsphere found spheres behind walls at step {}:", update->ntimestep);
  for (const auto &p : pen)
    msg += fmt::format(" atom {} ({:.8g} {:.8g} {:.8g}) is behind fix {} by {:.3g};", tag(p.i),
                       pos(p.i, 0), pos(p.i, 1), pos(p.i, 2), source_names[p.source], p.depth);
  if (pen.size() >= 5) msg += " (first 5 shown)";
  msg += " Move the atoms or the walls, or use 'overlap warn' or 'overlap ignore'";
  report(msg, !pen.empty());

  auto ov = engine->find_overlaps(contacts ? tol : 1e-10, 5);
  msg = fmt::format("Fix nve/hardsphere found overlapping spheres at step {}:", update->ntimestep);
  for (const auto &o : ov)
    msg += fmt::format(" atoms {} ({:.6g} {:.6g} {:.6g}) and {} ({:.6g} {:.6g} {:.6g}) overlap by "
                       "{:.3g};",
                       tag(o.i), pos(o.i, 0), pos(o.i, 1), pos(o.i, 2), tag(o.j), pos(o.j, 0),
                       pos(o.j, 1), pos(o.j, 2), o.depth);
  if (ov.size() >= 5) msg += " (first 5 shown)";
  if (mid_run)
    msg += fmt::format(" after fix {} changed the sizes: approaching overlapping pairs collide at "
                       "once and receding ones separate{}",
                       adapt_id, nwarn + 1 >= NWARN_MAX ? "; further warnings suppressed" : "");
  else
    msg += " Use 'overlap warn' or 'overlap ignore' to let approaching overlapping pairs collide "
           "at once and receding ones separate";
  report(msg, !ov.empty());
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
  if (forces_zero && !kick_g) return;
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

// The engine stopped on its hard limit of events in one step: say where, and how far the
// fastest sphere travels in a step (in its own diameters), which is what usually causes it.
void FixNVEHardsphere::abort_step(const HardSphere::StepStats &st)
{
  const int s = st.max_events_index;
  double fast[2] = {0.0, 0.0}, all[2];    // travel in diameters, atom ID
  for (int k = 0; k < engine->n; k++) {
    if (parallel_mode == DOMAIN && !engine->owned[k]) continue;
    const double *vk = &engine->v[3 * k];
    const double travel = std::sqrt(vk[0] * vk[0] + vk[1] * vk[1] + vk[2] * vk[2]) * dtv /
        std::max(2.0 * engine->radius[k], 1e-300);
    if (travel > fast[0]) {
      fast[0] = travel;
      fast[1] = static_cast<double>(parallel_mode == DOMAIN ? engine->tag[k] : engine_tags[k]);
    }
  }
  // the fastest on any rank (domain mode); replicated ranks agree already
  struct {
    double v;
    int rank;
  } in = {fast[0], comm->me}, out;
  MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  all[0] = out.v;
  all[1] = fast[1];
  MPI_Bcast(&all[1], 1, MPI_DOUBLE, out.rank, world);
  std::string where;
  if (s >= 0 && parallel_mode != DOMAIN)
    where = fmt::format(" (the busiest sphere, atom {} near {:.6g} {:.6g} {:.6g}, had {} events)",
                        engine_tags[s], engine->x[3 * s], engine->x[3 * s + 1],
                        engine->x[3 * s + 2], engine->events[s]);
  error->all(FLERR,
             "Fix nve/hardsphere: more than {:.0f} events {}in one step at step {}{}; the fastest "
             "sphere, atom {:.0f}, travels {:.3g} of its diameters in a step: reduce the time "
             "step{}",
             engine->params().max_events_factor * (engine->n + 100.0),
             parallel_mode == DOMAIN ? "on a rank " : "", update->ntimestep, where, all[1], all[0],
             all[0] > 1.0 ? "" : ", or raise vmin/tc (a dense inelastic bed)");
}

void FixNVEHardsphere::initial_integrate(int vflag)
{
  // sizes changed by fix adapt: pairs grown into each other are named at once
  if (!adapt_id.empty()) check_overlaps(true);
  kick();

  HardSphere::StepStats st;
  if (parallel_mode == DOMAIN) {
    if (update->ntimestep % REFRESH == 0) epoch_reset = true;
    domain_step(st);
    scatter();
  } else {
    // drift with collisions; predictions are kept from step to step and started afresh every
    // REFRESH steps (bounding the engine's internal clock) and after every restart file written
    if (update->ntimestep % REFRESH == 0) engine->invalidate();
    gather(engine_synced);
    // the drift covers [t - dt, t]: update->ntimestep is already the step being completed
    if (contacts) fill_accel();
    st = engine->step(dtv, gdrift, current_time() - dtv);
    if (st.aborted) abort_step(st);
    scatter();
    engine_synced = true;
  }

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
  contact_stats[0] = static_cast<double>(st.contacts);
  contact_stats[1] = static_cast<double>(st.groups);
  contact_stats[2] = st.contact_sweeps;
  contact_stats[3] = st.contact_residual;
  contact_stats[4] = static_cast<double>(st.sleeping);
  captures_total += static_cast<double>(st.captures);
  if (contacts) fill_contact_local();
  if (st.unconverged > 0 && !contact_warned && comm->me == 0) {
    contact_warned = true;
    error->warning(FLERR,
                   "Fix nve/hardsphere: {} group(s) of enduring contacts not solved to "
                   "contact_tol = {} within contact_iter = {} sweeps at step {} (residual {:.3g} "
                   "in velocity; the first group holds atom {}); further ones this run are "
                   "counted in thermo only",
                   st.unconverged, contact_tol, contact_iter, update->ntimestep,
                   st.contact_residual, st.unconverged_tag);
  }

  if (st.cap_hits > 0 && nwarn < NWARN_MAX && comm->me == 0) {
    const int s = st.max_events_index;
    nwarn++;
    std::string where;
    if (s >= 0)
      where = fmt::format(" near {:.6g} {:.6g} {:.6g}", engine->x[3 * s], engine->x[3 * s + 1],
                          engine->x[3 * s + 2]);
    error->warning(FLERR,
                   "Fix nve/hardsphere: {} collisions made elastic at step {} because "
                   "spheres reached maxevents = {} (the busiest had {} events{}){}",
                   st.cap_hits, update->ntimestep, maxevents, st.max_events, where,
                   nwarn == NWARN_MAX ? "; further warnings suppressed" : "");
  }

  // collisional virial: impulses averaged over the step (force = impulse / dt)
  v_init(vflag);
  if (vflag_global) {
    const double scale = 1.0 / (dtv * force->ftm2v);
    for (int k = 0; k < 6; k++) virial[k] = st.virial[k] * scale;
  }
}

// (the accelerations travel only when the contact solve reads them)
int FixNVEHardsphere::npack() const
{
  return contacts ? NPACK_CONTACT : NPACK;
}

// The enduring-contact solve needs the half kick that follows the step: the accelerations by
// the forces of other styles (and by gravity in linear drift mode), per engine sphere.
void FixNVEHardsphere::fill_accel()
{
  std::vector<double> &acc = engine->accel;
  const bool kick_g = drift_mode == LINEAR;
  if (forces_zero && !kick_g) {
    acc.clear();
    return;
  }
  const int n = engine->n;
  acc.assign(3 * static_cast<size_t>(n), 0.0);
  const bool one = comm->nprocs == 1 && static_cast<int>(atom_of_slot.size()) == n;
  for (int s = 0; s < n; s++) {
    double *a = &acc[3 * static_cast<size_t>(s)];
    if (!forces_zero) {
      if (one) {
        const int i = atom_of_slot[s];
        for (int d = 0; d < 3; d++) a[d] = atom->f[i][d] * force->ftm2v / atom->rmass[i];
      } else {
        const double *b = &recvbuf[(size_t) NPACK_CONTACT * order[s]];
        for (int d = 0; d < 3; d++) a[d] = b[15 + d];
      }
    }
    if (kick_g)
      for (int d = 0; d < 3; d++) a[d] += gravity[d];
  }
}

// The contacts the solve held in the last step, one row each: atom IDs of the two spheres (the
// second 0 for a wall), the wall (its place among the walls of this fix, from 1; 0 for a pair),
// the normal force on the second body, the magnitude of the tangential force, 1 if sliding,
// and the unit normal from the first body to the second (the wall). Forces are the impulses
// over the step divided by the step.
void FixNVEHardsphere::fill_contact_local()
{
  const auto &rec = engine->contact_records();
  const double scale = 1.0 / (dtv * force->ftm2v);
  // (a bed asleep keeps its records: nothing to do)
  if (engine->records_version() == contact_local_version && scale == contact_local_scale) return;
  contact_local_version = engine->records_version();
  contact_local_scale = scale;
  const int nrows = comm->me == 0 ? static_cast<int>(rec.size()) : 0;
  if (nrows > contact_local_max) {
    contact_local_max = nrows;
    memory->destroy(contact_local);
    memory->create(contact_local, contact_local_max, size_local_cols,
                   "nve/hardsphere:contact_local");
  }
  for (int r = 0; r < nrows; r++) {
    const auto &c = rec[r];
    double *row = contact_local[r];
    const double pn = c.P[0] * c.n[0] + c.P[1] * c.n[1] + c.P[2] * c.n[2];
    double pt2 = 0.0;
    for (int d = 0; d < 3; d++) {
      const double t = c.P[d] - pn * c.n[d];
      pt2 += t * t;
    }
    row[0] = static_cast<double>(c.a);
    row[1] = c.b >= 0 ? static_cast<double>(c.b) : 0.0;
    row[2] = c.b >= 0 ? 0.0 : static_cast<double>(-c.b);
    row[3] = pn * scale;
    row[4] = std::sqrt(pt2) * scale;
    row[5] = c.sliding ? 1.0 : 0.0;
    for (int d = 0; d < 3; d++) row[6 + d] = c.n[d];
  }
  size_local_rows = nrows;
  array_local = contact_local;
}

void FixNVEHardsphere::final_integrate()
{
  kick();
}

/* ----------------------------------------------------------------------
   parallel domain: LAMMPS's shift balancing (balance / fix balance shift) takes every atom
   through box coordinates and back, x -> (x - lo) / prd -> lo + prd lambda, which moves
   positions by an ulp or so; results would then depend on when and how the run was balanced.
   At each neighbor-list rebuild (after the atoms migrated, before forces) an owned position
   within a few ulps of what this fix handed out (or of its periodic image, as LAMMPS wraps it)
   is set back to it exactly, and the ghosts are updated.
------------------------------------------------------------------------- */

void FixNVEHardsphere::setup_pre_neighbor()
{
  restore_positions();
}

void FixNVEHardsphere::pre_neighbor()
{
  restore_positions();
}

void FixNVEHardsphere::restore_positions()
{
  if (parallel_mode != DOMAIN) return;
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  int *mask = atom->mask;
  constexpr double EPS = std::numeric_limits<double>::epsilon();
  int mine = 0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double *a = anc[i];    // (NaN where nothing was handed out: never close)
    for (int d = 0; d < 3; d++) {
      if (x[i][d] == a[7 + d]) continue;
      const double L = domain->periodicity[d] ? domain->prd[d] : 0.0;
      const double tol =
          8.0 * EPS * (std::fabs(a[7 + d]) + std::fabs(domain->boxlo[d]) + domain->prd[d]);
      for (const double want : {a[7 + d], a[7 + d] - L, a[7 + d] + L}) {
        if (x[i][d] != want && std::fabs(x[i][d] - want) <= tol) {
          x[i][d] = want;
          mine = 1;
          break;
        }
        if (x[i][d] == want || L == 0.0) break;
      }
    }
  }
  int any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (any) comm->forward_comm();
}

/* ----------------------------------------------------------------------
   1 collisions this step, 2 total collisions, 3 wall events this step, 4 total wall events,
   5 max events of one sphere this step, 6 energy dissipated this step, 7 total dissipated,
   8 vmin activations, 9 TC activations, 10 maxevents activations (totals),
   11 rounds of the last step (parallel domain), 12 most rounds of one step, 13 bytes this fix
   sent to other ranks (and itself) in the last step, all ranks together
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   potential energy of the uniform acceleration of the 'gravity' keyword, -sum m g . x over the
   group (unwrapped positions); zero without the keyword
------------------------------------------------------------------------- */

double FixNVEHardsphere::compute_scalar()
{
  if (gravity[0] == 0.0 && gravity[1] == 0.0 && gravity[2] == 0.0) return 0.0;
  double **x = atom->x, *rmass = atom->rmass;
  int *mask = atom->mask;
  imageint *image = atom->image;
  double pe = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      double xu[3];
      domain->unmap(x[i], image[i], xu);
      pe -= rmass[i] * (gravity[0] * xu[0] + gravity[1] * xu[1] + gravity[2] * xu[2]);
    }
  double all = 0.0;
  MPI_Allreduce(&pe, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all * force->mvv2e;
}

double FixNVEHardsphere::compute_vector(int n)
{
  const double values[19] = {step_stats[0],
                             totals[0],
                             step_stats[1],
                             totals[1],
                             step_stats[2],
                             step_stats[3],
                             totals[2],
                             totals[3],
                             totals[4],
                             totals[5],
                             (double) rounds_last,
                             (double) rounds_max,
                             comm_last * sizeof(double),
                             contact_stats[0],
                             contact_stats[1],
                             contact_stats[2],
                             contact_stats[3],
                             captures_total,
                             contact_stats[4]};
  return (n >= 0 && n < 19) ? values[n] : 0.0;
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
  if (parallel_mode == DOMAIN)
    return (s >= 0 && s < static_cast<int>(engine->tag.size())) ? engine->tag[s] : -1;
  if (s < 0 || s >= static_cast<int>(engine_tags.size())) return -1;
  return engine_tags[s];
}

/* ----------------------------------------------------------------------
   restart: global totals; per-atom time of last collision
------------------------------------------------------------------------- */

void FixNVEHardsphere::write_restart(FILE *fp)
{
  // the continued run starts its predictions afresh at this step, with every group awake: so
  // does this one
  engine->wake_all();
  engine->invalidate();
  epoch_reset = true;
  // a version mark (negative: the totals, which files without it start with, are counts), the
  // totals, the captures, and the enduring contacts of the last step with their impulses (the
  // warm start of the continued run's solve)
  if (comm->me == 0) {
    std::vector<double> buf = {-3.0};
    buf.insert(buf.end(), totals, totals + NTOTALS);
    buf.push_back(captures_total);
    const auto &rec = engine->contact_records();
    buf.push_back(static_cast<double>(rec.size()));
    for (const auto &r : rec) {
      buf.push_back(static_cast<double>(r.a));
      buf.push_back(static_cast<double>(r.b));
      buf.push_back(static_cast<double>(r.which));
      // (the key, a packed image, in two halves: exact in doubles)
      buf.push_back(static_cast<double>(static_cast<uint64_t>(r.key) >> 32));
      buf.push_back(static_cast<double>(static_cast<uint64_t>(r.key) & 0xffffffffULL));
      for (double p : r.P) buf.push_back(p);
      for (double m : r.M) buf.push_back(m);
    }
    int size = static_cast<int>(buf.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(buf.data(), sizeof(double), buf.size(), fp);
  }
}

void FixNVEHardsphere::restart(char *buf)
{
  auto *d = reinterpret_cast<double *>(buf);
  if (d[0] >= 0.0) {    // a file of an earlier version: the totals only
    memcpy(totals, buf, NTOTALS * sizeof(double));
    return;
  }
  memcpy(totals, d + 1, NTOTALS * sizeof(double));
  captures_total = d[1 + NTOTALS];
  const auto nrec = static_cast<size_t>(d[2 + NTOTALS]);
  std::vector<HardSphere::EventEngine::ContactRecord> rec(nrec);
  const double *q = d + 3 + NTOTALS;
  const bool resist = d[0] <= -3.0;    // (version -2: no angular impulses)
  for (size_t k = 0; k < nrec; k++, q += resist ? 11 : 8) {
    rec[k].a = static_cast<int64_t>(q[0]);
    rec[k].b = static_cast<int64_t>(q[1]);
    rec[k].which = static_cast<int>(q[2]);
    rec[k].key =
        static_cast<int64_t>(static_cast<uint64_t>(q[3]) << 32 | static_cast<uint64_t>(q[4]));
    for (int c = 0; c < 3; c++) rec[k].P[c] = q[5 + c];
    if (resist)
      for (int c = 0; c < 3; c++) rec[k].M[c] = q[8 + c];
  }
  engine->set_contact_memory(rec);
}

void FixNVEHardsphere::grow_arrays(int nmax)
{
  memory->grow(lastcoll, nmax, "nve/hardsphere:lastcoll");
  memory->grow(fwd, nmax, NFWD, "nve/hardsphere:fwd");
  memory->grow(anc, nmax, NANC, "nve/hardsphere:anc");
}

void FixNVEHardsphere::copy_arrays(int i, int j, int /*delflag*/)
{
  lastcoll[j] = lastcoll[i];
  for (int q = 0; q < NANC; q++) anc[j][q] = anc[i][q];
}

void FixNVEHardsphere::set_arrays(int i)
{
  lastcoll[i] = NEVER;
  anc[i][0] = std::nan("");                                    // no anchor yet
  for (int d = 0; d < 3; d++) anc[i][7 + d] = std::nan("");    // nothing handed out
}

// the anchor travels with the atom (parallel domain: the new owner continues from it)
int FixNVEHardsphere::pack_exchange(int i, double *buf)
{
  buf[0] = lastcoll[i];
  for (int q = 0; q < NANC; q++) buf[1 + q] = anc[i][q];
  return 1 + NANC;
}

int FixNVEHardsphere::unpack_exchange(int nlocal, double *buf)
{
  lastcoll[nlocal] = buf[0];
  for (int q = 0; q < NANC; q++) anc[nlocal][q] = buf[1 + q];
  return 1 + NANC;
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

bool FixNVEHardsphere::internal_dim(int d) const
{
  if (d == 2 && domain->dimension == 2) return false;
  // (a tiled decomposition may cut any dimension, except on one rank)
  return domain->periodicity[d] &&
      (comm->nprocs == 1 || (comm->procgrid[d] == 1 && comm->style == Comm::BRICK));
}

bool FixNVEHardsphere::uses_ghosts() const
{
  return comm->nprocs > 1;
}
