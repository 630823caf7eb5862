/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_collision.h"

#include "hs_vec3.h"

#include <cmath>
#include <limits>

namespace HardSphere {

static constexpr double TWO_SEVENTHS = 2.0 / 7.0;

// Impulse J on body 1 for reduced mass mu and contact-point relative velocity u; fr is the
// Coulomb friction coefficient (infinity: none).
static void impulse(const double *n, const double *u, double mu, double en, double et, bool spin,
                    double fr, CollisionResult &res)
{
  const double un = dot3(u, n);
  double ut[3] = {u[0] - un * n[0], u[1] - un * n[1], u[2] - un * n[2]};
  const double cn = -mu * (1.0 + en) * un;
  res.un = un;
  res.impulse[0] = cn * n[0];
  res.impulse[1] = cn * n[1];
  res.impulse[2] = cn * n[2];
  res.dissipated = 0.5 * mu * (1.0 - en * en) * un * un;
  if (spin && et != 1.0) {
    if (fr < std::numeric_limits<double>::infinity()) {
      // Walton: the sticking impulse capped at fr times the normal one (sliding beyond it)
      const double ut2 = dot3(ut, ut);
      if (ut2 > 0.0) {
        const double beta = 1.0 - 3.5 * fr * (1.0 + en) * std::fabs(un) / std::sqrt(ut2);
        if (beta > et) et = beta;
      }
    }
    const double ct = -TWO_SEVENTHS * mu * (1.0 - et);
    axpy3(ct, ut, res.impulse);
    res.dissipated += 0.5 * mu * TWO_SEVENTHS * (1.0 - et * et) * dot3(ut, ut);
  }
}

CollisionResult collide_spheres(const double *n, double m1, double m2, double r1, double r2,
                                double *v1, double *v2, double *w1, double *w2, double en,
                                double et, bool spin, double friction)
{
  CollisionResult res;
  double u[3] = {v1[0] - v2[0], v1[1] - v2[1], v1[2] - v2[2]};
  if (spin) {
    double rw[3] = {r1 * w1[0] + r2 * w2[0], r1 * w1[1] + r2 * w2[1], r1 * w1[2] + r2 * w2[2]};
    double c[3];
    cross3(rw, n, c);
    u[0] += c[0];
    u[1] += c[1];
    u[2] += c[2];
  }
  const double mu = m1 * m2 / (m1 + m2);
  impulse(n, u, mu, en, et, spin, friction, res);
  axpy3(1.0 / m1, res.impulse, v1);
  axpy3(-1.0 / m2, res.impulse, v2);
  if (spin && et != 1.0) {
    double nj[3];
    cross3(n, res.impulse, nj);
    // I = 2/5 m R^2: R (n x J) / I = 5/2 (n x J) / (m R)
    axpy3(2.5 / (m1 * r1), nj, w1);
    axpy3(2.5 / (m2 * r2), nj, w2);
  }
  return res;
}

CollisionResult collide_wall(const double *n, double m, double r, double *v, double *w,
                             const double *vwall, double en, double et, bool spin, double friction)
{
  CollisionResult res;
  double u[3] = {v[0] - vwall[0], v[1] - vwall[1], v[2] - vwall[2]};
  if (spin) {
    double c[3];
    cross3(w, n, c);
    axpy3(r, c, u);
  }
  impulse(n, u, m, en, et, spin, friction, res);
  axpy3(1.0 / m, res.impulse, v);
  if (spin && et != 1.0) {
    double nj[3];
    cross3(n, res.impulse, nj);
    axpy3(2.5 / (m * r), nj, w);
  }
  return res;
}

}    // namespace HardSphere
