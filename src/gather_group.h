/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Gathering a group's unwrapped positions in atom ID order, for the analysis fixes.

#ifndef LMP_HS_GATHER_GROUP_H
#define LMP_HS_GATHER_GROUP_H

#include "lmptype.h"

#include <vector>

namespace LAMMPS_NS {
class LAMMPS;

// Unwrapped positions (3 per atom) and IDs of the atoms in groupbit, sorted by ID, on every
// rank (all = true) or on rank 0 only (the others get empty vectors).
void gather_group_unwrapped(LAMMPS *lmp, int groupbit, bool all, std::vector<tagint> &tags,
                            std::vector<double> &xyz);
}    // namespace LAMMPS_NS

#endif
