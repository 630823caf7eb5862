/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// The hard-sphere event loop (LAMMPS-free).
//
// The engine is a persistent event-driven simulation; LAMMPS time steps are only the times at
// which it hands the spheres back. Between events every sphere moves ballistically under one
// uniform acceleration g (g = 0 for straight lines), x + v h + g h^2 / 2, so the relative
// motion of two spheres is a straight line and every pair contact is the root of a quadratic.
// Each sphere keeps its own local time (it is advanced only when it takes part in an event),
// an event counter and its next event, which alone sits in the queue (a calendar queue,
// hs_event_queue.h); after an event only the spheres involved are predicted again, and a pair
// event whose partner has changed since is dropped when it comes up (lazy invalidation).
//
// Candidate pairs come from neighbour shells (as in Smallenburg's EDMD code): each sphere has
// a shell centre c_i (where it was when its list was built, or in straight-line motion a little
// ahead of that along its velocity) and must stay within delta of it;
// its neighbours are the spheres j with |c_i - c_j| < R_i + R_j + 2 delta, so no other sphere
// can touch it while both stay in their shells. A sphere's exit from its shell is an event
// (predicted conservatively, |d| + |v| h + |g| h^2 / 2 = delta) at which only that sphere's list
// is rebuilt. Predictions are kept across time steps: a step costs nothing per sphere unless
// something outside the engine changed it (a force kicked it, LAMMPS wrapped it through a
// periodic boundary, a user command moved it); such spheres are found by comparing what the
// caller passes in with what the engine handed out, and are rebased and predicted again. A
// change of the sphere set, box, acceleration, sources or parameters (and invalidate()) starts
// everything afresh.
//
// External event sources (walls) plug in through EventSource: each predicts the next contact
// of a sphere with it up to a horizon and resolves it; these events share the same queue.
//
// The arithmetic of an event depends only on the states of the spheres involved, never on when
// or from which side the engine happened to look: a pair is always computed with the lower
// atom ID first, from the later of the two spheres' last events (their anchors, which shell
// exits do not move). So two engines that hold the same two spheres with the same anchors find
// the same contact to the last bit, which is what domain decomposition builds on.
//
// Local mode (domain decomposition, see fix nve/hardsphere): the spheres are one rank's own
// spheres and ghost copies of others (periodic images included, each copy with its image
// vector); positions are the owners' unwrapped values and the engine itself is not periodic.
// Each step records every sphere's history (its events with the states after them). A ghost
// can instead follow a script, its owner's history from an earlier round: its trajectory
// changes only at the script's events, and a collision of one of this rank's spheres with it
// changes only the former (the owner computes the same collision for its own sphere).

#ifndef HS_EVENT_ENGINE_H
#define HS_EVENT_ENGINE_H

#include "hs_contact_solve.h"
#include "hs_event_queue.h"
#include "hs_shell_grid.h"
#include "hs_small_list.h"

#include <cstdint>
#include <limits>
#include <map>
#include <unordered_map>
#include <vector>

