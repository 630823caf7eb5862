/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// First-contact root finders for gap functions f(t) (LAMMPS-free). A contact is a time where
// the gap reaches zero while closing (f' < 0). By the invalid-state rule a gap that is already
// closed (f <= 0) and still closing gives a contact at once; a closed gap that opens is left to
// open, and only a later closing crossing counts.

#ifndef HS_ROOT_H
#define HS_ROOT_H

#include <functional>

namespace HardSphere {

// f(t) = f0 + f1 t + f2 t^2 / 2 exactly: first contact in [0, tmax), or -1. Stable formulas
// (no cancellation between f1 and the square root of the discriminant).
double quadratic_contact(double f0, double f1, double f2, double tmax);

struct RootSearch {
  double t = -1.0;         // contact time, or -1 when there is none in the interval
  bool recheck = false;    // the iteration budget ran out: no contact before t, search again there
  int iterations = 0;
};

// General gap function on [a, b): fd(t, f, fp) gives f(t) and f'(t); M bounds |f''| on [a, b].
// Conservative advancement: from t the gap cannot close before t + s, where s is the positive
// root of f + f' s - M s^2 / 2 = 0, so no contact is ever stepped over. Near a simple root the
// steps converge quadratically; a grazing approach converges geometrically. A contact is taken
// where f <= tol while closing, then polished by one Newton step. After maxit steps the result
// is a recheck time (no contact before it).
RootSearch bounded_contact(const std::function<void(double, double &, double &)> &fd, double a,
                           double b, double M, double tol, int maxit = 200);

}    // namespace HardSphere

#endif
