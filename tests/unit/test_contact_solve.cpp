// The contact-dynamics solve (hs_contact_solve.h) against statics.

#include "hs_contact_solve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace HardSphere;

namespace {

ContactBody falling(double T, double g = 1.0)
{
  ContactBody b;
  for (int d = 0; d < 3; d++) b.v[d] = b.w[d] = 0.0;
  b.v[2] = -g * T;
  b.invm = 1.0;
  b.invI = 0.0;
  return b;
}

ContactPoint contact(int a, int b, double nx, double ny, double nz)
{
  ContactPoint c;
  const double l = std::sqrt(nx * nx + ny * ny + nz * nz);
  c.a = a;
  c.b = b;
  c.n[0] = nx / l;
  c.n[1] = ny / l;
  c.n[2] = nz / l;
  c.ra = 0.5;
  c.rb = b >= 0 ? 0.5 : 0.0;
  return c;
}

}    // namespace

// A column of n unit spheres on a floor: each contact carries the weight above it, the floor
// all of it, and every sphere ends at rest; solved from zero in a few dozen sweeps (the
// conjugate-gradient subspace steps; Gauss-Seidel alone needs about n^2).
TEST(ContactSolve, ColumnCarriesItsWeight)
{
  const double T = 0.01;
  for (int n : {1, 10, 30}) {
    std::vector<ContactBody> b(n, falling(T));
    std::vector<ContactPoint> c;
    c.push_back(contact(0, -1, 0, 0, -1));
    for (int k = 1; k < n; k++) c.push_back(contact(k - 1, k, 0, 0, 1));
    std::vector<int> order;
    for (int k = n - 1; k >= 0; k--) order.push_back(k);
    const auto r = solve_contacts(b, c, order, T, 1e-14, 1000);
    EXPECT_TRUE(r.converged) << n;
    EXPECT_LT(r.iterations, 100) << n;
    EXPECT_NEAR(-c[0].P[2] / T, n, 1e-10 * n);
    for (int k = 1; k < n; k++) EXPECT_NEAR(c[k].P[2] / T, n - k, 1e-10 * n) << n << " " << k;
    for (int k = 0; k < n; k++) EXPECT_NEAR(b[k].v[2], 0.0, 1e-13) << n << " " << k;
    // warm-started from its own solution: nothing to do
    for (auto &B : b) B = falling(T);
    const auto r2 = solve_contacts(b, c, order, T, 1e-14, 1000);
    EXPECT_EQ(r2.updates, 0) << n;
  }
}

// The frictionless wedge: statics leave the load of the contact between the lower spheres open
// (any load there is balanced by the side walls); the solve gives the least impulses, those of
// equally compliant contacts: nothing there, W / (2 sqrt 3) on each wall, W / sqrt 3 on each
// upper contact, 1.5 W under each lower sphere.
TEST(ContactSolve, WedgeTakesTheLeastImpulses)
{
  const double T = 0.01, s3 = std::sqrt(3.0);
  std::vector<ContactBody> b(3, falling(T));
  std::vector<ContactPoint> c = {contact(0, -1, -1, 0, 0),      contact(0, -1, 0, 0, -1),
                                 contact(0, 1, 1, 0, 0),        contact(0, 2, 0.5, 0, s3 / 2),
                                 contact(1, -1, 1, 0, 0),       contact(1, -1, 0, 0, -1),
                                 contact(1, 2, -0.5, 0, s3 / 2)};
  const std::vector<int> order = {3, 6, 0, 2, 4, 1, 5};
  const auto r = solve_contacts(b, c, order, T, 1e-14, 1000);
  EXPECT_TRUE(r.converged);
  auto force = [&](int k) {
    return std::sqrt(c[k].P[0] * c[k].P[0] + c[k].P[1] * c[k].P[1] + c[k].P[2] * c[k].P[2]) / T;
  };
  EXPECT_NEAR(force(0), 1 / (2 * s3), 1e-10);
  EXPECT_NEAR(force(4), 1 / (2 * s3), 1e-10);
  EXPECT_NEAR(force(2), 0.0, 1e-10);
  EXPECT_NEAR(force(3), 1 / s3, 1e-10);
  EXPECT_NEAR(force(6), 1 / s3, 1e-10);
  EXPECT_NEAR(force(1), 1.5, 1e-10);
  EXPECT_NEAR(force(5), 1.5, 1e-10);
}

