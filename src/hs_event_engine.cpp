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

void EventEngine::wrap_positions()
{
  x0_ = x;
  for (int d = 0; d < 3; d++) {
    if (!periodic_[d]) continue;
    const double len = hi_[d] - lo_[d];
    for (int i = 0; i < n; i++) {
      double &c = x0_[3 * i + d];
      if (c < lo_[d] || c >= hi_[d]) {
        c -= len * std::floor((c - lo_[d]) / len);
        if (c >= hi_[d] || c < lo_[d]) c = lo_[d];
      }
    }
  }
}

void EventEngine::build_pairs()
{
  double glo[3], ghi[3];
  for (int d = 0; d < 3; d++) {
    if (periodic_[d]) {
      glo[d] = lo_[d];
      ghi[d] = hi_[d];
    } else {
      glo[d] = 1e300;
      ghi[d] = -1e300;
      for (int i = 0; i < n; i++) {
        glo[d] = std::min(glo[d], x0_[3 * i + d]);
        ghi[d] = std::max(ghi[d], x0_[3 * i + d]);
      }
      if (n == 0) glo[d] = ghi[d] = 0.0;
    }
  }
  double bsum = 0.0;
  for (int i = 0; i < n; i++) bsum += budget_[i];
  const double bmean = n ? bsum / n : 0.0;
  // cells somewhat wider than a typical query radius R_i + R_max + 2 b_i: queries then visit
  // 2 to 3 cells per dimension (measured optimum on the elastic-fluid benchmark)
  grid_.build(glo, ghi, periodic_, 1.3 * (2.0 * rmax_ + 2.0 * bmean), x0_.data(), n);

  pairs_.clear();
  for (int i = 0; i < n; i++) {
    const double bi = budget_[i], ri = radius[i];
    const double *xi = &x0_[3 * i];
    grid_.query(xi, ri + rmax_ + 2.0 * bi, [&](int j, const double *off) {
      if (j == i) return;
      const double bj = budget_[j];
      if (bj > bi || (bj == bi && j < i)) return;    // found from j's own query
      const double s = ri + radius[j] + bi + bj;
      double d[3] = {x0_[3 * j] + off[0] - xi[0], x0_[3 * j + 1] + off[1] - xi[1],
                     x0_[3 * j + 2] + off[2] - xi[2]};
      if (dot3(d, d) >= s * s) return;
      pairs_.push_back({i, j, {off[0], off[1], off[2]}});
    });
  }
  adj_start_.assign(n + 1, 0);
  for (const auto &p : pairs_) {
    adj_start_[p.i + 1]++;
    adj_start_[p.j + 1]++;
  }
  for (int i = 0; i < n; i++) adj_start_[i + 1] += adj_start_[i];
  adj_.resize(adj_start_[n]);
  std::vector<int> fill(adj_start_.begin(), adj_start_.end() - 1);
  for (int p = 0; p < static_cast<int>(pairs_.size()); p++) {
    adj_[fill[pairs_[p].i]++] = p;
    adj_[fill[pairs_[p].j]++] = p;
  }
}

void EventEngine::push(const Event &e)
{
  heap_.push_back(e);
  std::push_heap(heap_.begin(), heap_.end(), std::greater<Event>());
}

void EventEngine::advance(int i, double t)
{
  const double dt = t - tloc_[i];
  if (dt != 0.0) {
    axpy3(dt, &v[3 * i], &x[3 * i]);
    tloc_[i] = t;
  }
}

void EventEngine::predict_pair(int p, double t)
{
  const Pair &pr = pairs_[p];
  const int i = pr.i, j = pr.j;
  const double ti = t - tloc_[i], tj = t - tloc_[j];
  const double *xi = &x[3 * i], *xj = &x[3 * j], *vi = &v[3 * i], *vj = &v[3 * j];
  const double dx[3] = {xj[0] + vj[0] * tj + pr.off[0] - xi[0] - vi[0] * ti,
                        xj[1] + vj[1] * tj + pr.off[1] - xi[1] - vi[1] * ti,
                        xj[2] + vj[2] * tj + pr.off[2] - xi[2] - vi[2] * ti};
  const double dv[3] = {vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]};
  const double dt = pair_contact_time(dx, dv, radius[i] + radius[j]);
  if (dt < 0.0) return;
  const double tc = t + dt;
  if (tc >= T_) return;
  push({tc, p, -1, 0, count_[i], count_[j]});
}

