/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Enduring contacts: one Moreau-Jean non-smooth contact-dynamics solve (LAMMPS-free).
//
// Bodies are solid spheres (I = 2/5 m R^2) or walls (infinite mass). Over a time step T the
// solve finds the impulses P of a set of contacts such that the bodies' end-of-step velocities
//   v = v_free + P / m,   w = w_free + (torque impulse) / I
// satisfy, at every contact, the velocity Signorini condition with a gap term,
//   P_n >= 0,  u_n + gap / T >= 0,  P_n (u_n + gap / T) = 0,
// (the contact may close its gap within the step, never overlap at its end; an overlap is
// pushed out), and Coulomb's law with sticking as the target, |P_t| <= mu P_n, u_t = 0 while
// sticking, P_t opposite to u_t while sliding (Jean 1999; Radjai & Richefeu 2009). u is the
// relative velocity of the contact point of body b with respect to that of body a, n the unit
// normal from a to b; P acts on b (-P on a).
//
// Method: projected Gauss-Seidel over the contacts of each connected group, in the order given
// (the caller sorts them by atom IDs, so that the result depends neither on atom order nor on
// rank count), sweeping forwards and backwards in turn over the contacts out of balance only,
// warm-started from the impulses passed in, until no contact's natural residual (the change one
// exact update would make to its velocity) exceeds tol. For spheres the normal
// and tangential parts of a contact decouple (the Delassus block is diagonal: k_n = 1/m_a +
// 1/m_b, k_t = k_n + R_a^2/I_a + R_b^2/I_b), so each contact update is exact for that contact.

#ifndef HS_CONTACT_SOLVE_H
#define HS_CONTACT_SOLVE_H

#include <limits>
#include <vector>

namespace HardSphere {

struct ContactBody {
  double v[3], w[3];    // free end-of-step velocities in, solved ones out
  double invm = 0.0;    // 1 / m
  double invI = 0.0;    // 1 / I (0: spin not updated)
};

struct ContactPoint {
  int a = -1, b = -1;           // bodies; b < 0: a wall (infinite mass)
  double n[3] = {0, 0, 1};      // unit normal from a towards b (the wall)
  double ra = 0.0, rb = 0.0;    // distances of the contact point from the centres along n
  double vb[3] = {0, 0, 0};     // b < 0: the wall's material velocity at the contact point
  double gap = 0.0;             // gap at the step start (negative: overlap)
  double mu = std::numeric_limits<double>::infinity();    // Coulomb (infinity: no cap)
  bool rough = false;         // tangential impulses (else a smooth contact)
  double P[3] = {0, 0, 0};    // impulse on b (-P on a): warm start in, solution out
  // rolling and twisting resistance (rough contacts): the angular impulse M on b (-M on a)
  // holds the relative spin w_b - w_a at zero, its part along n (twisting) up to twist P_n,
  // its part across n (rolling) up to roll P_n; roll and twist are lengths (the coefficient
  // times the contact's effective radius); 0: none
  double roll = 0.0, twist = 0.0;
  double wb[3] = {0, 0, 0};    // b < 0: the wall's angular velocity
  double M[3] = {0, 0, 0};     // angular impulse on b (-M on a): warm start in, solution out
};

struct ContactSolveResult {
  int iterations = 0;       // sweep equivalents: contact updates over the number of contacts
  long long updates = 0;    // contact updates
  long long checks = 0;     // contacts' residuals evaluated (the confirmations of convergence)
  double residual = 0.0;    // the natural residual at the end (velocity units)
  bool converged = true;
};

// Relative velocity of b's contact point with respect to a's (u in the header's notation).
void contact_velocity(const std::vector<ContactBody> &bodies, const ContactPoint &c, double *u);

// Rolling and twisting resistance (hs_contact_solve.h, ContactPoint::roll and twist): the
// angular impulse m, capped part by part at roll pn (across n) and twist pn (along n).
void cap_resistance(const ContactPoint &c, double pn, double *m);

// Solve the contacts listed in 'order' (indices into contacts; one connected group or any
// union of groups) over a step of length T. Bodies' velocities and contacts' impulses are
// updated in place. Stops when no contact's natural residual exceeds tol, or after maxiter
// sweeps' worth of contact updates (maxiter times the number of contacts).
ContactSolveResult solve_contacts(std::vector<ContactBody> &bodies,
                                  std::vector<ContactPoint> &contacts,
                                  const std::vector<int> &order, double T, double tol, int maxiter);

// Apply impulse P to the bodies of contact c (P on b, -P on a), changing their velocities.
void apply_contact_impulse(std::vector<ContactBody> &bodies, const ContactPoint &c,
                           const double *P);

}    // namespace HardSphere

#endif