namespace HardSphere {

// Per type pair restitution table (types 1..ntypes).
struct CoeffTable {
  int ntypes = 0;
  std::vector<double> en, et;    // (ntypes+1)^2, row major
  // 1: the type pair collides as hard spheres; 0: it never does (another pair style of a
  // pair_style hybrid owns it: its spheres meet through that style's forces only)
  std::vector<unsigned char> hard;
  // Coulomb friction coefficient (Walton's model, hs_collision.h); infinity: no cap
  std::vector<double> mu;
  // rolling and twisting resistance coefficients (enduring contacts; 0: none)
  std::vector<double> roll, twist;
  void resize(int n)
  {
    ntypes = n;
    en.assign((n + 1) * (n + 1), 1.0);
    et.assign((n + 1) * (n + 1), 1.0);
    hard.assign((n + 1) * (n + 1), 1);
    mu.assign((n + 1) * (n + 1), std::numeric_limits<double>::infinity());
    roll.assign((n + 1) * (n + 1), 0.0);
    twist.assign((n + 1) * (n + 1), 0.0);
  }
  double rolling(int i, int j) const { return roll[i * (ntypes + 1) + j]; }
  double twisting(int i, int j) const { return twist[i * (ntypes + 1) + j]; }
  double e_n(int i, int j) const { return en[i * (ntypes + 1) + j]; }
  double e_t(int i, int j) const { return et[i * (ntypes + 1) + j]; }
  double friction(int i, int j) const { return mu[i * (ntypes + 1) + j]; }
  bool collides(int i, int j) const { return hard[i * (ntypes + 1) + j] != 0; }
  bool any_rough() const;    // over the pairs that collide
  bool all_hard() const;
};

struct EngineParams {
  double vmin = 0.0;                 // normal speeds below this collide elastically
  double tc = 0.0;                   // TC model: elastic if either sphere collided < tc ago
  int max_events_particle = 1000;    // per sphere per step; beyond it, collisions are elastic
  double max_events_factor = 1e4;    // hard limit on events per step: factor * (n + 100)
  bool spin = true;                  // apply tangential impulses and update spins
  double shell = 0.5;                // neighbour-shell margin delta, in mean radii
  double source_horizon = 2.0;       // sources predict this many steps ahead at most
  bool defer_sources = true;         // a source's search may wait for the sphere's next event
                                     // (the same bits either way; false: for tests)
  // enduring contacts (hs_contact_solve.h): contacts within contact_gap (in units of the mean
  // radius of the pair, or of the sphere's for a wall) that approach slower than contact_speed
  // (0: twice the speed that gravity, the forces and the walls' motion give in a step), that
  // endured in the last step, or that collided 'capture' times in it, are held by one
  // contact-dynamics solve per step instead of collisions (replicated mode only)
  bool contacts = false;
  double contact_gap = 1e-3;
  double contact_speed = 0.0;
  int contact_iter = 1000;       // most sweeps of one group
  double contact_tol = 1e-10;    // a group is solved when no sweep changes a contact velocity
                                 // by more than this times the step's speed scale
  int capture = 2;               // collisions of one contact in one step that make it endure
  bool lanes = true;             // pair predictions two neighbours at a time (SSE2), the
                                 // same bits as one at a time (false: for tests)
  // sleeping: a solved group whose spheres all stayed slower than sleep_speed (0: ten times the
  // solve's tolerance) for sleep_steps steps in a row, among sources that all stay still, is
  // held where it is (no solve, no predictions) until something touches it (0: never)
  int sleep_steps = 10;
  double sleep_speed = 0.0;
};

struct StepStats {
  int64_t collisions = 0;                   // pair collisions
  int64_t source_events = 0;                // wall (external source) events
  int64_t rechecks = 0;                     // re-predictions requested by sources
  int64_t vmin_hits = 0;                    // collisions made elastic by vmin
  int64_t tc_hits = 0;                      // collisions made elastic by the TC model
  int64_t cap_hits = 0;                     // collisions made elastic by the per-sphere cap
  int64_t expansions = 0;                   // neighbour-shell rebuilds
  int64_t rebased = 0;                      // spheres changed from outside the engine
  int64_t stale = 0;                        // pair predictions dropped (partner changed)
  bool reinit = false;                      // predictions started afresh this step
  int max_events = 0;                       // most events of one sphere in this drift
  int max_events_index = -1;                // which sphere
  bool aborted = false;                     // hard limit reached: state is not valid
  int64_t script_events = 0;                // trajectory changes of scripted spheres
  int64_t conflicts = 0;                    // collisions with scripted spheres their script lacks
  double first_conflict = 1e300;            // time of the first
  double dissipated = 0.0;                  // kinetic energy lost
  double virial[6] = {0, 0, 0, 0, 0, 0};    // sum over collisions of r_ij (x) J_i, owned only
  // enduring contacts (EngineParams::contacts)
  int64_t contacts = 0;             // contacts held by the solve (pairs and walls)
  int64_t wall_contacts = 0;        //   of which with sources
  int64_t groups = 0;               // connected groups of them
  int64_t captures = 0;             // contacts made enduring within the step (repeated collisions)
  int64_t impacts = 0;              // events resolved over a group held by the solve
  int contact_sweeps = 0;           // most sweeps of one group
  double contact_residual = 0.0;    // largest final residual of a group (velocity)
  int64_t unconverged = 0;          // groups that reached contact_iter sweeps
  int64_t unconverged_tag = -1;     //   the smallest atom ID of the first of them
  int64_t sleeping = 0;             // spheres asleep (held without solve or predictions)
  int64_t woken = 0;                // spheres woken in this step
  double contact_dissipated =
      0.0;    // kinetic energy lost by the solve and captures (in dissipated)
};

// What the engine tells an event source when it resolves one of its events: the guards of the
// integrator that apply to this contact.
struct SourceContact {
  double vmin = 0.0;         // normal speeds below this are elastic
  bool tc_recent = false;    // the sphere collided less than tc ago (TC model): elastic
  bool capped = false;       // the sphere reached max_events_particle: elastic
  bool spin = false;         // tangential impulses and spins are active
  bool tally = true;         // count the contact in the source's tallies (owned spheres)
};

// A contact of a sphere with a source at a given instant, for the enduring-contact solve.
struct SourcePoint {
  int which = 0;              // the source's sub-surface (as in predict and resolve)
  double n[3] = {0, 0, 1};    // unit normal from the sphere centre towards the contact point
  double gap = 0.0;           // distance of the sphere's surface from the source's (< 0: overlap)
  double vwall[3] = {0, 0, 0};    // the source's material velocity at the contact point, as its
                                  // mean over the step (so that the gap at the step end is exact)
  double mu = std::numeric_limits<double>::infinity();
  bool rough = false;                // tangential impulses
  double en = 1.0;                   // normal restitution of a collision with it
  double roll = 0.0, twist = 0.0;    // rolling and twisting resistance coefficients
  double wwall[3] = {0, 0, 0};       // the source's angular velocity
  // a surface curved towards the sphere's path (the inside of a cylinder): the curvature
  // 1 / rho of the path of the sphere's centre along it (0: flat or curved away) and the
  // direction along which it is straight (the axis); a straight drift across it at v enters
  // it by (v T)^2 / (2 rho), v the velocity across the axis and the normal
  double kappa = 0.0;
  double axis[3] = {0, 0, 0};
};

// The gap a held contact with a curved surface needs for a straight drift of length T at the
// sphere's velocity v relative to the surface: p.gap less what the curvature takes.
inline double curved_gap(const SourcePoint &p, double gap, const double *v, double T)
{
  if (!(p.kappa > 0.0)) return gap;
  const double vn = v[0] * p.n[0] + v[1] * p.n[1] + v[2] * p.n[2];
  const double va = v[0] * p.axis[0] + v[1] * p.axis[1] + v[2] * p.axis[2];
  double w2 = 0.0;
  for (int d = 0; d < 3; d++) {
    const double c = v[d] - vn * p.n[d] - va * p.axis[d];
    w2 += c * c;
  }
  return gap - 0.5 * p.kappa * w2 * T * T;
}

struct SourceResult {
  double dissipated = 0.0;    // kinetic energy lost
  int guard = 0;              // 0 none, 1 vmin, 2 tc, 3 cap made the contact elastic
};

// A source of external events (e.g. a wall). Times passed to predict and resolve are relative
// to the engine's epoch, which begin_drift gives (absolute time); the engine calls it whenever
// it starts its predictions afresh. Positions and velocities are lab values at that time.
class EventSource {
 public:
  static constexpr int RECHECK = -1;    // 'which' of an event that only re-predicts the sphere
  // Set by the engine before each predict(): the sphere's next other event. A source may leave
  // the search for contacts after it for later: it then returns, with RECHECK, a time before
  // which it is sure of no contact, and is asked again then (same window, same trajectory:
  // the same contacts). 1e300: search now.
  double defer = 1e300;
  // Set by the engine before each predict(): sub-surfaces ('which') whose contact with this
  // sphere the enduring-contact solve holds in this step; predict() ignores them.
  const int *skip = nullptr;
  int nskip = 0;
  bool skipped(int which) const
  {
    for (int k = 0; k < nskip; k++)
      if (skip[k] == which) return true;
    return false;
  }

