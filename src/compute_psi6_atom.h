/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(psi6/atom,ComputePsi6Atom);
// clang-format on
#else

#ifndef LMP_COMPUTE_PSI6_ATOM_H
#define LMP_COMPUTE_PSI6_ATOM_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

class ComputePsi6Atom : public Compute {
 public:
  ComputePsi6Atom(class LAMMPS *, int, char **);
  ~ComputePsi6Atom() override;
  void init() override;
  void compute_peratom() override;
  void compute_vector() override;
  double memory_usage() override;

 protected:
  int k, axis;
  double cutoff, threshold;
  int nmax;
  double **values;    // per atom: |psi6|, Re, Im
  void evaluate();
};

}    // namespace LAMMPS_NS

#endif
#endif
