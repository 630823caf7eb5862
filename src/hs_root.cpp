/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_root.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace HardSphere {

double quadratic_contact(double f0, double f1, double f2, double tmax)
{
  if (f0 <= 0.0 && f1 < 0.0) return 0.0;    // closed and closing: at once
  double t = -1.0;
  if (f1 < 0.0) {
    // open and closing: the first root, 2 f0 / (-f1 + sqrt(f1^2 - 2 f2 f0))
    const double disc = f1 * f1 - 2.0 * f2 * f0;
    if (disc < 0.0) return -1.0;    // turns back before touching (f2 > 0)
    t = 2.0 * f0 / (-f1 + std::sqrt(disc));
  } else {
    // opening (or at rest): only an acceleration towards the wall closes it again, at the
    // larger root (f1 + sqrt(f1^2 - 2 f2 f0)) / (-f2)
    if (f2 >= 0.0) return -1.0;
    const double disc = f1 * f1 - 2.0 * f2 * f0;
    if (disc < 0.0) return -1.0;    // a closed gap that never opens (reported by the caller)
    t = (f1 + std::sqrt(disc)) / (-f2);
  }
  return (t >= 0.0 && t < tmax) ? t : -1.0;
}

}    // namespace HardSphere
