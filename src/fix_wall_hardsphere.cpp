/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// fix wall/hardsphere: hard walls (planes, boxes, cylinders) that stand still, translate or
// oscillate, as event sources in the collision loop of fix nve/hardsphere. The geometry,
// motion, contact times and impulses live in the LAMMPS-free kernel hs_wall.*.

#include "fix_wall_hardsphere.h"

#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_nve_hardsphere.h"
#include "force.h"
#include "modify.h"
#include "pair_hardsphere.h"
#include "update.h"

#include "hs_wall.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int NWARN_MAX = 10;
static constexpr int NCOLS = 8;    // per-surface output columns

/* ---------------------------------------------------------------------- */

FixWallHardsphere::FixWallHardsphere(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), wall(new HardSphere::Wall), nwarn(0)
{
  using HardSphere::WallMotion;
  using HardSphere::WallSurface;
  const std::string cmd = "fix wall/hardsphere";
  if (narg < 6) utils::missing_cmd_args(FLERR, cmd, error);

  // the coefficients: numbers, or "file FILE material1 material2" from a parameter file
  int iarg = 5;
  if (strcmp(arg[3], "file") == 0) {
    if (narg < 8) utils::missing_cmd_args(FLERR, cmd + " file", error);
    PairHardsphere::lookup(lmp, arg[4], arg[5], arg[6], wall->en, wall->et, &wall->mu, &wall->roll,
                           &wall->twist);
    iarg = 7;
  } else {
    wall->en = utils::numeric(FLERR, arg[3], false, lmp);
    wall->et = utils::numeric(FLERR, arg[4], false, lmp);
  }
  if (wall->en < 0.0 || wall->en > 1.0)
    error->all(FLERR, 3, "Fix wall/hardsphere e_n = {} must be between 0 and 1", wall->en);
  if (wall->et < -1.0 || wall->et > 1.0)
    error->all(FLERR, 4, "Fix wall/hardsphere e_t = {} must be between -1 and 1", wall->et);

  // the primitive
  if (iarg >= narg) utils::missing_cmd_args(FLERR, cmd, error);
  const std::string prim = arg[iarg];
  if (prim == "plane") {
    if (iarg + 7 > narg) utils::missing_cmd_args(FLERR, cmd + " plane", error);
    WallSurface s;
    s.kind = WallSurface::PLANE;
    double len = 0.0;
    for (int d = 0; d < 3; d++) {
      s.p[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      s.n[d] = utils::numeric(FLERR, arg[iarg + 4 + d], false, lmp);
      len += s.n[d] * s.n[d];
    }
    if (len == 0.0)
      error->all(FLERR, iarg + 4, "Fix wall/hardsphere plane normal must not be zero");
    for (double &c : s.n) c /= std::sqrt(len);
    wall->surfaces.push_back(s);
    iarg += 7;
  } else if (prim == "box") {
    if (iarg + 7 > narg) utils::missing_cmd_args(FLERR, cmd + " box", error);
    double lo[3], hi[3];
    bool has_lo[3], has_hi[3];
    for (int d = 0; d < 3; d++) {
      has_lo[d] = strcmp(arg[iarg + 1 + 2 * d], "NULL") != 0;
      has_hi[d] = strcmp(arg[iarg + 2 + 2 * d], "NULL") != 0;
      if (has_lo[d]) lo[d] = utils::numeric(FLERR, arg[iarg + 1 + 2 * d], false, lmp);
      if (has_hi[d]) hi[d] = utils::numeric(FLERR, arg[iarg + 2 + 2 * d], false, lmp);
      if (has_lo[d] && has_hi[d] && lo[d] >= hi[d])
        error->all(FLERR, iarg + 1 + 2 * d,
                   "Fix wall/hardsphere box: {}lo = {} must be less than {}hi = {}", "xyz"[d],
                   lo[d], "xyz"[d], hi[d]);
      for (int side = 0; side < 2; side++) {
        if (!(side ? has_hi[d] : has_lo[d])) continue;
        WallSurface s;
        s.kind = WallSurface::PLANE;
        s.n[0] = s.n[1] = s.n[2] = 0.0;
        s.n[d] = side ? -1.0 : 1.0;
        s.p[d] = side ? hi[d] : lo[d];
        wall->surfaces.push_back(s);
      }
    }
    if (wall->surfaces.empty())
      error->all(FLERR, iarg, "Fix wall/hardsphere box needs at least one face that is not NULL");
    iarg += 7;
  } else if (prim == "cylinder") {
    if (iarg + 6 > narg) utils::missing_cmd_args(FLERR, cmd + " cylinder", error);
    WallSurface s;
    s.kind = WallSurface::CYLINDER;
    axis_args(s, arg, iarg + 1, "cylinder");
    s.radius = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
    if (s.radius <= 0.0)
      error->all(FLERR, iarg + 4, "Fix wall/hardsphere cylinder radius {} must be > 0", s.radius);
    const std::string side = arg[iarg + 5];
    if (side == "inside")
      s.inside = true;
    else if (side == "outside")
      s.inside = false;
    else
      error->all(FLERR, iarg + 5, "Fix wall/hardsphere cylinder side {} must be inside or outside",
                 side);
    wall->surfaces.push_back(s);
    iarg += 6;
  } else if (prim == "disk") {
    if (iarg + 9 > narg) utils::missing_cmd_args(FLERR, cmd + " disk", error);
    WallSurface s;
    s.kind = WallSurface::DISK;
    double len = 0.0;
    for (int d = 0; d < 3; d++) {
      s.p[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      s.n[d] = utils::numeric(FLERR, arg[iarg + 4 + d], false, lmp);
      len += s.n[d] * s.n[d];
    }
    if (len == 0.0) error->all(FLERR, iarg + 4, "Fix wall/hardsphere disk normal must not be zero");
    for (double &c : s.n) c /= std::sqrt(len);
    s.radius = utils::numeric(FLERR, arg[iarg + 7], false, lmp);
    s.rin = utils::numeric(FLERR, arg[iarg + 8], false, lmp);
    if (s.radius <= 0.0)
      error->all(FLERR, iarg + 7, "Fix wall/hardsphere disk radius {} must be > 0", s.radius);
    if (s.rin < 0.0 || s.rin >= s.radius)
      error->all(FLERR, iarg + 8,
                 "Fix wall/hardsphere disk hole radius {} must be >= 0 and less than the radius {}",
                 s.rin, s.radius);
    wall->surfaces.push_back(s);
    WallSurface edge = s;
    edge.kind = WallSurface::RIM;
    wall->surfaces.push_back(edge);
    if (s.rin > 0.0) {
      edge.radius = s.rin;
      wall->surfaces.push_back(edge);
    }
    iarg += 9;
  } else if (prim == "tube") {
    if (iarg + 7 > narg) utils::missing_cmd_args(FLERR, cmd + " tube", error);
    WallSurface s;
    s.kind = WallSurface::TUBE;
    const int ax = axis_args(s, arg, iarg + 1, "tube");
    s.radius = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
    if (s.radius <= 0.0)
      error->all(FLERR, iarg + 4, "Fix wall/hardsphere tube radius {} must be > 0", s.radius);
    const double lo = utils::numeric(FLERR, arg[iarg + 5], false, lmp);
    const double hi = utils::numeric(FLERR, arg[iarg + 6], false, lmp);
    if (lo >= hi)
      error->all(FLERR, iarg + 5, "Fix wall/hardsphere tube: lo = {} must be less than hi = {}", lo,
                 hi);
    s.p[ax] = lo;
    s.length = hi - lo;
    wall->surfaces.push_back(s);
    WallSurface edge = s;
    edge.kind = WallSurface::RIM;
    wall->surfaces.push_back(edge);
    edge.p[ax] = hi;
    wall->surfaces.push_back(edge);
    iarg += 7;
  } else {
    error->all(FLERR, iarg,
               "Unknown fix wall/hardsphere primitive {}: use plane, box, cylinder, disk or tube",
               prim);
  }

  // motion and options
  bool translate = false, oscillate = false, has_stop = false, has_start = false;
  double stop_value = 0.0, rotate = 0.0, start = 0.0;
  int start_arg = -1;
  bool stop_is_time = true;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "translate") {
      if (iarg + 4 > narg) utils::missing_cmd_args(FLERR, cmd + " translate", error);
      for (int d = 0; d < 3; d++)
        wall->motion.vel[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      translate = true;
      iarg += 4;
    } else if (kw == "stop") {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, cmd + " stop", error);
      const std::string what = arg[iarg + 1];
      if (what == "time")
        stop_is_time = true;
      else if (what == "distance")
        stop_is_time = false;
      else
        error->all(FLERR, iarg + 1, "Fix wall/hardsphere stop {} must be time or distance", what);
      stop_value = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (stop_value < 0.0)
        error->all(FLERR, iarg + 2, "Fix wall/hardsphere stop {} = {} must be >= 0", what,
                   stop_value);
      has_stop = true;
      iarg += 3;
    } else if (kw == "oscillate") {
      if (iarg + 6 > narg) utils::missing_cmd_args(FLERR, cmd + " oscillate", error);
      double len = 0.0;
      for (int d = 0; d < 3; d++) {
        wall->motion.axis[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
        len += wall->motion.axis[d] * wall->motion.axis[d];
      }
      if (len == 0.0)
        error->all(FLERR, iarg + 1, "Fix wall/hardsphere oscillate direction must not be zero");
      for (double &c : wall->motion.axis) c /= std::sqrt(len);
      wall->motion.amplitude = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
      const double period = utils::numeric(FLERR, arg[iarg + 5], false, lmp);
      if (period <= 0.0)
        error->all(FLERR, iarg + 5, "Fix wall/hardsphere oscillate period {} must be > 0", period);
      wall->motion.omega = 2.0 * M_PI / period;
      oscillate = true;
      iarg += 6;
    } else if (kw == "phase") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, cmd + " phase", error);
      wall->motion.phase = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (kw == "rotate") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, cmd + " rotate", error);
      rotate = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (kw == "start") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, cmd + " start", error);
      start = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!std::isfinite(start))
        error->all(FLERR, iarg + 1, "Fix wall/hardsphere start = {} must be a finite time", start);
      has_start = true;
      start_arg = iarg + 1;
      iarg += 2;
    } else if (kw == "mu") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, cmd + " mu", error);
      if (!utils::is_double(arg[iarg + 1]))
        error->all(FLERR, iarg + 1, "Fix wall/hardsphere mu = {} is not a number: it must be >= 0",
                   arg[iarg + 1]);
      wall->mu = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(wall->mu >= 0.0) || !std::isfinite(wall->mu))
        error->all(FLERR, iarg + 1, "Fix wall/hardsphere mu = {} must be >= 0 and finite",
                   wall->mu);
      iarg += 2;
    } else if (kw == "roll" || kw == "twist") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, cmd + " " + kw, error);
      if (!utils::is_double(arg[iarg + 1]))
        error->all(FLERR, iarg + 1,
                   "Fix wall/hardsphere {} = {} is not a number: it must be >= 0 and finite", kw,
                   arg[iarg + 1]);
      const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(v >= 0.0) || !std::isfinite(v))
        error->all(FLERR, iarg + 1, "Fix wall/hardsphere {} = {} must be >= 0 and finite", kw, v);
      (kw == "roll" ? wall->roll : wall->twist) = v;
      iarg += 2;
    } else if (kw == "rest") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, cmd + " rest", error);
      wall->rest = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (wall->rest < 0.0 || wall->rest > 0.1)
        error->all(FLERR, iarg + 1, "Fix wall/hardsphere rest = {} must be between 0 and 0.1",
                   wall->rest);
      iarg += 2;
    } else {
      error->all(FLERR, iarg, "Unknown fix wall/hardsphere keyword: {}", kw);
    }
  }
  if (translate && oscillate)
    error->all(FLERR,
               "Fix wall/hardsphere: translate and oscillate conflict: use one motion "
               "per fix (several fixes may share a start time)");
  if (has_stop && !translate) error->all(FLERR, "Fix wall/hardsphere stop requires translate");
  if (wall->motion.phase != 0.0 && !oscillate)
    error->all(FLERR, "Fix wall/hardsphere phase requires oscillate");
  if (rotate != 0.0 && prim == "box")
    error->all(FLERR,
               "Fix wall/hardsphere rotate applies to a plane, cylinder, disk or tube, not a box");
  if (translate) {
    wall->motion.kind = WallMotion::TRANSLATE;
    if (has_stop) {
      if (stop_is_time)
        wall->motion.tstop = stop_value;
      else {
        const double speed = wall->motion.speed_bound();
        if (speed == 0.0)
          error->all(FLERR, "Fix wall/hardsphere stop distance needs a non-zero velocity");
        wall->motion.tstop = stop_value / speed;
      }
    }
  } else if (oscillate)
    wall->motion.kind = WallMotion::OSCILLATE;
  for (auto &s : wall->surfaces) s.spin = rotate;
  wall->origin = has_start ? start : current_time();
  // the phase omega (t - start) of an oscillation must keep its precision (1e-7 rad and
  // better): a start far from now leaves the wall's position to round-off
  if (oscillate && std::fabs(wall->motion.omega * (current_time() - wall->origin)) > 1e9)
    error->all(FLERR, start_arg,
               "Fix wall/hardsphere start = {} is too far from the current time {}: the "
               "oscillation's phase there, {:.3g} rad, has lost its precision (it must stay "
               "below 1e9 rad)",
               start, current_time(), wall->motion.omega * (current_time() - wall->origin));
  wall->init_tallies();
  wall->groupbit = groupbit;

  vector_flag = 1;
  size_vector = 14;
  array_flag = 1;
  size_array_rows = static_cast<int>(wall->surfaces.size());
  size_array_cols = NCOLS;
  global_freq = 1;
  extvector = 0;
  extarray = 0;
  restart_global = 1;
}

