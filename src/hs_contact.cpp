/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_contact.h"

#include "hs_vec3.h"

#include <cmath>

namespace HardSphere {

double pair_contact_time(const double *dx, const double *dv, double s)
{
  const double b = dot3(dx, dv);
  if (b >= 0.0) return -1.0;    // receding or moving tangentially
  const double c = dot3(dx, dx) - s * s;
  if (c <= 0.0) return 0.0;    // overlapping (or touching) and approaching
  const double a = dot3(dv, dv);
  const double disc = b * b - a * c;
  if (disc < 0.0) return -1.0;    // miss
  return c / (-b + std::sqrt(disc));
}

}    // namespace HardSphere
