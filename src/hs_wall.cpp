/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_wall.h"

#include "hs_collision.h"
#include "hs_root.h"
#include "hs_vec3.h"

#include <algorithm>
#include <cmath>

namespace HardSphere {

static constexpr int MAX_VIOLATIONS = 10;
static constexpr int MAX_RIM_STEPS = 400;    // steps of the near-axis rim search
static constexpr int MAX_CROSSINGS = 8;      // invalid roots passed in one search before a recheck

// component of y normal to the unit vector a
static void perp(const double *y, const double *a, double *out)
{
  const double c = dot3(y, a);
  for (int k = 0; k < 3; k++) out[k] = y[k] - c * a[k];
}

static double norm3(const double *a)
{
  return std::sqrt(dot3(a, a));
}

void Wall::init_tallies()
{
  const size_t ns = surfaces.size();
  hits_step.assign(ns, 0.0);
  hits_total.assign(ns, 0.0);
  impulse_step.assign(3 * ns, 0.0);
  impulse_total.assign(3 * ns, 0.0);
  active_.assign(ns, 1);
}

// Signed distance of the sphere surface from surface s (negative: overlapping the wall), for a
// sphere centre at y relative to the displaced surface point.
double Wall::gap_at(const WallSurface &w, const double *y, double radius) const
{
  const double z = dot3(w.n, y);
  if (w.kind == WallSurface::PLANE) return z - radius;
  double yp[3];
  perp(y, w.n, yp);
  const double r = norm3(yp);
  switch (w.kind) {
    case WallSurface::PLANE:
      return z - radius;
    case WallSurface::CYLINDER:
      return w.inside ? (w.radius - radius) - r : r - (w.radius + radius);
    case WallSurface::DISK:
      return (r >= w.rin && r <= w.radius) ? std::fabs(z) - radius : 1e300;
    case WallSurface::TUBE:
      return (z >= 0.0 && z <= w.length) ? std::fabs(r - w.radius) - radius : 1e300;
    case WallSurface::RIM:
      return std::sqrt(z * z + (r - w.radius) * (r - w.radius)) - radius;
  }
  return 1e300;
}

double Wall::gap(int s, const double *x, double radius, double t) const
{
  const WallSurface &w = surfaces[s];
  double d[3];
  displacement(t, d);
  const double y[3] = {x[0] - d[0] - w.p[0], x[1] - d[1] - w.p[1], x[2] - d[2] - w.p[2]};
  return gap_at(w, y, radius);
}

void Wall::begin_step(double, double)
{
  if (hits_step.size() != surfaces.size()) init_tallies();
  std::fill(hits_step.begin(), hits_step.end(), 0.0);
  std::fill(impulse_step.begin(), impulse_step.end(), 0.0);
}

void Wall::begin_drift(double t0, double T, const double *g)
{
  t0_ = t0;
  T_ = T;
  for (int k = 0; k < 3; k++) g_[k] = g[k];
  if (active_.size() != surfaces.size()) init_tallies();
  plane_constants();
  ref_t_ = -1e300;
}

void Wall::phase_reference(double t)
{
  ref_t_ = t;
  const double tm = t0_ + t - origin;
  ref_ok_ = motion.kind == WallMotion::OSCILLATE && tm >= 0.0 && motion.omega > 0.0;
  if (!ref_ok_) return;
  const double arg = motion.omega * tm + motion.phase;
  ref_s_ = std::sin(arg);
  ref_c_ = std::cos(arg);
}

void Wall::plane_constants()
{
  const bool osc = motion.kind == WallMotion::OSCILLATE;
  pc_.resize(surfaces.size());
  for (size_t s = 0; s < surfaces.size(); s++) {
    const WallSurface &w = surfaces[s];
    pc_[s].B = osc ? motion.amplitude * dot3(w.n, motion.axis) : 0.0;
    pc_[s].M = std::fabs(dot3(w.n, g_)) + motion.accel_bound(w.n);
    pc_[s].np = dot3(w.n, w.p);
  }
}

bool Wall::reachable(const double *lo, const double *hi, double reach)
{
  double d0[3];
  displacement(t0_, d0);
  double delta = 0.0;    // how far the wall moves in this drift, at most
  if (motion.kind == WallMotion::TRANSLATE)
    delta = motion.speed_bound() * T_;
  else if (motion.kind == WallMotion::OSCILLATE)
    delta = std::min(2.0 * std::fabs(motion.amplitude), motion.speed_bound() * T_);
  bool any = false;
  for (size_t s = 0; s < surfaces.size(); s++) {
    const WallSurface &w = surfaces[s];
    bool on = true;
    if (w.kind == WallSurface::PLANE) {
      double smin = 1e300;
      for (int c = 0; c < 8; c++) {
        const double y[3] = {((c & 1) ? hi[0] : lo[0]) - w.p[0] - d0[0],
                             ((c & 2) ? hi[1] : lo[1]) - w.p[1] - d0[1],
                             ((c & 4) ? hi[2] : lo[2]) - w.p[2] - d0[2]};
        smin = std::min(smin, dot3(w.n, y));
      }
      on = smin - reach - delta <= 0.0;
    } else if (w.kind == WallSurface::CYLINDER && w.inside) {
      double rmax = 0.0;
      for (int c = 0; c < 8; c++) {
        const double y[3] = {((c & 1) ? hi[0] : lo[0]) - w.p[0] - d0[0],
                             ((c & 2) ? hi[1] : lo[1]) - w.p[1] - d0[1],
                             ((c & 4) ? hi[2] : lo[2]) - w.p[2] - d0[2]};
        double yp[3];
        perp(y, w.n, yp);
        rmax = std::max(rmax, norm3(yp));
      }
      on = rmax + reach + delta >= w.radius;
    } else if (w.kind == WallSurface::CYLINDER) {
      double y[3], yp[3], h[3];
      for (int k = 0; k < 3; k++) {
        y[k] = 0.5 * (lo[k] + hi[k]) - w.p[k] - d0[k];
        h[k] = 0.5 * (hi[k] - lo[k]);
      }
      perp(y, w.n, yp);
      on = norm3(yp) - norm3(h) - reach - delta <= w.radius;
    } else {
      // finite surfaces: their bounding sphere against the box
      double c[3], bound = w.radius;
      for (int k = 0; k < 3; k++) c[k] = w.p[k] + d0[k];
      if (w.kind == WallSurface::TUBE) {
        for (int k = 0; k < 3; k++) c[k] += 0.5 * w.length * w.n[k];
        bound = std::sqrt(w.radius * w.radius + 0.25 * w.length * w.length);
      }
      double dist2 = 0.0;
      for (int k = 0; k < 3; k++) {
        const double e = std::max({lo[k] - c[k], 0.0, c[k] - hi[k]});
        dist2 += e * e;
      }
      on = std::sqrt(dist2) <= bound + reach + delta;
    }
    active_[s] = on ? 1 : 0;
    any = any || on;
  }
  return any;
}

// Planes at rest or oscillating (anywhere in their stroke) beyond the reach of a shell: such a
// sphere cannot touch them. Every other surface or motion: maybe.
bool Wall::may_reach(const double *c, double radius, double margin) const
{
  if (motion.kind == WallMotion::TRANSLATE) return true;
  const bool osc = motion.kind == WallMotion::OSCILLATE;
  const double reach = (radius + margin) * (1.0 + 1e-9);
  for (size_t s = 0; s < surfaces.size(); s++) {
    const WallSurface &w = surfaces[s];
    if (w.kind != WallSurface::PLANE) return true;
    if (!active_.empty() && !active_[s]) continue;
    const double B = osc ? std::fabs(motion.amplitude * dot3(w.n, motion.axis)) : 0.0;
    if (dot3(w.n, c) - dot3(w.n, w.p) - B - reach <= 0.0) return true;
  }
  return false;
}

bool Wall::polynomial(const WallSurface &s) const
{
  if (!motion.smooth_polynomial()) return false;
  if (s.kind == WallSurface::PLANE || s.kind == WallSurface::DISK) return true;
  if (s.kind == WallSurface::RIM) return false;
  double gp[3];
  perp(g_, s.n, gp);
  return dot3(gp, gp) == 0.0;
}

void Wall::relative(const WallSurface &s, double tau, double t, const double *x, const double *v,
                    double *y, double *u) const
{
  const double h = tau - t;
  const double tm = t0_ + tau - origin;
  if (tm != cache_t_) {
    motion.state(tm, cache_d_, cache_u_);
    cache_t_ = tm;
  }
  for (int k = 0; k < 3; k++) {
    y[k] = x[k] + v[k] * h + 0.5 * g_[k] * h * h - cache_d_[k] - s.p[k];
    u[k] = v[k] + g_[k] * h - cache_u_[k];
  }
}

int Wall::nbranches(const WallSurface &s) const
{
  return (s.kind == WallSurface::DISK || s.kind == WallSurface::TUBE) ? 2 : 1;
}

// Gap f and its rate f' of branch b. Cylinders and tubes use f = (rho^2 - r^2) / (2 rho) inside
// (rho = Rc - R) and (r^2 - rho^2) / (2 rho) outside (rho = Rc + R), rims
// f = (D^2 - R^2) / (2 R) with D the distance to the circle: near contact each is the distance
// to contact, and each is smooth where a contact can happen.
void Wall::eval(const WallSurface &s, int b, const double *y, const double *u, double radius,
                double &f, double &fp) const
{
  switch (s.kind) {
    case WallSurface::PLANE:
      f = dot3(s.n, y) - radius;
      fp = dot3(s.n, u);
      return;
    case WallSurface::DISK: {
      const double sg = b == 0 ? 1.0 : -1.0;
      f = sg * dot3(s.n, y) - radius;
      fp = sg * dot3(s.n, u);
      return;
    }
    case WallSurface::CYLINDER:
    case WallSurface::TUBE: {
      double yp[3], up[3];
      perp(y, s.n, yp);
      perp(u, s.n, up);
      const bool in = s.kind == WallSurface::CYLINDER ? s.inside : b == 0;
      if (in) {
        const double rho = s.radius - radius;
        f = (rho * rho - dot3(yp, yp)) / (2.0 * rho);
        fp = -dot3(yp, up) / rho;
      } else {
        const double rho = s.radius + radius;
        f = (dot3(yp, yp) - rho * rho) / (2.0 * rho);
        fp = dot3(yp, up) / rho;
      }
      return;
    }
    case WallSurface::RIM: {
      double yp[3], up[3];
      perp(y, s.n, yp);
      perp(u, s.n, up);
      const double r = norm3(yp), a = s.radius;
      f = (dot3(y, y) + a * a - 2.0 * a * r - radius * radius) / (2.0 * radius);
      fp = (dot3(y, u) - (r > 0.0 ? a * dot3(yp, up) / r : 0.0)) / radius;
      return;
    }
  }
}

// Whether a contact of branch b at relative position y is on the surface (the face of a disk
// within its annulus, the side of a tube within its length); with at_once, also whether a
// closed gap belongs to this branch (the sphere centre on that face's or side's side).
bool Wall::valid(const WallSurface &s, int b, const double *y, double radius, bool at_once) const
{
  if (s.kind == WallSurface::DISK) {
    double yp[3];
    perp(y, s.n, yp);
    const double r = norm3(yp), z = dot3(s.n, y);
    return r >= s.rin && r <= s.radius && (!at_once || (b == 0 ? z > 0.0 : z < 0.0));
  }
  if (s.kind == WallSurface::TUBE) {
    double yp[3];
    perp(y, s.n, yp);
    const double z = dot3(s.n, y);
    if (b == 0 && s.radius <= radius) return false;    // no room inside
    return z >= 0.0 && z <= s.length &&
        (!at_once || (b == 0 ? norm3(yp) < s.radius : norm3(yp) > s.radius));
  }
  return true;
}

// First valid contact of branch b in [a, end): the first closing zero of its gap where the
// contact lies on the surface. A zero off the surface (a sphere passing beside a disk or
// beyond the end of a tube) is stepped over: the search goes on after the gap opens again.
// (While the gap stays closed off the surface, the sphere cannot reach the surface without
// first touching a rim, which is a surface of its own.)
double Wall::search(const WallSurface &s, int b, double a, double end, double t, const double *x,
                    const double *v, double radius, bool &recheck) const
{
  const bool poly = polynomial(s);
  double y[3], u[3], f0, f1;
  relative(s, a, t, x, v, y, u);
  eval(s, b, y, u, radius, f0, f1);

  // the bound on |f''| for the bounded search
  double M = 0.0;
  const double L = end - a;
  if (!poly) {
    if (s.kind == WallSurface::PLANE || s.kind == WallSurface::DISK)
      M = std::fabs(dot3(s.n, g_)) + motion.accel_bound(s.n);
    else {
      double gp[3], yp[3], up[3];
      perp(g_, s.n, gp);
      perp(y, s.n, yp);
      perp(u, s.n, up);
      const double accp = norm3(gp) + motion.accel_bound_perp(s.n);
      const double Vp = norm3(up) + accp * L;
      if (s.kind == WallSurface::RIM) {
        // reach of the sphere in this piece; a rim out of reach costs nothing more
        const double acc = norm3(g_) + motion.accel_bound_perp(s.n) + motion.accel_bound(s.n);
        const double V = norm3(u) + acc * L;
        const double reach = V * L;
        const double r = norm3(yp), z = dot3(s.n, y);
        const double D = std::sqrt(z * z + (r - s.radius) * (r - s.radius));
        if (D - radius - reach > 0.0) return -1.0;
        const double rmin = r - reach;
        if (rmin <= 0.1 * s.radius) {
          // near the axis the distance to the rim is not smooth (only small holes can be
          // touched from there), but it changes no faster than the sphere moves
          return rim_near_axis(s, a, end, t, x, v, radius, V, recheck);
        }
        const double Y = norm3(y) + V * L;
        M = (V * V + Y * acc + s.radius * (Vp * Vp / rmin + accp)) / radius;
      } else {
        const double Y = norm3(yp) + Vp * L;
        const bool in = s.kind == WallSurface::CYLINDER ? s.inside : b == 0;
        M = (Vp * Vp + Y * accp) / (in ? s.radius - radius : s.radius + radius);
      }
    }
    // the gap cannot close on this piece when its lower bound stays positive
    if (f0 + std::min(0.0, f1) * L - 0.5 * M * L * L > 0.0) return -1.0;
  }
  double f2 = 0.0;
  if (poly) {
    if (s.kind == WallSurface::PLANE)
      f2 = dot3(s.n, g_);
    else if (s.kind == WallSurface::DISK)
      f2 = (b == 0 ? 1.0 : -1.0) * dot3(s.n, g_);
    else {
      double up[3];
      perp(u, s.n, up);
      const bool in = s.kind == WallSurface::CYLINDER ? s.inside : b == 0;
      f2 = in ? -dot3(up, up) / (s.radius - radius) : dot3(up, up) / (s.radius + radius);
    }
  }
  auto fd = [&](double tau, double &f, double &fp) {
    double yy[3], uu[3];
    relative(s, tau, t, x, v, yy, uu);
    eval(s, b, yy, uu, radius, f, fp);
  };
  auto fneg = [&](double tau, double &f, double &fp) {
    fd(tau, f, fp);
    f = -f;
    fp = -fp;
  };
  const double tol = this->tol * radius;

  bool first = true;
  for (int k = 0; k < MAX_CROSSINGS; k++) {
    // a closed gap: a contact at once if it closes further on the surface; else wait until
    // it opens (after an invalid zero, always)
    if (f0 <= 0.0 || !first) {
      if (first && f1 < 0.0) {
        relative(s, a, t, x, v, y, u);
        if (valid(s, b, y, radius, true)) return a;
      }
      double up;
      if (poly)
        up = quadratic_contact(-std::min(f0, 0.0), -f1, -f2, end - a);
      else {
        const RootSearch r = bounded_contact(fneg, a, end, M, tol);
        if (r.recheck) {
          recheck = true;
          return r.t;
        }
        up = r.t < 0.0 ? -1.0 : r.t - a;
      }
      if (up < 0.0) {
        // closed and not opening in the window (a sphere placed exactly touching a floor and at
        // rest under gravity, or one a round-off behind it and rising too slowly to clear it):
        // in contact again as soon as the gap starts to close, when its rate f1 + f2 h turns
        // negative; left alone it would sink through the surface
        if (poly && first && f2 < 0.0) {
          const double h = std::max(f1, 0.0) / -f2;
          if (a + h < end) {
            relative(s, a + h, t, x, v, y, u);
            if (valid(s, b, y, radius, true)) return a + h;
          }
        }
        return -1.0;
      }
      // step just past the opening so that the closing search starts on the open side
      a += up;
      fd(a, f0, f1);
      if (f1 < 0.0) f1 = 0.0;
      f0 = std::max(f0, 0.0);
    }
    first = false;
    // the next closing zero
    double tc;
    if (poly) {
      const double dtc = quadratic_contact(f0, f1, f2, end - a);
      tc = dtc < 0.0 ? -1.0 : a + dtc;
    } else {
      const RootSearch r = bounded_contact(fd, a, end, M, tol);
      if (r.recheck) {
        recheck = true;
        return r.t;
      }
      tc = r.t;
    }
    if (tc < 0.0) return -1.0;
    relative(s, tc, t, x, v, y, u);
    if (valid(s, b, y, radius, false)) return tc;
    a = tc;
    fd(a, f0, f1);
  }
  recheck = true;    // many invalid zeros in a row: look again from here
  return a;
}

// First contact in [a, end) with a plane that oscillates (the shaken plates of a vibrated bed:
// searched after nearly every event of the spheres on them; predict() calls it in place of
// contact() for such planes). Only the component along the normal matters: f = z + v_n h + g_n h^2 / 2 - B sin(omega t + phase) - R with B the amplitude
// along the normal, searched as in search() (a plane has one branch and every zero is on it).
double Wall::oscillating_plane(const WallSurface &s, double a, double end, double t,
                               const double *x, const double *v, double radius, double sn0,
                               double cs0, bool &recheck) const
{
  const double z = dot3(s.n, x) - dot3(s.n, s.p), vz = dot3(s.n, v), gz = dot3(s.n, g_);
  const double B = motion.amplitude * dot3(s.n, motion.axis), om = motion.omega;
  const double shift = t0_ - origin;
  auto fd = [&](double tau, double &f, double &fp) {
    const double h = tau - t;
    double sn = sn0, cs = cs0;    // the plane's phase at t, given
    if (tau != t) plane_phase(tau + shift, sn, cs);
    f = z + vz * h + 0.5 * gz * h * h - B * sn - radius;
    fp = vz + gz * h - B * cs;
  };
  const double M = std::fabs(gz) + std::fabs(B) * om * om;    // bounds |f''|
  const double tol = this->tol * radius;
  double f0, f1;
  fd(a, f0, f1);
  const double L = end - a;
  if (f0 + std::min(0.0, f1) * L - 0.5 * M * L * L > 0.0) return -1.0;    // out of reach
  if (f0 <= 0.0) {
    if (f1 < 0.0) return a;    // closed and closing: at once
    // closed and opening: the next contact comes after it opens
    auto fneg = [&](double tau, double &f, double &fp) {
      fd(tau, f, fp);
      f = -f;
      fp = -fp;
    };
    const RootSearch r = bounded_contact(fneg, a, end, M, tol);
    if (r.recheck) {
      recheck = true;
      return r.t;
    }
    if (r.t < 0.0) {
      // closed and not opening in the window: the gap's rate cannot turn negative before
      // f1 / M; a contact then (grazing: the sphere leaves at the separation speed), so that
      // the sphere does not sink through the plane while it is not looked at
      const double h = f1 > 0.0 ? f1 / M : 0.0;
      return a + h < end ? a + h : -1.0;
    }
    a = r.t;
  }
  const RootSearch r = bounded_contact(fd, a, end, M, tol);
  if (r.recheck) recheck = true;
  return r.t;
}

// First contact with a rim in [a, end) for a sphere near its axis, by conservative advancement
// on the distance itself: the gap D - R shrinks no faster than V, a bound on the sphere's speed
// relative to the rim over the interval, so a step of gap / V never passes a contact.
double Wall::rim_near_axis(const WallSurface &s, double a, double end, double t, const double *x,
                           const double *v, double radius, double V, bool &recheck) const
{
  const double tol = this->tol * radius;
  double tau = a;
  for (int it = 0; it < MAX_RIM_STEPS; it++) {
    double y[3], u[3], f, fp;
    relative(s, tau, t, x, v, y, u);
    eval(s, 0, y, u, radius, f, fp);
    const double gap = gap_at(s, y, radius);
    if (gap <= tol && fp < 0.0) return tau;
    if (!(V > 0.0)) return -1.0;    // nothing moves
    tau += std::max(gap, tol) / V;
    if (tau >= end) return -1.0;
  }
  recheck = true;    // no contact before tau: look again from there
  return tau;
}

double Wall::contact(const WallSurface &s, double t, double tend, const double *x, const double *v,
                     double radius, bool &recheck) const
{
  recheck = false;
  double best = -1.0;
  bool best_recheck = false;
  for (int b = 0; b < nbranches(s); b++) {
    double start = t;
    while (start < tend) {
      // pieces between the kinks of the motion (a translation that stops)
      const double k = motion.kink(t0_ + start - origin, t0_ + tend - origin);
      double end = std::min(tend, k + origin - t0_);
      if (!(end > start)) {
        // the kink lies at start within round-off (the conversion between the motion's clock
        // and the step's): the piece after it starts here. Without this the loop would not
        // advance and a translation that stops within the step would hang the run.
        end = std::min(tend, motion.kink(k, t0_ + tend - origin) + origin - t0_);
        if (!(end > start)) end = tend;
      }
      bool rc = false;
      const double tc = search(s, b, start, end, t, x, v, radius, rc);
      if (tc >= 0.0) {
        if (best < 0.0 || tc < best) {
          best = tc;
          best_recheck = rc;
        }
        break;
      }
      start = end;
    }
  }
  recheck = best_recheck;
  return best;
}

void Wall::note_violation(int i, int s, double depth, const double *x)
{
  nviolations++;
  for (auto &v : violations)
    if (v.i == i) {
      v.depth = std::max(v.depth, depth);
      return;
    }
  if (static_cast<int>(violations.size()) < MAX_VIOLATIONS)
    violations.push_back({i, s, depth, {x[0], x[1], x[2]}});
}

double Wall::predict(int i, double t, double tend, const double *x, const double *v, double radius,
                     int &which)
{
  clear_ = -1.0;
  if (mask && !((*mask)[i] & groupbit)) return -1.0;
  double best = -1.0;
  const double L = tend - t;
  // how long the planes ruled out stay out of reach: the lower bound g + min(f', 0) h - M h^2 / 2
  // of the gap stays above twice the contact tolerance until h (each searched surface: tend);
  // the bounds are kept and their roots taken only when the answer needs them
  const double ctol = 2.0 * this->tol * radius;
  auto bound_until = [&](const Bound &b) {    // t if the bound is not open
    const double m = std::min(b.f, 0.0), e = b.g - ctol;
    if (!(e > 0.0)) return t;
    if (b.M > 0.0) return t + 2.0 * e / (-m + std::sqrt(m * m + 2.0 * b.M * e));
    return m < 0.0 ? t + e / (-m) : 1e300;
  };
  Bound cut[MAX_BOUNDS], later[MAX_BOUNDS];    // planes out of reach; planes left for later
  int ncut = 0, nlater = 0;
  bool searched = false;    // some surface searched over the window (clear only until tend)
  double clear = 1e300, dclear = 1e300;    // (bounds beyond MAX_BOUNDS, taken at once)
  auto ruled_out = [&](double g, double f, double M) {
    if (ncut < MAX_BOUNDS)
      cut[ncut++] = {g, f, M};
    else
      clear = std::min(clear, bound_until({g, f, M}));
  };
  // planes at rest or oscillating: only the normal component, the plane's phase once
  const bool still = motion.kind == WallMotion::STATIC, osc = motion.kind == WallMotion::OSCILLATE;
  double sn0 = 0.0, cs0 = 0.0;
  bool phase0 = false;
  if (pc_.size() != surfaces.size()) plane_constants();
  // an oscillating plane's phase at t from the reference, within slack (Taylor remainders of
  // sine and cosine over d radians, plus the round-off of the phases' large arguments)
  double ps = 0.0, pcs = 0.0, slack = -1.0;
  if (osc) {
    if (!(t >= ref_t_ && motion.omega * (t - ref_t_) <= REF_SPAN)) phase_reference(t);
    if (ref_ok_) {
      const double d = motion.omega * (t - ref_t_);
      ps = ref_s_ + d * ref_c_;
      pcs = ref_c_ - d * ref_s_;
      slack = 0.5 * d * d + 1e-9;
    }
  }
  for (size_t s = 0; s < surfaces.size(); s++) {
    if (!active_[s]) continue;
    if (nskip > 0 && skipped(static_cast<int>(s))) continue;    // held by the contact solve
    const WallSurface &w = surfaces[s];
    if (w.kind == WallSurface::PLANE && (still || osc)) {
      // out of reach until tend: the gap's lower bound f + min(f', 0) L - M L^2 / 2 stays
      // positive (M bounds |f''|); first with the plane anywhere in its stroke (|B|), which
      // needs no sine
      const double B = pc_[s].B, M = pc_[s].M;
      const double z = dot3(w.n, x) - pc_[s].np - radius, vz = dot3(w.n, v);
      const double glo = z - std::fabs(B), flo = vz - std::fabs(B) * motion.omega;
      if (osc && glo > 0.0 && glo + std::min(flo, 0.0) * L - 0.5 * M * L * L > 0.0) {
        ruled_out(glo, flo, M);
        continue;
      }
      // then with the plane where the reference puts it: lower bounds of the gap and of its
      // rate, so that passing this test implies passing the exact one below (same decisions,
      // same bits), without its sine
      if (slack >= 0.0) {
        const double ab = std::fabs(B), om = motion.omega;
        const double gl = z - B * ps - ab * slack, fl = vz - B * om * pcs - ab * om * slack;
        if (gl > 0.0 && gl + std::min(fl, 0.0) * L - 0.5 * M * L * L > 0.0) {
          ruled_out(gl, fl, M);
          continue;
        }
        // in reach, but not before the sphere's next event (the bound, falling for h > 0,
        // still open there): searched later, if at all
        const double e = gl - ctol, hd = defer - t;
        if (e > 0.0 && (hd <= 0.0 || e + std::min(fl, 0.0) * hd - 0.5 * M * hd * hd > 0.0)) {
          if (nlater < MAX_BOUNDS)
            later[nlater++] = {gl, fl, M};
          else
            dclear = std::min(dclear, bound_until({gl, fl, M}));
          continue;
        }
      }
      if (osc && !phase0) {
        plane_phase(t0_ + t - origin, sn0, cs0);
        phase0 = true;
      }
      const double gp = z - B * sn0;
      const double fp = vz - B * cs0;
      if (gp < -behind_tol * radius) note_violation(i, static_cast<int>(s), -gp, x);
      if (gp > 0.0 && gp + std::min(fp, 0.0) * L - 0.5 * M * L * L > 0.0) {
        ruled_out(gp, fp, M);
        continue;
      }
      searched = true;
      bool recheck = false;
      const double tc = osc ? oscillating_plane(w, t, tend, t, x, v, radius, sn0, cs0, recheck)
                            : contact(w, t, tend, x, v, radius, recheck);
      if (tc >= 0.0 && (best < 0.0 || tc < best)) {
        best = tc;
        which = recheck ? RECHECK : static_cast<int>(s);
      }
      continue;
    }
    searched = true;    // (other surfaces: the window only)
    double y[3], u[3];
    relative(w, t, t, x, v, y, u);    // the wall state is cached for contact()
    const double gp = gap_at(w, y, radius);
    if (gp < -behind_tol * radius) note_violation(i, static_cast<int>(s), -gp, x);
    if (w.kind == WallSurface::PLANE && gp > 0.0) {
      // a plane out of reach until tend costs nothing more: the gap's lower bound
      // f + min(f', 0) L - M L^2 / 2 stays positive (M bounds |f''|)
      const double fp = dot3(w.n, u);
      const double M = std::fabs(dot3(w.n, g_)) + motion.accel_bound(w.n);
      if (gp + std::min(fp, 0.0) * L - 0.5 * M * L * L > 0.0) continue;
    }
    bool recheck;
    const double tc = contact(surfaces[s], t, tend, x, v, radius, recheck);
    if (tc >= 0.0 && (best < 0.0 || tc < best)) {
      best = tc;
      which = recheck ? RECHECK : static_cast<int>(s);
    }
  }
  if (nlater > 0 || dclear < 1e300) {
    // some plane left for later (its bound open past t): a contact found before it can be
    // reached stands; otherwise the sphere is asked again when that plane could first be
    // reached
    for (int k = 0; k < nlater; k++) dclear = std::min(dclear, bound_until(later[k]));
    if (dclear >= tend)
      clear = std::min(clear, dclear);
    else if (!(best >= 0.0 && best < dclear)) {
      which = RECHECK;
      return dclear;
    }
  }
  if (best < 0.0) {
    // (a sphere whose next event comes within the window will rarely see its re-check: the
    // roots are not worth taking then)
    if (searched || defer < tend)
      clear = tend;
    else
      for (int k = 0; k < ncut; k++) clear = std::min(clear, bound_until(cut[k]));
    clear_ = std::max(clear, tend);
  }
  return best;
}

SourceResult Wall::resolve(int, double t, int which, const double *x, double *v, double *w,
                           double mass, double radius, const SourceContact &c)
{
  SourceResult out;
  const WallSurface &s = surfaces[which];
  const double tabs = t0_ + t;
  double d[3], ud[3];
  displacement(tabs, d);
  velocity(tabs, ud);
  // nc: unit vector from the sphere centre to the contact point
  double nc[3];
  const double y[3] = {x[0] - d[0] - s.p[0], x[1] - d[1] - s.p[1], x[2] - d[2] - s.p[2]};
  double yp[3];
  perp(y, s.n, yp);
  const double r = norm3(yp), z = dot3(s.n, y);
  switch (s.kind) {
    case WallSurface::PLANE:
      for (int k = 0; k < 3; k++) nc[k] = -s.n[k];
      break;
    case WallSurface::DISK:
      for (int k = 0; k < 3; k++) nc[k] = z > 0.0 ? -s.n[k] : s.n[k];
      break;
    case WallSurface::CYLINDER:
    case WallSurface::TUBE: {
      if (r == 0.0) return out;
      const bool in = s.kind == WallSurface::CYLINDER ? s.inside : r < s.radius;
      for (int k = 0; k < 3; k++) nc[k] = (in ? 1.0 : -1.0) * yp[k] / r;
      break;
    }
    case WallSurface::RIM: {
      // towards the nearest point of the circle
      double q[3];
      for (int k = 0; k < 3; k++) q[k] = (r > 0.0 ? s.radius * yp[k] / r : 0.0) - y[k];
      const double len = norm3(q);
      if (len == 0.0) return out;
      for (int k = 0; k < 3; k++) nc[k] = q[k] / len;
      break;
    }
  }
  double vwall[3] = {ud[0], ud[1], ud[2]};
  if (s.spin != 0.0) {
    // material velocity of the spinning surface at the contact point q = x + R nc
    const double q[3] = {x[0] + radius * nc[0] - d[0] - s.p[0],
                         x[1] + radius * nc[1] - d[1] - s.p[1],
                         x[2] + radius * nc[2] - d[2] - s.p[2]};
    double wq[3];
    cross3(s.n, q, wq);
    axpy3(s.spin, wq, vwall);
  }
  const double u[3] = {v[0] - vwall[0], v[1] - vwall[1], v[2] - vwall[2]};
  const double un = dot3(u, nc);

  // rest guard: the acceleration that can press the sphere onto the wall
  double press = std::max(0.0, dot3(g_, nc)) + motion.accel_bound(nc);
  if ((s.kind == WallSurface::CYLINDER && s.inside) ||
      (s.kind == WallSurface::TUBE && r < s.radius)) {
    // sliding along the inside of a cylinder presses a sphere onto it: v_t^2 / (Rc - R)
    double up[3];
    perp(u, s.n, up);
    const double un_p = dot3(up, nc);
    press += (dot3(up, up) - un_p * un_p) / (s.radius - radius);
  }
  // (at least MIN_HOP radii, the checks' own tolerance, even with rest 0: a sphere at rest on a
  // floor would otherwise meet it again at the same instant without end, or in ever shorter hops)
  const double vrest = std::sqrt(2.0 * press * std::max(rest, MIN_HOP) * radius);
  // no contact leaves the sphere separating slower than this (which also guarantees that a
  // grazing contact, whose normal speed round-off may show as zero, is not found again at once)
  const double vsep = std::max(vrest, 1e-10 * std::sqrt(dot3(u, u)));

  if (un <= 0.0) {
    // grazing: the gap closed while the normal speed is zero to round-off
    const double push = vsep + un;
    if (push > 0.0) {
      const double k0 = dot3(v, v);
      axpy3(-push, nc, v);
      out.dissipated = 0.5 * mass * (k0 - dot3(v, v));
      if (c.tally) {
        hits_step[which] += 1.0;
        hits_total[which] += 1.0;
        for (int k = 0; k < 3; k++) {
          impulse_step[3 * which + k] += mass * push * nc[k];
          impulse_total[3 * which + k] += mass * push * nc[k];
        }
      }
    }
    return out;
  }

  double e_n = en, e_t = et;
  if (c.capped) {
    e_n = e_t = 1.0;
    out.guard = 3;
  } else if (e_n != 1.0) {
    if (un < std::max(c.vmin, vrest)) {
      e_n = 1.0;
      if (un < c.vmin) out.guard = 1;
    } else if (c.tc_recent) {
      e_n = 1.0;
      out.guard = 2;
    }
  }
  if (e_n * un < vsep) e_n = vsep / un;    // may exceed 1: lifts a slow sphere to vsep
  const bool spin = c.spin && e_t != 1.0;
  Resistance rs;    // (the coefficients times the sphere's radius; the surface's own spin)
  const double wwall[3] = {s.spin * s.n[0], s.spin * s.n[1], s.spin * s.n[2]};
  if (spin) {
    rs.roll = roll * radius;
    rs.twist = twist * radius;
    rs.wwall = wwall;
  }
  const CollisionResult res =
      collide_wall(nc, mass, radius, v, spin ? w : nullptr, vwall, e_n, e_t, spin, mu, rs);
  out.dissipated = res.dissipated;
  if (!c.tally) return out;
  hits_step[which] += 1.0;
  hits_total[which] += 1.0;
  for (int k = 0; k < 3; k++) {
    impulse_step[3 * which + k] -= res.impulse[k];
    impulse_total[3 * which + k] -= res.impulse[k];
  }
  return out;
}

// Enduring contacts: planes (still, translating or oscillating: the gap at the step end is the
// start gap plus the normal displacement relative to the plane's mean velocity, exactly) and
// still cylinders (whose curvature the linear gap ignores: a sphere sliding a distance s along
// the inside of one overlaps it by at most about s^2 / (2 (Rc - R)) at the step end, which the
// next step's solve removes).
int Wall::contact_points(int i, double t, double T, const double *x, double radius, double tol,
                         SourcePoint *out, int maxout)
{
  if (mask && !((*mask)[i] & groupbit)) return 0;
  int np = 0;
  double d0[3], d1[3];
  displacement(t, d0);
  displacement(t + T, d1);
  for (size_t s = 0; s < surfaces.size() && np < maxout; s++) {
    if (!active_[s]) continue;
    const WallSurface &w = surfaces[s];
    const bool plane = w.kind == WallSurface::PLANE;
    const bool cyl = w.kind == WallSurface::CYLINDER && motion.kind == WallMotion::STATIC;
    if (!plane && !cyl) continue;
    const double y[3] = {x[0] - d0[0] - w.p[0], x[1] - d0[1] - w.p[1], x[2] - d0[2] - w.p[2]};
    const double gp = gap_at(w, y, radius);
    if (!(gp <= tol)) continue;
    SourcePoint &p = out[np];
    p.which = static_cast<int>(s);
    p.gap = gp;
    if (plane) {
      for (int k = 0; k < 3; k++) p.n[k] = -w.n[k];
    } else {
      double yp[3];
      perp(y, w.n, yp);
      const double r = norm3(yp);
      if (!(r > 0.0)) continue;
      for (int k = 0; k < 3; k++) p.n[k] = (w.inside ? 1.0 : -1.0) * yp[k] / r;
      if (w.inside && w.radius > radius) {    // (the centre's path: a circle of radius Rc - R)
        p.kappa = 1.0 / (w.radius - radius);
        copy3(w.n, p.axis);
      }
    }
    for (int k = 0; k < 3; k++) p.vwall[k] = (d1[k] - d0[k]) / T;
    if (w.spin != 0.0) {
      // the surface's material velocity about its normal or axis at the contact point
      const double q[3] = {y[0] + radius * p.n[0], y[1] + radius * p.n[1], y[2] + radius * p.n[2]};
      double wq[3];
      cross3(w.n, q, wq);
      axpy3(w.spin, wq, p.vwall);
    }
    p.mu = mu;
    p.rough = et != 1.0;
    p.en = en;
    p.roll = roll;
    p.twist = twist;
    for (int k = 0; k < 3; k++) p.wwall[k] = w.spin * w.n[k];
    np++;
  }
  return np;
}

bool Wall::capturable(int which) const
{
  return which >= 0 && which < static_cast<int>(surfaces.size()) &&
      surfaces[which].kind == WallSurface::PLANE && motion.kind != WallMotion::OSCILLATE;
}

void Wall::contact_impulse(int which, const double *J)
{
  if (which < 0 || which >= static_cast<int>(surfaces.size())) return;
  if (impulse_step.size() != 3 * surfaces.size()) init_tallies();
  for (int k = 0; k < 3; k++) {
    impulse_step[3 * which + k] += J[k];
    impulse_total[3 * which + k] += J[k];
  }
}

double Wall::penetration(int i, const double *x, double radius, double t)
{
  if (mask && !((*mask)[i] & groupbit)) return 0.0;
  double depth = 0.0;
  for (size_t s = 0; s < surfaces.size(); s++)
    depth = std::max(depth, -gap(static_cast<int>(s), x, radius, t));
  return depth;
}

bool Wall::still_after(double t) const
{
  for (const WallSurface &s : surfaces)
    if (s.spin != 0.0) return false;
  switch (motion.kind) {
    case WallMotion::STATIC:
      return true;
    case WallMotion::TRANSLATE:
      return (motion.vel[0] == 0.0 && motion.vel[1] == 0.0 && motion.vel[2] == 0.0) ||
          t - origin >= motion.tstop;
    case WallMotion::OSCILLATE:
      return motion.amplitude == 0.0 || motion.omega == 0.0;
  }
  return false;
}

}    // namespace HardSphere
