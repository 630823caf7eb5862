/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(msd/origins,FixMSDOrigins);
// clang-format on
#else

#ifndef LMP_FIX_MSD_ORIGINS_H
#define LMP_FIX_MSD_ORIGINS_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixMSDOrigins : public Fix {
 public:
  FixMSDOrigins(class LAMMPS *, int, char **);

  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void post_run() override;
  double compute_array(int, int) override;
  double memory_usage() override;

 protected:
  bigint last_sample_step = -1;    // the time step of the last sample
  void report_peak();
  int nframes_max, dim, axis, per_decade;
  bool all_lags;
  std::string file;
  bigint nsample_atoms;
  std::vector<double> frames;    // rank 0: frame-major unwrapped positions, atom ID order
  int nframes;
  bool full_warned;
  std::vector<int> lags;
  std::vector<double> result;    // rows of lag, time, msd, m4, alpha2
  int result_frames;

  void sample();
  void analyse();
  void write_file();
};

}    // namespace LAMMPS_NS

#endif
#endif
