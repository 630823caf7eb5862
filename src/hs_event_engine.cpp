/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_event_engine.h"

#include "hs_collision.h"
#include "hs_contact.h"
#include "hs_vec3.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace HardSphere {


bool CoeffTable::any_rough() const
{
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++)
      if (e_t(i, j) != 1.0) return true;
  return false;
}

void EventEngine::resize(int nnew)
{
  if (nnew != n) fresh_ = true;
  n = nnew;
  x.resize(3 * n);
  v.resize(3 * n);
  w.resize(3 * n);
  radius.resize(n);
  mass.resize(n);
  type.resize(n);
  last_collision.resize(n, -1e300);
  owned.resize(n, 1);
  events.resize(n);
  mask.resize(n, -1);
}

void EventEngine::set_box(const double *lo, const double *hi, const bool *periodic)
{
  for (int d = 0; d < 3; d++) {
    lo_[d] = lo[d];
    hi_[d] = hi[d];
    periodic_[d] = periodic[d];
  }
}

double EventEngine::mean_neighbours() const
{
  if (n == 0 || nb_.size() < static_cast<size_t>(n)) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < n; i++) sum += static_cast<double>(nb_[i].size());
  return sum / n;
}

void EventEngine::push(const Event &e)
{
  heap_.push_back(e);
  std::push_heap(heap_.begin(), heap_.end(), std::greater<Event>());
}

void EventEngine::offset(int64_t img, double *off) const
{
  int k[3];
  unpack_image(img, k);
  for (int d = 0; d < 3; d++) off[d] = k[d] ? k[d] * len_[d] : 0.0;
}

// lab position and velocity of sphere i at internal time t
void EventEngine::state_at(int i, double t, double *xl, double *vl) const
{
  const double h = t - tloc_[i];
  const double hh = 0.5 * h * h;
  for (int d = 0; d < 3; d++) {
    xl[d] = xs_[3 * i + d] + vs_[3 * i + d] * h + g_[d] * hh;
    vl[d] = vs_[3 * i + d] + g_[d] * h;
  }
}

void EventEngine::advance(int i, double t)
{
  if (t == tloc_[i]) return;
  state_at(i, t, &xs_[3 * i], &vs_[3 * i]);
  tloc_[i] = t;
}

/* ----------------------------------------------------------------------
   neighbour shells
------------------------------------------------------------------------- */

// Add sphere i to the lists of every sphere whose shell overlaps its own (and they to its).
void EventEngine::link(int i)
{
  const double *ci = &c_[3 * i];
  const double ri = radius[i];
  grid_.query(ci, ri + rmax_ + 2.0 * delta_, [&](int j, const int *k) {
    if (j == i) return;
    const double s = ri + radius[j] + 2.0 * delta_;
    double d[3];
    for (int q = 0; q < 3; q++) d[q] = c_[3 * j + q] + k[q] * len_[q] - ci[q];
    if (dot3(d, d) >= s * s) return;
    const int mk[3] = {-k[0], -k[1], -k[2]};
    nb_[i].push_back({j, pack_image(k)});
    nb_[j].push_back({i, pack_image(mk)});
  });
}

// Sphere i gets a new shell about its current position (state at its local time).
void EventEngine::rebuild(int i, StepStats &st)
{
  for (const Neighbour &e : nb_[i]) {
    std::vector<Neighbour> &l = nb_[e.j];
    const int64_t back = negate_image(e.img);
    for (size_t k = 0; k < l.size(); k++)
      if (l[k].j == i && l[k].img == back) {
        l[k] = l.back();
        l.pop_back();
        break;
      }
  }
  nb_[i].clear();
  for (int d = 0; d < 3; d++) c_[3 * i + d] = xs_[3 * i + d];
  grid_.insert(i, &c_[3 * i]);
  link(i);
  st.expansions++;
}

/* ----------------------------------------------------------------------
   predictions
------------------------------------------------------------------------- */

