/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/hardsphere,FixWallHardsphere);
// clang-format on
#else

#ifndef LMP_FIX_WALL_HARDSPHERE_H
#define LMP_FIX_WALL_HARDSPHERE_H

#include "fix.h"

#include <string>
#include <vector>

namespace HardSphere {
class Wall;
struct WallSurface;
}    // namespace HardSphere

namespace LAMMPS_NS {

class FixWallHardsphere : public Fix {
 public:
  FixWallHardsphere(class LAMMPS *, int, char **);
  ~FixWallHardsphere() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_integrate() override;
  double compute_vector(int) override;
  double compute_array(int, int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  std::vector<double> hits_start, impulse_start;    // totals at the start of the step
  HardSphere::Wall *wall;
  std::vector<std::string> attached;    // IDs of the fix nve/hardsphere instances it joined
  int nwarn;
  double current_time() const;
  void detach();
  int axis_args(HardSphere::WallSurface &, char **, int, const char *);
};

}    // namespace LAMMPS_NS

#endif
#endif