/* ----------------------------------------------------------------------
   "dim c1 c2" of a cylinder or tube at arg[i]: axis along x, y or z through (c1, c2) in the
   other two dimensions (y z, x z, x y); returns the axis index
------------------------------------------------------------------------- */

int FixWallHardsphere::axis_args(HardSphere::WallSurface &s, char **arg, int i, const char *what)
{
  const std::string dim = arg[i];
  int ax = -1;
  if (dim == "x") ax = 0;
  if (dim == "y") ax = 1;
  if (dim == "z") ax = 2;
  if (ax < 0) error->all(FLERR, i, "Fix wall/hardsphere {} axis {} must be x, y or z", what, dim);
  s.n[0] = s.n[1] = s.n[2] = 0.0;
  s.n[ax] = 1.0;
  const double c1 = utils::numeric(FLERR, arg[i + 1], false, lmp);
  const double c2 = utils::numeric(FLERR, arg[i + 2], false, lmp);
  s.p[ax] = 0.0;
  s.p[(ax + 1) % 3] = ax == 1 ? c2 : c1;
  s.p[(ax + 2) % 3] = ax == 1 ? c1 : c2;
  return ax;
}

FixWallHardsphere::~FixWallHardsphere()
{
  if (copymode) return;
  detach();
  delete wall;
}