// A solid sphere (I = 2/5 m R^2) pushed along a rough floor: it sticks (the tangential impulse
// (2/7) m u_t, rolling) while that is within mu times the normal impulse, and slides with the
// cap mu P_n otherwise; spin from the tangential impulse, R P_t / I.
TEST(ContactSolve, CoulombCapsTheTangentialImpulse)
{
  const double T = 0.01, R = 0.5, ux = 0.01;
  for (double mu : {1.0, 0.1}) {
    ContactBody s = falling(T);
    s.v[0] = ux;
    s.invI = 1.0 / (0.4 * R * R);
    std::vector<ContactBody> b = {s};
    ContactPoint c = contact(0, -1, 0, 0, -1);
    c.ra = R;
    c.rough = true;
    c.mu = mu;
    std::vector<ContactPoint> cs = {c};
    const auto r = solve_contacts(b, cs, {0}, T, 1e-15, 100);
    EXPECT_TRUE(r.converged);
    const double pn = -cs[0].P[2], pt = cs[0].P[0];    // P on the floor, -P on the sphere
    EXPECT_NEAR(pn, T, 1e-15);
    const bool sticks = 2.0 / 7.0 * ux <= mu * T;
    EXPECT_EQ(sticks, mu == 1.0);
    EXPECT_NEAR(pt, sticks ? 2.0 / 7.0 * ux : mu * T, 1e-14) << mu;
    EXPECT_NEAR(b[0].v[0], ux - pt, 1e-14);
    EXPECT_NEAR(b[0].w[1], R * pt / (0.4 * R * R), 1e-12);
    if (sticks) EXPECT_NEAR(b[0].v[0] - R * b[0].w[1], 0.0, 1e-14);    // rolls
  }
}

// Unbounded friction (no mu) still needs a normal impulse: a rough contact that carries none (a
// sphere sliding up a still side wall it only touches, carried by a rising floor) takes no
// tangential impulse either, instead of gluing the sphere to the wall; where it is pressed, it
// sticks.
TEST(ContactSolve, UnboundedFrictionNeedsANormalImpulse)
{
  const double T = 0.01, R = 0.5, up = 0.1;
  for (double push : {0.0, 0.02}) {
    ContactBody s = falling(T);
    s.v[0] = push;    // (towards the side wall at +x)
    s.invI = 1.0 / (0.4 * R * R);
    std::vector<ContactBody> b = {s};
    ContactPoint floor = contact(0, -1, 0, 0, -1), side = contact(0, -1, 1, 0, 0);
    for (ContactPoint *c : {&floor, &side}) {
      c->ra = R;
      c->rough = true;
    }
    floor.vb[2] = up;    // the floor rises, the side wall stands
    std::vector<ContactPoint> cs = {floor, side};
    const auto r = solve_contacts(b, cs, {0, 1}, T, 1e-14, 1000);
    if (push == 0.0) {
      EXPECT_TRUE(r.converged);
      for (int d = 0; d < 3; d++) EXPECT_EQ(cs[1].P[d], 0.0) << d;    // nothing from the side
      EXPECT_NEAR(b[0].v[2], up, 1e-13);                              // rides with the floor
      EXPECT_NEAR(b[0].v[0], 0.0, 1e-13);
    } else {
      // pressed into the corner while the floor rises: sticking at both contacts has no
      // solution (the rising floor's contact would have to roll the sphere into the wall), and
      // the solve says so instead of claiming a result
      EXPECT_FALSE(r.converged);
    }
  }
}

// The gap term: an open gap may close within the step, never more; a contact that is separating
// takes no impulse.
TEST(ContactSolve, GapMayCloseButNotOverlap)
{
  const double T = 0.01;
  std::vector<ContactBody> b = {falling(T, 10.0)};    // would travel 0.001 in the step
  ContactPoint c = contact(0, -1, 0, 0, -1);
  c.gap = 4e-4;
  std::vector<ContactPoint> cs = {c};
  solve_contacts(b, cs, {0}, T, 1e-15, 100);
  EXPECT_NEAR(b[0].v[2] * T, -4e-4, 1e-17);    // ends exactly touching
  b[0].v[2] = 0.01;                            // moving away
  cs[0].P[0] = cs[0].P[1] = cs[0].P[2] = 0.0;
  solve_contacts(b, cs, {0}, T, 1e-15, 100);
  EXPECT_EQ(cs[0].P[2], 0.0);
  EXPECT_EQ(b[0].v[2], 0.01);
}