// Earliest time (conservative) at which sphere i can leave its shell; its state must be at t.
void EventEngine::predict_shell(int i, double t)
{
  double d[3];
  for (int q = 0; q < 3; q++) d[q] = xs_[3 * i + q] - c_[3 * i + q];
  const double rem = delta_ - std::sqrt(dot3(d, d));
  double tx;
  if (rem <= 0.0)
    tx = t;
  else {
    const double u = std::sqrt(dot3(&vs_[3 * i], &vs_[3 * i]));
    const double den = u + std::sqrt(u * u + 2.0 * gabs_ * rem);
    tx = den > 0.0 ? t + 2.0 * rem / den : 1e300;
  }
  texit_[i] = tx;
  if (tx < 1e300) push({tx, i, 0, SHELL, count_[i], 0, 0});
}

void EventEngine::predict_pair(int a, int b, int64_t img, double t)
{
  double xa[3], va[3], xb[3], vb[3], off[3];
  state_at(a, t, xa, va);
  state_at(b, t, xb, vb);
  offset(img, off);
  const double dx[3] = {xb[0] + off[0] - xa[0], xb[1] + off[1] - xa[1], xb[2] + off[2] - xa[2]};
  const double dv[3] = {vb[0] - va[0], vb[1] - va[1], vb[2] - va[2]};
  const double dt = pair_contact_time(dx, dv, radius[a] + radius[b]);
  if (dt < 0.0) return;
  const double tc = t + dt;
  // a contact after either sphere leaves its shell is predicted again at that exit
  if (tc >= texit_[a] || tc >= texit_[b]) return;
  push({tc, a, b, PAIR, count_[a], count_[b], img});
}

void EventEngine::predict_links(int i, double t, int skip, int64_t skip_img)
{
  for (const Neighbour &e : nb_[i])
    if (e.j != skip || e.img != skip_img) predict_pair(i, e.j, e.img, t);
}

void EventEngine::predict_source(int i, int s, double t)
{
  const double hz = std::min(texit_[i], t + params_.source_horizon * T_);
  if (!(hz > t)) return;    // the shell exit at t predicts again
  double xl[3], vl[3];
  state_at(i, t, xl, vl);
  int which = 0;
  const double tc = sources_[s]->predict(i, t, hz, xl, vl, radius[i], which);
  if (tc >= t && tc < hz)
    push({tc, i, 0, s, count_[i], 0, which});
  else if (hz < texit_[i])
    push({hz, i, 0, s, count_[i], 0, EventSource::RECHECK});
}

void EventEngine::predict_sources(int i, double t)
{
  for (int s = 0; s < static_cast<int>(sources_.size()); s++) predict_source(i, s, t);
}

/* ----------------------------------------------------------------------
   events
------------------------------------------------------------------------- */