  virtual ~EventSource() = default;
  // Once per step (before its drifts), with the absolute start time and the step length.
  virtual void begin_step(double /*t0*/, double /*dt*/) {}
  // When predictions start afresh: the absolute time t0 of the epoch (time 0 of predict and
  // resolve), the step length T and the drift acceleration g (never null).
  virtual void begin_drift(double /*t0*/, double /*T*/, const double * /*g*/) {}
  // Whether any sphere whose position lies in [lo, hi] and which moves at most 'reach' (its
  // radius included) can touch this source (for callers that cull sources).
  virtual bool reachable(const double * /*lo*/, const double * /*hi*/, double /*reach*/)
  {
    return true;
  }
  // Earliest contact of sphere i in [t, tend) given its lab position x and velocity v at t.
  // Returns the contact time or a negative value if none; 'which' identifies the sub-surface
  // for resolve(), or RECHECK for an event at which the sphere is only predicted again (used
  // by bounded searches that have not finished within their budget of iterations).
  virtual double predict(int i, double t, double tend, const double *x, const double *v,
                         double radius, int &which) = 0;
  // After a predict() without contact: a time up to which the sphere, on the trajectory it was
  // asked about, certainly has none (at least tend; the engine then skips the windows before
  // it), or a negative value when the source cannot tell.
  virtual double clear_until() const { return -1.0; }
  // Whether a contact with this source can change a sphere's spin or its tangential velocity
  // (a rough surface, e_t != 1): the integrator then carries spins even when every pair is
  // smooth.
  virtual bool rough() const { return false; }
  // Enduring contacts: the sub-surfaces within 'tol' of sphere i (lab position x, absolute time
  // t, the step ahead of length T) that can hold an enduring contact (a surface whose gap at the
  // step end follows from the sphere's displacement and the source's mean velocity), at most
  // maxout of them in out. Default: none (the source's contacts stay collisions).
  virtual int contact_points(int /*i*/, double /*t*/, double /*T*/, const double * /*x*/,
                             double /*radius*/, double /*tol*/, SourcePoint * /*out*/,
                             int /*maxout*/)
  {
    return 0;
  }
  // Whether repeated collisions of a sphere with sub-surface 'which' may be captured (the
  // sphere set to return to zero gap at the step end under gravity alone): a still or
  // translating flat surface.
  virtual bool capturable(int /*which*/) const { return false; }
  // The impulse J given to the source at sub-surface 'which' by the solve over the step (for
  // its force tallies); tally: count it (owned spheres).
  virtual void contact_impulse(int /*which*/, const double * /*J*/) {}
  // A bound of the acceleration of the source's surfaces (0: still or uniform motion).
  virtual double accel_bound() const { return 0.0; }
  // The Coulomb friction coefficient of its rough contacts (infinity: unbounded).
  virtual double friction() const { return std::numeric_limits<double>::infinity(); }
  // Whether no surface of the source moves (or spins) at any time from absolute time t on
  // (groups of enduring contacts may then sleep).
  virtual bool still_after(double /*t*/) const { return false; }
  // Apply the contact of sphere i at time t; x, v, w are lab values and v, w are updated.
  virtual SourceResult resolve(int i, double t, int which, const double *x, double *v, double *w,
                               double mass, double radius, const SourceContact &c) = 0;
  // Whether a sphere of this radius whose centre stays within 'margin' of c (lab position) may
  // touch the source at any time (true when unsure). The engine asks it about each sphere's
  // neighbour shell and predicts no contact with a source that the shell cannot reach.
  virtual bool may_reach(const double * /*c*/, double /*radius*/, double /*margin*/) const
  {
    return true;
  }
  // Depth by which sphere i (lab position x, absolute time t) is behind or inside the source's
  // surfaces (0 when it is on the allowed side); for input checks.
  virtual double penetration(int /*i*/, const double * /*x*/, double /*radius*/, double /*t*/)
  {
    return 0.0;
  }
};

class EventEngine {
 public:
  // Sphere state, filled by the caller before step() and read back after it. Between steps the
  // caller passes back what step() returned, changed only where something else acted.
  int n = 0;
  std::vector<double> x, v, w;           // 3n each (x is not wrapped into the box)
  std::vector<double> radius, mass;      // n
  std::vector<int> type;                 // n, 1..ntypes
  std::vector<double> last_collision;    // n, absolute time of the last collision (TC model)
  std::vector<char> owned;               // n, collisions of owned spheres tally the virial
  std::vector<int> events;               // n, events of each sphere in the last step
  std::vector<int> mask;                 // n, group bits (read by event sources)
  std::vector<int64_t> tag;              // n, atom IDs (order of pair arithmetic); default index
  std::vector<int> image;                // 3n, local mode: image of each copy (x + image L)
  std::vector<double> accel;             // 3n or empty: acceleration of each sphere by forces the
                                         // caller applies in half kicks around step() (read by
                                         // the enduring-contact solve)
  std::vector<double> anchor_t;          // n, local mode: x, v are each sphere's anchor (its
                                         // state after its last change), at this time
                                         // (relative to the epoch)

