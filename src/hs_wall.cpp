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

// component of a normal to the unit vector a
static void perp(const double *y, const double *a, double *out)
{
  const double c = dot3(y, a);
  for (int k = 0; k < 3; k++) out[k] = y[k] - c * a[k];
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

double Wall::gap(int s, const double *x, double radius, double t) const
{
  const WallSurface &w = surfaces[s];
  double d[3];
  displacement(t, d);
  const double y[3] = {x[0] - d[0] - w.p[0], x[1] - d[1] - w.p[1], x[2] - d[2] - w.p[2]};
  if (w.kind == WallSurface::PLANE) return dot3(w.n, y) - radius;
  double yp[3];
  perp(y, w.n, yp);
  const double r = std::sqrt(dot3(yp, yp));
  return w.inside ? (w.radius - radius) - r : r - (w.radius + radius);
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
    } else if (w.inside) {
      double rmax = 0.0;
      for (int c = 0; c < 8; c++) {
        const double y[3] = {((c & 1) ? hi[0] : lo[0]) - w.p[0] - d0[0],
                             ((c & 2) ? hi[1] : lo[1]) - w.p[1] - d0[1],
                             ((c & 4) ? hi[2] : lo[2]) - w.p[2] - d0[2]};
        double yp[3];
        perp(y, w.n, yp);
        rmax = std::max(rmax, std::sqrt(dot3(yp, yp)));
      }
      on = rmax + reach + delta >= w.radius;
    } else {
      double y[3], yp[3], h[3];
      for (int k = 0; k < 3; k++) {
        y[k] = 0.5 * (lo[k] + hi[k]) - w.p[k] - d0[k];
        h[k] = 0.5 * (hi[k] - lo[k]);
      }
      perp(y, w.n, yp);
      on = std::sqrt(dot3(yp, yp)) - std::sqrt(dot3(h, h)) - reach - delta <= w.radius;
    }
    active_[s] = on ? 1 : 0;
    any = any || on;
  }
  return any;
}

bool Wall::polynomial(const WallSurface &s) const
{
  if (!motion.smooth_polynomial()) return false;
  if (s.kind == WallSurface::PLANE) return true;
  double gp[3];
  perp(g_, s.n, gp);
  return dot3(gp, gp) == 0.0;
}

// Gap f and its rate f' at drift time tau for a sphere with lab x, v at drift time t. For a
// cylinder f = (rho^2 - r^2) / (2 rho) inside (rho = Rc - R) and (r^2 - rho^2) / (2 rho)
// outside (rho = Rc + R): the distance to contact near the wall, smooth everywhere.
void Wall::gap_rate(const WallSurface &s, double tau, double t, const double *x, const double *v,
                    double radius, double &f, double &fp) const
{
  const double h = tau - t;
  const double tm = t0_ + tau - origin;
  if (tm != cache_t_) {
    motion.state(tm, cache_d_, cache_u_);
    cache_t_ = tm;
  }
  const double *d = cache_d_, *ud = cache_u_;
  double y[3], u[3];
  for (int k = 0; k < 3; k++) {
    y[k] = x[k] + v[k] * h + 0.5 * g_[k] * h * h - d[k] - s.p[k];
    u[k] = v[k] + g_[k] * h - ud[k];
  }
  if (s.kind == WallSurface::PLANE) {
    f = dot3(s.n, y) - radius;
    fp = dot3(s.n, u);
    return;
  }
  double yp[3], up[3];
  perp(y, s.n, yp);
  perp(u, s.n, up);
  if (s.inside) {
    const double rho = s.radius - radius;
    f = (rho * rho - dot3(yp, yp)) / (2.0 * rho);
    fp = -dot3(yp, up) / rho;
  } else {
    const double rho = s.radius + radius;
    f = (dot3(yp, yp) - rho * rho) / (2.0 * rho);
    fp = dot3(yp, up) / rho;
  }
}

