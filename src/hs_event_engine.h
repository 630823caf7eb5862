/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// The hard-sphere event loop of one drift (LAMMPS-free).
//
// Within a drift of length T every sphere moves ballistically under one uniform acceleration g
// (g = 0 for straight lines). Relative motion of two spheres is then a straight line, so the
// loop works in the free-fall frame x' = x - g t^2 / 2, v' = v - g t, where all pair contacts
// are roots of a quadratic, and maps back at the end. Collisions are processed in time order
// from a binary heap with lazy invalidation: each sphere keeps its own local time and an event
// counter, and an event whose spheres have changed since it was predicted is dropped. After a
// collision only the two spheres involved are advanced and re-predicted.
//
// Candidate pairs: each sphere gets a travel budget b_i (how far it may move from its start
// position during the drift); a pair is a candidate when its start distance is below
// R_i + R_j + b_i + b_j. When a collision makes a sphere able to leave its budget, the budget
// grows and new candidates are searched at once, so no contact can be missed.
//
// External event sources (walls) plug in through EventSource: each can predict the next contact
// of a sphere with it within the drift and resolve it; these events share the same heap.

#ifndef HS_EVENT_ENGINE_H
#define HS_EVENT_ENGINE_H

#include "hs_cell_grid.h"

#include <cstdint>
#include <vector>

namespace HardSphere {

// Per type pair restitution table (types 1..ntypes).
struct CoeffTable {
  int ntypes = 0;
  std::vector<double> en, et;    // (ntypes+1)^2, row major
  void resize(int n)
  {
    ntypes = n;
    en.assign((n + 1) * (n + 1), 1.0);
    et.assign((n + 1) * (n + 1), 1.0);
  }
  double e_n(int i, int j) const { return en[i * (ntypes + 1) + j]; }
  double e_t(int i, int j) const { return et[i * (ntypes + 1) + j]; }
  bool any_rough() const;
};

struct EngineParams {
  double vmin = 0.0;                 // normal speeds below this collide elastically
  double tc = 0.0;                   // TC model: elastic if either sphere collided < tc ago
  int max_events_particle = 1000;    // per sphere per drift; beyond it, collisions are elastic
  double max_events_factor = 1e4;    // hard limit on events per drift: factor * (n + 100)
  bool spin = true;                  // apply tangential impulses and update spins
  double budget_margin = 1.2;        // initial budget = margin * max(|v_i|, v_floor) * T
  double subdrift_travel = 0.5;      // split drifts so the rms sphere moves this many mean radii
};

struct StepStats {
  int64_t collisions = 0;                   // pair collisions
  int64_t source_events = 0;                // wall (external source) events
  int64_t rechecks = 0;                     // re-predictions requested by sources
  int64_t vmin_hits = 0;                    // collisions made elastic by vmin
  int64_t tc_hits = 0;                      // collisions made elastic by the TC model
  int64_t cap_hits = 0;                     // collisions made elastic by the per-sphere cap
  int64_t expansions = 0;                   // budget expansions
  int max_events = 0;                       // most events of one sphere in this drift
  int max_events_index = -1;                // which sphere
  bool aborted = false;                     // hard limit reached: state is not valid
  double dissipated = 0.0;                  // kinetic energy lost
  double virial[6] = {0, 0, 0, 0, 0, 0};    // sum over collisions of r_ij (x) J_i, owned only
};

// What the engine tells an event source when it resolves one of its events: the guards of the
// integrator that apply to this contact.
struct SourceContact {
  double vmin = 0.0;         // normal speeds below this are elastic
  bool tc_recent = false;    // the sphere collided less than tc ago (TC model): elastic
  bool capped = false;       // the sphere reached max_events_particle: elastic
  bool spin = false;         // tangential impulses and spins are active
};

struct SourceResult {
  double dissipated = 0.0;    // kinetic energy lost
  int guard = 0;              // 0 none, 1 vmin, 2 tc, 3 cap made the contact elastic
};

// A source of external events (e.g. a wall). Times passed to predict and resolve are relative
// to the start of the current drift (sub-drift); begin_drift gives its absolute start time.
// Positions and velocities are real-frame (lab) values at that time.
class EventSource {
 public:
  static constexpr int RECHECK = -1;    // 'which' of an event that only re-predicts the sphere