int FixWallHardsphere::setmask()
{
  return POST_INTEGRATE;
}

double FixWallHardsphere::current_time() const
{
  return update->atime + (update->ntimestep - update->atimestep) * update->dt;
}

void FixWallHardsphere::detach()
{
  for (const auto &fid : attached) {
    auto *f = dynamic_cast<FixNVEHardsphere *>(modify->get_fix_by_id(fid));
    if (f) f->remove_source(wall);
  }
  attached.clear();
}

void FixWallHardsphere::init()
{
  // geometry against the box: walls must not cut across periodic directions
  const int dim = domain->dimension;
  for (size_t k = 0; k < wall->surfaces.size(); k++) {
    const auto &s = wall->surfaces[k];
    for (int d = 0; d < 3; d++) {
      const bool periodic = (d < dim) && domain->periodicity[d];
      if (s.kind == HardSphere::WallSurface::PLANE && s.n[d] != 0.0 && periodic)
        error->all(FLERR,
                   "Fix wall/hardsphere {}: plane normal has a component along periodic "
                   "dimension {}",
                   id, "xyz"[d]);
      if (s.kind == HardSphere::WallSurface::CYLINDER && s.n[d] == 0.0 && periodic)
        error->all(FLERR,
                   "Fix wall/hardsphere {}: a cylinder must not cross periodic dimension {} "
                   "(make the box non-periodic there, or use an axis along it)",
                   id, "xyz"[d]);
    }
    const bool finite = s.kind == HardSphere::WallSurface::DISK ||
        s.kind == HardSphere::WallSurface::TUBE || s.kind == HardSphere::WallSurface::RIM;
    if (finite) {
      // a finite surface is seen without periodic images: it must stay inside the box
      double c[3], bound = s.radius;
      for (int d = 0; d < 3; d++) c[d] = s.p[d];
      if (s.kind == HardSphere::WallSurface::TUBE) {
        for (int d = 0; d < 3; d++) c[d] += 0.5 * s.length * s.n[d];
        bound = std::sqrt(s.radius * s.radius + 0.25 * s.length * s.length);
      }
      bound += wall->motion.kind == HardSphere::WallMotion::OSCILLATE
          ? std::fabs(wall->motion.amplitude)
          : 0.0;
      for (int d = 0; d < dim; d++)
        if (domain->periodicity[d] &&
            (c[d] - bound < domain->boxlo[d] || c[d] + bound > domain->boxhi[d]))
          error->all(FLERR,
                     "Fix wall/hardsphere {}: a disk or tube must stay inside the box in "
                     "periodic dimension {} (it has no periodic images)",
                     id, "xyz"[d]);
      if (wall->motion.kind == HardSphere::WallMotion::TRANSLATE)
        for (int d = 0; d < dim; d++)
          if (domain->periodicity[d] && wall->motion.vel[d] != 0.0)
            error->all(FLERR,
                       "Fix wall/hardsphere {}: a disk or tube must not translate along "
                       "periodic dimension {}",
                       id, "xyz"[d]);
    }
    if (dim == 2 && finite)
      error->all(FLERR, "Fix wall/hardsphere {}: disks and tubes need a 3d simulation", id);
    if (dim == 2 && s.kind == HardSphere::WallSurface::PLANE && s.n[2] != 0.0)
      error->all(FLERR, "Fix wall/hardsphere {}: in 2d a plane normal must have no z component",
                 id);
    if (dim == 2 && s.kind == HardSphere::WallSurface::CYLINDER && s.n[2] != 1.0)
      error->all(FLERR, "Fix wall/hardsphere {}: in 2d a cylinder axis must be z", id);
  }
  const double *a = wall->motion.axis;
  if (dim == 2 && wall->motion.kind == HardSphere::WallMotion::OSCILLATE && a[2] != 0.0)
    error->all(FLERR, "Fix wall/hardsphere {}: in 2d oscillate must have no z component", id);

  // join every fix nve/hardsphere: the wall's contacts are events in its loop
  detach();
  for (auto &f : modify->get_fix_by_style("^nve/hardsphere$")) {
    auto *nve = dynamic_cast<FixNVEHardsphere *>(f);
    if (!nve) continue;
    nve->add_source(wall, id);
    wall->mask = &nve->engine_mask();
    // (with contact yes a sphere within contact_gap behind the wall is the solve's to push out)
    wall->behind_tol = std::max(1e-9, nve->held_overlap());
    attached.emplace_back(f->id);
  }
  if (attached.empty())
    error->all(FLERR,
               "Fix wall/hardsphere {} requires fix nve/hardsphere (it moves the spheres "
               "and resolves the wall contacts)",
               id);
  if (attached.size() > 1)
    error->all(FLERR, "Fix wall/hardsphere {}: only one fix nve/hardsphere may be defined", id);
}