void EventEngine::lab_state(int i, double t, double *xl, double *vl) const
{
  const double dt = t - tloc_[i];
  const double g[3] = {g_ ? g_[0] : 0.0, g_ ? g_[1] : 0.0, g_ ? g_[2] : 0.0};
  for (int d = 0; d < 3; d++) {
    xl[d] = x[3 * i + d] + v[3 * i + d] * dt + 0.5 * g[d] * t * t;
    vl[d] = v[3 * i + d] + g[d] * t;
  }
}

void EventEngine::predict_sources(int i, double t)
{
  if (sources_.empty()) return;
  double xl[3], vl[3];
  lab_state(i, t, xl, vl);
  for (int s = 0; s < static_cast<int>(sources_.size()); s++) {
    if (!active_[s]) continue;
    int which = 0;
    const double tc = sources_[s]->predict(i, t, T_, xl, vl, radius[i], which);
    if (tc >= t && tc < T_) push({tc, i, s, which, count_[i], 0});
  }
}

// Sources that a grown budget may now reach get predictions for every sphere from time t on.
void EventEngine::activate_sources(double t)
{
  const double reach = rmax_ + bmax_ + 0.5 * std::sqrt(g_ ? dot3(g_, g_) : 0.0) * T_ * T_;
  for (int s = 0; s < static_cast<int>(sources_.size()); s++) {
    if (active_[s] || !sources_[s]->reachable(bblo_, bbhi_, reach)) continue;
    active_[s] = 1;
    double xl[3], vl[3];
    for (int i = 0; i < n; i++) {
      lab_state(i, t, xl, vl);
      int which = 0;
      const double tc = sources_[s]->predict(i, t, T_, xl, vl, radius[i], which);
      if (tc >= t && tc < T_) push({tc, i, s, which, count_[i], 0});
    }
  }
}

void EventEngine::predict_sphere(int i, double t, int skip_pair)
{
  for (int k = adj_start_[i]; k < adj_start_[i + 1]; k++)
    if (adj_[k] != skip_pair) predict_pair(adj_[k], t);
  for (int p : extra_[i])
    if (p != skip_pair) predict_pair(p, t);
  predict_sources(i, t);
}

void EventEngine::check_budget(int i, double t, StepStats &st)
{
  const double *xi = &x[3 * i], *x0 = &x0_[3 * i];
  const double d[3] = {xi[0] - x0[0], xi[1] - x0[1], xi[2] - x0[2]};
  const double need = std::sqrt(dot3(d, d)) + std::sqrt(dot3(&v[3 * i], &v[3 * i])) * (T_ - t);
  if (need <= budget_[i]) return;
  st.expansions++;
  const double bnew = params_.budget_margin * need;
  budget_[i] = bnew;
  if (bnew > bmax_) {
    bmax_ = bnew;
    activate_sources(t);
  }
  const double ri = radius[i];
  grid_.query(x0, ri + rmax_ + bnew + bmax_, [&](int j, const double *off) {
    if (j == i) return;
    const double s = ri + radius[j] + bnew + budget_[j];
    double dd[3] = {x0_[3 * j] + off[0] - x0[0], x0_[3 * j + 1] + off[1] - x0[1],
                    x0_[3 * j + 2] + off[2] - x0[2]};
    if (dot3(dd, dd) >= s * s) return;
    auto same = [&](int q) {
      const Pair &pq = pairs_[q];
      if (pq.i == i && pq.j == j)
        return pq.off[0] == off[0] && pq.off[1] == off[1] && pq.off[2] == off[2];
      if (pq.i == j && pq.j == i)
        return pq.off[0] == -off[0] && pq.off[1] == -off[1] && pq.off[2] == -off[2];
      return false;
    };
    for (int k = adj_start_[i]; k < adj_start_[i + 1]; k++)
      if (same(adj_[k])) return;
    for (int q : extra_[i])
      if (same(q)) return;
    const int p = static_cast<int>(pairs_.size());
    pairs_.push_back({i, j, {off[0], off[1], off[2]}});
    if (extra_[i].empty()) extra_touched_.push_back(i);
    if (extra_[j].empty()) extra_touched_.push_back(j);
    extra_[i].push_back(p);
    extra_[j].push_back(p);
  });
}

