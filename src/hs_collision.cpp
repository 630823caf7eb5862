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
                    double fr, CollisionResult &res, double *et_used = nullptr)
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
    if (et_used) *et_used = et;
    const double ct = -TWO_SEVENTHS * mu * (1.0 - et);
    axpy3(ct, ut, res.impulse);
    res.dissipated += 0.5 * mu * TWO_SEVENTHS * (1.0 - et * et) * dot3(ut, ut);
  }
}

static bool resisting(bool spin, double et, const Resistance &rs)
{
  return spin && et != 1.0 && (rs.roll > 0.0 || rs.twist > 0.0);
}

// A rough collision with rolling and twisting resistance (hs_collision.h). Body 2 is a wall
// when m2 = 0 (v2 and w2 null; wwall its angular velocity, or null). u is the contact-point
// relative velocity before the collision, J the impulse on body 1 that the model without
// resistance gives (its normal part kept, its tangential part replaced), ett the ratio
// u_t' / u_t that it asks for (e_t, or Walton's sliding beta). Applies the whole impulse and M
// to the bodies; returns the energy dissipated.
static double collide_resisting(const double *n, double m1, double m2, double r1, double r2,
                                double *v1, double *v2, double *w1, double *w2, const double *wwall,
                                const double *u, double *J, double ett, double fr,
                                const Resistance &rs)
{
  const double im1 = 1.0 / m1, im2 = m2 > 0.0 ? 1.0 / m2 : 0.0;
  const double iI1 = 2.5 * im1 / (r1 * r1), iI2 = m2 > 0.0 ? 2.5 * im2 / (r2 * r2) : 0.0;
  const double jn = dot3(J, n);
  double ut[3], om[3];
  for (int k = 0; k < 3; k++) {
    ut[k] = u[k] - dot3(u, n) * n[k];
    om[k] = w1[k] - (m2 > 0.0 ? w2[k] : (wwall ? wwall[k] : 0.0));
  }
  // slip and relative spin are linear in the tangential impulse jt and M:
  //   u_t' = u_t + kt jt + c (M x n),   w' = w + c (n x jt) + kI M
  const double kt = 3.5 * (im1 + im2), kI = iI1 + iI2, c = r1 * iI1 - (m2 > 0.0 ? r2 * iI2 : 0.0);
  const double cap_t = fr < std::numeric_limits<double>::infinity() ? fr * std::fabs(jn) : fr,
               cap_r = rs.roll * std::fabs(jn), cap_w = rs.twist * std::fabs(jn);
  auto cap = [](double *x, double len) {
    const double l = std::sqrt(dot3(x, x));
    if (l > len) {
      const double sc = l > 0.0 ? len / l : 0.0;
      for (int k = 0; k < 3; k++) x[k] *= sc;
    }
  };
  auto angular = [&](const double *jt, double *m) {    // M for the spin, given jt
    double nj[3];
    cross3(n, jt, nj);
    for (int k = 0; k < 3; k++) m[k] = -(om[k] + c * nj[k]) / kI;
    const double mn = dot3(m, n);
    double mr[3] = {m[0] - mn * n[0], m[1] - mn * n[1], m[2] - mn * n[2]};
    cap(mr, cap_r);
    const double mt = std::copysign(std::min(std::fabs(mn), cap_w), mn);
    for (int k = 0; k < 3; k++) m[k] = mr[k] + mt * n[k];
  };
  // Walton's tangential impulse
  double jw[3];
  for (int k = 0; k < 3; k++) jw[k] = J[k] - jn * n[k];
  // together: block Gauss-Seidel, each block exact (it converges geometrically, at the ratio
  // c^2 / (kt kI) = 5/7 for a sphere on a wall; 0 between equal spheres, where they decouple)
  double jt[3], m[3];
  copy3(jw, jt);
  angular(jt, m);
  const double scale = std::sqrt(dot3(ut, ut)) + std::sqrt(dot3(om, om)) * std::max(r1, r2);
  for (int it = 0; it < 500; it++) {
    double mxn[3], jt1[3], m1v[3];
    cross3(m, n, mxn);
    for (int k = 0; k < 3; k++) jt1[k] = ((ett - 1.0) * ut[k] - c * mxn[k]) / kt;
    cap(jt1, cap_t);
    angular(jt1, m1v);
    double d = 0.0;
    for (int k = 0; k < 3; k++)
      d = std::max(d, std::fabs(jt1[k] - jt[k]) * kt + std::fabs(m1v[k] - m[k]) * kI * r1);
    copy3(jt1, jt);
    copy3(m1v, m);
    if (!(d > 1e-15 * scale)) break;
  }
  // the energy the tangential and angular impulses give (their mean conjugate velocities): it
  // must not be positive; where it would be, Walton's impulse and then M for what spin it leaves
  auto gain = [&](const double *j, const double *mm) {
    double du[3], dw[3], mxn[3], nj[3];
    cross3(mm, n, mxn);
    cross3(n, j, nj);
    for (int k = 0; k < 3; k++) {
      du[k] = ut[k] + 0.5 * (kt * j[k] + c * mxn[k]);
      dw[k] = om[k] + 0.5 * (c * nj[k] + kI * mm[k]);
    }
    return dot3(j, du) + dot3(mm, dw);
  };
  if (gain(jt, m) > 0.0) {
    copy3(jw, jt);
    angular(jt, m);
  }
  const double lost = -gain(jt, m);
  // apply: the normal impulse and jt as impulse J on body 1 (-J on body 2), M likewise
  for (int k = 0; k < 3; k++) J[k] = jn * n[k] + jt[k];
  double nj[3];
  cross3(n, jt, nj);
  axpy3(im1, J, v1);
  axpy3(2.5 * im1 / r1, nj, w1);
  axpy3(iI1, m, w1);
  if (m2 > 0.0) {
    axpy3(-im2, J, v2);
    axpy3(2.5 * im2 / r2, nj, w2);
    axpy3(-iI2, m, w2);
  }
  return lost;
}

CollisionResult collide_spheres(const double *n, double m1, double m2, double r1, double r2,
                                double *v1, double *v2, double *w1, double *w2, double en,
                                double et, bool spin, double friction, const Resistance &rs)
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
  if (resisting(spin, et, rs)) {
    double ett = et;
    impulse(n, u, mu, en, et, spin, friction, res, &ett);
    res.dissipated = 0.5 * mu * (1.0 - en * en) * res.un * res.un +
        collide_resisting(n, m1, m2, r1, r2, v1, v2, w1, w2, nullptr, u, res.impulse, ett, friction,
                          rs);
    return res;
  }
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
                             const double *vwall, double en, double et, bool spin, double friction,
                             const Resistance &rs)
{
  CollisionResult res;
  double u[3] = {v[0] - vwall[0], v[1] - vwall[1], v[2] - vwall[2]};
  if (spin) {
    double c[3];
    cross3(w, n, c);
    axpy3(r, c, u);
  }
  if (resisting(spin, et, rs)) {
    double ett = et;
    impulse(n, u, m, en, et, spin, friction, res, &ett);
    res.dissipated = 0.5 * m * (1.0 - en * en) * res.un * res.un +
        collide_resisting(n, m, 0.0, r, 0.0, v, nullptr, w, nullptr, rs.wwall, u, res.impulse, ett,
                          friction, rs);
    return res;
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