  // One event of a sphere's history: its time (relative to the step start), its state right
  // after it, and what it met: an atom ID (pair) with the image of that copy relative to this
  // one, or -1 - source index.
  struct HistoryEvent {
    double t;
    double x[3], v[3], w[3];
    int64_t partner;
    int pimg[3];
    bool operator==(const HistoryEvent &o) const;
  };

  void resize(int nnew);
  void set_box(const double *lo, const double *hi, const bool *periodic);
  void set_coeffs(const CoeffTable *c)
  {
    coeffs_ = c;
    fresh_ = true;
  }
  void set_params(const EngineParams &p)
  {
    params_ = p;
    fresh_ = true;
  }
  const EngineParams &params() const { return params_; }
  void add_source(EventSource *s)
  {
    sources_.push_back(s);
    fresh_ = true;
  }
  void remove_source(EventSource *s)
  {
    for (size_t k = 0; k < sources_.size(); k++)
      if (sources_[k] == s) sources_.erase(sources_.begin() + k--);
    fresh_ = true;
  }
  // Local mode on (domain decomposition) or off; len: the periodic box lengths by which images
  // are offset (0 in non-periodic dimensions). The box passed to set_box must then be
  // non-periodic.
  void set_local(bool on, const double *len);
  bool local() const { return local_; }
  // Mean radius that sets the shell margin (0: the mean over the engine's spheres). Ranks of a
  // decomposed run pass the global one, so that shells, and with them every event time, do not
  // depend on which spheres a rank holds.
  void set_mean_radius(double r)
  {
    if (r != rbar_) fresh_ = true;
    rbar_ = r;
  }
  // Local mode: sphere i follows these events in the next step (cleared after it) until time
  // release (after the events at that time), from when on it moves on its own.
  void set_script(int i, const HistoryEvent *ev, int nev, double release = 1e300);
  void clear_scripts();
  bool scripted(int i) const { return !scripted_.empty() && scripted_[i]; }
  bool voided(int i) const { return local_ && void_[i]; }
  // Local mode: record histories (default on; off when nobody reads them, e.g. one rank)
  void set_record(bool on) { record_ = on; }
  // Local mode: sphere i's events in the last step (in time order)
  const std::vector<HistoryEvent> &history(int i) const { return hist_[i]; }
  // Local mode: whether sphere i met (had a pair event with) an owned sphere in the last step
  bool met_owned(int i) const { return met_[i] != 0; }