void EventEngine::collide(const Event &e, double t0, StepStats &st)
{
  const Pair &pr = pairs_[e.a];
  const int i = pr.i, j = pr.j;
  const double t = e.t;
  advance(i, t);
  advance(j, t);
  double *xi = &x[3 * i], *xj = &x[3 * j];
  double dx[3] = {xj[0] + pr.off[0] - xi[0], xj[1] + pr.off[1] - xi[1], xj[2] + pr.off[2] - xi[2]};
  const double dist = std::sqrt(dot3(dx, dx));
  const double nrm[3] = {dx[0] / dist, dx[1] / dist, dx[2] / dist};
  double *vi = &v[3 * i], *vj = &v[3 * j];
  const double un = (vi[0] - vj[0]) * nrm[0] + (vi[1] - vj[1]) * nrm[1] + (vi[2] - vj[2]) * nrm[2];

  const int ti = type[i], tj = type[j];
  double en = coeffs_ ? coeffs_->e_n(ti, tj) : 1.0;
  double et = (coeffs_ && params_.spin) ? coeffs_->e_t(ti, tj) : 1.0;
  const double tabs = t0 + t;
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
  check_budget(i, t, st);
  check_budget(j, t, st);
  predict_sphere(i, t, e.a);
  predict_sphere(j, t, e.a);
}

void EventEngine::collide_source(const Event &e, double t0, StepStats &st)
{
  const int i = e.a;
  const double t = e.t;
  advance(i, t);
  if (e.which == EventSource::RECHECK) {
    st.rechecks++;
    count_[i]++;
    predict_sphere(i, t, -1);
    return;
  }
  double xl[3], vl[3];
  lab_state(i, t, xl, vl);
  SourceContact c;
  c.vmin = params_.vmin;
  c.spin = params_.spin;
  c.capped = events[i] >= params_.max_events_particle;
  c.tc_recent = params_.tc > 0.0 && t0 + t - last_collision[i] < params_.tc;
  const SourceResult res =
      sources_[e.src]->resolve(i, t, e.which, xl, vl, &w[3 * i], mass[i], radius[i], c);
  st.dissipated += res.dissipated;
  if (res.guard == 1) st.vmin_hits++;
  if (res.guard == 2) st.tc_hits++;
  if (res.guard == 3) st.cap_hits++;
  last_collision[i] = t0 + t;
  const double g[3] = {g_ ? g_[0] : 0.0, g_ ? g_[1] : 0.0, g_ ? g_[2] : 0.0};
  for (int d = 0; d < 3; d++) v[3 * i + d] = vl[d] - g[d] * t;
  st.source_events++;
  count_[i]++;
  if (++events[i] > st.max_events) {
    st.max_events = events[i];
    st.max_events_index = i;
  }
  check_budget(i, t, st);
  predict_sphere(i, t, -1);
}

StepStats EventEngine::step(double T, const double *g, double t0)
{
  StepStats st;
  events.assign(n, 0);
  for (EventSource *s : sources_) s->begin_step(t0, T);
  if (n == 0) return st;
  // Long drifts are split into sub-drifts over which the rms sphere travels about a quarter of
  // a mean diameter: the candidate lists then stay short whatever the time step. The result is
  // the same exact event sequence (nothing but the candidate search restarts in between).
  double v2sum = 0.0, rsum = 0.0;
  for (int i = 0; i < n; i++) {
    v2sum += dot3(&v[3 * i], &v[3 * i]);
    rsum += radius[i];
  }
  const double travel = std::sqrt(v2sum / n) * T;
  const double target = params_.subdrift_travel * (rsum / n);
  int nsub = 1;
  if (target > 0.0 && travel > target)
    nsub = static_cast<int>(std::min(std::ceil(travel / target), 1e4));
  const double h = T / nsub;
  for (int k = 0; k < nsub && !st.aborted; k++) {
    // a sub-drift of length h starting at time offset k h of the step
    substep(h, g, t0 + k * h, st);
  }
  return st;
}