/* ----------------------------------------------------------------------
   after the drift: report spheres found behind a surface
------------------------------------------------------------------------- */

void FixWallHardsphere::setup(int)
{
  hits_start = wall->hits_total;
  impulse_start = wall->impulse_total;
}

void FixWallHardsphere::post_integrate()
{
  // parallel domain: each rank tallied its own spheres' contacts in the step's last round;
  // the totals are the sums over the ranks
  auto *nvef = attached.empty()
      ? nullptr
      : dynamic_cast<FixNVEHardsphere *>(modify->get_fix_by_id(attached[0]));
  if (nvef && nvef->decomposed() && !wall->hits_step.empty()) {
    const int ns = static_cast<int>(wall->hits_step.size());
    std::vector<double> in(4 * ns), out(4 * ns);
    for (int i = 0; i < ns; i++) {
      in[i] = wall->hits_step[i];
      for (int k = 0; k < 3; k++) in[ns + 3 * i + k] = wall->impulse_step[3 * i + k];
    }
    MPI_Allreduce(in.data(), out.data(), 4 * ns, MPI_DOUBLE, MPI_SUM, world);
    if ((int) hits_start.size() != ns) {
      hits_start.assign(ns, 0.0);
      impulse_start.assign(3 * ns, 0.0);
    }
    for (int i = 0; i < ns; i++) {
      wall->hits_step[i] = out[i];
      wall->hits_total[i] = hits_start[i] += out[i];
      for (int k = 0; k < 3; k++) {
        wall->impulse_step[3 * i + k] = out[ns + 3 * i + k];
        wall->impulse_total[3 * i + k] = impulse_start[3 * i + k] += out[ns + 3 * i + k];
      }
    }
  }
  if (wall->violations.empty()) return;
  auto *nve = dynamic_cast<FixNVEHardsphere *>(modify->get_fix_by_id(attached[0]));
  if (nwarn < NWARN_MAX && comm->me == 0) {
    nwarn++;
    std::string msg = fmt::format("Fix wall/hardsphere {}: {} sphere predictions found spheres "
                                  "behind the wall at step {}:",
                                  id, wall->nviolations, update->ntimestep);
    for (const auto &v : wall->violations)
      msg +=
          fmt::format(" atom {} at ({:.8g} {:.8g} {:.8g}) behind surface {} by {:.3g};",
                      nve ? nve->tag_of(v.i) : -1, v.x[0], v.x[1], v.x[2], v.surface + 1, v.depth);
    msg += " they collide at once when approaching the surface and are left to cross back "
           "otherwise";
    if (nwarn == NWARN_MAX) msg += "; further warnings suppressed";
    error->warning(FLERR, msg);
  }
  wall->violations.clear();
  wall->nviolations = 0;
}

