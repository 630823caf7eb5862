// Unit tests of the collision kernel against closed-form results and conservation laws.

#include "hs_collision.h"
#include "hs_vec3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace HardSphere;

namespace {

struct Body {
  double m, r, x[3], v[3], w[3];
  double inertia() const { return 0.4 * m * r * r; }
};

// Contact-point velocity of body b at point p (lab frame).
void point_velocity(const Body &b, const double *p, double *u)
{
  double d[3] = {p[0] - b.x[0], p[1] - b.x[1], p[2] - b.x[2]};
  cross3(b.w, d, u);
  for (int k = 0; k < 3; k++) u[k] += b.v[k];
}

double kinetic(const Body &b)
{
  return 0.5 * b.m * dot3(b.v, b.v) + 0.5 * b.inertia() * dot3(b.w, b.w);
}

// Angular momentum of a body about point p.
void ang_mom(const Body &b, const double *p, double *L)
{
  double d[3] = {b.x[0] - p[0], b.x[1] - p[1], b.x[2] - p[2]};
  double mv[3] = {b.m * b.v[0], b.m * b.v[1], b.m * b.v[2]};
  cross3(d, mv, L);
  for (int k = 0; k < 3; k++) L[k] += b.inertia() * b.w[k];
}

}    // namespace

TEST(Collision, HeadOnClosedForm)
{
  for (double en : {0.0, 0.3, 0.8, 1.0})
    for (double ratio : {1.0, 3.0, 0.1}) {
      const double m1 = 1.0, m2 = ratio, v1 = 2.0, v2 = -0.5;
      double va[3] = {v1, 0, 0}, vb[3] = {v2, 0, 0};
      const double n[3] = {1, 0, 0};
      CollisionResult res =
          collide_spheres(n, m1, m2, 0.5, 0.7, va, vb, nullptr, nullptr, en, 1.0, false);
      // textbook one-dimensional result
      const double e1 = (m1 * v1 + m2 * v2 - m2 * en * (v1 - v2)) / (m1 + m2);
      const double e2 = (m1 * v1 + m2 * v2 + m1 * en * (v1 - v2)) / (m1 + m2);
      EXPECT_NEAR(va[0], e1, 1e-14);
      EXPECT_NEAR(vb[0], e2, 1e-14);
      EXPECT_EQ(va[1], 0.0);
      const double mu = m1 * m2 / (m1 + m2);
      EXPECT_NEAR(res.dissipated, 0.5 * mu * (1 - en * en) * (v1 - v2) * (v1 - v2), 1e-13);
    }
}

