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

// One Gauss-Seidel update of contact c towards the proximal problem about the impulse P0
// (weight rho times the contact's own inverse mass: rho = 0 is plain PGS); returns the largest
// change of its velocity.
static double update(std::vector<ContactBody> &bodies, ContactPoint &c, const double *P0,
                     double rho, double T)
{
  const ContactBody *A = c.a >= 0 ? &bodies[c.a] : nullptr;
  const ContactBody *B = c.b >= 0 ? &bodies[c.b] : nullptr;
  const double ma = A ? A->invm : 0.0, mb = B ? B->invm : 0.0;
  const double kn = ma + mb;
  if (!(kn > 0.0)) return 0.0;
  double u[3];
  contact_velocity(bodies, c, u);
  const double un = dot3(u, c.n);
  const double pn_old = dot3(c.P, c.n);
  double pt_old[3];
  for (int d = 0; d < 3; d++) pt_old[d] = c.P[d] - pn_old * c.n[d];
  const double pn0 = dot3(P0, c.n);
  const double pn =
      std::max(0.0, pn_old - (un + c.gap / T + rho * kn * (pn_old - pn0)) / (kn * (1.0 + rho)));
  double pt[3] = {0.0, 0.0, 0.0};
  double change = std::fabs(pn - pn_old) * kn;
  if (c.rough) {
    const double kt = kn + (A ? c.ra * c.ra * A->invI : 0.0) + (B ? c.rb * c.rb * B->invI : 0.0);
    // the tangential relative velocity (a normal impulse does not change it for spheres)
    double ut[3];
    for (int d = 0; d < 3; d++) ut[d] = u[d] - un * c.n[d];
    for (int d = 0; d < 3; d++) {
      const double p0 = P0[d] - pn0 * c.n[d];
      pt[d] = pt_old[d] - (ut[d] + rho * kt * (pt_old[d] - p0)) / (kt * (1.0 + rho));
    }
    const double cap = c.mu * pn, len = std::sqrt(dot3(pt, pt));
    if (len > cap) {
      const double s = len > 0.0 ? cap / len : 0.0;
      for (double &p : pt) p *= s;
    }
    double dpt[3] = {pt[0] - pt_old[0], pt[1] - pt_old[1], pt[2] - pt_old[2]};
    change = std::max(change, std::sqrt(dot3(dpt, dpt)) * kt);
  }
  double dP[3];
  for (int d = 0; d < 3; d++) {
    const double p = pn * c.n[d] + pt[d];
    dP[d] = p - c.P[d];
    c.P[d] = p;
  }
  apply_contact_impulse(bodies, c, dP);
  return change;
}

ContactSolveResult solve_contacts(std::vector<ContactBody> &bodies,
                                  std::vector<ContactPoint> &contacts,
                                  const std::vector<int> &order, double T, double tol, int maxiter,
                                  double rho_)
{
  ContactSolveResult r;
  if (order.empty()) return r;
  // warm start: the impulses passed in, projected onto the current cone, applied
  for (int k : order) {
    ContactPoint &c = contacts[k];
    const double pn = std::max(0.0, dot3(c.P, c.n));
    double pt[3];
    for (int d = 0; d < 3; d++) pt[d] = c.rough ? c.P[d] - dot3(c.P, c.n) * c.n[d] : 0.0;
    const double len = std::sqrt(dot3(pt, pt)), cap = c.mu * pn;
    if (len > cap) {
      const double s = len > 0.0 ? cap / len : 0.0;
      for (double &p : pt) p *= s;
    }
    for (int d = 0; d < 3; d++) c.P[d] = pn * c.n[d] + pt[d];
    apply_contact_impulse(bodies, c, c.P);
  }
  const int m = static_cast<int>(order.size());
  r.converged = false;
  // proximal point iterations (each a strictly convex problem about the last one's impulses,
  // solved by PGS): where the impulses are not unique (a hyperstatic group such as a wedge,
  // whose redundant contact loops carry any self-balanced load) they keep the part the contact
  // laws do not fix at that of the warm start, so that a group solved from rest carries the
  // loads of equally compliant contacts (the least impulses), not those of the sweeps' order
  std::vector<double> P0(3 * static_cast<size_t>(m));
  auto anchor = [&]() {
    for (int q = 0; q < m; q++) copy3(contacts[order[q]].P, &P0[3 * q]);
  };
  anchor();
  int inner = 0;
  for (int it = 0; it < maxiter; it++) {
    double change = 0.0;
    if (it % 2 == 0)
      for (int q = 0; q < m; q++)
        change = std::max(change, update(bodies, contacts[order[q]], &P0[3 * q], rho_, T));
    else
      for (int q = m - 1; q >= 0; q--)
        change = std::max(change, update(bodies, contacts[order[q]], &P0[3 * q], rho_, T));
    r.iterations = it + 1;
    r.residual = change;
    inner++;
    if (change > tol) continue;
    // the proximal problem is solved: so is the contact problem when its impulses stayed
    double moved = 0.0;
    for (int q = 0; q < m; q++) {
      const ContactPoint &c = contacts[order[q]];
      const double kn = (c.a >= 0 ? bodies[c.a].invm : 0.0) + (c.b >= 0 ? bodies[c.b].invm : 0.0);
      double dp[3] = {c.P[0] - P0[3 * q], c.P[1] - P0[3 * q + 1], c.P[2] - P0[3 * q + 2]};
      moved = std::max(moved, 3.5 * kn * std::sqrt(dot3(dp, dp)));
    }
    if ((moved <= tol || inner == 1) && change <= tol) {
      r.converged = true;
      break;
    }
    anchor();
    inner = 0;
  }
  return r;
}

}    // namespace HardSphere