void EventEngine::collide(const Event &e, StepStats &st)
{
  const int i = e.a, j = e.b;
  const double t = e.t;
  advance(i, t);
  advance(j, t);
  double off[3];
  offset(e.which, off);
  double *xi = &xs_[3 * i], *xj = &xs_[3 * j];
  const double dx[3] = {xj[0] + off[0] - xi[0], xj[1] + off[1] - xi[1], xj[2] + off[2] - xi[2]};
  const double dist = std::sqrt(dot3(dx, dx));
  const double nrm[3] = {dx[0] / dist, dx[1] / dist, dx[2] / dist};
  double *vi = &vs_[3 * i], *vj = &vs_[3 * j];
  const double un = (vi[0] - vj[0]) * nrm[0] + (vi[1] - vj[1]) * nrm[1] + (vi[2] - vj[2]) * nrm[2];

  const int ti = type[i], tj = type[j];
  double en = coeffs_ ? coeffs_->e_n(ti, tj) : 1.0;
  double et = (coeffs_ && params_.spin) ? coeffs_->e_t(ti, tj) : 1.0;
  const double tabs = epoch_ + t;
  if (events[i] >= params_.max_events_particle || events[j] >= params_.max_events_particle) {
    en = et = 1.0;
    st.cap_hits++;
  } else if (en != 1.0) {
    if (std::fabs(un) < params_.vmin) {
      en = 1.0;
      st.vmin_hits++;
    } else if (params_.tc > 0.0 &&
               (tabs - last_collision[i] < params_.tc || tabs - last_collision[j] < params_.tc)) {
      en = 1.0;
      st.tc_hits++;
    }
  }
  const bool spin = params_.spin && et != 1.0;
  CollisionResult res =
      collide_spheres(nrm, mass[i], mass[j], radius[i], radius[j], vi, vj,
                      spin ? &w[3 * i] : nullptr, spin ? &w[3 * j] : nullptr, en, et, spin);
  st.dissipated += res.dissipated;
  st.collisions++;
  last_collision[i] = last_collision[j] = tabs;
  count_[i]++;
  count_[j]++;
  for (int k : {i, j})
    if (++events[k] > st.max_events) {
      st.max_events = events[k];
      st.max_events_index = k;
    }
  if (owned[i]) {
    // r_ij = x_i - x_j = -dx, impulse J on i
    const double *J = res.impulse;
    st.virial[0] -= dx[0] * J[0];
    st.virial[1] -= dx[1] * J[1];
    st.virial[2] -= dx[2] * J[2];
    st.virial[3] -= dx[0] * J[1];
    st.virial[4] -= dx[0] * J[2];
    st.virial[5] -= dx[1] * J[2];
  }
  // the pair itself separates: it cannot meet again before one of them has another event
  predict_shell(i, t);
  predict_shell(j, t);
  predict_links(i, t, j, e.which);
  predict_links(j, t, i, negate_image(e.which));
  predict_sources(i, t);
  predict_sources(j, t);
}

void EventEngine::collide_source(const Event &e, StepStats &st)
{
  const int i = e.a;
  const double t = e.t;
  if (e.which == EventSource::RECHECK) {
    // the source found nothing up to here: it looks further, nothing else changes
    st.rechecks++;
    predict_source(i, e.src, t);
    return;
  }
  advance(i, t);
  SourceContact c;
  c.vmin = params_.vmin;
  c.spin = params_.spin;
  c.capped = events[i] >= params_.max_events_particle;
  c.tc_recent = params_.tc > 0.0 && epoch_ + t - last_collision[i] < params_.tc;
  const SourceResult res = sources_[e.src]->resolve(i, t, static_cast<int>(e.which), &xs_[3 * i],
                                                    &vs_[3 * i], &w[3 * i], mass[i], radius[i], c);
  st.dissipated += res.dissipated;
  if (res.guard == 1) st.vmin_hits++;
  if (res.guard == 2) st.tc_hits++;
  if (res.guard == 3) st.cap_hits++;
  last_collision[i] = epoch_ + t;
  st.source_events++;
  count_[i]++;
  if (++events[i] > st.max_events) {
    st.max_events = events[i];
    st.max_events_index = i;
  }
  predict_shell(i, t);
  predict_links(i, t, -1, 0);
  predict_sources(i, t);
}

/* ----------------------------------------------------------------------
   steps
------------------------------------------------------------------------- */

bool EventEngine::need_fresh(double T, const double *g, double t0) const
{
  if (fresh_ || xs_.size() != 3 * static_cast<size_t>(n)) return true;
  for (int d = 0; d < 3; d++) {
    if ((g ? g[d] : 0.0) != g_[d]) return true;
    if (periodic_[d] && (lo_[d] != boxlo_[d] || hi_[d] != boxhi_[d])) return true;
    if (periodic_[d] != (len_[d] != 0.0)) return true;
  }
  // the step must continue the last one
  if (std::fabs(t0 - (epoch_ + tend_)) > 1e-9 * T + 1e-14 * std::fabs(t0)) return true;
  for (int i = 0; i < n; i++)
    if (radius[i] != rprev_[i] || mass[i] != mprev_[i] || type[i] != tprev_[i] ||
        mask[i] != maskprev_[i])
      return true;
  return false;
}