// Work where the contacts are out of balance, not over the whole group: a row of 1000 spheres
// resting on a floor with their weights carried (warm start), one of them then struck from
// above; the solve touches only that sphere's contacts (a sweep over the group would update
// all 1000 every time) and still balances it.
TEST(ContactSolve, DisturbanceIsSolvedWhereItIs)
{
  const double T = 0.01;
  const int n = 1000;
  std::vector<ContactBody> b(n, falling(T));
  std::vector<ContactPoint> c;
  std::vector<int> order;
  for (int k = 0; k < n; k++) {
    c.push_back(contact(k, -1, 0, 0, -1));
    c.back().P[2] = -T;    // each carries its own weight
    order.push_back(k);
  }
  for (int k = 0; k + 1 < n; k++) {    // touching neighbours along x
    c.push_back(contact(k, k + 1, 1, 0, 0));
    order.push_back(n + k);
  }
  b[500].v[2] -= 0.3;    // struck
  const auto r = solve_contacts(b, c, order, T, 1e-14, 1000);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(-c[500].P[2], T + 0.3, 1e-13);
  for (int k = 0; k < n; k++) EXPECT_NEAR(b[k].v[2], 0.0, 1e-13) << k;
  EXPECT_LT(r.updates, 50);    // (a sweep alone: 1999 updates)
}

// Rolling and twisting resistance between two spheres pressed together (P_n = m u): the
// angular impulse that would stop their relative spin, capped at roll P_n across the normal and
// twist P_n along it (mu = 0: no sliding friction to mix in).
TEST(ContactSolve, RollingAndTwistingCapsTheAngularImpulse)
{
  const double T = 0.01, R = 0.5, u = 0.1, I = 0.4 * R * R, om = 1.0;
  for (double len : {0.001, 1.0}) {    // (capped; sticking)
    for (int axis : {0, 1}) {          // twisting (along n = x); rolling (across it)
      ContactBody a, b;
      for (int d = 0; d < 3; d++) a.v[d] = a.w[d] = b.v[d] = b.w[d] = 0.0;
      a.v[0] = u;
      b.v[0] = -u;
      a.w[axis] = om;
      a.invm = b.invm = 1.0;
      a.invI = b.invI = 1.0 / I;
      std::vector<ContactBody> bodies = {a, b};
      ContactPoint c = contact(0, 1, 1, 0, 0);
      c.rough = true;
      c.mu = 0.0;
      (axis == 0 ? c.twist : c.roll) = len;
      std::vector<ContactPoint> cs = {c};
      const auto r = solve_contacts(bodies, cs, {0}, T, 1e-15, 1000);
      EXPECT_TRUE(r.converged);
      EXPECT_NEAR(cs[0].P[0], u, 1e-14);    // on b, along +x
      const double stop = 0.5 * om * I;     // stops the relative spin
      const double m = std::min(stop, len * u);
      EXPECT_NEAR(std::fabs(cs[0].M[axis]), m, 1e-13) << len << " " << axis;
      EXPECT_NEAR(bodies[0].w[axis], om - m / I, 1e-12) << len << " " << axis;
      EXPECT_NEAR(bodies[1].w[axis], m / I, 1e-12) << len << " " << axis;
    }
  }
}