/* ----------------------------------------------------------------------
   vector: 1 wall collisions this step, 2 in total, 3-5 force on the wall this step
   (momentum received / dt), 6-8 total momentum received, 9-11 displacement from the given
   position, 12-14 wall velocity
   array (one row per surface): columns 1-8 as vector values 1-8
------------------------------------------------------------------------- */

double FixWallHardsphere::compute_array(int i, int j)
{
  if (i < 0 || i >= static_cast<int>(wall->surfaces.size()) || j < 0 || j >= NCOLS) return 0.0;
  const double fscale = 1.0 / (update->dt * force->ftm2v);
  switch (j) {
    case 0:
      return wall->hits_step[i];
    case 1:
      return wall->hits_total[i];
    case 2:
    case 3:
    case 4:
      return wall->impulse_step[3 * i + j - 2] * fscale;
    default:
      return wall->impulse_total[3 * i + j - 5];
  }
}

double FixWallHardsphere::compute_vector(int n)
{
  if (n < 0 || n >= 14) return 0.0;
  if (n < NCOLS) {
    double sum = 0.0;
    for (int i = 0; i < static_cast<int>(wall->surfaces.size()); i++) sum += compute_array(i, n);
    return sum;
  }
  double d[3], u[3];
  const double t = current_time();
  wall->displacement(t, d);
  wall->velocity(t, u);
  return n < 11 ? d[n - 8] : u[n - 11];
}