void EventEngine::start_fresh(double T, const double *g, double t0)
{
  epoch_ = t0;
  tend_ = 0.0;
  for (int d = 0; d < 3; d++) {
    g_[d] = g ? g[d] : 0.0;
    boxlo_[d] = lo_[d];
    boxhi_[d] = hi_[d];
    len_[d] = periodic_[d] ? hi_[d] - lo_[d] : 0.0;
  }
  gabs_ = std::sqrt(dot3(g_, g_));
  xs_ = x;
  vs_ = v;
  tloc_.assign(n, 0.0);
  texit_.assign(n, 0.0);
  count_.assign(n, 0);
  rprev_ = radius;
  mprev_ = mass;
  tprev_ = type;
  maskprev_ = mask;
  isdirty_.assign(n, 0);

  rmax_ = 0.0;
  double rsum = 0.0;
  for (int i = 0; i < n; i++) {
    rmax_ = std::max(rmax_, radius[i]);
    rsum += radius[i];
  }
  delta_ = params_.shell * (n ? rsum / n : 0.0);
  if (!(delta_ > 0.0)) delta_ = 1.0;    // point particles never collide: any shell will do

  // the grid covers the box (periodic dimensions) or the box and the spheres (others)
  double glo[3], ghi[3];
  for (int d = 0; d < 3; d++) {
    glo[d] = lo_[d];
    ghi[d] = hi_[d];
    if (!periodic_[d])
      for (int i = 0; i < n; i++) {
        glo[d] = std::min(glo[d], xs_[3 * i + d]);
        ghi[d] = std::max(ghi[d], xs_[3 * i + d]);
      }
  }
  grid_.build(glo, ghi, periodic_, 2.0 * (rmax_ + delta_), n);
  c_ = xs_;
  if (nb_.size() < static_cast<size_t>(n)) nb_.resize(n);
  for (int i = 0; i < n; i++) nb_[i].clear();
  for (int i = 0; i < n; i++) {
    grid_.insert(i, &c_[3 * i]);
    link(i);    // links i with the spheres filed before it
  }

  heap_.clear();
  for (int i = 0; i < n; i++) predict_shell(i, 0.0);
  for (int i = 0; i < n; i++)
    for (const Neighbour &e : nb_[i])
      if (e.j > i) predict_pair(i, e.j, e.img, 0.0);
  const double zero[3] = {0.0, 0.0, 0.0};
  for (EventSource *s : sources_) s->begin_drift(t0, T, g ? g : zero);
  for (int i = 0; i < n; i++) predict_sources(i, 0.0);
  fresh_ = false;
}

// Spheres that something outside the engine changed since the last step are taken as they are
// now (time t) and predicted again; spheres that were moved get new shells.
void EventEngine::rebase(double t, StepStats &st)
{
  dirty_.clear();
  for (int i = 0; i < n; i++) {
    const double *xi = &x[3 * i], *vi = &v[3 * i], *xo = &xout_[3 * i], *vo = &vout_[3 * i];
    const bool moved = xi[0] != xo[0] || xi[1] != xo[1] || xi[2] != xo[2];
    if (!moved && vi[0] == vo[0] && vi[1] == vo[1] && vi[2] == vo[2]) continue;
    dirty_.push_back(i);
    isdirty_[i] = 1;
    for (int d = 0; d < 3; d++) {
      xs_[3 * i + d] = xi[d];
      vs_[3 * i + d] = vi[d];
    }
    tloc_[i] = t;
    count_[i]++;
    if (moved) rebuild(i, st);
  }
  st.rebased += static_cast<int64_t>(dirty_.size());
  for (int i : dirty_) predict_shell(i, t);
  for (int i : dirty_) {
    for (const Neighbour &e : nb_[i])
      if (!isdirty_[e.j] || e.j > i) predict_pair(i, e.j, e.img, t);
    predict_sources(i, t);
  }
  for (int i : dirty_) isdirty_[i] = 0;
}