  // Start all predictions afresh at the next step (the sphere set or order changed, a run
  // starts, anything the engine cannot see changed).
  void invalidate()
  {
    fresh_ = true;
    keep_epoch_ = false;
  }
  // Local mode: start afresh at the next step from the anchors passed, keeping the epoch (event
  // times do not depend on it: a rank can start afresh alone, or replay a step).
  void refresh()
  {
    fresh_ = true;
    keep_epoch_ = !first_;
  }
  double epoch() const { return epoch_; }
  // For the next step only (not in local mode): the caller promises that, of the spheres'
  // positions and velocities, only those of the spheres listed may differ from what the last
  // step handed out, and their radii, masses, types and masks only if props. The engine then
  // examines those spheres alone instead of comparing every one.
  void promise_changes(const std::vector<int> &changed, bool props)
  {
    promised_ = true;
    promised_props_ = props;
    promised_list_ = changed;
  }
  // Local mode: the sphere set changed (LAMMPS rebuilt its ghosts); sphere k of the new set was
  // sphere old_of_new[k] of the last step (-1: new). Call after filling the new set's arrays and
  // before step(): kept spheres keep their shells and predictions, new ones are linked and
  // predicted, instead of everything starting afresh.
  void remap(const std::vector<int> &old_of_new);
  // Local mode: sphere i's anchor after the last step (time relative to the epoch)
  void anchor(int i, double &t, double *xa, double *va) const
  {
    t = sp_[i].t;
    for (int d = 0; d < 3; d++) {
      xa[d] = sp_[i].x[d];
      va[d] = sp_[i].v[d];
    }
  }

  // Advance all spheres from absolute time t0 to t0 + T under acceleration g (may be null).
  // Returns the statistics of this step.
  StepStats step(double T, const double *g, double t0);

  // Enduring contacts held in the last step: the atom IDs (b < 0: -1 - source index, with the
  // sub-surface in 'which'), the impulse on b over the step, the normal from a to b, the gap
  // at the step start, and whether it slides (the friction cap is reached).
  struct ContactRecord {
    int64_t a, b;
    int which;
    int64_t key = 0;    // the contact's key: the pair's packed image, or the sub-surface
    double P[3], n[3], gap;
    double M[3] = {0, 0, 0};    // angular impulse (rolling and twisting resistance)
    bool sliding;
  };
  const std::vector<ContactRecord> &contact_records() const { return records_; }
  // changes whenever contact_records() may have changed
  uint64_t records_version() const { return records_version_; }
  // Sleeping groups wake (their contacts go to the warm-start memory): a run starts, a restart
  // file is written, the step changes.
  void wake_all();
  int64_t sleeping() const { return nasleep_; }
  // The warm-start memory (restart files): the contacts of the last step with their impulses
  void set_contact_memory(const std::vector<ContactRecord> &m);

  // Pairs (i, j, image offset) overlapping by more than tol * (R_i + R_j); for input checks.
  struct Overlap {
    int i, j;
    double depth;
  };
  std::vector<Overlap> find_overlaps(double tol, int maxreport) const;
  // Spheres behind or inside a source's surfaces by more than tol * radius, at absolute time t.
  struct Penetration {
    int i, source;
    double depth;
  };
  std::vector<Penetration> find_penetrations(double tol, double t, int maxreport) const;
  int nsources() const { return static_cast<int>(sources_.size()); }
  // mean number of neighbours per sphere in the shells (diagnostics)
  double mean_neighbours() const;
  // every neighbour entry's mirror is where the entry says (for tests)
  bool neighbour_lists_consistent() const;
  // bytes held by the engine (sphere arrays, neighbour lists, grid, queue)
  double memory_bytes() const;

