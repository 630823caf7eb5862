/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_contact_solve.h"

#include "hs_vec3.h"

#include <algorithm>
#include <cmath>

namespace HardSphere {

void contact_velocity(const std::vector<ContactBody> &bodies, const ContactPoint &c, double *u)
{
  // a's contact point moves with v_a + w_a x (ra n), b's with v_b + w_b x (-rb n)
  double pa[3] = {0, 0, 0}, pb[3] = {0, 0, 0}, t[3];
  if (c.a >= 0) {
    const ContactBody &A = bodies[c.a];
    cross3(A.w, c.n, t);
    for (int d = 0; d < 3; d++) pa[d] = A.v[d] + c.ra * t[d];
  }
  if (c.b >= 0) {
    const ContactBody &B = bodies[c.b];
    cross3(B.w, c.n, t);
    for (int d = 0; d < 3; d++) pb[d] = B.v[d] - c.rb * t[d];
  } else
    copy3(c.vb, pb);
  for (int d = 0; d < 3; d++) u[d] = pb[d] - pa[d];
}

void apply_contact_impulse(std::vector<ContactBody> &bodies, const ContactPoint &c, const double *P)
{
  double nxp[3];
  cross3(c.n, P, nxp);
  if (c.a >= 0) {
    ContactBody &A = bodies[c.a];
    // -P at ra n: torque ra n x (-P)
    axpy3(-A.invm, P, A.v);
    axpy3(-c.ra * A.invI, nxp, A.w);
  }
  if (c.b >= 0) {
    ContactBody &B = bodies[c.b];
    // P at -rb n: torque -rb n x P
    axpy3(B.invm, P, B.v);
    axpy3(-c.rb * B.invI, nxp, B.w);
  }
}

// Coulomb's cone: a tangential impulse pt capped at length cap.
static void cap_tangential(double *pt, double cap)
{
  const double len = std::sqrt(dot3(pt, pt));
  if (len > cap) {
    const double sc = len > 0.0 ? cap / len : 0.0;
    for (int d = 0; d < 3; d++) pt[d] *= sc;
  }
}

// The friction cap of a contact that carries the normal impulse pn: mu pn, and none at all
// without a normal impulse even when mu is unbounded (inf 0 would leave the tangential impulse
// free: a sphere that only touches a wall would be glued to it)
static double friction_cap(const ContactPoint &c, double pn)
{
  return pn > 0.0 ? c.mu * pn : 0.0;
}

void cap_resistance(const ContactPoint &c, double pn, double *m)
{
  const double mn = dot3(m, c.n);
  double mr[3];
  for (int d = 0; d < 3; d++) mr[d] = m[d] - mn * c.n[d];
  cap_tangential(mr, c.roll * pn);
  const double tw = std::min(std::fabs(mn), c.twist * pn);
  const double mt = mn < 0.0 ? -tw : tw;
  for (int d = 0; d < 3; d++) m[d] = mr[d] + mt * c.n[d];
}

static bool resists(const ContactPoint &c)
{
  return c.rough && (c.roll > 0.0 || c.twist > 0.0);
}

static double inv_inertia(const std::vector<ContactBody> &bodies, const ContactPoint &c)
{
  return (c.a >= 0 ? bodies[c.a].invI : 0.0) + (c.b >= 0 ? bodies[c.b].invI : 0.0);
}

// the relative spin w_b - w_a of contact c
static void relative_spin(const std::vector<ContactBody> &bodies, const ContactPoint &c, double *om)
{
  for (int d = 0; d < 3; d++)
    om[d] = (c.b >= 0 ? bodies[c.b].w[d] : c.wb[d]) - (c.a >= 0 ? bodies[c.a].w[d] : 0.0);
}

// The angular impulse m that one exact update of contact c's rolling and twisting resistance
// would give, with normal impulse pn; returns the change in velocity units (the spin change
// times the larger lever).
static double angular_update(const std::vector<ContactBody> &bodies, const ContactPoint &c,
                             double pn, double *m)
{
  copy3(c.M, m);
  const double ki = inv_inertia(bodies, c);
  if (!(ki > 0.0)) return 0.0;
  double om[3];
  relative_spin(bodies, c, om);
  for (int d = 0; d < 3; d++) m[d] = c.M[d] - om[d] / ki;
  cap_resistance(c, pn, m);
  const double dm[3] = {m[0] - c.M[0], m[1] - c.M[1], m[2] - c.M[2]};
  return std::sqrt(dot3(dm, dm)) * ki * std::max(c.ra, c.rb);
}

// Contact c's angular impulse becomes m; the change is applied to the bodies.
static void set_angular(std::vector<ContactBody> &bodies, ContactPoint &c, const double *m)
{
  double dm[3];
  for (int d = 0; d < 3; d++) {
    dm[d] = m[d] - c.M[d];
    c.M[d] = m[d];
  }
  if (c.a >= 0) axpy3(-bodies[c.a].invI, dm, bodies[c.a].w);
  if (c.b >= 0) axpy3(bodies[c.b].invI, dm, bodies[c.b].w);
}

// Contact c's impulse becomes pn n + pt; the change is applied to the bodies.
static void set_impulse(std::vector<ContactBody> &bodies, ContactPoint &c, double pn,
                        const double *pt)
{
  double dP[3];
  for (int d = 0; d < 3; d++) {
    const double v = pn * c.n[d] + pt[d];
    dP[d] = v - c.P[d];
    c.P[d] = v;
  }
  apply_contact_impulse(bodies, c, dP);
}

// The impulse pn n + pt that one exact update of contact c's normal and tangential laws gives
// from the bodies' present velocities; returns the change of its velocity (0: no mass).
static double exact_impulse(const std::vector<ContactBody> &bodies, const ContactPoint &c, double T,
                            double &pn, double *pt)
{
  const double kn = (c.a >= 0 ? bodies[c.a].invm : 0.0) + (c.b >= 0 ? bodies[c.b].invm : 0.0);
  const double pn_old = dot3(c.P, c.n);
  pn = pn_old;
  for (int d = 0; d < 3; d++) pt[d] = c.rough ? c.P[d] - pn_old * c.n[d] : 0.0;
  if (!(kn > 0.0)) return 0.0;
  double u[3];
  contact_velocity(bodies, c, u);
  const double un = dot3(u, c.n);
  pn = std::max(0.0, pn_old - (un + c.gap / T) / kn);
  double change = std::fabs(pn - pn_old) * kn;
  if (c.rough) {
    const double kt = kn + (c.a >= 0 ? c.ra * c.ra * bodies[c.a].invI : 0.0) +
        (c.b >= 0 ? c.rb * c.rb * bodies[c.b].invI : 0.0);
    // the tangential relative velocity (a normal impulse does not change it for spheres)
    double pt_old[3];
    for (int d = 0; d < 3; d++) {
      pt_old[d] = pt[d];
      pt[d] = pt_old[d] - (u[d] - un * c.n[d]) / kt;
    }
    cap_tangential(pt, friction_cap(c, pn));
    double dpt[3] = {pt[0] - pt_old[0], pt[1] - pt_old[1], pt[2] - pt_old[2]};
    change = std::max(change, std::sqrt(dot3(dpt, dpt)) * kt);
  }
  return change;
}

// One Gauss-Seidel update of contact c; returns the largest change of its velocity.
static double update(std::vector<ContactBody> &bodies, ContactPoint &c, double T)
{
  const double kn = (c.a >= 0 ? bodies[c.a].invm : 0.0) + (c.b >= 0 ? bodies[c.b].invm : 0.0);
  if (!(kn > 0.0)) return 0.0;
  double pn, pt[3], m[3];
  double change = exact_impulse(bodies, c, T, pn, pt);
  set_impulse(bodies, c, pn, pt);
  if (resists(c)) {
    change = std::max(change, angular_update(bodies, c, pn, m));
    set_angular(bodies, c, m);
  }
  return change;
}

// A subspace step (as in PGS-SM, Morales, Nocedal & Smelyanskiy 2008): the contacts' active
// parts taken from the current impulses (a normal part where P_n > 0, a tangential part where
// the contact sticks), their velocity targets solved as a linear system by conjugate
// gradients (the operator W restricted to them is symmetric and positive semidefinite; every
// product applies impulses to bodies at rest and reads the contact velocities), and the
// result projected back onto the cones. Returns the CG iterations spent.
static constexpr int SUBSPACE_EVERY = 8;
static constexpr int SUBSPACE_MAX_CG = 30;

// The natural residual of contact c's laws (velocity units): how far one exact update of the
// contact would move its velocity.
static double contact_residual(const std::vector<ContactBody> &bodies, const ContactPoint &c,
                               double T)
{
  double pn, pt[3], m[3];
  double worst = exact_impulse(bodies, c, T, pn, pt);
  // (the angular part from the velocities before the update's impulse: an estimate)
  if (resists(c)) worst = std::max(worst, angular_update(bodies, c, pn, m));
  return worst;
}

// The largest natural residual over the contacts.
static double natural_residual(const std::vector<ContactBody> &bodies,
                               const std::vector<ContactPoint> &contacts,
                               const std::vector<int> &order, double T)
{
  double worst = 0.0;
  for (int k : order) worst = std::max(worst, contact_residual(bodies, contacts[k], T));
  return worst;
}

static int subspace_step(std::vector<ContactBody> &bodies, std::vector<ContactPoint> &contacts,
                         const std::vector<int> &order, double T, double tol)
{
  const int m = static_cast<int>(order.size());
  std::vector<char> nact(m), tact(m);
  for (int q = 0; q < m; q++) {
    const ContactPoint &c = contacts[order[q]];
    const double pn = dot3(c.P, c.n);
    nact[q] = pn > 0.0;
    double pt[3];
    for (int d = 0; d < 3; d++) pt[d] = c.P[d] - pn * c.n[d];
    tact[q] = c.rough && pn > 0.0 && std::sqrt(dot3(pt, pt)) < c.mu * pn * (1.0 - 1e-12);
  }
  // (a sliding contact's tangential impulse follows its normal one, which the step's linear
  // system leaves out: with one, the step comes back rejected; measured on a settling bed of
  // 184 spheres, 306 contacts, a third of them sliding: every step rejected, 2688 sweeps with
  // them, 1988 without)
  // (nor are the angular impulses of rolling and twisting resistance in it)
  for (int q = 0; q < m; q++)
    if ((contacts[order[q]].rough && nact[q] && !tact[q]) || resists(contacts[order[q]])) return 0;
  auto project = [&](int q, const double *y, double *out) {
    const double *n = contacts[order[q]].n;
    const double yn = dot3(y, n);
    for (int d = 0; d < 3; d++)
      out[d] = (nact[q] ? yn * n[d] : 0.0) + (tact[q] ? y[d] - yn * n[d] : 0.0);
  };
  std::vector<double> x(3 * m, 0.0), r(3 * m), p(3 * m), Ap(3 * m);
  double rs = 0.0;
  for (int q = 0; q < m; q++) {
    const ContactPoint &c = contacts[order[q]];
    double u[3], y[3];
    contact_velocity(bodies, c, u);
    for (int d = 0; d < 3; d++) y[d] = -c.gap / T * c.n[d] - u[d];
    project(q, y, &r[3 * q]);
    rs += dot3(&r[3 * q], &r[3 * q]);
  }
  p = r;
  // bodies at rest for the products
  std::vector<ContactBody> zero(bodies.size());
  for (size_t b = 0; b < bodies.size(); b++) {
    zero[b] = bodies[b];
    for (int d = 0; d < 3; d++) zero[b].v[d] = zero[b].w[d] = 0.0;
  }
  int it = 0;
  const double stop = tol * tol;
  double rs_best = rs;
  std::vector<double> xbest(x);
  std::vector<ContactBody> dz = zero;
  while (it < SUBSPACE_MAX_CG && rs > stop) {
    for (size_t b = 0; b < dz.size(); b++)
      for (int d = 0; d < 3; d++) dz[b].v[d] = dz[b].w[d] = 0.0;
    for (int q = 0; q < m; q++) apply_contact_impulse(dz, contacts[order[q]], &p[3 * q]);
    double pAp = 0.0;
    for (int q = 0; q < m; q++) {
      double u[3];
      ContactPoint c = contacts[order[q]];
      contact_velocity(dz, c, u);
      if (c.b < 0)    // (a wall's own velocity is not the impulses')
        for (int d = 0; d < 3; d++) u[d] -= c.vb[d];
      project(q, u, &Ap[3 * q]);
      pAp += dot3(&p[3 * q], &Ap[3 * q]);
    }
    if (!(pAp > 0.0)) break;
    const double alpha = rs / pAp;
    double rs1 = 0.0;
    for (int k = 0; k < 3 * m; k++) {
      x[k] += alpha * p[k];
      r[k] -= alpha * Ap[k];
      rs1 += r[k] * r[k];
    }
    const double beta = rs1 / rs;
    for (int k = 0; k < 3 * m; k++) p[k] = r[k] + beta * p[k];
    rs = rs1;
    it++;
    // (on an inconsistent set, e.g. a closed loop asked to open or targets that a sphere's
    // contacts cannot all meet, the residual stops falling and the iterates run off along the
    // singular directions: the best one is kept)
    if (rs < rs_best) {
      rs_best = rs;
      xbest = x;
    } else if (rs > 1e4 * rs_best)
      break;
  }
  x.swap(xbest);
  // the new impulses, back on the cones, applied; kept only where they bring the contacts
  // closer to their laws (a step on an inconsistent set, such as a closed loop asked to open,
  // is dropped)
  const double before = natural_residual(bodies, contacts, order, T);
  const std::vector<ContactBody> saved = bodies;
  std::vector<double> Psaved(3 * m);
  for (int q = 0; q < m; q++) copy3(contacts[order[q]].P, &Psaved[3 * q]);
  for (int q = 0; q < m; q++) {
    ContactPoint &c = contacts[order[q]];
    double P[3];
    for (int d = 0; d < 3; d++) P[d] = c.P[d] + x[3 * q + d];
    const double pn = std::max(0.0, dot3(P, c.n));
    double pt[3];
    for (int d = 0; d < 3; d++) pt[d] = c.rough ? P[d] - dot3(P, c.n) * c.n[d] : 0.0;
    cap_tangential(pt, friction_cap(c, pn));
    set_impulse(bodies, c, pn, pt);
  }
  if (!(natural_residual(bodies, contacts, order, T) < before)) {
    bodies = saved;
    for (int q = 0; q < m; q++) copy3(&Psaved[3 * q], contacts[order[q]].P);
    return -it;
  }
  return it;
}

ContactSolveResult solve_contacts(std::vector<ContactBody> &bodies,
                                  std::vector<ContactPoint> &contacts,
                                  const std::vector<int> &order, double T, double tol, int maxiter)
{
  ContactSolveResult r;
  if (order.empty()) return r;
  // warm start: the impulses passed in, projected onto the current cone, applied
  for (int k : order) {
    ContactPoint &c = contacts[k];
    const double pn = std::max(0.0, dot3(c.P, c.n));
    double pt[3];
    for (int d = 0; d < 3; d++) pt[d] = c.rough ? c.P[d] - dot3(c.P, c.n) * c.n[d] : 0.0;
    cap_tangential(pt, friction_cap(c, pn));
    c.P[0] = c.P[1] = c.P[2] = 0.0;    // (not yet applied)
    set_impulse(bodies, c, pn, pt);
    double mw[3] = {0.0, 0.0, 0.0};
    if (resists(c)) {
      copy3(c.M, mw);
      cap_resistance(c, pn, mw);
    }
    c.M[0] = c.M[1] = c.M[2] = 0.0;
    if (resists(c)) set_angular(bodies, c, mw);
  }
  const int m = static_cast<int>(order.size());
  // each body's contacts (positions in order), for the work list
  const int nb = static_cast<int>(bodies.size());
  std::vector<int> start(nb + 1, 0), of(2 * static_cast<size_t>(m));
  for (int q = 0; q < m; q++) {
    const ContactPoint &c = contacts[order[q]];
    if (c.a >= 0) start[c.a + 1]++;
    if (c.b >= 0) start[c.b + 1]++;
  }
  for (int b = 0; b < nb; b++) start[b + 1] += start[b];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int q = 0; q < m; q++) {
      const ContactPoint &c = contacts[order[q]];
      if (c.a >= 0) of[fill[c.a]++] = q;
      if (c.b >= 0) of[fill[c.b]++] = q;
    }
  }
  // Gauss-Seidel sweeps, forwards and backwards in turn, over the contacts out of balance only:
  // a contact is marked when its laws are not met, and an update that moves a contact's
  // velocity by more than tol marks its bodies' other contacts (one later in the sweep's
  // direction is updated in the same sweep, as in a full sweep). Solved from zero, every
  // contact is marked and the sweeps are full ones: the order given (top down) carries the
  // weight down and the floor's answer back up without overshoot (a hyperstatic group keeps
  // its least impulses). Where only part of a group changed (an impact, a step after one at
  // rest) only that part is worked on.
  const int nw = (m + 63) / 64;
  std::vector<unsigned long long> marked(nw, 0ULL);
  int nmarked = 0;
  auto mark = [&](int q) {
    unsigned long long &word = marked[q >> 6];
    const unsigned long long bit = 1ULL << (q & 63);
    if (!(word & bit)) {
      word |= bit;
      nmarked++;
    }
  };
  auto next_marked = [&](int q) {    // the first marked at or after q, or -1
    if (q >= m) return -1;
    int k = q >> 6;
    unsigned long long word = marked[k] & (~0ULL << (q & 63));
    while (!word) {
      if (++k >= nw) return -1;
      word = marked[k];
    }
    return (k << 6) + __builtin_ctzll(word);
  };
  auto prev_marked = [&](int q) {    // the last marked at or before q, or -1
    if (q < 0) return -1;
    int k = q >> 6;
    const int sh = 63 - (q & 63);
    unsigned long long word = marked[k] & (~0ULL >> sh);
    while (!word) {
      if (--k < 0) return -1;
      word = marked[k];
    }
    return (k << 6) + 63 - __builtin_clzll(word);
  };
  auto seed = [&]() {    // the contacts out of balance; returns the largest residual
    double worst = 0.0;
    r.checks += m;
    for (int q = 0; q < m; q++) {
      const double res = contact_residual(bodies, contacts[order[q]], T);
      worst = std::max(worst, res);
      if (res > tol) mark(q);
    }
    return worst;
  };
  const long long budget = static_cast<long long>(maxiter) * m;
  long long since = 0;    // updates since the last subspace step
  long long every = static_cast<long long>(SUBSPACE_EVERY) * m;
  r.residual = seed();
  r.converged = false;
  bool forward = true;
  // (the budget counts the residuals that confirmations evaluate too: a solve that stalls with a
  // few contacts just above tol would otherwise confirm, over every contact, after each handful
  // of updates, without bound)
  while (r.updates + r.checks < budget) {
    if (nmarked == 0) {
      // nothing marked: every update since moved its contact by at most tol, which may have
      // added up; confirmed by the residuals themselves
      r.residual = seed();
      if (nmarked == 0) {
        r.converged = true;
        break;
      }
    }
    for (int q = forward ? next_marked(0) : prev_marked(m - 1);
         q >= 0 && r.updates + r.checks < budget;
         q = forward ? next_marked(q + 1) : prev_marked(q - 1)) {
      marked[q >> 6] &= ~(1ULL << (q & 63));
      nmarked--;
      ContactPoint &c = contacts[order[q]];
      const double change = update(bodies, c, T);
      r.updates++;
      since++;
      if (change > tol) {
        for (int b : {c.a, c.b})
          if (b >= 0)
            for (int k = start[b]; k < start[b + 1]; k++)
              if (of[k] != q) mark(of[k]);
        // (with rolling or twisting resistance the update itself is inexact: its angular
        // impulse changes the spin and so the slip its tangential impulse had just stopped; the
        // contact is looked at again, or a part of the group that never settles, such as a
        // jam, would keep the work list busy while this one stays out of balance)
        if (resists(c)) mark(q);
      }
    }
    forward = !forward;
    // slow to converge: a conjugate-gradient step on the contacts' active parts (Gauss-Seidel
    // needs about n^2 sweeps to carry a load through n layers, CG about n iterations)
    if (since >= every && nmarked > 0) {
      since = 0;
      const int k = subspace_step(bodies, contacts, order, T, tol);
      r.updates += static_cast<long long>(std::abs(k)) * m;
      if (k < 0)
        every *= 2;    // (a step that did not help: the next one later)
      else if (k > 0)
        seed();    // (everything may have moved)
    }
  }
  if (!r.converged) r.residual = natural_residual(bodies, contacts, order, T);
  r.iterations = static_cast<int>(std::min<long long>((r.updates + m - 1) / m, 2000000000LL));
  return r;
}

}    // namespace HardSphere