void EventEngine::compact_heap()
{
  size_t m = 0;
  for (const Event &e : heap_) {
    bool ok = e.ca == count_[e.a];
    if (ok && e.src == PAIR) ok = e.cb == count_[e.b];
    if (ok) heap_[m++] = e;
  }
  heap_.resize(m);
  std::make_heap(heap_.begin(), heap_.end(), std::greater<Event>());
}

StepStats EventEngine::step(double T, const double *g, double t0)
{
  StepStats st;
  events.assign(n, 0);
  for (EventSource *s : sources_) s->begin_step(t0, T);
  if (n == 0) {
    fresh_ = true;
    return st;
  }
  T_ = T;
  if (need_fresh(T, g, t0)) {
    start_fresh(T, g, t0);
    st.reinit = true;
  } else
    rebase(tend_, st);
  const double tend = t0 + T - epoch_;

  const double limit = params_.max_events_factor * (n + 100.0);
  int64_t handled = 0;
  while (!heap_.empty() && heap_.front().t < tend) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<Event>());
    const Event e = heap_.back();
    heap_.pop_back();
    if (e.ca != count_[e.a]) continue;
    if (e.src == PAIR) {
      if (e.cb != count_[e.b]) continue;
      collide(e, st);
    } else if (e.src == SHELL) {
      advance(e.a, e.t);
      count_[e.a]++;
      rebuild(e.a, st);
      predict_shell(e.a, e.t);
      predict_links(e.a, e.t, -1, 0);
      predict_sources(e.a, e.t);
    } else
      collide_source(e, st);
    if (++handled > limit) {
      st.aborted = true;
      fresh_ = true;
      break;
    }
  }
  if (heap_.size() > 64 * static_cast<size_t>(n) + 4096) compact_heap();

  // hand the spheres back at the end of the step (their own states stay where they are)
  for (int i = 0; i < n; i++) state_at(i, tend, &x[3 * i], &v[3 * i]);
  xout_ = x;
  vout_ = v;
  tend_ = tend;
  return st;
}

std::vector<EventEngine::Penetration> EventEngine::find_penetrations(double tol, double t,
                                                                     int maxreport) const
{
  std::vector<Penetration> out;
  for (int s = 0; s < static_cast<int>(sources_.size()); s++)
    for (int i = 0; i < n && static_cast<int>(out.size()) < maxreport; i++) {
      const double depth = sources_[s]->penetration(i, &x[3 * i], radius[i], t);
      if (depth > tol * radius[i]) out.push_back({i, s, depth});
    }
  return out;
}

std::vector<EventEngine::Overlap> EventEngine::find_overlaps(double tol, int maxreport) const
{
  std::vector<Overlap> out;
  double glo[3], ghi[3], len[3], rmax = 0.0;
  for (int i = 0; i < n; i++) rmax = std::max(rmax, radius[i]);
  for (int d = 0; d < 3; d++) {
    glo[d] = lo_[d];
    ghi[d] = hi_[d];
    len[d] = periodic_[d] ? hi_[d] - lo_[d] : 0.0;
    if (!periodic_[d])
      for (int i = 0; i < n; i++) {
        glo[d] = std::min(glo[d], x[3 * i + d]);
        ghi[d] = std::max(ghi[d], x[3 * i + d]);
      }
  }
  ShellGrid grid;
  grid.build(glo, ghi, periodic_, 2.0 * rmax, n);
  for (int i = 0; i < n; i++) grid.insert(i, &x[3 * i]);
  for (int i = 0; i < n && static_cast<int>(out.size()) < maxreport; i++) {
    const double *xi = &x[3 * i];
    grid.query(xi, radius[i] + rmax, [&](int j, const int *k) {
      if (j <= i || static_cast<int>(out.size()) >= maxreport) return;
      const double s = radius[i] + radius[j];
      double d[3];
      for (int q = 0; q < 3; q++) d[q] = x[3 * j + q] + k[q] * len[q] - xi[q];
      const double depth = s - std::sqrt(dot3(d, d));
      if (depth > tol * s) out.push_back({i, j, depth});
    });
  }
  return out;
}

}    // namespace HardSphere