// The work of a solve that cannot reach its tolerance stays within its budget, confirmations of
// convergence included: each one evaluates every contact's residual, and a solve that stalls
// with a few contacts just above the tolerance must not confirm after every handful of updates
// (a bed of 1000 spheres at rest once spent 42 s in one step so). The group is one dumped from
// a settling pour of 36 spheres (tests/unit/data/contact_group_36.txt: T, tol, bodies,
// contacts, then per body v w 1/m 1/I, per contact a b n ra rb v_wall gap mu rough P), solved
// to a millionth of its tolerance, below round-off.
TEST(ContactSolve, StalledSolveStaysWithinItsBudget)
{
  FILE *f = std::fopen(HARDSPHERE_SOURCE_DIR "/tests/unit/data/contact_group_36.txt", "r");
  ASSERT_NE(f, nullptr);
  double T = 0.0, tol = 0.0;
  int nb = 0;
  size_t nc = 0;
  ASSERT_EQ(std::fscanf(f, "%lf %lf %d %zu", &T, &tol, &nb, &nc), 4);
  std::vector<ContactBody> b(nb);
  for (auto &x : b)
    ASSERT_EQ(std::fscanf(f, "%lf %lf %lf %lf %lf %lf %lf %lf", &x.v[0], &x.v[1], &x.v[2], &x.w[0],
                          &x.w[1], &x.w[2], &x.invm, &x.invI),
              8);
  std::vector<ContactPoint> c(nc);
  for (auto &x : c) {
    int rough = 0;
    ASSERT_EQ(std::fscanf(f, "%d %d %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %d %lf %lf %lf", &x.a,
                          &x.b, &x.n[0], &x.n[1], &x.n[2], &x.ra, &x.rb, &x.vb[0], &x.vb[1],
                          &x.vb[2], &x.gap, &x.mu, &rough, &x.P[0], &x.P[1], &x.P[2]),
              16);
    x.rough = rough != 0;
  }
  std::fclose(f);
  std::vector<int> order(nc);
  for (size_t k = 0; k < nc; k++) order[k] = static_cast<int>(k);
  const int maxiter = 30000;
  const auto r = solve_contacts(b, c, order, T, 1e-6 * tol, maxiter);
  const long long m = static_cast<long long>(nc);
  EXPECT_FALSE(r.converged);
  EXPECT_LE(r.updates + r.checks, (maxiter + 2) * m);
  // (while getting within a thousandth of the group's own tolerance)
  EXPECT_LT(r.residual, 1e-3 * tol);
}

// A part of a group that has a solution is solved even while another part has none: sphere 0
// jammed between a rising floor and a still lid (no solution: its updates never end), touching
// sphere 1, which rolls slowly on the floor with rolling resistance (its own update is inexact:
// the angular impulse changes the spin and so the slip the tangential impulse had just
// stopped). Sphere 1 ends as it does solved alone; before, the jam kept the work list busy
// and sphere 1's contact, left out of balance by its own update, was never looked at again
// (residual 7e-4).
TEST(ContactSolve, SolvablePartSolvedBesideAJam)
{
  const double T = 0.02, tol = 4e-12;
  auto rolling_sphere = [&]() {
    ContactBody b = falling(T);
    b.invI = 10.0;    // (I = 2/5 m R^2, R = 1/2)
    b.v[0] = 0.001;
    return b;
  };
  auto floor_of = [&](int i) {
    ContactPoint c = contact(i, -1, 0, 0, -1);
    c.rough = true;
    c.mu = 0.5;
    c.roll = c.twist = 0.025;
    return c;
  };
  // alone
  std::vector<ContactBody> one = {rolling_sphere()};
  std::vector<ContactPoint> c1 = {floor_of(0)};
  const auto r1 = solve_contacts(one, c1, {0}, T, tol, 1000);
  ASSERT_TRUE(r1.converged);
  // beside the jam
  std::vector<ContactBody> two = {falling(T), rolling_sphere()};
  two[0].invI = 10.0;
  std::vector<ContactPoint> c2;
  c2.push_back(contact(0, -1, 0, 0, -1));
  c2.back().vb[2] = 0.01;                   // the rising floor under sphere 0
  c2.push_back(contact(0, -1, 0, 0, 1));    // the still lid over it
  c2.push_back(floor_of(1));
  c2.push_back(contact(0, 1, 1, 0, 0));    // the two side by side
  const auto r2 = solve_contacts(two, c2, {0, 1, 2, 3}, T, tol, 1000);
  EXPECT_FALSE(r2.converged);    // (the jam)
  for (int d = 0; d < 3; d++) {
    EXPECT_NEAR(two[1].v[d], one[0].v[d], 1e-9) << d;
    EXPECT_NEAR(two[1].w[d], one[0].w[d], 1e-9) << d;
    EXPECT_NEAR(c2[2].P[d], c1[0].P[d], 1e-9 * T) << d;
  }
}
