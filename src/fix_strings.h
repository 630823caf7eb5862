/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(strings,FixStrings);
// clang-format on
#else

#ifndef LMP_FIX_STRINGS_H
#define LMP_FIX_STRINGS_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixStrings : public Fix {
 public:
  FixStrings(class LAMMPS *, int, char **);
  ~FixStrings() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int) override;
  double compute_array(int, int) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

 protected:
  bigint last_sample_step = -1;    // the time step of the last sample
  int lag, dim, axis;
  double rstar, fraction, delta;
  double *string_id;                        // per atom: string number + 1, 0 if not mobile
  std::vector<std::vector<double>> ring;    // the last lag + 1 samples (ID order)
  std::vector<tagint> tags;                 // ID order of the samples
  int nsamples;
  bool rstar_auto;    // r* from the van Hove function at every sample
  double stats[8];
  int nbins;
  std::string file;    // pooled length distribution, written after each run
  std::vector<bigint> pooled;
  bigint norigins = 0;
  std::vector<double> vanhove;    // bins x (r, measured, gaussian)

  void sample();
};

}    // namespace LAMMPS_NS

#endif
#endif
