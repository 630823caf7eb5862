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

RootSearch bounded_contact(const std::function<void(double, double &, double &)> &fd, double a,
                           double b, double M, double tol, int maxit)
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
