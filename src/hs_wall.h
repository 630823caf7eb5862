/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Hard walls as event sources of the collision engine (LAMMPS-free).
//
// A Wall is a set of surfaces (infinite planes and cylinders; disks, tubes and their rims) that
// share one rigid motion
// (WallMotion) and one pair of restitution coefficients; each surface may also spin about its
// normal (plane) or axis (cylinder), which moves its material points tangentially.
//
// Contact times are exact: the sphere's lab trajectory within a drift is ballistic,
// x + v t + g t^2 / 2, and the wall's displacement is evaluated exactly. Where the gap is a
// quadratic in time (a plane at rest or translating; a cylinder when g has no component
// normal to its axis) it is solved in closed form, piece by piece between the kinks of the
// motion (a translation that stops); otherwise (oscillation; a cylinder under transverse
// gravity) a bounded conservative-advancement search (hs_root.h) finds the first root without
// ever stepping over one.
//
// Guards: approach speeds below max(vmin, v_rest) are elastic, and no contact leaves a sphere
// slower than v_rest relative to the wall, with v_rest = sqrt(2 a h) where a bounds the
// acceleration pressing the sphere onto the wall (gravity plus the wall's own acceleration)
// and h = rest * R. A sphere resting on a floor therefore hops at most about h high and
// 2 v_rest / a apart in time instead of undergoing inelastic collapse (an infinite number of
// ever smaller bounces). With no acceleration towards the wall, v_rest = 0.

#ifndef HS_WALL_H
#define HS_WALL_H

#include "hs_event_engine.h"
#include "hs_wall_motion.h"

#include <cmath>
#include <limits>
#include <vector>

namespace HardSphere {

struct WallSurface {
  // PLANE: infinite, spheres on the +n side. CYLINDER: infinite, spheres inside or outside.
  // DISK: finite plane (annulus rin..radius about p), both faces. TUBE: finite open cylinder
  // (axis from p along n, length 'length'), both sides. RIM: a circle of radius 'radius' about
  // p in the plane normal to n (the edges of disks and tubes).
  enum Kind { PLANE, CYLINDER, DISK, TUBE, RIM };
  Kind kind = PLANE;
  double p[3] = {0.0, 0.0, 0.0};    // a point of the plane / the axis; centre of disk and rim
  double n[3] = {0.0, 0.0, 1.0};    // plane or disk normal, cylinder, tube or rim axis (unit)
  double radius = 0.0;              // cylinder, tube or rim radius; outer radius of a disk
  double rin = 0.0;                 // inner radius of a disk (its hole)
  double length = 0.0;              // tube length
  bool inside = true;               // CYLINDER: spheres inside (else outside)
  double spin = 0.0;                // angular velocity about n through p (right-handed)
};

class Wall : public EventSource {
 public:
  std::vector<WallSurface> surfaces;
  WallMotion motion;
  double origin = 0.0;    // absolute time at which the motion starts
  double en = 1.0, et = 1.0;
  double mu = std::numeric_limits<double>::infinity();    // Coulomb friction (none: no cap)
  double roll = 0.0, twist = 0.0;    // rolling and twisting resistance (enduring contacts)
  double rest = 1e-4;                // rest-height guard h / R
  double tol = 1e-12;                // contact tolerance of the bounded search, in sphere radii
  double behind_tol = 1e-9;    // a sphere more than this (in radii) behind a surface is reported
  static constexpr double MIN_HOP = 1e-9;    // rest guard height at least this (in radii)
  const std::vector<int> *mask = nullptr;    // only spheres with (mask[i] & groupbit) collide
  int groupbit = -1;

  // tallies: per surface, of the current step and in total (impulse = momentum given to the wall)
  std::vector<double> hits_step, hits_total, impulse_step, impulse_total;
  struct Violation {
    int i, surface;
    double depth, x[3];
  };
  std::vector<Violation> violations;    // spheres found behind a surface (first few)
  long long nviolations = 0;

  void init_tallies();
  // Wall displacement and velocity at absolute time t.
  void displacement(double t, double *d) const { motion.displacement(t - origin, d); }
  void velocity(double t, double *u) const { motion.velocity(t - origin, u); }
  // Signed distance of a sphere surface from surface s (negative: behind / inside the wall).
  double gap(int s, const double *x, double radius, double t) const;

