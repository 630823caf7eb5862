/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(nve/hardsphere,FixNVEHardsphere);
// clang-format on
#else

#ifndef LMP_FIX_NVE_HARDSPHERE_H
#define LMP_FIX_NVE_HARDSPHERE_H

#include "fix.h"

#include <cstdint>
#include <string>
#include <vector>

namespace HardSphere {
class EventEngine;
class EventSource;
struct StepStats;
}    // namespace HardSphere

namespace LAMMPS_NS {

class FixNVEHardsphere : public Fix {
 public:
  FixNVEHardsphere(class LAMMPS *, int, char **);
  ~FixNVEHardsphere() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void setup_pre_neighbor() override;
  void pre_exchange() override;
  void pre_neighbor() override;
  void final_integrate() override;
  void reset_dt() override;
  double compute_scalar() override;
  double compute_vector(int) override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

  // for wall fixes: register an event source for the next drifts
  void add_source(HardSphere::EventSource *, const std::string &name);
  void remove_source(HardSphere::EventSource *);
  // group bits of the spheres in the engine's order (for sources that act on a group)
  const std::vector<int> &engine_mask() const;
  // atom ID of the sphere at engine index s in the last drift
  tagint tag_of(int s) const;
  // the overlap (in radii) that the contact solve holds and pushes out: contact_gap with
  // contact yes, else 0 (every overlap is an invalid state)
  double held_overlap() const { return contacts ? contact_gap : 0.0; }
  // the drift acceleration (zero in linear drift mode) and the absolute time of this step
  const double *drift_gravity() const { return gdrift; }
  // whether each rank resolves only its own spheres' events (their tallies must be summed)
  bool decomposed() const { return parallel_mode == DOMAIN; }

 protected:
  enum { LINEAR, BALLISTIC };
  enum { REPLICATED, DOMAIN };
  enum { FWD_STATE, FWD_HISTORY };
  enum { OVERLAP_ERROR, OVERLAP_WARN, OVERLAP_IGNORE };
  int drift_mode, overlap_mode;
  double gravity[3], gdrift[3];
  double vmin, tc;
  int maxevents;
  double shell;    // neighbour-shell margin in mean radii
  // enduring contacts (EngineParams)
  bool contacts;
  double contact_gap, contact_speed, contact_tol;
  int contact_iter, capture;
  bool friction_warned = false;    // rough enduring contacts without mu were named once
  int sleep_steps = 10;            // steps at rest before a group of enduring contacts sleeps
  double sleep_speed = 0.0;        // 0: ten times the solve's tolerance
  uint64_t contact_local_version = ~0ULL;    // engine records the local array was filled from
  double contact_local_scale = 0.0;
  double contact_stats[5];    // contacts, groups, sweeps, residual, spheres asleep (last step)
  double captures_total;
  bool contact_warned;    // a group did not converge in this run (warned once)
  void fill_accel();
  int npack() const;         // doubles per atom in the replicated gather over the ranks
  double **contact_local;    // per enduring contact (rank 0): atoms, wall, forces, normal
  int contact_local_max;
  void fill_contact_local();
  int parallel_mode;
  int maxrounds;         // domain mode: most replay rounds of one step
  double ghost_depth;    // domain mode: ghost atoms out to at least this many largest diameters
  static constexpr int REFRESH = 1000;    // steps between fresh starts of the predictions
  double dtv, dtf;
  bool spin;
  int nwarn;

  double *lastcoll;    // per-atom absolute time of the last collision (TC model)

  class PairHardsphere *pair;
  std::vector<HardSphere::EventSource *> sources;
  std::vector<std::string> source_names;
  HardSphere::EventEngine *engine;

  // statistics: this step and totals
  double step_stats[4];    // collisions, source events, max events, dissipated
  static constexpr int NTOTALS = 7;
  double totals[NTOTALS];    // collisions, source events, dissipated, vmin, tc, cap, expansions

  // domain mode
  static constexpr int NFWD = 17;     // anchor x3, image3, anchor v3, omega3, last coll., anchor t,
                                      // periodic crossings of the forward3
  static constexpr int NANC = 16;     // anchor t, x3, v3; x3, v3 handed out; wraps by LAMMPS3
  static constexpr int HCHUNK = 4;    // history events per atom in one forward communication
  static constexpr int NHIST = 14;    // t, x3, v3, w3, partner, image3
  double **fwd;                       // per atom (owned and ghost): forwarded state
  double **anc;                       // per owned atom: its anchor (NaN: none yet)
  int fwd_mode, fwd_chunk;
  double rbar;                              // (smallest + largest radius) / 2 of the group
  std::vector<int> eng_atom;                // engine index -> local atom index
  std::vector<int> atom_eng;                // local atom index -> engine index (-1 none)
  std::vector<tagint> owned_tags;           // sorted
  bool forces_zero = false;                 // no style adds forces: no kicks
  bool outside_still = false;               // no other fix moves atoms between steps (see setup())
  bool any_fixed_bound = false;             // the box has a fixed ('f') boundary
  std::vector<double> xs0;                  // positions at the start of the step
  std::vector<tagint> engine_sig;           // the engine's spheres at the last step
  std::vector<std::vector<double>> auth;    // per ghost atom: its owner's history (packed)
  int rounds_last, rounds_max;
  double travel_max, travel_round;
  double own_lo[3], own_hi[3];    // box of this rank's spheres at the step start
  double rmax_group;              // largest radius in the group
  double epoch_time, tnow;        // domain mode: the engine's epoch; the step start relative to it
  bool epoch_reset;               // start the epoch anew at the next step
  bigint set_built;               // neighbor build step of the engine's sphere set
  int set_nlocal;
  double comm_doubles, comm_last;    // doubles packed for forward communication

  // gather buffers
  std::vector<int> counts, displs, order, slot_of;
  std::vector<int> mine;              // local indices of the group's atoms
  std::vector<tagint> engine_tags;    // atom IDs in engine order at the last gather
  std::vector<double> sendbuf, recvbuf;

  void kick();
  void check_integrators();
  void abort_step(const HardSphere::StepStats &);
  void check_hybrid();
  void check_sizes();
  void check_containment();
  void gather_local();
  void exchange_histories();
  double first_disagreement(double conflict);
  void set_ghost_scripts(double tau);
  void domain_step(HardSphere::StepStats &);
  void check_reach(bool at_setup);
  double own_travel() const;
  // a periodic dimension that one rank spans: the engine handles its images
  bool internal_dim(int d) const;
  bool uses_ghosts() const;
  void restore_positions();
  bool fill_engine(bool all);
  // synced: the engine's arrays hold what the last step handed out (nothing else wrote them
  // since), so on one rank only the atoms that differ are handed to the engine as changed
  void gather(bool synced = false);
  bool gather_same_atoms();
  void engine_box();                // the box and its periodicity to the engine
  bool engine_synced = false;       // the last engine call was the step of initial_integrate
  std::vector<int> changed;         // gather(): spheres that differ from the engine's arrays
  std::vector<int> atom_of_slot;    // one rank: the local index of each engine sphere
  int gathered_nlocal = -1;         // nlocal at the last one-rank gather
  void scatter();
  void check_overlaps(bool mid_run = false);
  std::string adapt_id;    // a fix adapt that may change sizes during the run
  double current_time() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
