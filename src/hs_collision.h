/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Instantaneous collision of two rough solid spheres (I = 2/5 m R^2), and of a sphere with a
// wall of infinite mass. LAMMPS-free.
//
// n is the unit vector from body 1 to body 2 at contact. The contact-point relative velocity is
//   u = v1 - v2 + (R1 w1 + R2 w2) x n,  u_n = (u.n) n,  u_t = u - u_n.
// The impulse on body 1 is J = -mu (1 + e_n) u_n - (2/7) mu (1 - e_t) u_t (on body 2: -J), which
// gives u_n' = -e_n u_n and u_t' = e_t u_t, conserves linear momentum and each body's angular
// momentum about the contact point, and dissipates
//   (mu/2) [ (1 - e_n^2) u_n^2 + (2/7) (1 - e_t^2) u_t^2 ].
// With spin off (e_t = 1 everywhere), the angular terms are skipped.
//
// Coulomb friction (Walton's three-parameter model, Walton & Braun 1986): with a friction
// coefficient mu_f, the tangential impulse that e_t asks for is capped at mu_f times the normal
// impulse; beyond the cap the contact slides, u_t' = beta u_t with
//   beta = 1 - (7/2) mu_f (1 + e_n) |u_n| / |u_t|  (> e_t),
// and the loss is that of e_t replaced by beta. mu_f = infinity (the default) is no cap: the
// arithmetic of the model without friction, to the last bit.
//
// Rolling and twisting resistance (Resistance: lengths, the coefficients times the effective
// radius; rough collisions only): an angular impulse M on body 1 (-M on body 2) that holds the
// relative spin w1 - w2 (a wall's own spin for body 2) at zero, its part across n (rolling) capped
// at roll |J_n| and its part along n (twisting) at twist |J_n|, as the contact solve of enduring
// contacts has it. M and the tangential impulse are found together (a rolling sphere's spin and
// its slip on a wall are coupled: stopping one moves the other), by block Gauss-Seidel between
// the tangential impulse (its Walton target e_t u_t, capped at mu_f |J_n|) and M (its caps),
// each block exact; where that would give the tangential and rotational motion energy (a
// reversing e_t with a spin against the slip), Walton's impulse comes first and M after it,
// which only dissipates. Without resistance (both 0, the default) the arithmetic is that of the
// model without it, to the last bit.

#ifndef HS_COLLISION_H
#define HS_COLLISION_H

#include <limits>

namespace HardSphere {

struct CollisionResult {
  double impulse[3];    // impulse J applied to body 1 (body 2 gets -J)
  double un;            // normal component u.n before the collision (< 0 when approaching)
  double dissipated;    // kinetic energy lost
};

struct Resistance {
  double roll = 0.0, twist = 0.0;    // lengths: the coefficients times the effective radius
  const double *wwall = nullptr;     // collide_wall: the wall's angular velocity (null: none)
};

// Two spheres. v1, v2, w1, w2 are updated in place; w1 and w2 may be null when spin is false.
CollisionResult collide_spheres(const double *n, double m1, double m2, double r1, double r2,
                                double *v1, double *v2, double *w1, double *w2, double en,
                                double et, bool spin,
                                double friction = std::numeric_limits<double>::infinity(),
                                const Resistance &res = Resistance());

// A sphere (body 1) against a wall of infinite mass. n points from the sphere centre to the wall
// contact point; vwall is the velocity of the wall's material point at the contact (translation,
// oscillation, rotation). w may be null when spin is false.
CollisionResult collide_wall(const double *n, double m, double r, double *v, double *w,
                             const double *vwall, double en, double et, bool spin,
                             double friction = std::numeric_limits<double>::infinity(),
                             const Resistance &res = Resistance());

}    // namespace HardSphere

#endif
