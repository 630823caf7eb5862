/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Rigid motion of a wall (LAMMPS-free): at rest, translating at a constant velocity until an
// optional stop time, or oscillating as d(t) = A e sin(omega t + phase) about its given
// position. t is the time since the motion started (t < 0: the wall is at its start).

#ifndef HS_WALL_MOTION_H
#define HS_WALL_MOTION_H

#include <limits>

namespace HardSphere {

struct WallMotion {
  enum Kind { STATIC, TRANSLATE, OSCILLATE };
  Kind kind = STATIC;
  double vel[3] = {0.0, 0.0, 0.0};                           // TRANSLATE
  double tstop = std::numeric_limits<double>::infinity();    // TRANSLATE: stops at this t
  double axis[3] = {0.0, 0.0, 0.0};                          // OSCILLATE: unit vector e
  double amplitude = 0.0, omega = 0.0, phase = 0.0;          // OSCILLATE

  void displacement(double t, double *d) const;
  // displacement and velocity together (one sine and cosine evaluation)
  void state(double t, double *d, double *u) const;
  void velocity(double t, double *u) const;
  void acceleration(double t, double *a) const;
  // Largest |acceleration| along unit vector n (A omega^2 |n.e| when oscillating, else 0).
  double accel_bound(const double *n) const;
  // Largest |acceleration| in the plane normal to unit vector a.
  double accel_bound_perp(const double *a) const;
  // Largest speed ever.
  double speed_bound() const;
  // The motion is a polynomial of degree <= 1 on [t0, t1) except at a kink: returns the kink
  // time inside (t0, t1), or +inf when there is none (always +inf for STATIC and OSCILLATE).
  double kink(double t0, double t1) const;
  bool smooth_polynomial() const { return kind != OSCILLATE; }
};

}    // namespace HardSphere

#endif
