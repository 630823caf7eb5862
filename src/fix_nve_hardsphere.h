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

#include <string>
#include <vector>

namespace HardSphere {
class EventEngine;
class EventSource;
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
  void final_integrate() override;
  void reset_dt() override;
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

  // for wall fixes: register an event source for the next drifts
  void add_source(HardSphere::EventSource *, const std::string &name);
  void remove_source(HardSphere::EventSource *);
  // group bits of the spheres in the engine's order (for sources that act on a group)
  const std::vector<int> &engine_mask() const;
  // atom ID of the sphere at engine index s in the last drift
  tagint tag_of(int s) const;
  // the drift acceleration (zero in linear drift mode) and the absolute time of this step
  const double *drift_gravity() const { return gdrift; }

 protected:
  enum { LINEAR, BALLISTIC };
  enum { OVERLAP_ERROR, OVERLAP_WARN, OVERLAP_IGNORE };
  int drift_mode, overlap_mode;
  double gravity[3], gdrift[3];
  double vmin, tc;
  int maxevents;
  double shell;    // neighbour-shell margin in mean radii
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

  // gather buffers
  std::vector<int> counts, displs, order, slot_of;
  std::vector<tagint> engine_tags;    // atom IDs in engine order at the last gather
  std::vector<double> sendbuf, recvbuf;

  void kick();
  void gather();
  void scatter();
  void check_overlaps();
  double current_time() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
