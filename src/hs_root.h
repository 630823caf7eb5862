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

#include <algorithm>
#include <cmath>
#include <limits>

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
// (A template, so that the gap function is inlined: it is evaluated a few times per search and
// wall contacts are searched after every event of a sphere near a moving wall.)
template <class FD>
RootSearch bounded_contact(const FD &fd, double a, double b, double M, double tol, int maxit = 200)
{
  RootSearch r;
  double t = a, f, fp;
  fd(t, f, fp);
  if (f <= 0.0 && fp < 0.0) {
    r.t = a;
    return r;
  }
  // smallest step: keeps a search that starts exactly at a touching, resting state moving;
  // never below a few units in the last place of t, so that t always advances
  const double smin = std::max(1e-14 * std::max(b - a, 0.0),
                               8.0 * std::numeric_limits<double>::epsilon() *
                                   std::max(std::fabs(a), std::fabs(b))) +
      1e-300;
  for (int it = 0; it < maxit; it++) {
    r.iterations = it + 1;
    if (t > a && f <= tol && fp < 0.0) {
      // contact: one Newton step towards the root, never past b and never backwards
      if (f > 0.0) {
        const double tn = t + f / (-fp);
        double fn, fpn;
        fd(tn, fn, fpn);
        if (tn < b && fn > -tol) t = tn;
      }
      r.t = t;
      return r;
    }
    const double fe = std::max(f, 0.0);
    double s;
    if (M > 0.0)
      s = (fp + std::sqrt(fp * fp + 2.0 * M * fe)) / M;
    else {
      if (fp >= 0.0) return r;    // linear and opening: never
      s = fe / (-fp);
    }
    s = std::max(s, smin);
    t += s;
    if (t >= b) return r;
    fd(t, f, fp);
    if (f <= 0.0 && fp < 0.0) {
      r.t = t;
      return r;
    }
  }
  r.t = t;
  r.recheck = true;
  return r;
}

}    // namespace HardSphere

#endif