TEST(Collision, ObliqueRoughWithSpin)
{
  const double ens[] = {0.2, 0.5, 0.9, 1.0};
  const double ets[] = {-1.0, -0.4, 0.0, 0.5, 0.9, 1.0};
  for (double en : ens)
    for (double et : ets)
      for (double m2 : {1.0, 2.5, 0.2}) {
        Body a{1.0, 0.5, {0, 0, 0}, {1.0, 0.3, -0.2}, {0.4, -1.0, 2.0}};
        Body b{m2, 0.8, {0, 0, 0}, {-0.6, 0.1, 0.5}, {-0.3, 0.7, 0.1}};
        // contact geometry: n from a to b, oblique
        double n[3] = {0.6, 0.48, 0.64};
        const double nn = std::sqrt(dot3(n, n));
        for (double &c : n) c /= nn;
        for (int k = 0; k < 3; k++) b.x[k] = (a.r + b.r) * n[k];
        double pc[3];
        for (int k = 0; k < 3; k++) pc[k] = a.r * n[k];    // contact point

        double ua[3], ub[3], u0[3];
        point_velocity(a, pc, ua);
        point_velocity(b, pc, ub);
        for (int k = 0; k < 3; k++) u0[k] = ua[k] - ub[k];
        const double un0 = dot3(u0, n);
        double ut0[3] = {u0[0] - un0 * n[0], u0[1] - un0 * n[1], u0[2] - un0 * n[2]};
        const double ke0 = kinetic(a) + kinetic(b);
        double P0[3], La0[3], Lb0[3];
        for (int k = 0; k < 3; k++) P0[k] = a.m * a.v[k] + b.m * b.v[k];
        ang_mom(a, pc, La0);
        ang_mom(b, pc, Lb0);

        CollisionResult res =
            collide_spheres(n, a.m, b.m, a.r, b.r, a.v, b.v, a.w, b.w, en, et, true);

        point_velocity(a, pc, ua);
        point_velocity(b, pc, ub);
        double u1[3];
        for (int k = 0; k < 3; k++) u1[k] = ua[k] - ub[k];
        const double un1 = dot3(u1, n);
        EXPECT_NEAR(un1, -en * un0, 1e-13);
        for (int k = 0; k < 3; k++) EXPECT_NEAR(u1[k] - un1 * n[k], et * ut0[k], 1e-13);
        double La1[3], Lb1[3];
        ang_mom(a, pc, La1);
        ang_mom(b, pc, Lb1);
        for (int k = 0; k < 3; k++) {
          EXPECT_NEAR(a.m * a.v[k] + b.m * b.v[k], P0[k], 1e-13);
          EXPECT_NEAR(La1[k], La0[k], 1e-13);
          EXPECT_NEAR(Lb1[k], Lb0[k], 1e-13);
        }
        const double mu = a.m * b.m / (a.m + b.m);
        const double expect =
            0.5 * mu * ((1 - en * en) * un0 * un0 + (2.0 / 7.0) * (1 - et * et) * dot3(ut0, ut0));
        const double ke1 = kinetic(a) + kinetic(b);
        EXPECT_NEAR(ke0 - ke1, expect, 1e-12);
        EXPECT_NEAR(res.dissipated, expect, 1e-12);
      }
}

TEST(Collision, SmoothSkipsSpin)
{
  double va[3] = {1, 0.5, 0}, vb[3] = {0, 0, 0};
  const double n[3] = {1, 0, 0};
  collide_spheres(n, 1, 1, 0.5, 0.5, va, vb, nullptr, nullptr, 1.0, 1.0, false);
  // tangential velocity untouched, normal exchanged
  EXPECT_DOUBLE_EQ(va[0], 0.0);
  EXPECT_DOUBLE_EQ(va[1], 0.5);
  EXPECT_DOUBLE_EQ(vb[0], 1.0);
}

TEST(Collision, WallInfiniteMass)
{
  for (double en : {0.0, 0.5, 0.9})
    for (double et : {-1.0, 0.0, 0.9}) {
      Body a{2.0, 0.3, {0, 0, 0}, {0.7, -0.2, -1.5}, {1.0, 2.0, -0.5}};
      const double n[3] = {0, 0, -1};    // wall below
      const double vw[3] = {0.1, 0.0, 0.4};
      double pc[3] = {0, 0, -a.r}, ua[3];
      point_velocity(a, pc, ua);
      double u0[3] = {ua[0] - vw[0], ua[1] - vw[1], ua[2] - vw[2]};
      const double un0 = dot3(u0, n);
      double ut0[3] = {u0[0] - un0 * n[0], u0[1] - un0 * n[1], u0[2] - un0 * n[2]};
      double L0[3];
      ang_mom(a, pc, L0);
      collide_wall(n, a.m, a.r, a.v, a.w, vw, en, et, true);
      point_velocity(a, pc, ua);
      double u1[3] = {ua[0] - vw[0], ua[1] - vw[1], ua[2] - vw[2]};
      const double un1 = dot3(u1, n);
      EXPECT_NEAR(un1, -en * un0, 1e-13);
      for (int k = 0; k < 3; k++) EXPECT_NEAR(u1[k] - un1 * n[k], et * ut0[k], 1e-13);
      double L1[3];
      ang_mom(a, pc, L1);    // no torque about the contact point
      for (int k = 0; k < 3; k++) EXPECT_NEAR(L1[k], L0[k], 1e-13);
    }
}