double Wall::contact(const WallSurface &s, double t, double tend, const double *x, const double *v,
                     double radius, bool &recheck) const
{
  recheck = false;
  const bool poly = polynomial(s);
  double start = t;
  while (start < tend) {
    // pieces between the kinks of the motion (a translation that stops)
    const double k = motion.kink(t0_ + start - origin, t0_ + tend - origin);
    const double end = std::min(tend, k + origin - t0_);
    double f0, f1;
    gap_rate(s, start, t, x, v, radius, f0, f1);
    if (poly) {
      double f2;
      if (s.kind == WallSurface::PLANE)
        f2 = dot3(s.n, g_);
      else {
        double ud[3], u[3], up[3];
        motion.velocity(t0_ + start - origin, ud);
        for (int c = 0; c < 3; c++) u[c] = v[c] + g_[c] * (start - t) - ud[c];
        perp(u, s.n, up);
        f2 = (s.inside ? -1.0 : 1.0) * dot3(up, up) /
            (s.inside ? s.radius - radius : s.radius + radius);
      }
      const double tc = quadratic_contact(f0, f1, f2, end - start);
      if (tc >= 0.0) return start + tc;
    } else {
      double M;
      const double L = end - start;
      if (s.kind == WallSurface::PLANE)
        M = std::fabs(dot3(s.n, g_)) + motion.accel_bound(s.n);
      else {
        double gp[3];
        perp(g_, s.n, gp);
        const double acc = std::sqrt(dot3(gp, gp)) + motion.accel_bound_perp(s.n);
        // |d/dt y_perp| and |y_perp| over the piece
        const double tm = t0_ + start - origin;
        double d[3], ud[3], y[3], u[3], yp[3], up[3];
        motion.state(tm, d, ud);
        const double h = start - t;
        for (int c = 0; c < 3; c++) {
          y[c] = x[c] + v[c] * h + 0.5 * g_[c] * h * h - d[c] - s.p[c];
          u[c] = v[c] + g_[c] * h - ud[c];
        }
        perp(y, s.n, yp);
        perp(u, s.n, up);
        const double V = std::sqrt(dot3(up, up)) + acc * L;
        const double Y = std::sqrt(dot3(yp, yp)) + V * L;
        const double rho = s.inside ? s.radius - radius : s.radius + radius;
        M = (V * V + Y * acc) / rho;
      }
      // the gap cannot close on this piece when its lower bound stays positive
      if (f0 + std::min(0.0, f1) * L - 0.5 * M * L * L > 0.0) {
        start = end;
        continue;
      }
      auto fd = [&](double tau, double &f, double &fp) {
        gap_rate(s, tau, t, x, v, radius, f, fp);
      };
      const RootSearch r = bounded_contact(fd, start, end, M, tol * radius);
      if (r.t >= 0.0) {
        recheck = r.recheck;
        return r.t;
      }
    }
    start = end;
  }
  return -1.0;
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
  if (mask && !((*mask)[i] & groupbit)) return -1.0;
  double best = -1.0;
  for (size_t s = 0; s < surfaces.size(); s++) {
    if (!active_[s]) continue;
    double f0, f1;
    gap_rate(surfaces[s], t, t, x, v, radius, f0, f1);
    if (f0 < 0.0) {
      const double gp = gap(static_cast<int>(s), x, radius, t0_ + t);
      if (gp < -behind_tol * radius) note_violation(i, static_cast<int>(s), -gp, x);
    }
    bool recheck;
    const double tc = contact(surfaces[s], t, tend, x, v, radius, recheck);
    if (tc >= 0.0 && (best < 0.0 || tc < best)) {
      best = tc;
      which = recheck ? RECHECK : static_cast<int>(s);
    }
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
  if (s.kind == WallSurface::PLANE) {
    for (int k = 0; k < 3; k++) nc[k] = -s.n[k];
  } else {
    const double y[3] = {x[0] - d[0] - s.p[0], x[1] - d[1] - s.p[1], x[2] - d[2] - s.p[2]};
    double yp[3];
    perp(y, s.n, yp);
    const double r = std::sqrt(dot3(yp, yp));
    if (r == 0.0) return out;
    const double sign = s.inside ? 1.0 : -1.0;
    for (int k = 0; k < 3; k++) nc[k] = sign * yp[k] / r;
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
  if (s.kind == WallSurface::CYLINDER && s.inside) {
    // sliding along the inside of a cylinder presses a sphere onto it: v_t^2 / (Rc - R)
    double up[3];
    perp(u, s.n, up);
    const double un_p = dot3(up, nc);
    press += (dot3(up, up) - un_p * un_p) / (s.radius - radius);
  }
  const double vrest = std::sqrt(2.0 * press * rest * radius);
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
      hits_step[which] += 1.0;
      hits_total[which] += 1.0;
      for (int k = 0; k < 3; k++) {
        impulse_step[3 * which + k] += mass * push * nc[k];
        impulse_total[3 * which + k] += mass * push * nc[k];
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
  const CollisionResult res =
      collide_wall(nc, mass, radius, v, spin ? w : nullptr, vwall, e_n, e_t, spin);
  out.dissipated = res.dissipated;
  hits_step[which] += 1.0;
  hits_total[which] += 1.0;
  for (int k = 0; k < 3; k++) {
    impulse_step[3 * which + k] -= res.impulse[k];
    impulse_total[3 * which + k] -= res.impulse[k];
  }
  return out;
}

double Wall::penetration(int i, const double *x, double radius, double t)
{
  if (mask && !((*mask)[i] & groupbit)) return 0.0;
  double depth = 0.0;
  for (size_t s = 0; s < surfaces.size(); s++)
    depth = std::max(depth, -gap(static_cast<int>(s), x, radius, t));
  return depth;
}

}    // namespace HardSphere