 private:
  enum { PAIR = -1, SHELL = -2, NONE = -3, SCRIPT = -4 };
  struct Neighbour {
    int j;
    int back;       // where the mirror entry (the owner, seen from j) lies in j's list
    int64_t img;    // packed image vector of j relative to the owner of the list
  };
  // image vectors (periodic box lengths, at most 2^20 in magnitude) packed in 21 bits each
  static constexpr int64_t PIMG_BIAS = 1 << 20, PIMG_MASK = (1 << 21) - 1;
  static int64_t pack_image(const int *k)
  {
    return (k[0] + PIMG_BIAS) | (k[1] + PIMG_BIAS) << 21 | (k[2] + PIMG_BIAS) << 42;
  }
  static int image_field(int64_t p, int d)    // component d of a packed image vector
  {
    return static_cast<int>(((p >> (21 * d)) & PIMG_MASK) - PIMG_BIAS);
  }
  static void unpack_image(int64_t p, int *k)
  {
    for (int d = 0; d < 3; d++) k[d] = image_field(p, d);
  }
  static constexpr int64_t ZERO_IMAGE = PIMG_BIAS | PIMG_BIAS << 21 | PIMG_BIAS << 42;
  // the offset of periodic image p for box lengths len (offset() with the engine's lengths)
  static void image_offset(int64_t p, const double *len, double *off)
  {
    // without a branch (0 L = 0 for the zero image): a pair across a boundary is data
    for (int d = 0; d < 3; d++) off[d] = image_field(p, d) * len[d];
  }
  static int64_t negate_image(int64_t p)
  {
    int k[3];
    unpack_image(p, k);
    for (int &c : k) c = -c;
    return pack_image(k);
  }

  const CoeffTable *coeffs_ = nullptr;
  EngineParams params_;
  std::vector<EventSource *> sources_;
  double lo_[3] = {0, 0, 0}, hi_[3] = {1, 1, 1};
  bool periodic_[3] = {false, false, false};
  bool local_ = false;
  bool record_ = true;
  double plen_[3] = {0, 0, 0};    // local mode: image offsets
  double rbar_ = 0.0;
  double events_last_ = 0.0;    // events handled in the last step

  // persistent state (internal times are relative to epoch_)
  bool fresh_ = true;
  bool keep_epoch_ = false, first_ = true;
  std::vector<double> wprev_;
  double epoch_ = 0.0, tend_ = 0.0, T_ = 0.0, delta_ = 0.0, rmax_ = 0.0;
  bool some_soft_ = false;     // some type pairs never collide (CoeffTable::hard)
  double inv_window_ = 0.0;    // 1 / (source_horizon T_)
  bool promised_ = false, promised_props_ = true;    // promise_changes() for this step
  std::vector<int> promised_list_;
  double g_[3] = {0, 0, 0}, gabs_ = 0.0;
  double len_[3] = {0, 0, 0}, boxlo_[3] = {0, 0, 0}, boxhi_[3] = {0, 0, 0};
  int ns_ = 0;    // number of sources
  ShellGrid grid_;
  struct alignas(64) Sphere {    // one cache line each
    double x[3], v[3];           // lab position and velocity at local time t
    double t;
    double texit;    // shell exit
  };
  std::vector<Sphere> sp_;
  std::vector<double> c_;          // shell centres (in each sphere's own frame)
  std::vector<double> soff_;       // local mode: offset of each copy's frame (image * len)
  std::vector<int> shift_;         // per sphere: periodic image it is handed out in
  std::vector<uint32_t> count_;    // changes of each sphere's trajectory
  // each sphere's neighbours, up to 15 inside its own slot (one cache line for its size and
  // first entries)
  using NeighbourList = SmallList<Neighbour, 15>;
  std::vector<NeighbourList> nb_;
  std::vector<double> xout_, vout_;    // what the last step handed out
  std::vector<double> rprev_, mprev_;
  std::vector<int> tprev_, maskprev_;
  std::vector<int> dirty_;
  // local mode
  std::vector<std::vector<HistoryEvent>> hist_, script_;
  std::vector<int> spos_;          // next script event of each sphere
  std::vector<double> release_;    // when each scripted sphere moves on its own
  std::vector<char> scripted_, met_;
  std::vector<char> void_;    // scripted spheres in conflict: ignored for the rest of the step

