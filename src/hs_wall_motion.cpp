/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_wall_motion.h"

#include "hs_vec3.h"

#include <algorithm>
#include <cmath>

namespace HardSphere {

void WallMotion::displacement(double t, double *d) const
{
  d[0] = d[1] = d[2] = 0.0;
  if (t <= 0.0) t = 0.0;
  if (kind == TRANSLATE) {
    const double s = std::min(t, tstop);
    for (int k = 0; k < 3; k++) d[k] = vel[k] * s;
  } else if (kind == OSCILLATE) {
    const double a = amplitude * std::sin(omega * t + phase);
    for (int k = 0; k < 3; k++) d[k] = a * axis[k];
  }
}

void WallMotion::state(double t, double *d, double *u) const
{
  if (kind != OSCILLATE) {
    displacement(t, d);
    velocity(t, u);
    return;
  }
  const double arg = omega * (t < 0.0 ? 0.0 : t) + phase;
  const double a = amplitude * std::sin(arg);
  const double b = t < 0.0 ? 0.0 : amplitude * omega * std::cos(arg);
  for (int k = 0; k < 3; k++) {
    d[k] = a * axis[k];
    u[k] = b * axis[k];
  }
}

void WallMotion::velocity(double t, double *u) const
{
  u[0] = u[1] = u[2] = 0.0;
  if (kind == TRANSLATE) {
    if (t >= 0.0 && t < tstop)
      for (int k = 0; k < 3; k++) u[k] = vel[k];
  } else if (kind == OSCILLATE) {
    if (t < 0.0) return;
    const double a = amplitude * omega * std::cos(omega * t + phase);
    for (int k = 0; k < 3; k++) u[k] = a * axis[k];
  }
}

void WallMotion::acceleration(double t, double *acc) const
{
  acc[0] = acc[1] = acc[2] = 0.0;
  if (kind == OSCILLATE && t >= 0.0) {
    const double a = -amplitude * omega * omega * std::sin(omega * t + phase);
    for (int k = 0; k < 3; k++) acc[k] = a * axis[k];
  }
}

double WallMotion::accel_bound(const double *n) const
{
  if (kind != OSCILLATE) return 0.0;
  return std::fabs(amplitude) * omega * omega * std::fabs(dot3(n, axis));
}

double WallMotion::accel_bound_perp(const double *a) const
{
  if (kind != OSCILLATE) return 0.0;
  const double c = dot3(a, axis);
  return std::fabs(amplitude) * omega * omega * std::sqrt(std::max(0.0, 1.0 - c * c));
}

double WallMotion::speed_bound() const
{
  if (kind == TRANSLATE) return std::sqrt(dot3(vel, vel));
  if (kind == OSCILLATE) return std::fabs(amplitude * omega);
  return 0.0;
}

double WallMotion::kink(double t0, double t1) const
{
  const double inf = std::numeric_limits<double>::infinity();
  if (kind == TRANSLATE) {
    if (tstop > t0 && tstop < t1) return tstop;
    if (0.0 > t0 && 0.0 < t1) return 0.0;
  }
  if (kind == OSCILLATE && 0.0 > t0 && 0.0 < t1) return 0.0;
  return inf;
}

}    // namespace HardSphere