  virtual ~EventSource() = default;
  // Once per step (before its drifts), with the absolute start time and the step length.
  virtual void begin_step(double /*t0*/, double /*dt*/) {}
  // Before each drift: absolute start time t0, length T, drift acceleration g (never null).
  virtual void begin_drift(double /*t0*/, double /*T*/, const double * /*g*/) {}
  // Whether any sphere whose start position lies in [lo, hi] and which moves at most 'reach'
  // (its radius included) during the drift can touch this source. An unreachable source costs
  // nothing per sphere. Called after begin_drift, again when a budget grows.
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
  // Apply the contact of sphere i at time t; x, v, w are lab values and v, w are updated.
  virtual SourceResult resolve(int i, double t, int which, const double *x, double *v, double *w,
                               double mass, double radius, const SourceContact &c) = 0;
  // Depth by which sphere i (lab position x, absolute time t) is behind or inside the source's
  // surfaces (0 when it is on the allowed side); for input checks.
  virtual double penetration(int /*i*/, const double * /*x*/, double /*radius*/, double /*t*/)
  {
    return 0.0;
  }
};

class EventEngine {
 public:
  // Sphere state, filled by the caller before step() and read back after it.
  int n = 0;
  std::vector<double> x, v, w;           // 3n each; x wrapped into the box by step()
  std::vector<double> radius, mass;      // n
  std::vector<int> type;                 // n, 1..ntypes
  std::vector<double> last_collision;    // n, absolute time of the last collision (TC model)
  std::vector<char> owned;               // n, collisions of owned spheres tally the virial
  std::vector<int> events;               // n, events of each sphere in the last drift
  std::vector<int> mask;                 // n, group bits (read by event sources)

  void resize(int nnew);
  void set_box(const double *lo, const double *hi, const bool *periodic);
  void set_coeffs(const CoeffTable *c) { coeffs_ = c; }
  void set_params(const EngineParams &p) { params_ = p; }
  const EngineParams &params() const { return params_; }
  void add_source(EventSource *s) { sources_.push_back(s); }
  void remove_source(EventSource *s)
  {
    for (size_t k = 0; k < sources_.size(); k++)
      if (sources_[k] == s) sources_.erase(sources_.begin() + k--);
  }

  // Advance all spheres by T under acceleration g (may be null); t0 is the absolute time at
  // the start (for the TC model). Returns the statistics of this drift.
  StepStats step(double T, const double *g, double t0);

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

 private:
  struct Pair {
    int i, j;
    double off[3];    // image offset added to x_j
  };
  struct Event {
    double t;
    int a;        // pair index, or sphere index for a source event
    int src;      // -1 for a pair, else source index
    int which;    // sub-surface for a source event
    uint32_t ci, cj;
    bool operator>(const Event &o) const
    {
      if (t != o.t) return t > o.t;
      if (src != o.src) return src > o.src;
      return a > o.a;
    }
  };

  const CoeffTable *coeffs_ = nullptr;
  EngineParams params_;
  std::vector<EventSource *> sources_;
  std::vector<char> active_;    // per source: reachable in this drift
  double bblo_[3], bbhi_[3];    // bounding box of the start positions of this drift
  double lo_[3] = {0, 0, 0}, hi_[3] = {1, 1, 1};
  bool periodic_[3] = {false, false, false};

  // per drift
  CellGrid grid_;
  std::vector<double> xin_, x0_, tloc_, budget_;
  std::vector<uint32_t> count_;
  std::vector<Pair> pairs_;
  std::vector<int> adj_start_, adj_;       // CSR adjacency (pair indices)
  std::vector<std::vector<int>> extra_;    // pairs added by budget expansion
  std::vector<int> extra_touched_;
  std::vector<Event> heap_;
  double rmax_ = 0.0, bmax_ = 0.0, T_ = 0.0;
  const double *g_ = nullptr;

  void substep(double T, const double *g, double t0, StepStats &st);
  void wrap_positions();
  void build_pairs();
  void push(const Event &e);
  void predict_pair(int p, double t);
  void predict_sources(int i, double t);
  void predict_sphere(int i, double t, int skip_pair);
  void advance(int i, double t);
  void check_budget(int i, double t, StepStats &st);
  void activate_sources(double t);
  void collide(const Event &e, double t0, StepStats &st);
  void collide_source(const Event &e, double t0, StepStats &st);
  void lab_state(int i, double t, double *xl, double *vl) const;
};

}    // namespace HardSphere

#endif