  // Each sphere's next event: the earliest of its shell exit, its contacts with the sources
  // and its earliest pair contact. Only that one sits in the event queue, keyed by (time,
  // sphere). A pair event whose partner changed after the prediction is
  // dropped when it comes up and the sphere's pairs are predicted again from then on: any
  // contact of the two before that is found by the partner, which predicted its own pairs
  // when it changed.
  std::vector<double> pt_;          // earliest pair contact
  std::vector<int> pj_;             //   its partner (-1 none)
  std::vector<int64_t> pimg_;       //   the partner's image
  std::vector<uint32_t> pcount_;    //   the partner's count at the prediction
  std::vector<double> st_;          // per sphere and source: next contact
  std::vector<int> swhich_;         //   its sub-surface, RECHECK, or GATED (out of the shell's
                                    //   reach: predicted again when the shell is rebuilt)
  std::vector<char> gate_;          //   may_reach of the shell: 0 not asked yet, 1 yes, 2 no
  static constexpr int GATED = -2;
  static constexpr double SHELL_LEAD = 0.85;    // new shell centres ahead by this many delta
  std::vector<int> kind_;                       // the next event: PAIR, SHELL, a source or NONE
  EventQueue queue_;                            // the spheres by the time of their next event
  double queue_width(int nspheres) const;