  void begin_step(double t0, double dt) override;
  void begin_drift(double t0, double T, const double *g) override;
  bool reachable(const double *lo, const double *hi, double reach) override;
  double predict(int i, double t, double tend, const double *x, const double *v, double radius,
                 int &which) override;
  SourceResult resolve(int i, double t, int which, const double *x, double *v, double *w,
                       double mass, double radius, const SourceContact &c) override;
  double penetration(int i, const double *x, double radius, double t) override;
  bool may_reach(const double *c, double radius, double margin) const override;
  double clear_until() const override { return clear_; }
  bool rough() const override { return et != 1.0; }
  int contact_points(int i, double t, double T, const double *x, double radius, double tol,
                     SourcePoint *out, int maxout) override;
  bool capturable(int which) const override;
  void contact_impulse(int which, const double *J) override;
  bool still_after(double t) const override;
  double friction() const override { return mu; }
  double accel_bound() const override
  {
    return motion.kind == WallMotion::OSCILLATE
        ? std::fabs(motion.amplitude) * motion.omega * motion.omega
        : 0.0;
  }

 private:
  double t0_ = 0.0, T_ = 0.0, g_[3] = {0.0, 0.0, 0.0};
  std::vector<char> active_;
  // per surface, for the planes' fast path: the amplitude along the normal, a bound of the
  // gap's second derivative and n.p (set in begin_drift, where g is known)
  struct PlaneConst {
    double B, M, np;
  };
  std::vector<PlaneConst> pc_;
  void plane_constants();
  // an oscillating wall's phase at a recent drift time ref_t_ (sine and cosine): predictions
  // soon after it bound the plane's position and speed without a sine of their own
  static constexpr double REF_SPAN = 0.05;    // radians of phase a reference serves
  double ref_t_ = -1e300, ref_s_ = 0.0, ref_c_ = 0.0;
  double clear_ = -1.0;    // the last predict()'s clear time (clear_until)
  // predict(): a plane's gap bound g + min(f, 0) h - M h^2 / 2 from time t
  struct Bound {
    double g, f, M;
  };
  static constexpr int MAX_BOUNDS = 8;
  bool ref_ok_ = false;
  void phase_reference(double t);
  // the wall state at the last motion time asked for (predictions of one sphere share it)
  mutable double cache_t_ = -1e300, cache_d_[3] = {0, 0, 0}, cache_u_[3] = {0, 0, 0};

  // sphere relative to surface s at drift time tau, for lab x, v given at drift time t
  void relative(const WallSurface &s, double tau, double t, const double *x, const double *v,
                double *y, double *u) const;
  // a surface has one or two branches (the two faces of a disk, the two sides of a tube)
  int nbranches(const WallSurface &s) const;
  void eval(const WallSurface &s, int b, const double *y, const double *u, double radius, double &f,
            double &fp) const;
  bool valid(const WallSurface &s, int b, const double *y, double radius, bool at_once) const;
  bool polynomial(const WallSurface &s) const;
  double gap_at(const WallSurface &s, const double *y, double radius) const;
  double contact(const WallSurface &s, double t, double tend, const double *x, const double *v,
                 double radius, bool &recheck) const;
  double search(const WallSurface &s, int b, double a, double end, double t, const double *x,
                const double *v, double radius, bool &recheck) const;
  double oscillating_plane(const WallSurface &s, double a, double end, double t, const double *x,
                           const double *v, double radius, double sn0, double cs0,
                           bool &recheck) const;
  // an oscillating wall's sin(omega tm + phase) and omega cos(...) at motion time tm (before the
  // motion starts: its start, at rest), as WallMotion::state has them
  void plane_phase(double tm, double &sn, double &cs) const
  {
    const double arg = motion.omega * (tm < 0.0 ? 0.0 : tm) + motion.phase;
    sn = std::sin(arg);
    cs = tm < 0.0 ? 0.0 : motion.omega * std::cos(arg);
  }
  double rim_near_axis(const WallSurface &s, double a, double end, double t, const double *x,
                       const double *v, double radius, double V, bool &recheck) const;
  void note_violation(int i, int s, double depth, const double *x);
};

}    // namespace HardSphere

#endif