/* ----------------------------------------------------------------------
   restart: the motion's start time (so that an oscillation keeps its phase and a translation
   its progress) and the tallies
------------------------------------------------------------------------- */

void FixWallHardsphere::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const int ns = static_cast<int>(wall->surfaces.size());
  std::vector<double> buf;
  buf.push_back(ns);
  buf.push_back(wall->origin);
  for (int i = 0; i < ns; i++) {
    buf.push_back(wall->hits_total[i]);
    for (int k = 0; k < 3; k++) buf.push_back(wall->impulse_total[3 * i + k]);
  }
  const int size = static_cast<int>(buf.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(buf.data(), sizeof(double), buf.size(), fp);
}

void FixWallHardsphere::restart(char *buf)
{
  auto *b = reinterpret_cast<double *>(buf);
  const int ns = static_cast<int>(b[0]);
  if (ns != static_cast<int>(wall->surfaces.size()))
    error->all(FLERR, "Fix wall/hardsphere {}: the restart file has {} surfaces, this fix {}", id,
               ns, wall->surfaces.size());
  wall->origin = b[1];
  for (int i = 0; i < ns; i++) {
    wall->hits_total[i] = b[2 + 4 * i];
    for (int k = 0; k < 3; k++) wall->impulse_total[3 * i + k] = b[3 + 4 * i + k];
  }
}