// Coulomb friction (Walton's model): an oblique collision whose sticking impulse would exceed
// mu_f times the normal one slides, with u_t' = beta u_t, beta = 1 - (7/2) mu_f (1 + e_n) |u_n| /
// |u_t|, |J_t| = mu_f |J_n|; momentum and each body's angular momentum about the contact point
// are conserved and the loss is that of e_t = beta. A cap that the impulse does not reach
// changes nothing (the same bits as without friction), and mu_f = 0 leaves u_t as it is.
TEST(Collision, CoulombFrictionCapsTheTangentialImpulse)
{
  const double n[3] = {0.6, 0.8, 0.0};    // from body 1 to body 2
  const double en = 0.5, et = 0.0;
  auto bodies = [&](Body &a, Body &b) {
    a = {1.0, 0.5, {0, 0, 0}, {1.0, 0.2, 0.7}, {0.3, -0.5, 2.0}};
    b = {2.5, 0.8, {1.3 * n[0], 1.3 * n[1], 0.0}, {-0.4, -0.9, 0.1}, {-1.0, 0.4, 0.7}};
  };
  auto contact_u = [&](const Body &a, const Body &b, double *u) {
    const double p[3] = {a.x[0] + a.r * n[0], a.x[1] + a.r * n[1], a.x[2] + a.r * n[2]};
    double ua[3], ub[3];
    point_velocity(a, p, ua);
    point_velocity(b, p, ub);
    for (int k = 0; k < 3; k++) u[k] = ua[k] - ub[k];
  };
  Body a, b;
  bodies(a, b);
  double u0[3];
  contact_u(a, b, u0);
  const double un0 = dot3(u0, n);
  double ut0[3];
  for (int k = 0; k < 3; k++) ut0[k] = u0[k] - un0 * n[k];
  const double ut0m = std::sqrt(dot3(ut0, ut0)), red = a.m * b.m / (a.m + b.m);
  ASSERT_GT(un0, 0.0);    // approaching: u = v1 - v2 along n, from body 1 to body 2
  // the mu_f at which the sticking impulse (2/7) red (1 - e_t) |u_t| is just reached
  const double mu_stick = (2.0 / 7.0) * (1.0 - et) * ut0m / ((1.0 + en) * std::fabs(un0));
  {
    const double mf = 0.3 * mu_stick;
    const double p[3] = {a.r * n[0], a.r * n[1], 0.0};
    double La0[3], Lb0[3];
    ang_mom(a, p, La0);
    ang_mom(b, p, Lb0);
    const double E0 = kinetic(a) + kinetic(b);
    const CollisionResult res =
        collide_spheres(n, a.m, b.m, a.r, b.r, a.v, b.v, a.w, b.w, en, et, true, mf);
    double u1[3];
    contact_u(a, b, u1);
    const double un1 = dot3(u1, n), beta = 1.0 - 3.5 * mf * (1.0 + en) * std::fabs(un0) / ut0m;
    EXPECT_NEAR(un1, -en * un0, 1e-13);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(u1[k] - un1 * n[k], beta * ut0[k], 1e-13);
    const double jn = dot3(res.impulse, n);
    double jt[3];
    for (int k = 0; k < 3; k++) jt[k] = res.impulse[k] - jn * n[k];
    EXPECT_NEAR(std::sqrt(dot3(jt, jt)), mf * std::fabs(jn), 1e-13);
    double La1[3], Lb1[3];
    ang_mom(a, p, La1);
    ang_mom(b, p, Lb1);
    for (int k = 0; k < 3; k++) {
      EXPECT_NEAR(La1[k], La0[k], 1e-13);
      EXPECT_NEAR(Lb1[k], Lb0[k], 1e-13);
    }
    const double loss =
        0.5 * red * ((1 - en * en) * un0 * un0 + 2.0 / 7.0 * (1 - beta * beta) * ut0m * ut0m);
    EXPECT_NEAR(res.dissipated, loss, 1e-13);
    EXPECT_NEAR(E0 - kinetic(a) - kinetic(b), loss, 1e-12);
  }
  {
    // a cap above the sticking impulse: the frictionless model's bits
    Body a2, b2;
    bodies(a, b);
    bodies(a2, b2);
    const CollisionResult r1 =
        collide_spheres(n, a.m, b.m, a.r, b.r, a.v, b.v, a.w, b.w, en, et, true, 1.01 * mu_stick);
    const CollisionResult r2 =
        collide_spheres(n, a2.m, b2.m, a2.r, b2.r, a2.v, b2.v, a2.w, b2.w, en, et, true);
    for (int k = 0; k < 3; k++) {
      EXPECT_EQ(a.v[k], a2.v[k]);
      EXPECT_EQ(b.w[k], b2.w[k]);
      EXPECT_EQ(r1.impulse[k], r2.impulse[k]);
    }
    EXPECT_EQ(r1.dissipated, r2.dissipated);
  }
  {
    // frictionless contact: the tangential velocity is kept
    bodies(a, b);
    collide_spheres(n, a.m, b.m, a.r, b.r, a.v, b.v, a.w, b.w, en, et, true, 0.0);
    double u1[3];
    contact_u(a, b, u1);
    const double un1 = dot3(u1, n);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(u1[k] - un1 * n[k], ut0[k], 1e-13);
  }
}