  bool need_fresh(double T, const double *g, double t0) const;
  void start_fresh(double T, const double *g, double t0);
  void rebase(double t, StepStats &st);
  // lab position and velocity of sphere i at internal time t
  void state_at(int i, double t, double *xl, double *vl) const
  {
    const Sphere &p = sp_[i];
    const double h = t - p.t;
    if (gabs_ == 0.0) {    // no gravity: no gravity terms (the same values)
      for (int d = 0; d < 3; d++) {
        xl[d] = p.x[d] + p.v[d] * h;
        vl[d] = p.v[d];
      }
      return;
    }
    const double hh = 0.5 * h * h;
    for (int d = 0; d < 3; d++) {
      xl[d] = p.x[d] + p.v[d] * h + g_[d] * hh;
      vl[d] = p.v[d] + g_[d] * h;
    }
  }
  void advance(int i, double t);
  void rebuild(int i, double t, StepStats &st);
  // canonical order of a pair: whether a comes first
  bool first(int a, int b) const { return tag[a] < tag[b] || (tag[a] == tag[b] && a < b); }
  double pair_time(int a, int b, const double *off_ab, double sigma) const;
  // the next script event of sphere i, or its release
  double script_time(int i) const
  {
    if (scripted_.empty() || !scripted_[i]) return 1e300;
    return spos_[i] < static_cast<int>(script_[i].size()) ? script_[i][spos_[i]].t : release_[i];
  }
  void record(int i, double t, int64_t partner, int64_t img);
  void follow_script(int i, StepStats &st);
  bool consume_script(int i, double t, int64_t partner, int64_t img, StepStats &st);
  void script_event(int i, StepStats &st);
  void link(int i);
  void build_grid();
  void offset(int64_t img, double *off) const;
  void predict_pairs(int i, double t, int skip, int64_t skip_img);
  template <bool GRAVITY> void predict_pairs_lanes(int i, double t, int skip, int64_t skip_img);
  struct Candidate {    // predict_pairs_lanes: a neighbour that may meet before the shells' exits
    double T, b, c, a, lim;
    int k;
  };
  std::vector<Candidate> cand_;
  // enduring contacts
  struct Excl {
    int j;          // partner sphere, or -1 - source
    int64_t img;    // its packed image (pair) or the sub-surface (source)
  };
  std::vector<std::vector<Excl>> excl_;    // per sphere: contacts held by the solve this step
  bool any_excl_ = false;
  std::vector<char> kicked_;    // per sphere: kicked by the solve this step
  std::vector<double> kick_;    // 3n: taken off at the hand-out ((g + a) T / 2)
  struct CKey {
    int64_t a, b, c;
    bool operator<(const CKey &o) const
    {
      return a < o.a || (a == o.a && (b < o.b || (b == o.b && c < o.c)));
    }
    bool operator==(const CKey &o) const { return a == o.a && b == o.b && c == o.c; }
  };
  struct CKeyHash {
    size_t operator()(const CKey &k) const
    {
      return static_cast<size_t>(k.a * 0x9E3779B97F4A7C15ULL ^ (k.b + 0x632BE59BD9B4E019ULL) * 31 ^
                                 k.c * 1000003);
    }
  };
  struct Memo {
    double P[3];
    double M[3] = {0, 0, 0};
    bool captured;
  };
  std::map<CKey, Memo> memo_;                       // enduring in the last step, or captured in it
  std::unordered_map<CKey, int, CKeyHash> hits_;    // collisions of each contact in this step
  std::vector<ContactRecord> records_;
  double tend_step_ = 0.0;    // end of the current step (internal time)
  bool has_excl(int i) const { return any_excl_ && !excl_[i].empty(); }
  bool excluded(int i, int j, int64_t img) const
  {
    for (const Excl &e : excl_[i])
      if (e.j == j && e.img == img) return true;
    return false;
  }
  void exclude(int i, int j, int64_t img);
  void release(int i);    // sphere i's trajectory changed: its contacts are collisions again
  void contact_phase(double t, StepStats &st);
  struct Cand {    // a contact found at the step start
    CKey key;
    ContactPoint c;
    double gap;    // the true gap
    int i, j;      // spheres (j < 0: source -1 - j)
    int64_t img;
  };
  void solve_phase(double t, std::vector<Cand> &cand, std::map<CKey, Memo> &old,
                   const std::vector<double> &xs, const std::vector<double> &vs, double vc,
                   StepStats &st);
  void finish_phase(double t, const std::vector<int> &woken, size_t last_awake_records,
                    size_t ncand, StepStats &st);
  // sleeping groups (EngineParams::sleep_steps)
  struct Held {    // a contact of a sleeping group, as its last solve left it
    CKey key;
    int i, j;    // spheres (j < 0: source -1 - j)
    int64_t img;
    ContactPoint c;
  };
  struct Island {
    std::vector<int> spheres;
    std::vector<int64_t> tags;
    std::vector<Held> held;
    std::vector<ContactRecord> records;
    double virial[6] = {0, 0, 0, 0, 0, 0};
    int64_t wall_contacts = 0;
    bool awake = false;
  };
  std::vector<Island> islands_;
  std::vector<int> asleep_;        // per sphere: its island + 1 (0: awake); empty: none asleep
  std::vector<int> quiet_;         // per sphere: steps in a row slower than the sleep speed
  std::vector<double> x0_, a0_;    // 3 per sphere asleep: where it is held, its forces per mass
  std::vector<int> border_;        // awake spheres with a sleeping neighbour
  std::vector<int> wake_req_;      // islands the caller disturbed (rebase)
  std::vector<const EventSource *> island_sources_;    // the sources the islands lie among
  std::vector<double> island_coeffs_;                  // the coefficients they were solved with
  double island_T_ = 0.0, island_g_[3] = {0, 0, 0};
  EngineParams island_params_;
  int64_t nasleep_ = 0;
  bool border_dirty_ = false, sleepers_cleared_ = false, records_dirty_ = true;
  uint64_t records_version_ = 0;
  size_t awake_records_ = 0;    // records_ of the last step's awake contacts
  bool asleep(int i) const { return nasleep_ > 0 && asleep_[i] != 0; }
  void sleep_phase(double t, std::map<CKey, Memo> &old, std::vector<int> &woken, StepStats &st);
  void wake_island(int k, double t, std::map<CKey, Memo> *old, std::vector<int> *woken,
                   StepStats &st);
  bool sources_still_ = false;    // this step: every source stays still (groups may sleep)
  bool islands_valid(double T, const double *g) const;
  std::vector<double> coeff_snapshot() const;
  void update_border();
  // a sleeping sphere's velocity as handed out: at rest after the caller's half kick
  void sleeper_velocity(int i, double *vout) const
  {
    for (int d = 0; d < 3; d++) vout[d] = -0.5 * a0_[3 * i + d] * T_;
  }
  void drop_islands(std::map<CKey, Memo> &into);
  void clear_predictions(int i);
  double sleep_speed(double vc) const;
  bool count_hit(const CKey &k);    // counts a collision; true when it is to be captured
  void capture_source(int i, int s, int which, double t, StepStats &st);
  bool source_point(int i, int s, int which, double t, double h, const double *x, double tol,
                    SourcePoint &out) const;
  // an event of a sphere held in a group: the impact resolved over the group near it
  std::vector<int> in_set_;    // group_impact(): each sphere's body there, from 1 (0: none)
  // rolling and twisting resistance of the pair i, j as lengths: the pair's coefficients times
  // the effective radius R_i R_j / (R_i + R_j)
  void pair_resistance(int i, int j, double &roll, double &twist) const
  {
    const double reff = radius[i] * radius[j] / (radius[i] + radius[j]);
    roll = coeffs_->rolling(type[i], type[j]) * reff;
    twist = coeffs_->twisting(type[i], type[j]) * reff;
  }
  bool group_impact(int a, int b, int64_t img, int s, int which, double t, double en,
                    StepStats &st);
  void predict_source(int i, int s, double t, bool may_defer = false);
  void predict_shell(int i, double t);
  void predict(int i, double t, int skip = -1, int64_t skip_img = 0);
  void update_key(int i);
  void collide(int i, StepStats &st);
  void collide_source(int i, int s, StepStats &st);
};

}    // namespace HardSphere

#endif
