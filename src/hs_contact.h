/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Contact-time solvers (LAMMPS-free).

#ifndef HS_CONTACT_H
#define HS_CONTACT_H

#include <cmath>

namespace HardSphere {

// Time until two spheres in relative straight-line motion touch.
// dx = x2 - x1, dv = v2 - v1, s = R1 + R2. Returns a negative value when they never meet
// (receding, or a miss). An overlapping pair that approaches returns 0 (it collides at once);
// an overlapping pair that recedes returns -1 (it is left to separate).
// Uses t = c / (-b + sqrt(b^2 - a c)) with a = dv.dv, b = dx.dv, c = dx.dx - s^2, free of
// cancellation for grazing and near-contact pairs.
// The root t = c / (-b + sqrt(b^2 - a c)) itself, for b < 0 < c and b^2 >= a c.
inline double contact_root(double b, double c, double a)
{
  return c / (-b + std::sqrt(b * b - a * c));
}

// (Inline: the engine calls it for every approaching neighbour of every sphere it predicts.)
inline double pair_contact_time(const double *dx, const double *dv, double s)
{
  const double b = dx[0] * dv[0] + dx[1] * dv[1] + dx[2] * dv[2];
  if (b >= 0.0) return -1.0;    // receding or moving tangentially
  const double c = (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]) - s * s;
  if (c <= 0.0) return 0.0;    // overlapping (or touching) and approaching
  const double a = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
  if (b * b - a * c < 0.0) return -1.0;    // miss
  return contact_root(b, c, a);
}

}    // namespace HardSphere

#endif