void EventEngine::substep(double T, const double *g, double t0, StepStats &st)
{
  T_ = T;
  g_ = g;
  xin_ = x;    // reuses the buffer
  wrap_positions();
  x = x0_;
  tloc_.assign(n, 0.0);
  count_.assign(n, 0);
  budget_.resize(n);
  if (extra_.size() < static_cast<size_t>(n)) extra_.resize(n);

  rmax_ = 0.0;
  double v2sum = 0.0;
  for (int i = 0; i < n; i++) {
    rmax_ = std::max(rmax_, radius[i]);
    v2sum += dot3(&v[3 * i], &v[3 * i]);
  }
  const double vfloor = n ? std::sqrt(v2sum / n) : 0.0;
  bmax_ = 0.0;
  for (int i = 0; i < n; i++) {
    const double vi = std::sqrt(dot3(&v[3 * i], &v[3 * i]));
    budget_[i] = params_.budget_margin * std::max(vi, vfloor) * T;
    bmax_ = std::max(bmax_, budget_[i]);
  }
  build_pairs();

  heap_.clear();
  for (int p = 0; p < static_cast<int>(pairs_.size()); p++) predict_pair(p, 0.0);
  if (!sources_.empty()) {
    // sources that no sphere can reach in this drift are skipped for every sphere
    for (int d = 0; d < 3; d++) {
      bblo_[d] = 1e300;
      bbhi_[d] = -1e300;
    }
    for (int i = 0; i < n; i++)
      for (int d = 0; d < 3; d++) {
        bblo_[d] = std::min(bblo_[d], x0_[3 * i + d]);
        bbhi_[d] = std::max(bbhi_[d], x0_[3 * i + d]);
      }
    const double zero[3] = {0.0, 0.0, 0.0};
    const double reach = rmax_ + bmax_ + 0.5 * std::sqrt(g ? dot3(g, g) : 0.0) * T * T;
    active_.assign(sources_.size(), 0);
    for (size_t s = 0; s < sources_.size(); s++) {
      sources_[s]->begin_drift(t0, T, g ? g : zero);
      active_[s] = sources_[s]->reachable(bblo_, bbhi_, reach) ? 1 : 0;
    }
    for (int i = 0; i < n; i++) predict_sources(i, 0.0);
  }

  const double limit = params_.max_events_factor * (n + 100.0);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<Event>());
    const Event e = heap_.back();
    heap_.pop_back();
    if (e.src < 0) {
      const Pair &pr = pairs_[e.a];
      if (e.ci != count_[pr.i] || e.cj != count_[pr.j]) continue;
      collide(e, t0, st);
    } else {
      if (e.ci != count_[e.a]) continue;
      collide_source(e, t0, st);
    }
    if (st.collisions + st.source_events + st.rechecks > limit) {
      st.aborted = true;
      break;
    }
  }

  const double gz[3] = {g ? g[0] : 0.0, g ? g[1] : 0.0, g ? g[2] : 0.0};
  const double hT2 = 0.5 * T * T;
  for (int i = 0; i < n; i++) {
    advance(i, T);
    for (int d = 0; d < 3; d++) {
      x[3 * i + d] = xin_[3 * i + d] + (x[3 * i + d] + gz[d] * hT2 - x0_[3 * i + d]);
      v[3 * i + d] += gz[d] * T;
    }
  }
  for (int i : extra_touched_) extra_[i].clear();
  extra_touched_.clear();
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
  EventEngine copy;
  copy.n = n;
  copy.x = x;
  copy.set_box(lo_, hi_, periodic_);
  copy.wrap_positions();
  double glo[3], ghi[3], rmax = 0.0;
  for (int i = 0; i < n; i++) rmax = std::max(rmax, radius[i]);
  for (int d = 0; d < 3; d++) {
    glo[d] = periodic_[d] ? lo_[d] : 1e300;
    ghi[d] = periodic_[d] ? hi_[d] : -1e300;
    if (!periodic_[d])
      for (int i = 0; i < n; i++) {
        glo[d] = std::min(glo[d], copy.x0_[3 * i + d]);
        ghi[d] = std::max(ghi[d], copy.x0_[3 * i + d]);
      }
    if (n == 0) glo[d] = ghi[d] = 0.0;
  }
  CellGrid grid;
  grid.build(glo, ghi, periodic_, 2.0 * rmax, copy.x0_.data(), n);
  for (int i = 0; i < n && static_cast<int>(out.size()) < maxreport; i++) {
    const double *xi = &copy.x0_[3 * i];
    grid.query(xi, radius[i] + rmax, [&](int j, const double *off) {
      if (j <= i || static_cast<int>(out.size()) >= maxreport) return;
      const double s = radius[i] + radius[j];
      double d[3] = {copy.x0_[3 * j] + off[0] - xi[0], copy.x0_[3 * j + 1] + off[1] - xi[1],
                     copy.x0_[3 * j + 2] + off[2] - xi[2]};
      const double depth = s - std::sqrt(dot3(d, d));
      if (depth > tol * s) out.push_back({i, j, depth});
    });
  }
  return out;
}

}    // namespace HardSphere