namespace {

// Rolling and twisting resistance in collisions: the angular impulse M (capped at roll |J_n|
// across n and twist |J_n| along it) found together with the tangential impulse.
// A sphere landing on a still floor with slip u and no spin, friction unbounded, resistance
// never at its caps: slip and spin stop together, so its velocity along the floor becomes e_t u
// (a reversing e_t sends it back, as Hertz-Mindlin spheres with rolling resistance do) and its
// spin 0; the floor's torque impulse about the contact point is M.
TEST(Collision, ResistanceStopsSlipAndSpinTogether)
{
  const double n[3] = {0, 0, -1}, vw[3] = {0, 0, 0};
  for (double et : {-0.55, 0.0, 0.5}) {
    Body a{1.0, 0.5, {0, 0, 0}, {0.8, 0.0, -2.0}, {0, 0, 0}};
    const double pc[3] = {0, 0, -a.r};
    double L0[3];
    ang_mom(a, pc, L0);
    const double k0 = kinetic(a);
    Resistance rs;
    rs.roll = rs.twist = 10.0;
    const CollisionResult res = collide_wall(n, a.m, a.r, a.v, a.w, vw, 0.5, et, true,
                                             std::numeric_limits<double>::infinity(), rs);
    EXPECT_NEAR(a.v[0], et * 0.8, 1e-13) << et;
    EXPECT_NEAR(a.v[2], 1.0, 1e-13);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(a.w[k], 0.0, 1e-13) << et;
    EXPECT_NEAR(res.dissipated, k0 - kinetic(a), 1e-13);
    // the impulse is the momentum change; the torque impulse about the contact point is M, and
    // M is within its cap
    EXPECT_NEAR(res.impulse[0], a.m * (et - 1.0) * 0.8, 1e-13);
    double L1[3];
    ang_mom(a, pc, L1);
    const double M = L1[1] - L0[1];
    EXPECT_LE(std::fabs(M), rs.roll * std::fabs(res.impulse[2]) * (1.0 + 1e-12));
  }
}

// At the cap: with rolling resistance mu_r R small, the floor's torque impulse about the contact
// point is exactly mu_r R |J_n| (against the spin the friction gives), and the slip then follows
// from the sphere's momentum balance: v' = v + J_t/m, w' with I dw = R (n x J_t) + M. Sticking
// friction (unbounded) makes the contact point's slip e_t u; a sphere rolling onto the floor with
// backspin keeps energy from growing; twisting alone stops a spin about the normal up to its cap.
TEST(Collision, ResistanceAtItsCap)
{
  const double n[3] = {0, 0, -1}, vw[3] = {0, 0, 0}, et = -0.5, en = 0.5, roll = 0.02;
  Body a{1.0, 0.5, {0, 0, 0}, {0.8, 0.0, -2.0}, {0, 0, 0}};
  const double pc[3] = {0, 0, -a.r};
  double L0[3];
  ang_mom(a, pc, L0);
  Resistance rs;
  rs.roll = roll;
  const CollisionResult res = collide_wall(n, a.m, a.r, a.v, a.w, vw, en, et, true,
                                           std::numeric_limits<double>::infinity(), rs);
  const double jn = a.m * (1.0 + en) * 2.0;
  EXPECT_NEAR(res.impulse[2], jn, 1e-13);
  double L1[3];
  ang_mom(a, pc, L1);
  EXPECT_NEAR(std::fabs(L1[1] - L0[1]), roll * jn, 1e-13);    // at the cap
  // the contact point's slip: e_t u (sticking friction, target met)
  double ua[3];
  point_velocity(a, pc, ua);
  EXPECT_NEAR(ua[0], et * 0.8, 1e-12);
  // twisting: a sphere spinning about the normal, landing, stops spinning by twist |J_n| / I
  Body b{1.0, 0.5, {0, 0, 0}, {0.0, 0.0, -2.0}, {0, 0, 3.0}};
  Resistance rw;
  rw.twist = 0.01;
  collide_wall(n, b.m, b.r, b.v, b.w, vw, en, et, true, std::numeric_limits<double>::infinity(),
               rw);
  EXPECT_NEAR(b.w[2], 3.0 - 0.01 * jn / b.inertia(), 1e-12);
  // never an energy gain: random states, restitutions, caps and spinning walls
  unsigned s = 12345;
  auto rnd = [&]() {
    s = s * 1103515245u + 12345u;
    return ((s >> 8) & 0xFFFF) / 65535.0 * 2.0 - 1.0;
  };
  for (int trial = 0; trial < 2000; trial++) {
    Body c{1.0 + 0.5 * rnd(),
           0.5 + 0.2 * rnd(),
           {0, 0, 0},
           {rnd(), rnd(), -1.0 + 0.5 * rnd()},
           {3 * rnd(), 3 * rnd(), 3 * rnd()}};
    const double ww[3] = {0.0, 0.0, 2.0 * rnd()};
    Resistance rr;
    rr.roll = 0.2 * (1.0 + rnd());
    rr.twist = 0.2 * (1.0 + rnd());
    rr.wwall = ww;
    const double vwall[3] = {0.3 * rnd(), 0.3 * rnd(), 0.0};
    const double k0 = kinetic(c);
    const double e = rnd();
    const double pcc[3] = {0, 0, -c.r};
    double Lc0[3], Lc1[3];
    ang_mom(c, pcc, Lc0);
    const CollisionResult r = collide_wall(n, c.m, c.r, c.v, c.w, vwall, 0.5 + 0.5 * rnd(), e, true,
                                           0.5 * (1.0 + rnd()), rr);
    ang_mom(c, pcc, Lc1);
    // (the energy a moving, spinning wall gives: the impulse times its velocity, the torque
    // impulse about the contact point, M, times its spin)
    const double wallwork = dot3(r.impulse, vwall) + (Lc1[2] - Lc0[2]) * ww[2];
    EXPECT_GE(r.dissipated, -1e-12) << trial;
    EXPECT_NEAR(r.dissipated, k0 - kinetic(c) + wallwork, 1e-10) << trial;
  }
}

// Two spheres: linear and angular momentum are conserved (M and -M, J and -J at the same point),
// the relative spin stops where the caps allow, the energy never grows; equal spheres decouple:
// their slip follows Walton's e_t exactly.
TEST(Collision, ResistanceBetweenSpheres)
{
  unsigned s = 777;
  auto rnd = [&]() {
    s = s * 1103515245u + 12345u;
    return ((s >> 8) & 0xFFFF) / 65535.0 * 2.0 - 1.0;
  };
  for (int trial = 0; trial < 2000; trial++) {
    double n[3] = {rnd(), rnd(), rnd()};
    const double ln = std::sqrt(dot3(n, n));
    for (double &x : n) x /= ln;
    const bool equal = trial % 2 == 0;
    Body a{1.0, 0.5, {0, 0, 0}, {rnd(), rnd(), rnd()}, {3 * rnd(), 3 * rnd(), 3 * rnd()}};
    Body b{equal ? 1.0 : 1.5 + rnd(),
           equal ? 0.5 : 0.7 + 0.2 * rnd(),
           {0, 0, 0},
           {rnd(), rnd(), rnd()},
           {3 * rnd(), 3 * rnd(), 3 * rnd()}};
    for (int k = 0; k < 3; k++) b.x[k] = (a.r + b.r) * n[k];
    // approaching
    const double gap = 0.1 - dot3(a.v, n) + dot3(b.v, n);
    if (gap > 0.0)
      for (int k = 0; k < 3; k++) a.v[k] += gap * n[k];
    const double pc[3] = {a.r * n[0], a.r * n[1], a.r * n[2]};
    double ua0[3], ub0[3];
    point_velocity(a, pc, ua0);
    point_velocity(b, pc, ub0);
    double La[3], Lb[3], P0[3];
    ang_mom(a, pc, La);
    ang_mom(b, pc, Lb);
    for (int k = 0; k < 3; k++) P0[k] = a.m * a.v[k] + b.m * b.v[k];
    const double k0 = kinetic(a) + kinetic(b);
    Resistance rr;
    rr.roll = equal ? 10.0 : 0.1 * (1.0 + rnd());
    rr.twist = equal ? 10.0 : 0.1 * (1.0 + rnd());
    const double et = rnd();
    const CollisionResult r = collide_spheres(n, a.m, b.m, a.r, b.r, a.v, b.v, a.w, b.w, 0.7, et,
                                              true, std::numeric_limits<double>::infinity(), rr);
    double La1[3], Lb1[3];
    ang_mom(a, pc, La1);
    ang_mom(b, pc, Lb1);
    for (int k = 0; k < 3; k++) {
      EXPECT_NEAR(a.m * a.v[k] + b.m * b.v[k], P0[k], 1e-12) << trial;
      EXPECT_NEAR(La1[k] + Lb1[k], La[k] + Lb[k], 1e-12) << trial;
    }
    EXPECT_GE(r.dissipated, -1e-12) << trial;
    EXPECT_NEAR(r.dissipated, k0 - kinetic(a) - kinetic(b), 1e-11) << trial;
    if (equal) {    // decoupled, caps never reached: Walton's slip, no relative spin
      double ua[3], ub[3];
      point_velocity(a, pc, ua);
      point_velocity(b, pc, ub);
      double u0[3], u1[3];
      for (int k = 0; k < 3; k++) {
        u0[k] = ua0[k] - ub0[k];
        u1[k] = ua[k] - ub[k];
      }
      const double un0 = dot3(u0, n), un1 = dot3(u1, n);
      for (int k = 0; k < 3; k++) {
        EXPECT_NEAR(u1[k] - un1 * n[k], et * (u0[k] - un0 * n[k]), 1e-12) << trial;
        EXPECT_NEAR(a.w[k], b.w[k], 1e-12) << trial;
      }
    }
  }
}

}    // namespace
