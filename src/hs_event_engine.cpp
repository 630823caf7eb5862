/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_event_engine.h"

#include "hs_contact_solve.h"

#include "hs_collision.h"
#include "hs_contact.h"
#include "hs_vec3.h"

#include <algorithm>
#include <cmath>
#if defined(__SSE2__) && !defined(HS_NO_LANES)
#include <emmintrin.h>
#define HS_LANES 1
#endif
#include <functional>
#include <tuple>

#if defined(__GNUC__)
#define HS_PREFETCH(p) __builtin_prefetch(p)
#else
#define HS_PREFETCH(p) ((void) 0)
#endif

namespace HardSphere {

namespace {
  // floor of a window count: non-negative and far below 2^63 in practice, where truncation is
  // the floor and needs no rounding-mode dance (SSE2 has no floor instruction)
  constexpr double INF = std::numeric_limits<double>::infinity();

  inline double count_floor(double x)
  {
    return x >= 0.0 && x < 9e18 ? static_cast<double>(static_cast<int64_t>(x)) : std::floor(x);
  }
}    // namespace

bool CoeffTable::any_rough() const
{
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++)
      if (collides(i, j) && e_t(i, j) != 1.0) return true;
  return false;
}

bool CoeffTable::all_hard() const
{
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++)
      if (!collides(i, j)) return false;
  return true;
}

bool EventEngine::HistoryEvent::operator==(const HistoryEvent &o) const
{
  if (t != o.t || partner != o.partner) return false;
  for (int d = 0; d < 3; d++)
    if (x[d] != o.x[d] || v[d] != o.v[d] || w[d] != o.w[d] || pimg[d] != o.pimg[d]) return false;
  return true;
}

void EventEngine::resize(int nnew)
{
  if (nnew != n) fresh_ = true;
  const int nold = static_cast<int>(tag.size());
  tag.resize(nnew);
  for (int i = nold; i < nnew; i++) tag[i] = i;
  image.resize(3 * static_cast<size_t>(nnew), 0);
  anchor_t.resize(nnew, 0.0);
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

void EventEngine::set_local(bool on, const double *len)
{
  if (on != local_) fresh_ = true;
  local_ = on;
  for (int d = 0; d < 3; d++) plen_[d] = on && len ? len[d] : 0.0;
}

void EventEngine::set_script(int i, const HistoryEvent *ev, int nev, double release)
{
  if (scripted_.size() != static_cast<size_t>(n)) {
    scripted_.assign(n, 0);
    script_.resize(n);
    release_.assign(n, 1e300);
  }
  scripted_[i] = 1;
  script_[i].assign(ev, ev + nev);
  release_[i] = release;
}

void EventEngine::clear_scripts()
{
  scripted_.clear();
  for (auto &s : script_) s.clear();
}

double EventEngine::mean_neighbours() const
{
  if (n == 0 || nb_.size() < static_cast<size_t>(n)) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < n; i++) sum += static_cast<double>(nb_[i].size());
  return sum / n;
}

bool EventEngine::neighbour_lists_consistent() const
{
  for (size_t i = 0; i < nb_.size() && i < static_cast<size_t>(n); i++)
    for (const Neighbour &e : nb_[i]) {
      if (e.j < 0 || e.j >= n || e.back < 0 || e.back >= static_cast<int>(nb_[e.j].size()))
        return false;
      const Neighbour &m = nb_[e.j][e.back];
      if (m.j != static_cast<int>(i) || m.img != negate_image(e.img)) return false;
    }
  return true;
}

double EventEngine::memory_bytes() const
{
  double b = static_cast<double>(sp_.capacity() * sizeof(Sphere));
  for (const auto &l : nb_) b += static_cast<double>(l.capacity() * sizeof(Neighbour));
  b += static_cast<double>((x.capacity() + v.capacity() + w.capacity() + radius.capacity() +
                            mass.capacity() + last_collision.capacity() + c_.capacity() +
                            xout_.capacity() + vout_.capacity() + pt_.capacity() + st_.capacity()) *
                           sizeof(double));
  b += static_cast<double>((type.capacity() + mask.capacity() + events.capacity() +
                            shift_.capacity() + pj_.capacity() + swhich_.capacity() +
                            kind_.capacity()) *
                           sizeof(int));
  b += static_cast<double>(nb_.capacity() * sizeof(nb_[0]));
  return b + grid_.memory_bytes() + queue_.memory_bytes();
}

// Days of the event queue: about one event per day at the rate of the last step (events_last_),
// one event per sphere and step before any step has been counted.
double EventEngine::queue_width(int nspheres) const
{
  const double rate = events_last_ > 0 ? events_last_ : std::max(nspheres, 1);
  return T_ > 0.0 ? T_ / rate : 1.0;
}

// The earliest of the sphere's stored predictions becomes its key.
void EventEngine::update_key(int i)
{
  double t = sp_[i].texit;
  int kind = t < 1e300 ? SHELL : NONE;
  if (pj_[i] >= 0 && pt_[i] < t) {
    t = pt_[i];
    kind = PAIR;
  }
  const double *sti = &st_[static_cast<size_t>(i) * ns_];
  for (int s = 0; s < ns_; s++)
    if (sti[s] < t) {
      t = sti[s];
      kind = s;
    }
  if (!scripted_.empty() && scripted_[i]) {
    const double ts = script_time(i);
    if (ts < t) {
      t = ts;
      kind = SCRIPT;
    }
  }
  kind_[i] = kind;
  queue_.update(i, t);
}

void EventEngine::offset(int64_t img, double *off) const
{
  image_offset(img, local_ ? plen_ : len_, off);
}

void EventEngine::advance(int i, double t)
{
  if (t == sp_[i].t) return;
  state_at(i, t, sp_[i].x, sp_[i].v);
  sp_[i].t = t;
}

/* ----------------------------------------------------------------------
   neighbour shells
------------------------------------------------------------------------- */

// Add sphere i to the lists of every sphere whose shell overlaps its own (and they to its).
void EventEngine::link(int i)
{
  double ci[3];
  for (int q = 0; q < 3; q++) ci[q] = c_[3 * i + q] + soff_[3 * i + q];
  const double ri = radius[i];
  grid_.query(ci, ri + rmax_ + 2.0 * delta_, [&](int j, const int *k, double d2) {
    if (j == i) return;
    const double s = ri + radius[j] + 2.0 * delta_;
    if (d2 >= s * s) return;
    if (some_soft_ && !coeffs_->collides(type[i], type[j])) return;
    int kk[3] = {k[0], k[1], k[2]};
    if (local_)    // the grid's own periodic images plus those of the ghost copies
      for (int q = 0; q < 3; q++) kk[q] += image[3 * j + q] - image[3 * i + q];
    const int mk[3] = {-kk[0], -kk[1], -kk[2]};
    const int pi = static_cast<int>(nb_[i].size()), pj = static_cast<int>(nb_[j].size());
    HS_PREFETCH(&sp_[j]);    // for the predictions that follow
    if (nasleep_ > 0 && (asleep_[i] || asleep_[j])) border_dirty_ = true;
    nb_[i].push_back({j, pj, pack_image(kk)});
    nb_[j].push_back({i, pi, pack_image(mk)});
  });
}

// Sphere i gets a new shell at time t (its anchor stays where it is). In straight-line motion
// the new centre lies ahead of the sphere along its velocity, SHELL_LEAD delta away: the sphere
// runs through its shell instead of starting from its middle (a quarter to a third fewer shell
// rebuilds per collision in an elastic gas at packing fraction 0.25; bench/engine_shell.cpp).
// Under gravity, whose exits are bounded conservatively from the distance to the centre, the
// centre is where the sphere is.
void EventEngine::rebuild(int i, double t, StepStats &st)
{
  // i leaves its neighbours' lists: each mirror entry is replaced by its list's last one (whose
  // own mirror then learns where it went)
  for (const Neighbour &e : nb_[i]) {
    NeighbourList &l = nb_[e.j];
    const int p = e.back, last = static_cast<int>(l.size()) - 1;
    if (p != last) {
      l[p] = l[last];
      nb_[l[p].j][l[p].back].back = p;
    }
    l.pop_back();
  }
  nb_[i].clear();
  double vl[3];
  double *ci = &c_[3 * i];
  state_at(i, t, ci, vl);
  if (gabs_ == 0.0) {
    const double u = std::sqrt(dot3(vl, vl));
    if (u > 0.0) {
      const double f = SHELL_LEAD * delta_ / u;
      for (int d = 0; d < 3; d++) ci[d] += f * vl[d];
    }
  }
  for (int s = 0; s < ns_; s++) gate_[static_cast<size_t>(i) * ns_ + s] = 0;
  double cs[3];
  for (int d = 0; d < 3; d++) cs[d] = c_[3 * i + d] + soff_[3 * i + d];
  grid_.insert(i, cs);
  link(i);
  st.expansions++;
}

/* ----------------------------------------------------------------------
   predictions
------------------------------------------------------------------------- */

// Earliest time (conservative) at which sphere i can leave its shell, from its state at t.
void EventEngine::predict_shell(int i, double t)
{
  double xl[3], vl[3], d[3];
  state_at(i, t, xl, vl);
  for (int q = 0; q < 3; q++) d[q] = xl[q] - c_[3 * i + q];
  const double rem = delta_ - std::sqrt(dot3(d, d));
  if (rem <= 0.0) {
    sp_[i].texit = t;
    return;
  }
  const double u2 = dot3(vl, vl);
  if (gabs_ == 0.0) {
    // straight line: exactly when |d + v h| = delta, h = (delta^2 - d^2) / (d.v + sqrt(...))
    const double dv = dot3(d, vl), c = rem * (2.0 * delta_ - rem);
    const double den = dv + std::sqrt(dv * dv + u2 * c);
    sp_[i].texit = den > 0.0 ? t + c / den : 1e300;
    return;
  }
  // under gravity: conservatively, |d| + |v| h + |g| h^2 / 2 = delta
  const double u = std::sqrt(u2);
  const double den = u + std::sqrt(u * u + 2.0 * gabs_ * rem);
  sp_[i].texit = den > 0.0 ? t + 2.0 * rem / den : 1e300;
}

// Contact time of the pair (a, b), b offset by off_ab relative to a, a first in the canonical
// order; computed from the later of the two anchors, so that it does not depend on when it is
// asked. Negative if none.
HS_ALWAYS_INLINE double EventEngine::pair_time(int a, int b, const double *off, double sigma) const
{
  const Sphere &pa = sp_[a], &pb = sp_[b];
  // the states at the later anchor t as state_at gives them (the later sphere needs no
  // arithmetic), straight into the relative position and velocity; written out per component
  // (this runs for every neighbour of every sphere predicted)
  const bool alater = pa.t >= pb.t;
  const Sphere &late = alater ? pa : pb, &early = alater ? pb : pa;
  const double t = late.t, h = t - early.t;
  double x0 = early.x[0], x1 = early.x[1], x2 = early.x[2];
  double v0 = early.v[0], v1 = early.v[1], v2 = early.v[2];
  if (h != 0.0) {
    x0 += v0 * h;
    x1 += v1 * h;
    x2 += v2 * h;
    if (gabs_ != 0.0) {    // no gravity: no gravity terms (the same values)
      const double hh = 0.5 * h * h;
      x0 += g_[0] * hh;
      x1 += g_[1] * hh;
      x2 += g_[2] * hh;
      v0 += g_[0] * h;
      v1 += g_[1] * h;
      v2 += g_[2] * h;
    }
  }
  double dx[3], dv[3];
  // dx = (x_b - x_a) + off: swapping the pair negates it exactly, so the contact time does not
  // depend on the order (predict_pairs_lanes relies on it)
  if (alater) {
    dx[0] = (x0 - late.x[0]) + off[0];
    dx[1] = (x1 - late.x[1]) + off[1];
    dx[2] = (x2 - late.x[2]) + off[2];
    dv[0] = v0 - late.v[0];
    dv[1] = v1 - late.v[1];
    dv[2] = v2 - late.v[2];
  } else {
    dx[0] = (late.x[0] - x0) + off[0];
    dx[1] = (late.x[1] - x1) + off[1];
    dx[2] = (late.x[2] - x2) + off[2];
    dv[0] = late.v[0] - v0;
    dv[1] = late.v[1] - v1;
    dv[2] = late.v[2] - v2;
  }
  const double dt = pair_contact_time(dx, dv, sigma);    // receding pairs return at once
  return dt < 0.0 ? -1.0 : t + dt;
}

void EventEngine::predict_pairs(int i, double t, int skip, int64_t skip_img)
{
#ifdef HS_LANES
  if (params_.lanes && !scripted(i) && !has_excl(i)) {
    if (gabs_ != 0.0)
      predict_pairs_lanes<true>(i, t, skip, skip_img);
    else
      predict_pairs_lanes<false>(i, t, skip, skip_img);
    return;
  }
#endif
  double best = 1e300;
  int bj = -1;
  int64_t bimg = 0;
  const double ri = radius[i], ti = sp_[i].texit;
  const bool si = scripted(i), xi = has_excl(i);
  if (!voided(i))
    for (const Neighbour &e : nb_[i]) {
      if (e.j == skip && e.img == skip_img) continue;
      if (xi && excluded(i, e.j, e.img)) continue;    // held by the contact solve
      const int j = e.j;
      if (si && scripted_[j]) continue;    // both follow their owners' histories
      if (voided(j)) continue;
      const double sigma = ri + radius[j];
      double off[3];
      offset(e.img, off);
      const bool ifirst = first(i, j);
      if (!ifirst) {
        off[0] = -off[0];
        off[1] = -off[1];
        off[2] = -off[2];
      }
      double tc = pair_time(ifirst ? i : j, ifirst ? j : i, off, sigma);
      if (tc < 0.0) continue;
      tc = std::max(tc, t);    // overlapping and approaching now
      if (tc >= ti || tc >= sp_[j].texit) tc = 1e300;
      if (tc < best || (tc == best && bj >= 0 && j < bj)) {
        best = tc;
        bj = j;
        bimg = e.img;
      }
    }
  pt_[i] = best;
  pj_[i] = best < 1e300 ? bj : -1;
  pimg_[i] = bimg;
  pcount_[i] = bj >= 0 ? count_[bj] : 0;
}

#ifdef HS_LANES
// predict_pairs for a sphere that follows no script, two neighbours at a time in the two
// lanes of SSE2 registers, without a branch until the earliest is chosen: whether the pair
// approaches and which of its anchors is later are data, not jumps (the scalar loop
// mispredicted them about every other neighbour). Both spheres are taken to the later anchor
// (the later one by a step of zero, which changes no bit) and every operation is the scalar
// loop's in its order (the pair taken from i to j, whose relative position is exactly the
// negated canonical one when j comes first), so the contact times are the same to the last
// bit (tested). Without gravity the gravity terms are left out (adding their zeros would
// change no bit).
template <bool GRAVITY>
void EventEngine::predict_pairs_lanes(int i, double t, int skip, int64_t skip_img)
{
  double best = 1e300;
  int bj = -1;
  int64_t bimg = 0;
  const NeighbourList &nbi = nb_[i];
  const size_t nn = nbi.size();
  if (!voided(i) && nn > 0) {
    const Sphere &si = sp_[i];
    const double *len = local_ ? plen_ : len_;
    const __m128d len0 = _mm_set1_pd(len[0]), len1 = _mm_set1_pd(len[1]),
                  len2 = _mm_set1_pd(len[2]);
    const __m128d half = _mm_set1_pd(0.5), zero = _mm_setzero_pd();
    const __m128d sign = _mm_set1_pd(-0.0);
    const __m128d gx = _mm_set1_pd(g_[0]), gy = _mm_set1_pd(g_[1]), gz = _mm_set1_pd(g_[2]);
    const __m128d xi0 = _mm_set1_pd(si.x[0]), xi1 = _mm_set1_pd(si.x[1]),
                  xi2 = _mm_set1_pd(si.x[2]);
    const __m128d vi0 = _mm_set1_pd(si.v[0]), vi1 = _mm_set1_pd(si.v[1]),
                  vi2 = _mm_set1_pd(si.v[2]);
    const __m128d ti = _mm_set1_pd(si.t), texi = _mm_set1_pd(si.texit);
    const __m128d ri = _mm_set1_pd(radius[i]);
    const __m128d two = _mm_set1_pd(2.0), margin = _mm_set1_pd(1.0 + 1e-9),
                  tiny = _mm_set1_pd(1e-12);
    if (cand_.size() < nn + 2) cand_.resize(nn + 2);
    Candidate *cand = cand_.data();
    int nc = 0;
    for (size_t k = 0; k < nn; k += 2) {
      const Neighbour &e0 = nbi[k], &e1 = nbi[k + 1 < nn ? k + 1 : k];
      const int j0 = e0.j, j1 = e1.j;
      const Sphere &s0 = sp_[j0], &s1 = sp_[j1];
      // j's image offsets
      // (k L per dimension, without a branch: a pair across a periodic boundary is data)
      const auto lane_offset = [&](int d, __m128d l) {
        return _mm_mul_pd(
            _mm_cvtepi32_pd(_mm_setr_epi32(image_field(e0.img, d), image_field(e1.img, d), 0, 0)),
            l);
      };
      const __m128d o0 = lane_offset(0, len0), o1 = lane_offset(1, len1), o2 = lane_offset(2, len2);
      // the neighbours' states, one per lane
      const __m128d a01 = _mm_loadu_pd(s0.x), b01 = _mm_loadu_pd(s1.x);
      const __m128d a2v0 = _mm_loadu_pd(s0.x + 2), b2v0 = _mm_loadu_pd(s1.x + 2);
      const __m128d av12 = _mm_loadu_pd(s0.v + 1), bv12 = _mm_loadu_pd(s1.v + 1);
      const __m128d att = _mm_loadu_pd(&s0.t), btt = _mm_loadu_pd(&s1.t);
      __m128d xj0 = _mm_unpacklo_pd(a01, b01), xj1 = _mm_unpackhi_pd(a01, b01);
      __m128d xj2 = _mm_unpacklo_pd(a2v0, b2v0), vj0 = _mm_unpackhi_pd(a2v0, b2v0);
      __m128d vj1 = _mm_unpacklo_pd(av12, bv12), vj2 = _mm_unpackhi_pd(av12, bv12);
      const __m128d tj = _mm_unpacklo_pd(att, btt), texj = _mm_unpackhi_pd(att, btt);
      const __m128d sig = _mm_add_pd(ri, _mm_set_pd(radius[j1], radius[j0]));
      // both at the later anchor T: x + v h + g h^2 / 2 (h = 0 for the later one)
      const __m128d T = _mm_max_pd(tj, ti);
      const __m128d hi = _mm_sub_pd(T, ti), hj = _mm_sub_pd(T, tj);
      // a += b f per component
      const auto add_scaled = [](__m128d &a0, __m128d &a1, __m128d &a2, __m128d b0, __m128d b1,
                                 __m128d b2, __m128d f) {
        a0 = _mm_add_pd(a0, _mm_mul_pd(b0, f));
        a1 = _mm_add_pd(a1, _mm_mul_pd(b1, f));
        a2 = _mm_add_pd(a2, _mm_mul_pd(b2, f));
      };
      __m128d pi0 = xi0, pi1 = xi1, pi2 = xi2, ui0 = vi0, ui1 = vi1, ui2 = vi2;
      add_scaled(pi0, pi1, pi2, vi0, vi1, vi2, hi);
      add_scaled(xj0, xj1, xj2, vj0, vj1, vj2, hj);
      if (GRAVITY) {
        const __m128d hhi = _mm_mul_pd(_mm_mul_pd(half, hi), hi);
        const __m128d hhj = _mm_mul_pd(_mm_mul_pd(half, hj), hj);
        add_scaled(pi0, pi1, pi2, gx, gy, gz, hhi);
        add_scaled(ui0, ui1, ui2, gx, gy, gz, hi);
        add_scaled(xj0, xj1, xj2, gx, gy, gz, hhj);
        add_scaled(vj0, vj1, vj2, gx, gy, gz, hj);
      }
      // dx = (x_j - x_i) + off and dv = v_j - v_i: the negation of the canonical pair's (first
      // sphere a, dx = (x_b - x_a) + off_ab) when j comes first, exactly, and so the same
      // contact time
      const __m128d dx0 = _mm_add_pd(_mm_sub_pd(xj0, pi0), o0);
      const __m128d dx1 = _mm_add_pd(_mm_sub_pd(xj1, pi1), o1);
      const __m128d dx2 = _mm_add_pd(_mm_sub_pd(xj2, pi2), o2);
      const __m128d dv0 = _mm_sub_pd(vj0, ui0);
      const __m128d dv1 = _mm_sub_pd(vj1, ui1);
      const __m128d dv2 = _mm_sub_pd(vj2, ui2);
      // pair_contact_time, operation for operation
      const __m128d b =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx0, dv0), _mm_mul_pd(dx1, dv1)), _mm_mul_pd(dx2, dv2));
      const __m128d c = _mm_sub_pd(
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx0, dx0), _mm_mul_pd(dx1, dx1)), _mm_mul_pd(dx2, dx2)),
          _mm_mul_pd(sig, sig));
      const __m128d a =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(dv0, dv0), _mm_mul_pd(dv1, dv1)), _mm_mul_pd(dv2, dv2));
      const __m128d disc = _mm_sub_pd(_mm_mul_pd(b, b), _mm_mul_pd(a, c));
      const __m128d touching = _mm_cmple_pd(c, zero);
      const __m128d meets =
          _mm_and_pd(_mm_cmplt_pd(b, zero), _mm_or_pd(touching, _mm_cmpge_pd(disc, zero)));
      // a contact at or after either shell's exit does not count, and the root is at least
      // c / (-2 b): pairs that cannot meet before lim = min(exits) are dropped here, without
      // the square root and division (with a margin far above their round-off)
      const __m128d lim = _mm_min_pd(texi, texj);
      const __m128d reach = _mm_add_pd(_mm_mul_pd(_mm_sub_pd(lim, T), margin),
                                       _mm_mul_pd(tiny, _mm_andnot_pd(sign, lim)));
      const __m128d soon = _mm_or_pd(
          touching, _mm_cmplt_pd(c, _mm_mul_pd(_mm_mul_pd(two, _mm_xor_pd(b, sign)), reach)));
      const int keep = _mm_movemask_pd(_mm_and_pd(meets, soon));
      // the candidates, appended without a branch
      Candidate *q = cand + nc;
      _mm_storel_pd(&q->T, T);
      _mm_storel_pd(&q->b, b);
      _mm_storel_pd(&q->c, c);
      _mm_storel_pd(&q->a, a);
      _mm_storel_pd(&q->lim, lim);
      q->k = static_cast<int>(k);
      nc += keep & 1;
      q = cand + nc;
      _mm_storeh_pd(&q->T, T);
      _mm_storeh_pd(&q->b, b);
      _mm_storeh_pd(&q->c, c);
      _mm_storeh_pd(&q->a, a);
      _mm_storeh_pd(&q->lim, lim);
      q->k = static_cast<int>(k + 1 < nn ? k + 1 : k);
      nc += (keep >> 1) & 1;
    }
    // the roots of the few that may meet, as pair_contact_time computes them; the earliest,
    // among equal times the lowest index; the partner just collided with and voided spheres
    // excluded
    for (int m = 0; m < nc; m++) {
      const Candidate &q = cand[m];
      double tc = q.T;
      if (q.c > 0.0) tc = q.T + contact_root(q.b, q.c, q.a);
      tc = std::max(tc, t);
      if (tc >= q.lim) continue;
      const Neighbour &e = nbi[q.k];
      if (tc < best || (tc == best && e.j < bj)) {
        if ((e.j == skip && e.img == skip_img) || voided(e.j)) continue;
        best = tc;
        bj = e.j;
        bimg = e.img;
      }
    }
  }
  pt_[i] = best;
  pj_[i] = best < 1e300 ? bj : -1;
  pimg_[i] = bimg;
  pcount_[i] = bj >= 0 ? count_[bj] : 0;
}
#endif

// Sphere i's next contact with source s from time t on. Sources are searched in windows of
// source_horizon steps counted from the sphere's anchor (its last change of trajectory), so
// that the contact found depends only on the trajectory, not on when it is asked; a window
// without contact ends with a RECHECK event that searches the next one.
void EventEngine::predict_source(int i, int s, double t, bool may_defer)
{
  double &ts = st_[static_cast<size_t>(i) * ns_ + s];
  int &which = swhich_[static_cast<size_t>(i) * ns_ + s];
  ts = 1e300;
  if (scripted(i)) return;    // its wall contacts are in its script
  // a source out of reach of the sphere's shell: nothing until the shell is rebuilt
  char &gate = gate_[static_cast<size_t>(i) * ns_ + s];
  if (!gate) gate = sources_[s]->may_reach(&c_[3 * i], radius[i], delta_) ? 1 : 2;
  if (gate == 2) {
    which = GATED;
    return;
  }
  const double a = sp_[i].t, H = params_.source_horizon * T_;
  // (at the anchor itself, after the sphere's own events, the first window: no quotient)
  double k = t == a ? 0.0 : count_floor((t - a) / H);
  if (!(k >= 0.0)) k = 0.0;
  double w0 = a + k * H, w1 = a + (k + 1.0) * H;
  if (w1 <= t) {    // t lies on a window's end (round-off): the next window
    w0 = w1;
    w1 = a + (k + 2.0) * H;
  }
  double xl[3], vl[3];
  state_at(i, w0, xl, vl);
  int w = 0;
  // the sphere's next other event: a search for contacts after it may wait (the source then
  // asks to be called again when the contact could first come; what it finds then is the
  // same, so only the work moves)
  double next = 1e300;
  if (may_defer && params_.defer_sources) {
    next = std::min(sp_[i].texit, pj_[i] >= 0 ? pt_[i] : 1e300);
    const double *sti = &st_[static_cast<size_t>(i) * ns_];
    for (int q = 0; q < ns_; q++)
      if (q != s) next = std::min(next, sti[q]);
  }
  sources_[s]->defer = next;
  int skipbuf[8], nskip = 0;
  if (has_excl(i))
    for (const Excl &e : excl_[i])
      if (e.j == -1 - s && nskip < 8) skipbuf[nskip++] = static_cast<int>(e.img);
  sources_[s]->skip = skipbuf;
  sources_[s]->nskip = nskip;
  const double tc = sources_[s]->predict(i, w0, w1, xl, vl, radius[i], w);
  sources_[s]->nskip = 0;
  if (tc >= w0 && tc < w1) {
    ts = std::max(tc, t);
    which = w;
    return;
  }
  which = EventSource::RECHECK;
  ts = w1;
  // the source may know the sphere clear of it for longer: the re-check comes at the start of
  // the window that holds that time (each window skipped would have found nothing, so the
  // contacts found, and every bit, stay the same)
  const double clear = tc < 0.0 ? sources_[s]->clear_until() : -1.0;
  if (clear > w1) {
    if (!(clear < 1e300)) {
      ts = 1e300;    // never, on this trajectory
      return;
    }
    // (any window start at or before the clear time will do: a product, not a quotient)
    double kc = count_floor((clear - a) * inv_window_);
    if (a + kc * H > clear) kc -= 1.0;
    const double wc = a + kc * H;
    if (wc > w1) ts = wc;
  }
}

// Everything of sphere i from time t on (after a change of its trajectory or shell).
void EventEngine::predict(int i, double t, int skip, int64_t skip_img)
{
  predict_shell(i, t);
  predict_pairs(i, t, skip, skip_img);
  for (int s = 0; s < ns_; s++) predict_source(i, s, t, true);
  update_key(i);
}

/* ----------------------------------------------------------------------
   events
------------------------------------------------------------------------- */

void EventEngine::record(int i, double t, int64_t partner, int64_t img)
{
  if (!local_ || !record_) return;
  HistoryEvent e;
  e.t = t;
  for (int d = 0; d < 3; d++) {
    e.x[d] = sp_[i].x[d];
    e.v[d] = sp_[i].v[d];
    e.w[d] = w[3 * i + d];
  }
  e.partner = partner;
  unpack_image(img, e.pimg);
  hist_[i].push_back(e);
}

// The scripted sphere i takes the state of its next script event.
void EventEngine::follow_script(int i, StepStats &st)
{
  const HistoryEvent &e = script_[i][spos_[i]++];
  for (int d = 0; d < 3; d++) {
    sp_[i].x[d] = e.x[d];
    sp_[i].v[d] = e.v[d];
    w[3 * i + d] = e.w[d];
  }
  sp_[i].t = e.t;
  last_collision[i] = epoch_ + e.t;
  count_[i]++;
  events[i]++;
  if (record_) hist_[i].push_back(e);
  st.script_events++;
}

// If the scripted sphere i's next event is this collision (same time, partner and image), it
// takes it now.
bool EventEngine::consume_script(int i, double t, int64_t partner, int64_t img, StepStats &st)
{
  if (spos_[i] >= static_cast<int>(script_[i].size()) || script_time(i) != t) return false;
  const HistoryEvent &e = script_[i][spos_[i]];
  int k[3];
  unpack_image(img, k);
  if (e.partner != partner || e.pimg[0] != k[0] || e.pimg[1] != k[1] || e.pimg[2] != k[2])
    return false;
  follow_script(i, st);
  return true;
}

void EventEngine::collide(int i, StepStats &st)
{
  const double t = queue_.key(i);
  // the canonical order: a before b, b in image img relative to a
  int a = i, b = pj_[i];
  int64_t img = pimg_[i];
  if (!first(a, b)) {
    std::swap(a, b);
    img = negate_image(img);
  }
  // a sphere that meets a sleeping group wakes it (the impact is then resolved over it)
  if (nasleep_ > 0)
    for (int k : {a, b})
      if (asleep(k)) wake_island(asleep_[k] - 1, t, nullptr, nullptr, st);
  // the neighbours of both, whose states the predictions below read, are fetched meanwhile
  for (const Neighbour &e : nb_[a]) HS_PREFETCH(&sp_[e.j]);
  for (const Neighbour &e : nb_[b]) HS_PREFETCH(&sp_[e.j]);
  const bool sa = scripted(a), sb = scripted(b);
  double xa[3], va[3], xb[3], vb[3], wa[3] = {0.0, 0.0, 0.0}, wb[3] = {0.0, 0.0, 0.0}, off[3];
  state_at(a, t, xa, va);
  state_at(b, t, xb, vb);
  offset(img, off);
  const double dx[3] = {xb[0] + off[0] - xa[0], xb[1] + off[1] - xa[1], xb[2] + off[2] - xa[2]};
  const double dist = std::sqrt(dot3(dx, dx));
  const double nrm[3] = {dx[0] / dist, dx[1] / dist, dx[2] / dist};
  const double un = (va[0] - vb[0]) * nrm[0] + (va[1] - vb[1]) * nrm[1] + (va[2] - vb[2]) * nrm[2];

  // statistics count each collision once: where a is owned (every rank in replicated mode)
  const bool tally = !local_ || owned[a];
  const int ta = type[a], tb = type[b];
  double en = coeffs_ ? coeffs_->e_n(ta, tb) : 1.0;
  double et = (coeffs_ && params_.spin) ? coeffs_->e_t(ta, tb) : 1.0;
  const double tabs = epoch_ + t;
  // a pair that collides again and again in one step is captured: this collision is plastic
  // and the pair is held by the contact solve from the next step on
  const bool cap = params_.contacts && !local_ && count_hit({tag[a], tag[b], img});
  if (cap) {
    en = 0.0;
    if (tally) st.captures++;
  } else if (events[a] >= params_.max_events_particle || events[b] >= params_.max_events_particle) {
    en = et = 1.0;
    if (tally) st.cap_hits++;
  } else if (en != 1.0) {
    if (std::fabs(un) < params_.vmin) {
      en = 1.0;
      if (tally) st.vmin_hits++;
    } else if (params_.tc > 0.0 &&
               (tabs - last_collision[a] < params_.tc || tabs - last_collision[b] < params_.tc)) {
      en = 1.0;
      if (tally) st.tc_hits++;
    }
  }
  if (any_excl_ && !local_ && (has_excl(a) || has_excl(b)) &&
      group_impact(a, b, img, -1, 0, t, en, st))
    return;
  const bool spin = params_.spin && et != 1.0;
  if (spin)    // the spins only when they take part
    for (int d = 0; d < 3; d++) {
      wa[d] = w[3 * a + d];
      wb[d] = w[3 * b + d];
    }
  Resistance rs;
  if (spin) pair_resistance(a, b, rs.roll, rs.twist);
  CollisionResult res = collide_spheres(nrm, mass[a], mass[b], radius[a], radius[b], va, vb,
                                        spin ? wa : nullptr, spin ? wb : nullptr, en, et, spin,
                                        spin ? coeffs_->friction(ta, tb) : INF, rs);
  if (tally) {
    st.dissipated += res.dissipated;
    st.collisions++;
  }
  if (owned[a]) {
    // r_ab = x_a - x_b = -dx, impulse J on a
    const double *J = res.impulse;
    st.virial[0] -= dx[0] * J[0];
    st.virial[1] -= dx[1] * J[1];
    st.virial[2] -= dx[2] * J[2];
    st.virial[3] -= dx[0] * J[1];
    st.virial[4] -= dx[0] * J[2];
    st.virial[5] -= dx[1] * J[2];
  }
  // the spheres that move on their own take the outcome; a scripted one takes its script's
  // event if that is this collision (its owner computed the same), else it is left alone
  const int64_t img_ba = negate_image(img);
  for (int k : {a, b}) {
    const bool isa = k == a;
    if (isa ? sa : sb) {
      if (!consume_script(k, t, tag[isa ? b : a], isa ? img : img_ba, st)) {
        // the owner did not see this collision: this round disagrees from here on, and a
        // script that ignores a sphere could crush it against a wall without end; the
        // scripted sphere is ignored for the rest of the round
        st.conflicts++;
        st.first_conflict = std::min(st.first_conflict, t);
        void_[k] = 1;
      }
      continue;
    }
    const double *xk = isa ? xa : xb, *vk = isa ? va : vb, *wk = isa ? wa : wb;
    for (int d = 0; d < 3; d++) {
      sp_[k].x[d] = xk[d];
      sp_[k].v[d] = vk[d];
      if (spin) w[3 * k + d] = wk[d];
    }
    sp_[k].t = t;
    last_collision[k] = tabs;
    count_[k]++;
    if (++events[k] > st.max_events && (!local_ || owned[k])) {
      st.max_events = events[k];
      st.max_events_index = k;
    }
    record(k, t, tag[isa ? b : a], isa ? img : img_ba);
  }
  if (local_) {
    if (owned[a]) met_[b] = 1;
    if (owned[b]) met_[a] = 1;
  }
  if (any_excl_) {
    release(a);
    release(b);
  }
  if (cap) {
    // the two now move together along the normal: nothing between them until one of them
    // meets something else
    exclude(a, b, img);
    exclude(b, a, img_ba);
    Memo &m = memo_[{tag[a], tag[b], img}];
    m.captured = true;
  }
  // the pair itself separates: it cannot meet again before one of them has another event.
  // Shells first: each pair prediction needs both spheres' exit times.
  // Then the pairs, then the sources, which may leave a search for later when the sphere's
  // next event comes first.
  predict_shell(a, t);
  predict_shell(b, t);
  predict_pairs(a, t, b, img);
  predict_pairs(b, t, a, img_ba);
  for (int s = 0; s < ns_; s++) {
    predict_source(a, s, t, true);
    predict_source(b, s, t, true);
  }
  update_key(a);
  update_key(b);
}

// A scripted sphere's next script event has come up.
void EventEngine::script_event(int i, StepStats &st)
{
  const double t = queue_.key(i);
  if (spos_[i] >= static_cast<int>(script_[i].size())) {
    // released: from now on it moves on its own (its trajectory stays as it is)
    scripted_[i] = 0;
    predict(i, t);
    return;
  }
  // a sphere that predicted its contact with i at this very time collides first (and so
  // takes i's event if the script agrees)
  for (const Neighbour &e : nb_[i]) {
    const int p = e.j;
    if (kind_[p] == PAIR && queue_.key(p) == t && pj_[p] == i && pcount_[p] == count_[i] &&
        pimg_[p] == negate_image(e.img) && !voided(i)) {
      collide(p, st);
      break;
    }
  }
  if (spos_[i] < static_cast<int>(script_[i].size()) && script_time(i) == t) {
    follow_script(i, st);
    predict(i, t);
  }
}

void EventEngine::collide_source(int i, int s, StepStats &st)
{
  const double t = queue_.key(i);
  const size_t k = static_cast<size_t>(i) * ns_ + s;
  if (swhich_[k] == EventSource::RECHECK) {
    // the source found nothing up to here: it looks further, nothing else changes
    st.rechecks++;
    predict_source(i, s, t, true);
    update_key(i);
    return;
  }
  if (any_excl_ && !local_ && has_excl(i) && group_impact(i, -1, 0, s, swhich_[k], t, -1.0, st))
    return;
  advance(i, t);
  const bool tally = !local_ || owned[i];
  SourceContact c;
  c.tally = tally;
  c.vmin = params_.vmin;
  c.spin = params_.spin;
  c.capped = events[i] >= params_.max_events_particle;
  c.tc_recent = params_.tc > 0.0 && epoch_ + t - last_collision[i] < params_.tc;
  const SourceResult res =
      sources_[s]->resolve(i, t, swhich_[k], sp_[i].x, sp_[i].v, &w[3 * i], mass[i], radius[i], c);
  if (tally) {
    st.dissipated += res.dissipated;
    if (res.guard == 1) st.vmin_hits++;
    if (res.guard == 2) st.tc_hits++;
    if (res.guard == 3) st.cap_hits++;
    st.source_events++;
  }
  last_collision[i] = epoch_ + t;
  count_[i]++;
  if (++events[i] > st.max_events && tally) {
    st.max_events = events[i];
    st.max_events_index = i;
  }
  if (any_excl_) release(i);
  if (params_.contacts && !local_ && sources_[s]->capturable(swhich_[k]) &&
      count_hit({tag[i], -1 - s, swhich_[k]}))
    capture_source(i, s, swhich_[k], t, st);
  record(i, t, -1 - s, ZERO_IMAGE);
  predict(i, t);
}

/* ----------------------------------------------------------------------
   steps
------------------------------------------------------------------------- */

bool EventEngine::need_fresh(double T, const double *g, double t0) const
{
  if (fresh_ || sp_.size() != static_cast<size_t>(n)) return true;
  if (ns_ != static_cast<int>(sources_.size())) return true;
  for (int d = 0; d < 3; d++) {
    if ((g ? g[d] : 0.0) != g_[d]) return true;
    if (periodic_[d] && (lo_[d] != boxlo_[d] || hi_[d] != boxhi_[d])) return true;
    if (periodic_[d] != (len_[d] != 0.0)) return true;
  }
  // the step must continue the last one
  if (std::fabs(t0 - (epoch_ + tend_)) > 1e-9 * T + 1e-14 * std::fabs(t0)) return true;
  if (promised_ && !promised_props_ && !local_) return false;    // the caller compared them
  for (int i = 0; i < n; i++)
    if (radius[i] != rprev_[i] || mass[i] != mprev_[i] || type[i] != tprev_[i] ||
        mask[i] != maskprev_[i])
      return true;
  return false;
}

void EventEngine::start_fresh(double T, const double *g, double t0)
{
  // local mode may keep its epoch and take the anchors as given; otherwise everything is
  // anchored at t0, the new epoch
  const bool keep = local_ && keep_epoch_;
  if (!keep) epoch_ = t0;
  const double tnow = keep ? t0 - epoch_ : 0.0;
  tend_ = tnow;
  for (int d = 0; d < 3; d++) {
    g_[d] = g ? g[d] : 0.0;
    boxlo_[d] = lo_[d];
    boxhi_[d] = hi_[d];
    len_[d] = periodic_[d] ? hi_[d] - lo_[d] : 0.0;
  }
  gabs_ = std::sqrt(dot3(g_, g_));
  ns_ = static_cast<int>(sources_.size());
  some_soft_ = coeffs_ && !coeffs_->all_hard();
  // the engine's own positions lie in the periodic box, wrapped as LAMMPS wraps atoms (so that
  // a run started from a restart file, whose atoms LAMMPS has wrapped, starts from the same
  // state); shift_ holds the image each sphere is handed out in
  sp_.resize(n);
  shift_.assign(3 * static_cast<size_t>(n), 0);
  soff_.assign(3 * static_cast<size_t>(n), 0.0);
  if (local_)
    for (int i = 0; i < n; i++)
      for (int d = 0; d < 3; d++) soff_[3 * i + d] = image[3 * i + d] * plen_[d];
  for (int i = 0; i < n; i++) {
    for (int d = 0; d < 3; d++) {
      double c = x[3 * i + d];
      if (len_[d] > 0.0 && !local_) {
        int &k = shift_[3 * i + d];
        if (c < lo_[d]) {
          c += len_[d];
          k = -1;
        }
        if (c >= hi_[d]) {
          c -= len_[d];
          c = std::max(c, lo_[d]);
          k = 1;
        }
      }
      sp_[i].x[d] = c;
      sp_[i].v[d] = v[3 * i + d];
    }
    sp_[i].t = keep ? anchor_t[i] : 0.0;
    sp_[i].texit = 1e300;
  }
  count_.assign(n, 0);
  rprev_ = radius;
  mprev_ = mass;
  tprev_ = type;
  maskprev_ = mask;
  pt_.assign(n, 1e300);
  pj_.assign(n, -1);
  pimg_.assign(n, 0);
  pcount_.assign(n, 0);
  st_.assign(static_cast<size_t>(n) * ns_, 1e300);
  swhich_.assign(static_cast<size_t>(n) * ns_, 0);
  kind_.assign(n, NONE);
  queue_.reset(n, tnow, queue_width(n));

  rmax_ = 0.0;
  double rsum = 0.0;
  for (int i = 0; i < n; i++) {
    rmax_ = std::max(rmax_, radius[i]);
    rsum += radius[i];
  }
  delta_ = params_.shell * (rbar_ > 0.0 ? rbar_ : (n ? rsum / n : 0.0));
  if (!(delta_ > 0.0)) delta_ = 1.0;    // point particles never collide: any shell will do

  // the grid covers the box (periodic dimensions) or the box and the spheres (others)
  // shells about where the spheres are now
  c_.resize(3 * static_cast<size_t>(n));
  for (int i = 0; i < n; i++) {
    double vl[3];
    state_at(i, tnow, &c_[3 * i], vl);
  }
  build_grid();
  if (nb_.size() < static_cast<size_t>(n)) nb_.resize(n);
  for (int i = 0; i < n; i++) nb_[i].clear();
  for (int i = 0; i < n; i++) {
    double cs[3];
    for (int d = 0; d < 3; d++) cs[d] = c_[3 * i + d] + soff_[3 * i + d];
    grid_.insert(i, cs);
    link(i);    // links i with the spheres filed before it
  }

  const double zero[3] = {0.0, 0.0, 0.0};
  for (EventSource *s : sources_) s->begin_drift(epoch_, T, g ? g : zero);
  gate_.assign(static_cast<size_t>(n) * ns_, 0);
  for (int i = 0; i < n; i++) predict_shell(i, tnow);
  for (int i = 0; i < n; i++) {
    for (int s = 0; s < ns_; s++) predict_source(i, s, tnow);
    predict_pairs(i, tnow, -1, 0);
    update_key(i);
  }
  fresh_ = false;
  keep_epoch_ = false;
  first_ = false;
}

// An empty grid over the box (periodic dimensions) or the box and every shell centre (others).
void EventEngine::build_grid()
{
  double glo[3], ghi[3];
  for (int d = 0; d < 3; d++) {
    glo[d] = lo_[d];
    ghi[d] = hi_[d];
    if (!periodic_[d])
      for (int i = 0; i < n; i++) {
        glo[d] = std::min(glo[d], c_[3 * i + d] + soff_[3 * i + d]);
        ghi[d] = std::max(ghi[d], c_[3 * i + d] + soff_[3 * i + d]);
      }
  }
  grid_.build(glo, ghi, periodic_, 2.0 * (rmax_ + delta_), n);
}

void EventEngine::remap(const std::vector<int> &old_of_new)
{
  const int nn = static_cast<int>(old_of_new.size());
  const int nold = static_cast<int>(sp_.size());
  if (fresh_ || !local_ || nn != n || ns_ != static_cast<int>(sources_.size()) || nold == 0) {
    fresh_ = true;
    keep_epoch_ = !first_;
    return;
  }
  const double t = tend_;
  std::vector<int> new_of_old(nold, -1);
  for (int k = 0; k < nn; k++)
    if (old_of_new[k] >= 0) new_of_old[old_of_new[k]] = k;

  std::vector<Sphere> sp2(nn);
  std::vector<double> c2(3 * static_cast<size_t>(nn)), pt2(nn, 1e300),
      st2(static_cast<size_t>(nn) * ns_, 1e300), wp2(3 * static_cast<size_t>(nn), 0.0);
  std::vector<uint32_t> count2(nn, 0), pcount2(nn, 0);
  std::vector<int> pj2(nn, -1), sw2(static_cast<size_t>(nn) * ns_, 0);
  std::vector<int64_t> pimg2(nn, 0);
  std::vector<NeighbourList> nb2(nn);
  std::vector<char> todo(nn, 0);    // 1: new, 2: kept but its pair partner is gone
  for (int k = 0; k < nn; k++) {
    const int o = old_of_new[k];
    if (o < 0) {
      Sphere &p = sp2[k];
      for (int d = 0; d < 3; d++) {
        p.x[d] = x[3 * k + d];
        p.v[d] = v[3 * k + d];
      }
      p.t = anchor_t[k];
      p.texit = 1e300;
      todo[k] = 1;
      continue;
    }
    sp2[k] = sp_[o];
    for (int d = 0; d < 3; d++) {
      c2[3 * k + d] = c_[3 * o + d];
      wp2[3 * k + d] = wprev_.size() > 3 * static_cast<size_t>(o) + d ? wprev_[3 * o + d] : 0.0;
    }
    count2[k] = count_[o];
    for (int q = 0; q < ns_; q++) {
      st2[static_cast<size_t>(k) * ns_ + q] = st_[static_cast<size_t>(o) * ns_ + q];
      sw2[static_cast<size_t>(k) * ns_ + q] = swhich_[static_cast<size_t>(o) * ns_ + q];
    }
    if (pj_[o] >= 0) {
      if (new_of_old[pj_[o]] >= 0) {
        pj2[k] = new_of_old[pj_[o]];
        pt2[k] = pt_[o];
        pimg2[k] = pimg_[o];
        pcount2[k] = pcount_[o];
      } else
        todo[k] = 2;
    }
    for (const Neighbour &e : nb_[o])
      if (new_of_old[e.j] >= 0) nb2[k].push_back({new_of_old[e.j], -1, e.img});
  }
  // the mirror entries' places in the kept lists
  for (int k = 0; k < nn; k++)
    for (Neighbour &e : nb2[k]) {
      const NeighbourList &l = nb2[e.j];
      const int64_t back = negate_image(e.img);
      for (size_t q = 0; q < l.size(); q++)
        if (l[q].j == k && l[q].img == back) {
          e.back = static_cast<int>(q);
          break;
        }
    }
  sp_.swap(sp2);
  c_.swap(c2);
  pt_.swap(pt2);
  st_.swap(st2);
  wprev_.swap(wp2);
  count_.swap(count2);
  pcount_.swap(pcount2);
  pj_.swap(pj2);
  swhich_.swap(sw2);
  gate_.assign(static_cast<size_t>(nn) * ns_, 0);
  pimg_.swap(pimg2);
  nb_.swap(nb2);
  shift_.assign(3 * static_cast<size_t>(nn), 0);
  rprev_ = radius;
  mprev_ = mass;
  tprev_ = type;
  maskprev_ = mask;
  soff_.assign(3 * static_cast<size_t>(nn), 0.0);
  for (int i = 0; i < nn; i++)
    for (int d = 0; d < 3; d++) soff_[3 * i + d] = image[3 * i + d] * plen_[d];
  for (int i = 0; i < nn; i++) {
    rmax_ = std::max(rmax_, radius[i]);
    if (todo[i] == 1) {
      double vl[3];
      state_at(i, t, &c_[3 * i], vl);
    }
  }
  // the grid anew over every shell centre; kept spheres first, new ones linked as filed
  build_grid();
  for (int pass = 0; pass < 2; pass++)
    for (int i = 0; i < nn; i++) {
      if ((todo[i] == 1) != (pass == 1)) continue;
      double cs[3];
      for (int d = 0; d < 3; d++) cs[d] = c_[3 * i + d] + soff_[3 * i + d];
      grid_.insert(i, cs);
      if (pass == 1) link(i);
    }
  kind_.assign(nn, NONE);
  queue_.reset(nn, tend_, queue_width(nn));
  for (int i = 0; i < nn; i++)
    if (todo[i] == 1) predict_shell(i, t);
  for (int i = 0; i < nn; i++) {
    if (todo[i] == 1)
      for (int q = 0; q < ns_; q++) predict_source(i, q, t);
    if (todo[i]) predict_pairs(i, t, -1, 0);
    update_key(i);
  }
}

// Spheres that something outside the engine changed since the last step are taken as they are
// now (time t) and predicted again; spheres that were moved get new shells.
void EventEngine::rebase(double t, StepStats &st)
{
  dirty_.clear();
  if (local_) {
    // local mode: the caller passes every sphere's anchor; those that differ from ours (kicked,
    // moved, or a ghost whose owner says otherwise) are taken as given
    for (int i = 0; i < n; i++) {
      Sphere &p = sp_[i];
      const double *xi = &x[3 * i], *vi = &v[3 * i], *wi = &w[3 * i], *wp = &wprev_[3 * i];
      if (p.t == anchor_t[i] && p.x[0] == xi[0] && p.x[1] == xi[1] && p.x[2] == xi[2] &&
          p.v[0] == vi[0] && p.v[1] == vi[1] && p.v[2] == vi[2] && wp[0] == wi[0] &&
          wp[1] == wi[1] && wp[2] == wi[2])
        continue;
      for (int d = 0; d < 3; d++) {
        p.x[d] = xi[d];
        p.v[d] = vi[d];
      }
      p.t = anchor_t[i];
      count_[i]++;
      rebuild(i, t, st);
      dirty_.push_back(i);
    }
  } else {
    const bool has_a = accel.size() == 3 * static_cast<size_t>(n);
    for (int m = 0, mend = promised_ ? static_cast<int>(promised_list_.size()) : n; m < mend; m++) {
      const int i = promised_ ? promised_list_[m] : m;
      const double *xi = &x[3 * i], *vi = &v[3 * i], *xo = &xout_[3 * i], *vo = &vout_[3 * i];
      // as handed out (the common case: one test without branches)
      if ((xi[0] == xo[0]) & (xi[1] == xo[1]) & (xi[2] == xo[2]) & (vi[0] == vo[0]) &
          (vi[1] == vo[1]) & (vi[2] == vo[2]))
        continue;
      bool moved = false;
      for (int d = 0; d < 3; d++) {
        if (xi[d] == xo[d]) continue;
        if (len_[d] > 0.0) {
          // wrapped through a periodic boundary: only the image the sphere is handed out in
          // changes, the engine's own state (and so the dynamics) does not
          const double k = std::round((xi[d] - xo[d]) / len_[d]);
          if (k != 0.0 &&
              std::fabs(xi[d] - xo[d] - k * len_[d]) <= 1e-12 * (std::fabs(xo[d]) + len_[d])) {
            shift_[3 * i + d] += static_cast<int>(k);
            continue;
          }
        }
        moved = true;
      }
      if (!moved && vi[0] == vo[0] && vi[1] == vo[1] && vi[2] == vo[2]) continue;
      if (asleep(i)) {
        // a sleeping sphere was handed out held (its forces' half kick off): the caller's two
        // half kicks bring it back to that; anything else (moved, a new velocity) wakes it
        bool held = !moved;
        for (int d = 0; d < 3 && held; d++) {
          const double a = has_a ? accel[3 * i + d] : 0.0;
          held = std::fabs(vi[d] - vo[d] - a * T_) <= 1e-9 * (gabs_ + std::fabs(a)) * T_ + 1e-300;
        }
        if (held) continue;
        wake_req_.push_back(asleep_[i] - 1);
      }
      dirty_.push_back(i);
      if (moved) {
        for (int d = 0; d < 3; d++) {
          sp_[i].x[d] = xi[d];
          shift_[3 * i + d] = 0;
        }
        sp_[i].t = t;
      } else
        advance(i, t);
      for (int d = 0; d < 3; d++) sp_[i].v[d] = vi[d];
      count_[i]++;
      if (moved) rebuild(i, t, st);
    }
  }
  st.rebased += static_cast<int64_t>(dirty_.size());
  for (int i : dirty_) predict_shell(i, t);
  for (int i : dirty_) {
    for (int s = 0; s < ns_; s++) predict_source(i, s, t);
    predict_pairs(i, t, -1, 0);
    update_key(i);
  }
}

StepStats EventEngine::step(double T, const double *g, double t0)
{
  StepStats st;
  events.assign(n, 0);
  for (EventSource *s : sources_) s->begin_step(t0, T);
  if (n == 0) {
    fresh_ = true;
    promised_ = false;
    return st;
  }
  T_ = T;
  inv_window_ = 1.0 / (params_.source_horizon * T);
  if (local_) {
    if (hist_.size() < static_cast<size_t>(n)) hist_.resize(n);
    for (int i = 0; i < n; i++) hist_[i].clear();
    met_.assign(n, 0);
    void_.assign(n, 0);
    spos_.assign(n, 0);
    if (!scripted_.empty() && scripted_.size() != static_cast<size_t>(n)) clear_scripts();
  }
  if (need_fresh(T, g, t0)) {
    // sleeping groups survive a fresh start of the predictions when nothing they rest on
    // changed (their spheres are then only taken off the queue again)
    if (nasleep_ > 0 && !(sp_.size() == static_cast<size_t>(n) && islands_valid(T, g)))
      drop_islands(memo_);
    start_fresh(T, g, t0);
    if (nasleep_ > 0) {
      sleepers_cleared_ = false;
      border_dirty_ = true;
    }
    st.reinit = true;
  } else
    rebase(tend_, st);
  const double tend = t0 + T - epoch_;
  tend_step_ = tend;
  if (params_.contacts && !local_) contact_phase(tend_, st);

  const double limit = params_.max_events_factor * (n + 100.0);
  int64_t handled = 0;
  for (;;) {
    const int i = queue_.front();
    if (i < 0 || !(queue_.key(i) < tend)) break;
    const double t = queue_.key(i);
    const int kind = kind_[i];
    if (kind == PAIR) {
      if (pcount_[i] == count_[pj_[i]] && !voided(pj_[i]) && !voided(i))
        collide(i, st);
      else {
        // the partner changed: this sphere's pairs from now on
        st.stale++;
        predict_pairs(i, t, -1, 0);
        update_key(i);
      }
    } else if (kind == SHELL) {
      // a new shell about where the sphere is; its trajectory (and so every prediction that
      // others hold with it) stays as it is
      rebuild(i, t, st);
      predict_shell(i, t);
      for (int s = 0; s < ns_; s++)
        if (swhich_[static_cast<size_t>(i) * ns_ + s] == GATED) predict_source(i, s, t);
      predict_pairs(i, t, -1, 0);
      update_key(i);
    } else if (kind == SCRIPT)
      script_event(i, st);
    else
      collide_source(i, kind, st);
    if (++handled > limit) {
      st.aborted = true;
      fresh_ = true;
      break;
    }
  }
  // the queue's days follow the rate of events (about one a day)
  events_last_ = static_cast<double>(handled);
  const double qw = queue_width(n);
  if (queue_.width() > 2.0 * qw || queue_.width() < 0.5 * qw) queue_.set_width(qw);

  // hand the spheres back at the end of the step (their own states stay where they are), in
  // the periodic images the caller keeps them in
  // (and noted as handed out, for the next step's comparison)
  xout_.resize(3 * static_cast<size_t>(n));
  vout_.resize(3 * static_cast<size_t>(n));
  for (int i = 0; i < n; i++) {
    double *xi = &x[3 * i], *vi = &v[3 * i];
    if (asleep(i)) {    // back where it is held, to the last bit, at rest after the half kick
      copy3(&x0_[3 * i], xi);
      sleeper_velocity(i, vi);
    } else
      state_at(i, tend, xi, vi);
    if (!asleep(i) && (any_excl_ || !kicked_.empty())) {
      if (i < static_cast<int>(kicked_.size()) && kicked_[i]) {
        // the solve's kick comes off: the velocity at the step end (before the caller's half
        // kick by the forces)
        const double k0 = dot3(vi, vi);
        for (int d = 0; d < 3; d++) vi[d] -= kick_[3 * i + d];
        const double de = 0.5 * mass[i] * (k0 - dot3(vi, vi));
        st.dissipated += de;
        st.contact_dissipated += de;
      }
    }
    const int *k = &shift_[3 * i];
    if (k[0] | k[1] | k[2])
      for (int d = 0; d < 3; d++) xi[d] += k[d] * len_[d];
    copy3(xi, &xout_[3 * i]);
    copy3(vi, &vout_[3 * i]);
  }
  tend_ = tend;
  if (params_.contacts && !local_) {
    // the contacts held end with the step: their spheres' predictions are made again (those
    // that left them out said 'never' where only they could have come); the kicked spheres
    // continue from what was handed out (the solve's kick off), re-anchored there
    std::vector<int> moved;
    for (int i = 0; i < n; i++) {
      if (asleep(i)) continue;    // (held again at the next step's start)
      const bool kicked = i < static_cast<int>(kicked_.size()) && kicked_[i];
      if (kicked) {
        advance(i, tend);
        for (int d = 0; d < 3; d++) sp_[i].v[d] = vout_[3 * i + d];
        count_[i]++;
      }
      if (kicked || has_excl(i)) moved.push_back(i);
    }
    for (int i = 0; i < n && any_excl_; i++) excl_[i].clear();
    any_excl_ = false;
    hits_.clear();
    for (int i : moved) predict_shell(i, tend);
    for (int i : moved) {
      for (int s = 0; s < ns_; s++) predict_source(i, s, tend);
      predict_pairs(i, tend, -1, 0);
      update_key(i);
    }
    kicked_.assign(n, 0);
  }
  if (local_) {
    clear_scripts();
    wprev_ = w;
  }
  promised_ = false;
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
  // positions in one frame (local mode: each copy in its image)
  std::vector<double> xs(x.begin(), x.begin() + 3 * static_cast<size_t>(n));
  if (local_)
    for (int i = 0; i < n; i++)
      for (int d = 0; d < 3; d++) xs[3 * i + d] += image[3 * i + d] * plen_[d];
  double glo[3], ghi[3], len[3], rmax = 0.0;
  for (int i = 0; i < n; i++) rmax = std::max(rmax, radius[i]);
  for (int d = 0; d < 3; d++) {
    glo[d] = lo_[d];
    ghi[d] = hi_[d];
    len[d] = periodic_[d] ? hi_[d] - lo_[d] : 0.0;
    if (!periodic_[d])
      for (int i = 0; i < n; i++) {
        glo[d] = std::min(glo[d], xs[3 * i + d]);
        ghi[d] = std::max(ghi[d], xs[3 * i + d]);
      }
  }
  ShellGrid grid;
  grid.build(glo, ghi, periodic_, 2.0 * rmax, n);
  for (int i = 0; i < n; i++) grid.insert(i, &xs[3 * i]);
  for (int i = 0; i < n && static_cast<int>(out.size()) < maxreport; i++) {
    if (local_ && !owned[i]) continue;    // each rank reports its own spheres' overlaps
    const double *xi = &xs[3 * i];
    grid.query(xi, radius[i] + rmax, [&](int j, const int *k, double) {
      if (j == i || (j < i && (!local_ || owned[j])) || static_cast<int>(out.size()) >= maxreport)
        return;
      if (tag[j] == tag[i]) return;
      if (coeffs_ && !coeffs_->collides(type[i], type[j])) return;    // soft pairs may overlap
      const double s = radius[i] + radius[j];
      double d[3];
      for (int q = 0; q < 3; q++) d[q] = xs[3 * j + q] + k[q] * len[q] - xi[q];
      const double depth = s - std::sqrt(dot3(d, d));
      if (depth > tol * s) out.push_back({i, j, depth});
    });
  }
  return out;
}

}    // namespace HardSphere

/* ----------------------------------------------------------------------
   enduring contacts (hs_contact_solve.h)
------------------------------------------------------------------------- */

namespace HardSphere {

void EventEngine::exclude(int i, int j, int64_t img)
{
  if (excl_.size() < static_cast<size_t>(n)) excl_.resize(n);
  if (!excluded(i, j, img)) excl_[i].push_back({j, img});
  any_excl_ = true;
}

// Sphere i's trajectory changed (an event): the contacts the solve held for it become
// collisions again, on both sides (its partners predict nothing with it before their own
// next change; i predicts them all now).
void EventEngine::release(int i)
{
  if (!has_excl(i)) return;
  for (const Excl &e : excl_[i]) {
    if (e.j < 0) continue;
    std::vector<Excl> &o = excl_[e.j];
    const int64_t back = negate_image(e.img);
    for (size_t k = 0; k < o.size(); k++)
      if (o[k].j == i && o[k].img == back) {
        o.erase(o.begin() + static_cast<long>(k));
        break;
      }
  }
  excl_[i].clear();
}

bool EventEngine::count_hit(const CKey &k)
{
  return ++hits_[k] >= params_.capture;
}

// Sphere i's contact with sub-surface 'which' of source s (position x at step time t, the step
// ending h later), found within tol radii; false when the source gives none there.
bool EventEngine::source_point(int i, int s, int which, double t, double h, const double *x,
                               double tol, SourcePoint &out) const
{
  SourcePoint pts[8];
  const int np =
      sources_[s]->contact_points(i, epoch_ + t, h, x, radius[i], tol * radius[i], pts, 8);
  for (int k = 0; k < np; k++)
    if (pts[k].which == which) {
      out = pts[k];
      return true;
    }
  return false;
}

// Sphere i collided again and again with a flat still or moving surface in this step: it is set
// to leave it at the speed with which gravity brings it back to zero gap exactly at the step's
// end, the contact is held until then and endures from the next step on.
void EventEngine::capture_source(int i, int s, int which, double t, StepStats &st)
{
  const double rem = tend_step_ - t;
  if (!(rem > 0.0)) return;
  SourcePoint pt;
  if (!source_point(i, s, which, t, rem, sp_[i].x, 1e-3, pt)) return;
  const SourcePoint *p = &pt;
  double *v = sp_[i].v;
  const double press = std::max(0.0, dot3(g_, p->n));
  const double target = 0.5 * press * rem;
  double u[3];
  for (int d = 0; d < 3; d++) u[d] = v[d] - p->vwall[d];
  const double usep = -dot3(u, p->n);
  const double dv = target - usep;    // along -n
  const double k0 = dot3(v, v);
  axpy3(-dv, p->n, v);
  const double de = 0.5 * mass[i] * (k0 - dot3(v, v));
  const bool tally = !local_ || owned[i];
  if (tally) {
    st.dissipated += de;
    st.contact_dissipated += de;
    st.captures++;
    const double J[3] = {mass[i] * dv * p->n[0], mass[i] * dv * p->n[1], mass[i] * dv * p->n[2]};
    sources_[s]->contact_impulse(which, J);
  }
  exclude(i, -1 - s, which);
  memo_[{tag[i], -1 - s, which}].captured = true;
}

// A pair contact's impulse P (on b, -P on a) over a distance dist in the virial:
// r_ab (x) J_a with r_ab = -n dist and J_a = -P.
static void add_contact_virial(const ContactPoint &c, double dist, StepStats &st)
{
  double dx[3];
  for (int d = 0; d < 3; d++) dx[d] = c.n[d] * dist;
  st.virial[0] += dx[0] * c.P[0];
  st.virial[1] += dx[1] * c.P[1];
  st.virial[2] += dx[2] * c.P[2];
  st.virial[3] += dx[0] * c.P[1];
  st.virial[4] += dx[0] * c.P[2];
  st.virial[5] += dx[1] * c.P[2];
}

// The gap the solve works with: an open gap may close within the step; an overlap within
// round-off (OVERLAP_SLOP of the radius r) is only kept from deepening, a deeper one is pushed
// out in one step. (Pushing out round-off overlaps would load closed loops of contacts, such as
// a sphere row between two walls, without bound: their gaps cannot all open.)
static double solve_gap(double gap, double r)
{
  constexpr double OVERLAP_SLOP = 1e-10;
  if (gap >= 0.0) return gap;
  const double slop = OVERLAP_SLOP * r;
  return gap < -slop ? gap + slop : 0.0;
}

// The same for a solve over the rest h of a step of length T (an impact): an overlap is pushed
// out at the speed a whole step's solve would give it, -gap / T, not -gap / h (an impact an
// instant before the step's end, on a group that an unconverged solve had let sink 1e-5 D into a
// wall, launched spheres at 50 D per unit time)
static double impact_gap(double gap, double r, double h, double T)
{
  const double g = solve_gap(gap, r);
  return g < 0.0 && h < T ? g * (h / T) : g;
}

// An event of sphere a with sphere b (image img) or with source s (sub-surface which), one of
// them held in a group by the solve: the impact is resolved at once over the group near it
// (Moreau's impact law: the event's contact rebounds with e_n, the group's contacts are kept
// from closing before the step's end, walls under gravity included) instead of as a sequence
// of binary collisions, which at zero gaps would not end. Every sphere connected to the event
// by touching spheres takes part (a region cut short either loads fixed spheres it cannot
// move, or, left free at its edge, hands the event on to the next region at the same instant
// without end). en < 0: the source's own. Returns false where the source cannot take part (the event is then a
// collision).
bool EventEngine::group_impact(int a, int b, int64_t img, int s, int which, double t, double en,
                               StepStats &st)
{
  const double h = tend_step_ - t;
  if (!(h > 0.0)) return false;
  const double wtol = std::max(1e-3, params_.contact_gap);    // finds walls' held contacts
  // the incoming wall contact first (a source that cannot give one leaves the event alone)
  SourcePoint in;
  if (b < 0) {
    double xa[3], va[3];
    state_at(a, t, xa, va);
    if (!source_point(a, s, which, t, h, xa, wtol, in)) return false;
    if (en < 0.0) en = in.en;
  }
  // the spheres connected to the event
  if (in_set_.size() < static_cast<size_t>(n)) in_set_.assign(n, 0);
  std::vector<int> set;
  auto visit = [&](int i) {
    if (in_set_[i]) return;
    set.push_back(i);
    in_set_[i] = static_cast<int>(set.size());    // its body, from 1
  };
  visit(a);
  if (b >= 0) visit(b);
  // (every sphere touching a moving one within wtol of its radius, held or not)
  struct Touch {
    int i, j;
    int64_t img;
  };
  std::vector<Touch> touching;
  for (size_t q = 0; q < set.size(); q++) {
    const int i = set[q];
    double xi[3], vi[3];
    state_at(i, t, xi, vi);
    for (const Neighbour &e : nb_[i]) {
      const int j = e.j;
      if (b >= 0 && ((i == a && j == b && e.img == img) || (i == b && j == a))) continue;
      if (in_set_[j] && in_set_[j] - 1 < static_cast<int>(q)) continue;    // (taken from j)
      double xj[3], vj[3], off[3];
      state_at(j, t, xj, vj);
      offset(e.img, off);
      double dx[3];
      for (int d = 0; d < 3; d++) dx[d] = xj[d] + off[d] - xi[d];
      const double gap = std::sqrt(dot3(dx, dx)) - radius[i] - radius[j];
      if (gap > wtol * std::min(radius[i], radius[j])) continue;
      if (asleep(j)) wake_island(asleep_[j] - 1, t, nullptr, nullptr, st);
      visit(j);
      touching.push_back({i, j, e.img});
    }
  }
  const int nb = static_cast<int>(set.size());
  std::vector<double> xs(3 * static_cast<size_t>(nb));
  std::vector<ContactBody> bodies(nb);
  double vscale = std::max(gabs_ * T_, 1e-300);
  for (int q = 0; q < nb; q++) {
    const int i = set[q];
    ContactBody &B = bodies[q];
    state_at(i, t, &xs[3 * q], B.v);
    copy3(&w[3 * i], B.w);
    B.invm = 1.0 / mass[i];
    B.invI = params_.spin ? 1.0 / (0.4 * mass[i] * radius[i] * radius[i]) : 0.0;
    vscale = std::max(vscale, std::sqrt(dot3(B.v, B.v)));
  }
  auto body = [&](int i) {
    return in_set_[i] - 1;
  };
  std::vector<ContactPoint> cps;
  std::vector<int> csrc, cwhich;    // per contact: the source (-1: a pair) and its sub-surface
  std::vector<int64_t> cimg;        //   a pair's image
  // (every contact with its rolling and twisting resistance, the event's own as in a binary
  // collision; the group's hold a sphere struck on a rough floor)
  auto pair_contact = [&](int i, int j, int64_t im) {
    const int bi = body(i), bj = body(j);
    double off[3], dx[3];
    offset(im, off);
    ContactPoint c;
    c.a = bi;
    c.b = bj;
    for (int d = 0; d < 3; d++) dx[d] = xs[3 * bj + d] + off[d] - xs[3 * bi + d];
    const double dist = std::sqrt(dot3(dx, dx));
    for (int d = 0; d < 3; d++) c.n[d] = dx[d] / dist;
    c.ra = radius[i];
    c.rb = radius[j];
    c.gap = impact_gap(dist - radius[i] - radius[j], 0.5 * (radius[i] + radius[j]), h, T_);
    c.rough = params_.spin && coeffs_ && coeffs_->e_t(type[i], type[j]) != 1.0;
    c.mu = coeffs_ ? coeffs_->friction(type[i], type[j]) : INF;
    if (c.rough) pair_resistance(i, j, c.roll, c.twist);
    cps.push_back(c);
    csrc.push_back(-1);
    cwhich.push_back(0);
    cimg.push_back(im);
  };
  auto wall_contact = [&](int i, const SourcePoint &p, int src) {
    ContactPoint c;
    c.a = body(i);
    c.b = -1;
    copy3(p.n, c.n);
    c.ra = radius[i];
    copy3(p.vwall, c.vb);
    // back at zero gap by the step's end at the latest, gravity pressing it on
    const double press = dot3(g_, p.n);
    c.gap = impact_gap(p.gap, radius[i], h, T_) - 0.5 * press * h * h;
    if (p.kappa > 0.0) {
      double u[3];
      for (int d = 0; d < 3; d++) u[d] = bodies[c.a].v[d] - p.vwall[d];
      c.gap = curved_gap(p, c.gap, u, h);
    }
    c.rough = params_.spin && p.rough;
    c.mu = p.mu;
    if (c.rough) {
      c.roll = p.roll * radius[i];
      c.twist = p.twist * radius[i];
      copy3(p.wwall, c.wb);
    }
    cps.push_back(c);
    csrc.push_back(src);
    cwhich.push_back(p.which);
    cimg.push_back(0);
  };
  // the event's own contact: it rebounds with en
  if (b >= 0)
    pair_contact(a, b, img);
  else
    wall_contact(a, in, s);
  // (or more: no closer than its gap allows by the step's end, which under gravity on a wall
  // is the held contacts' rule)
  {
    double u[3];
    contact_velocity(bodies, cps[0], u);
    const double rebound = -en * std::max(0.0, -dot3(u, cps[0].n)) * h;
    cps[0].gap = std::min(cps[0].gap, rebound);
  }
  // the other contacts of the moving spheres: with the spheres and the walls they touch
  for (const Touch &c : touching) pair_contact(c.i, c.j, c.img);
  for (int q = 0; q < nb; q++) {
    const int i = set[q];
    for (int src = 0; src < ns_; src++) {
      SourcePoint pts[8];
      const int np = sources_[src]->contact_points(i, epoch_ + t, h, &xs[3 * q], radius[i],
                                                   wtol * radius[i], pts, 8);
      for (int k = 0; k < np; k++)
        if (!(b < 0 && i == a && src == s && pts[k].which == which)) wall_contact(i, pts[k], src);
    }
  }
  std::vector<int> order(cps.size());
  for (size_t k = 0; k < cps.size(); k++) order[k] = static_cast<int>(k);
  const std::vector<ContactBody> before = bodies;
  const ContactSolveResult r =
      solve_contacts(bodies, cps, order, h, params_.contact_tol * vscale, params_.contact_iter);
  st.contact_sweeps = std::max(st.contact_sweeps, r.iterations);
  st.contact_residual = std::max(st.contact_residual, r.residual);
  if (!r.converged) {
    if (st.unconverged == 0) st.unconverged_tag = tag[a];
    st.unconverged++;
  }
  // the moving spheres take their new velocities
  for (int q = 0; q < nb; q++) {
    const int i = set[q];
    const ContactBody &B0 = before[q], &B = bodies[q];
    double k0 = mass[i] * dot3(B0.v, B0.v), k1 = mass[i] * dot3(B.v, B.v);
    if (params_.spin) {
      const double I = 0.4 * mass[i] * radius[i] * radius[i];
      k0 += I * dot3(B0.w, B0.w);
      k1 += I * dot3(B.w, B.w);
      copy3(B.w, &w[3 * i]);
    }
    st.dissipated += 0.5 * (k0 - k1);
    st.contact_dissipated += 0.5 * (k0 - k1);
    Sphere &p = sp_[i];
    copy3(&xs[3 * q], p.x);
    copy3(B.v, p.v);
    p.t = t;
    count_[i]++;
  }
  // tallies: the walls' forces, the virial, the event
  for (size_t k = 0; k < cps.size(); k++) {
    const ContactPoint &c = cps[k];
    if (csrc[k] >= 0) {
      sources_[csrc[k]]->contact_impulse(cwhich[k], c.P);
      continue;
    }
    if (owned[set[c.a]]) add_contact_virial(c, c.ra + c.rb, st);    // (once over the ranks)
  }
  const double tabs = epoch_ + t;
  for (int i : {a, b}) {
    if (i < 0) continue;
    last_collision[i] = tabs;
    if (++events[i] > st.max_events) {
      st.max_events = events[i];
      st.max_events_index = i;
    }
  }
  if (b >= 0)
    st.collisions++;
  else
    st.source_events++;
  st.impacts++;
  // every contact of the solve now keeps its gap open until the step's end (pairs move apart
  // along straight lines, a sphere leaves a plane at least as fast as gravity brings it back
  // by then): they are held for the rest of the step
  // (the region's spheres' other contacts held so far, with spheres outside it or grown apart,
  // are collisions again)
  for (int i : set) release(i);
  for (size_t k = 0; k < cps.size(); k++) {
    const ContactPoint &c = cps[k];
    const int i = set[c.a];
    if (csrc[k] >= 0) {
      exclude(i, -1 - csrc[k], cwhich[k]);
      continue;
    }
    const int j = set[c.b];
    const int64_t im = k == 0 ? img : cimg[k];
    exclude(i, j, im);
    exclude(j, i, negate_image(im));
  }
  // the moved spheres predicted again
  const std::vector<int> moved = set;
  for (int i : set) in_set_[i] = 0;
  for (int i : moved) predict_shell(i, t);
  for (int i : moved) {
    for (int q = 0; q < ns_; q++) predict_source(i, q, t);
    predict_pairs(i, t, -1, 0);
    update_key(i);
  }
  return true;
}

void EventEngine::set_contact_memory(const std::vector<ContactRecord> &m)
{
  memo_.clear();
  for (const ContactRecord &r : m) {
    Memo &e = memo_[{r.a, r.b, r.key}];
    copy3(r.P, e.P);
    copy3(r.M, e.M);
    e.captured = false;
  }
}

/* ----------------------------------------------------------------------
   sleeping groups
------------------------------------------------------------------------- */

// A group of enduring contacts whose spheres have stayed still for sleep_steps steps among
// still sources sleeps: each step its spheres are held where they are (the drift of a held
// sphere, v - g T / 2 from its place, brings it back there at the step's end), its contacts
// keep the impulses of their last solve (tallied as before), and it takes no solve and no
// predictions (sleepers never meet each other, and the awake spheres next to them predict their
// pairs with them again each step). An event with an awake sphere, an awake sphere touching it
// at a step start, a change by the caller (moved, a new velocity or spin, other forces), a
// source that starts moving, or a change of what it rests on wakes the whole group.

double EventEngine::sleep_speed(double vc) const
{
  return params_.sleep_speed > 0.0 ? params_.sleep_speed : 10.0 * params_.contact_tol * vc;
}

// The coefficients a group was solved with, one after the other (a change wakes every group).
std::vector<double> EventEngine::coeff_snapshot() const
{
  std::vector<double> out;
  if (coeffs_)
    for (const std::vector<double> *c :
         {&coeffs_->en, &coeffs_->et, &coeffs_->mu, &coeffs_->roll, &coeffs_->twist})
      out.insert(out.end(), c->begin(), c->end());
  return out;
}

// The awake neighbours of the sleeping spheres (in index order), when the neighbour lists or
// the groups changed.
void EventEngine::update_border()
{
  if (!border_dirty_) return;
  border_.clear();
  std::vector<char> mark(n, 0);
  for (const Island &isl : islands_)
    if (!isl.awake)
      for (int i : isl.spheres)
        for (const Neighbour &e : nb_[i])
          if (!asleep(e.j) && !mark[e.j]) {
            mark[e.j] = 1;
            border_.push_back(e.j);
          }
  std::sort(border_.begin(), border_.end());
  border_dirty_ = false;
}

bool EventEngine::islands_valid(double T, const double *g) const
{
  if (asleep_.size() != static_cast<size_t>(n) || island_sources_.size() != sources_.size())
    return false;
  for (size_t k = 0; k < sources_.size(); k++)
    if (island_sources_[k] != sources_[k]) return false;
  if (T != island_T_) return false;
  for (int d = 0; d < 3; d++)
    if ((g ? g[d] : 0.0) != island_g_[d]) return false;
  const EngineParams &p = params_, &q = island_params_;
  if (p.contacts != q.contacts || p.spin != q.spin || p.contact_gap != q.contact_gap ||
      p.contact_tol != q.contact_tol || p.contact_speed != q.contact_speed ||
      p.sleep_steps != q.sleep_steps || p.sleep_speed != q.sleep_speed || !p.contacts ||
      p.sleep_steps <= 0)
    return false;
  if (coeff_snapshot() != island_coeffs_) return false;
  for (const Island &isl : islands_) {
    if (isl.awake) continue;
    for (size_t q2 = 0; q2 < isl.spheres.size(); q2++) {
      const int i = isl.spheres[q2];
      if (i >= n || tag[i] != isl.tags[q2] || radius[i] != rprev_[i] || mass[i] != mprev_[i] ||
          type[i] != tprev_[i] || mask[i] != maskprev_[i])
        return false;
    }
  }
  return true;
}

// Every sleeping group wakes; its contacts go to the warm-start memory 'into'. The caller
// starts the predictions afresh (or gives the spheres their states).
void EventEngine::drop_islands(std::map<CKey, Memo> &into)
{
  for (Island &isl : islands_) {
    if (isl.awake) continue;
    for (const Held &h : isl.held) {
      Memo &m = into[h.key];
      copy3(h.c.P, m.P);
      copy3(h.c.M, m.M);
      m.captured = false;
    }
    for (int i : isl.spheres)
      if (i < static_cast<int>(quiet_.size())) quiet_[i] = 0;
  }
  islands_.clear();
  asleep_.clear();
  border_.clear();
  wake_req_.clear();
  nasleep_ = 0;
  records_dirty_ = true;
}

void EventEngine::wake_all()
{
  if (nasleep_ == 0) return;
  drop_islands(memo_);
  fresh_ = true;
}

// Sphere i has no events (asleep).
void EventEngine::clear_predictions(int i)
{
  pt_[i] = 1e300;
  pj_[i] = -1;
  sp_[i].texit = 1e300;
  for (int s = 0; s < ns_; s++) st_[static_cast<size_t>(i) * ns_ + s] = 1e300;
  update_key(i);
}

// Island k wakes at time t: at the step start (old: its contacts join the warm start there,
// its spheres take the caller's states and join the solve), or within the step (its held
// trajectories stand for the rest of the step with its contacts held, and it is predicted).
void EventEngine::wake_island(int k, double t, std::map<CKey, Memo> *old, std::vector<int> *woken,
                              StepStats &st)
{
  Island &isl = islands_[k];
  if (isl.awake) return;
  isl.awake = true;
  for (const Held &h : isl.held) {
    Memo &m = old ? (*old)[h.key] : memo_[h.key];
    copy3(h.c.P, m.P);
    copy3(h.c.M, m.M);
    m.captured = false;
    if (old) continue;
    exclude(h.i, h.j, h.img);
    if (h.j >= 0) exclude(h.j, h.i, negate_image(h.img));
  }
  for (int i : isl.spheres) {
    asleep_[i] = 0;
    quiet_[i] = 0;
    nasleep_--;
    st.woken++;
    if (old) {
      if (sp_[i].t != t) {    // (else the caller moved it: rebase took its state)
        advance(i, t);
        copy3(&v[3 * i], sp_[i].v);
      }
      count_[i]++;
      woken->push_back(i);
    }
  }
  if (!old) {
    // (their energy as a held drift's, not as the hand-out of a sleeper's)
    for (int i : isl.spheres) {
      double vout[3];
      sleeper_velocity(i, vout);
      const double de = 0.5 * mass[i] * (dot3(vout, vout) - dot3(sp_[i].v, sp_[i].v));
      st.dissipated += de;
      st.contact_dissipated += de;
    }
    for (int i : isl.spheres) predict_shell(i, t);
    for (int i : isl.spheres) {
      for (int s = 0; s < ns_; s++) predict_source(i, s, t);
      predict_pairs(i, t, -1, 0);
      update_key(i);
    }
  }
  border_dirty_ = true;
  records_dirty_ = true;
  if (nasleep_ == 0) {
    islands_.clear();
    asleep_.clear();
    border_.clear();
  }
}

// At the step start t (contact_phase): the sleeping groups are held for this step, or woken.
void EventEngine::sleep_phase(double t, std::map<CKey, Memo> &old, std::vector<int> &woken,
                              StepStats &st)
{
  if (nasleep_ == 0) {
    wake_req_.clear();
    return;
  }
  const double T = T_;
  const bool still = params_.sleep_steps > 0 && sources_still_;
  const bool has_accel = accel.size() == 3 * static_cast<size_t>(n);
  std::vector<char> req(islands_.size(), 0);
  for (int k : wake_req_) req[k] = 1;
  wake_req_.clear();
  for (size_t k = 0; k < islands_.size() && nasleep_ > 0; k++) {
    Island &isl = islands_[k];
    if (isl.awake) continue;
    bool wake = !still || req[k];
    for (size_t q = 0; q < isl.spheres.size() && !wake; q++) {
      const int i = isl.spheres[q];
      for (int d = 0; d < 3; d++)
        if ((has_accel ? accel[3 * i + d] : 0.0) != a0_[3 * i + d] || w[3 * i + d] != 0.0)
          wake = true;
    }
    if (wake) {
      wake_island(static_cast<int>(k), t, &old, &woken, st);
      continue;
    }
    // (the step's energy from the caller's velocity to what the hand-out gives, the forces' half
    // kick off: v = -a T / 2; wake_island() turns it into a held drift's if it wakes)
    for (int i : isl.spheres) {
      Sphere &p = sp_[i];
      const double *vi = &v[3 * i];
      double vout[3];
      copy3(&x0_[3 * i], p.x);
      for (int d = 0; d < 3; d++) {
        p.v[d] = -0.5 * g_[d] * T;
        kick_[3 * i + d] = 0.5 * (g_[d] + a0_[3 * i + d]) * T;
      }
      sleeper_velocity(i, vout);
      p.t = t;
      kicked_[i] = 1;
      const double de = 0.5 * mass[i] * (dot3(vi, vi) - dot3(vout, vout));
      st.dissipated += de;
      st.contact_dissipated += de;
    }
    for (const Held &h : isl.held) {
      if (h.j >= 0) {
        if (owned[h.i]) add_contact_virial(h.c, h.c.ra + h.c.rb + h.c.gap, st);
      } else
        sources_[-1 - h.j]->contact_impulse(static_cast<int>(h.img), h.c.P);
    }
    st.contacts += static_cast<int64_t>(isl.held.size());
    st.wall_contacts += isl.wall_contacts;
    st.groups++;
  }
  if (nasleep_ > 0 && !sleepers_cleared_) {
    for (const Island &isl : islands_)
      if (!isl.awake)
        for (int i : isl.spheres) clear_predictions(i);
    sleepers_cleared_ = true;
  }
}

// The contact solve at the step start t: find the enduring contacts, solve each connected
// group, and kick its spheres (Moreau-Jean, theta = 1: the end velocity v = v_free + P / m
// satisfies the contact laws, and the drift covers T v exactly: the spheres start it at
// v - g T / 2, and (g + a) T / 2 comes off at the hand-out, a being the caller's forces per
// mass, which it kicks by half after the step).
void EventEngine::contact_phase(double t, StepStats &st)
{
  const double T = T_;
  std::map<CKey, Memo> old;
  old.swap(memo_);
  if (excl_.size() < static_cast<size_t>(n)) excl_.resize(n);
  kicked_.assign(n, 0);
  kick_.assign(3 * static_cast<size_t>(n), 0.0);
  if (quiet_.size() != static_cast<size_t>(n)) quiet_.assign(n, 0);
  sources_still_ = true;
  for (const EventSource *src : sources_)
    sources_still_ = sources_still_ && src->still_after(epoch_ + t);
  // the sleeping groups held (or woken) first
  std::vector<int> woken;
  sleep_phase(t, old, woken, st);
  const size_t last_awake_records = awake_records_;
  if (nasleep_ == n) {    // (all asleep: nothing else can touch)
    finish_phase(t, woken, last_awake_records, 0, st);
    return;
  }
  const bool has_accel = accel.size() == 3 * static_cast<size_t>(n);
  double amax = 0.0;
  if (has_accel)
    for (int i = 0; i < n; i++)
      amax = std::max(amax, std::sqrt(dot3(&accel[3 * i], &accel[3 * i])));
  double asrc = 0.0;
  for (EventSource *src : sources_) asrc = std::max(asrc, src->accel_bound());
  const double vc = params_.contact_speed > 0.0 ? params_.contact_speed
                                                : 2.0 * (gabs_ + amax + asrc) * T;
  // states at t
  std::vector<double> xs(3 * static_cast<size_t>(n)), vs(3 * static_cast<size_t>(n));
  for (int i = 0; i < n; i++)
    if (!asleep(i))
      state_at(i, t, &xs[3 * i], &vs[3 * i]);
    else
      copy3(&x0_[3 * i], &xs[3 * i]);    // (held there; its velocity is not read)
  const double gtol = params_.contact_gap;
  // an awake sphere that touches a sleeping one wakes its group (and so on)
  if (nasleep_ > 0) {
    update_border();    // (only the awake neighbours of sleepers can touch one)
    std::vector<int> look;
    for (int i : border_)
      if (!asleep(i)) look.push_back(i);
    for (size_t q = 0; q < look.size() && nasleep_ > 0; q++) {
      const int i = look[q];
      for (const Neighbour &e : nb_[i]) {
        const int j = e.j;
        if (!asleep(j)) continue;
        double off[3], dx[3];
        offset(e.img, off);
        for (int d = 0; d < 3; d++) dx[d] = xs[3 * j + d] + off[d] - xs[3 * i + d];
        const double sigma = radius[i] + radius[j];
        if (std::sqrt(dot3(dx, dx)) - sigma > 0.5 * gtol * sigma) continue;
        const size_t w0 = woken.size();
        wake_island(asleep_[j] - 1, t, &old, &woken, st);
        for (size_t m = w0; m < woken.size(); m++) {
          const int k = woken[m];
          state_at(k, t, &xs[3 * k], &vs[3 * k]);
          look.push_back(k);
        }
      }
    }
  }

  std::vector<Cand> cand;
  for (int i = 0; i < n; i++) {
    if (asleep(i)) continue;
    const double *xi = &xs[3 * i], *vi = &vs[3 * i];
    for (const Neighbour &e : nb_[i]) {
      const int j = e.j;
      if (!first(i, j) || asleep(j)) continue;
      const double sigma = radius[i] + radius[j];
      double off[3];
      offset(e.img, off);
      const double *xj = &xs[3 * j], *vj = &vs[3 * j];
      const double dx[3] = {xj[0] + off[0] - xi[0], xj[1] + off[1] - xi[1], xj[2] + off[2] - xi[2]};
      const double dist = std::sqrt(dot3(dx, dx));
      const double gap = dist - sigma;
      if (gap > 0.5 * gtol * sigma || !(dist > 0.0)) continue;
      const double nrm[3] = {dx[0] / dist, dx[1] / dist, dx[2] / dist};
      const double un =
          (vj[0] - vi[0]) * nrm[0] + (vj[1] - vi[1]) * nrm[1] + (vj[2] - vi[2]) * nrm[2];
      const CKey key{tag[i], tag[j], e.img};
      if (std::fabs(un) > vc && old.find(key) == old.end()) continue;    // (a new one: slow)
      Cand c;
      c.key = key;
      c.i = i;
      c.j = j;
      c.img = e.img;
      copy3(nrm, c.c.n);
      c.c.ra = radius[i];
      c.c.rb = radius[j];
      c.gap = gap;
      c.c.gap = solve_gap(gap, 0.5 * sigma);
      const int ti = type[i], tj = type[j];
      c.c.rough = params_.spin && coeffs_ && coeffs_->e_t(ti, tj) != 1.0;
      c.c.mu = coeffs_ ? coeffs_->friction(ti, tj) : INF;
      if (c.c.rough) pair_resistance(i, j, c.c.roll, c.c.twist);
      cand.push_back(c);
    }
    for (int s = 0; s < ns_; s++) {
      if (gate_.size() == static_cast<size_t>(n) * ns_ &&
          gate_[static_cast<size_t>(i) * ns_ + s] == 2)
        continue;
      SourcePoint pts[8];
      const int np =
          sources_[s]->contact_points(i, epoch_ + t, T, xi, radius[i], gtol * radius[i], pts, 8);
      for (int k = 0; k < np; k++) {
        const SourcePoint &p = pts[k];
        const double un = (p.vwall[0] - vi[0]) * p.n[0] + (p.vwall[1] - vi[1]) * p.n[1] +
            (p.vwall[2] - vi[2]) * p.n[2];
        const CKey key{tag[i], -1 - s, p.which};
        if (std::fabs(un) > vc && old.find(key) == old.end()) continue;
        Cand c;
        c.key = key;
        c.i = i;
        c.j = -1 - s;
        c.img = p.which;
        copy3(p.n, c.c.n);
        c.c.ra = radius[i];
        c.c.rb = 0.0;
        copy3(p.vwall, c.c.vb);
        c.gap = p.gap;
        c.c.gap = solve_gap(p.gap, radius[i]);
        if (p.kappa > 0.0) {    // (the free velocity at the step's end, relative to the wall)
          double u[3];
          for (int d = 0; d < 3; d++)
            u[d] = vi[d] + g_[d] * T + (has_accel ? 0.5 * accel[3 * i + d] * T : 0.0) - p.vwall[d];
          c.c.gap = curved_gap(p, c.c.gap, u, T);
        }
        c.c.rough = params_.spin && p.rough;
        c.c.mu = p.mu;
        if (c.c.rough) {
          c.c.roll = p.roll * radius[i];
          c.c.twist = p.twist * radius[i];
          copy3(p.wwall, c.c.wb);
        }
        cand.push_back(c);
      }
    }
  }
  if (!cand.empty()) solve_phase(t, cand, old, xs, vs, vc, st);
  finish_phase(t, woken, last_awake_records, cand.size(), st);
}

void EventEngine::solve_phase(double t, std::vector<Cand> &cand, std::map<CKey, Memo> &old,
                              const std::vector<double> &xs, const std::vector<double> &vs,
                              double vc, StepStats &st)
{
  const double T = T_;
  const bool has_accel = accel.size() == 3 * static_cast<size_t>(n);
  std::sort(cand.begin(), cand.end(), [](const Cand &a, const Cand &b) {
    return a.key < b.key;
  });
  records_.clear();

  // bodies (spheres with an enduring contact) and groups (union-find over pair contacts)
  std::vector<int> body_of(n, -1), sphere_of;
  auto body = [&](int i) {
    if (body_of[i] < 0) {
      body_of[i] = static_cast<int>(sphere_of.size());
      sphere_of.push_back(i);
    }
    return body_of[i];
  };
  for (Cand &c : cand) {
    c.c.a = body(c.i);
    c.c.b = c.j >= 0 ? body(c.j) : -1;
  }
  const int nb = static_cast<int>(sphere_of.size());
  std::vector<int> parent(nb);
  for (int b = 0; b < nb; b++) parent[b] = b;
  std::function<int(int)> find = [&](int b) {
    while (parent[b] != b) b = parent[b] = parent[parent[b]];
    return b;
  };
  for (const Cand &c : cand)
    if (c.c.b >= 0) {
      const int ra = find(c.c.a), rb = find(c.c.b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  std::vector<ContactBody> bodies(nb);
  for (int b = 0; b < nb; b++) {
    const int i = sphere_of[b];
    ContactBody &B = bodies[b];
    const double *vi = &vs[3 * i];
    for (int d = 0; d < 3; d++) {
      const double a = has_accel ? accel[3 * i + d] : 0.0;
      B.v[d] = vi[d] + g_[d] * T + 0.5 * a * T;
      B.w[d] = w[3 * i + d];
    }
    B.invm = 1.0 / mass[i];
    B.invI = params_.spin ? 1.0 / (0.4 * mass[i] * radius[i] * radius[i]) : 0.0;
  }
  std::vector<ContactPoint> cps(cand.size());
  std::vector<int> group_of_root(nb, -1);
  std::vector<std::vector<int>> groups;
  for (size_t k = 0; k < cand.size(); k++) {
    cps[k] = cand[k].c;
    auto it = old.find(cand[k].key);
    if (it != old.end()) {
      copy3(it->second.P, cps[k].P);
      copy3(it->second.M, cps[k].M);
    }
    const int r = find(cps[k].a);
    if (group_of_root[r] < 0) {
      group_of_root[r] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[group_of_root[r]].push_back(static_cast<int>(k));
  }
  double vscale = vc;
  for (const ContactBody &B : bodies) vscale = std::max(vscale, std::sqrt(dot3(B.v, B.v)));
  if (!(vscale > 0.0)) vscale = 1.0;
  const double tol = params_.contact_tol * vscale;
  // within a group from the top down along gravity (ties and no gravity: by atom IDs): the
  // forward sweeps carry the weight down a stack and the backward ones the floor's answer up
  // (shock propagation), and the impulses grow without overshoot, which in a hyperstatic group
  // (a wedge) would leave redundant contacts loaded
  if (gabs_ > 0.0) {
    std::vector<double> height(cand.size());
    for (size_t k = 0; k < cand.size(); k++) {
      const double *xa = &xs[3 * cand[k].i];
      double q[3];
      for (int d = 0; d < 3; d++) q[d] = xa[d] + cps[k].ra * cps[k].n[d];
      height[k] = -dot3(q, g_) / gabs_;
    }
    for (std::vector<int> &g : groups)
      std::stable_sort(g.begin(), g.end(), [&](int a, int b) {
        return height[a] > height[b];
      });
  }
  std::vector<char> converged(groups.size(), 1);
  for (size_t gi = 0; gi < groups.size(); gi++) {
    const std::vector<int> &g = groups[gi];
    const ContactSolveResult r = solve_contacts(bodies, cps, g, T, tol, params_.contact_iter);
    st.contact_sweeps = std::max(st.contact_sweeps, r.iterations);
    st.contact_residual = std::max(st.contact_residual, r.residual);
    if (!r.converged) {
      if (st.unconverged == 0) st.unconverged_tag = cand[g[0]].key.a;
      st.unconverged++;
      converged[gi] = 0;
    }
  }
  st.groups += static_cast<int64_t>(groups.size());
  st.contacts += static_cast<int64_t>(cand.size());

  // sleeping: a solved group whose spheres have all been slower than the sleep speed for
  // sleep_steps steps (ending this one) sleeps from here on, at rest
  const size_t first_island = islands_.size();
  std::vector<size_t> onset;    // the groups that fell asleep, in island order
  if (params_.sleep_steps > 0) {
    const double vsl = sleep_speed(vc);
    for (int i = 0; i < n; i++)
      if (body_of[i] < 0) quiet_[i] = 0;
    for (int b = 0; b < nb; b++) {
      const int i = sphere_of[b];
      const ContactBody &B = bodies[b];
      const bool q =
          std::sqrt(dot3(B.v, B.v)) <= vsl && std::sqrt(dot3(B.w, B.w)) * radius[i] <= vsl;
      quiet_[i] = q ? std::min(quiet_[i] + 1, 1 << 30) : 0;
    }
    std::vector<int> members;
    std::vector<char> seen(sources_still_ ? nb : 0, 0);
    for (size_t gi = 0; gi < groups.size() && sources_still_; gi++) {
      if (!converged[gi]) continue;
      members.clear();
      bool ready = true;
      for (int k : groups[gi])
        for (int b : {cps[k].a, cps[k].b}) {
          if (b < 0 || seen[b]) continue;
          seen[b] = 1;
          members.push_back(b);
          ready = ready && quiet_[sphere_of[b]] >= params_.sleep_steps;
        }
      if (!ready) continue;
      if (nasleep_ == 0) {    // what the islands rest on (a change wakes them all)
        islands_.clear();
        asleep_.assign(n, 0);
        x0_.assign(3 * static_cast<size_t>(n), 0.0);
        a0_.assign(3 * static_cast<size_t>(n), 0.0);
        island_sources_.assign(sources_.begin(), sources_.end());
        island_T_ = T;
        copy3(g_, island_g_);
        island_params_ = params_;
        island_coeffs_ = coeff_snapshot();
      }
      islands_.emplace_back();
      onset.push_back(gi);
      Island &isl = islands_.back();
      const int id = static_cast<int>(islands_.size());
      for (int b : members) {
        const int i = sphere_of[b];
        isl.spheres.push_back(i);
        isl.tags.push_back(tag[i]);
        copy3(&xs[3 * i], &x0_[3 * i]);
        for (int d = 0; d < 3; d++) {
          a0_[3 * i + d] = has_accel ? accel[3 * i + d] : 0.0;
          bodies[b].v[d] = bodies[b].w[d] = 0.0;    // (at rest: the kicks below hold it)
        }
        asleep_[i] = id;
        nasleep_++;
      }
      for (int k : groups[gi]) {
        isl.held.push_back({cand[k].key, cand[k].i, cand[k].j, cand[k].img, cps[k]});
        if (cand[k].j < 0) isl.wall_contacts++;
      }
      border_dirty_ = true;
      records_dirty_ = true;
    }
  }

  // the kicks: the drift starts at v - g T / 2 (the spin takes its end value at once)
  for (int b = 0; b < nb; b++) {
    const int i = sphere_of[b];
    const ContactBody &B = bodies[b];
    const double *vi = &vs[3 * i];
    double *wi = &w[3 * i];
    double k0 = mass[i] * dot3(vi, vi), k1 = 0.0;
    if (params_.spin) k0 += 0.4 * mass[i] * radius[i] * radius[i] * dot3(wi, wi);
    Sphere &p = sp_[i];
    for (int d = 0; d < 3; d++) {
      const double a = has_accel ? accel[3 * i + d] : 0.0;
      p.x[d] = xs[3 * i + d];
      p.v[d] = B.v[d] - 0.5 * g_[d] * T;
      kick_[3 * i + d] = 0.5 * (g_[d] + a) * T;
      if (params_.spin) wi[d] = B.w[d];
    }
    k1 = mass[i] * dot3(p.v, p.v);
    if (params_.spin) k1 += 0.4 * mass[i] * radius[i] * radius[i] * dot3(wi, wi);
    p.t = t;
    count_[i]++;
    kicked_[i] = 1;
    st.dissipated += 0.5 * (k0 - k1);
    st.contact_dissipated += 0.5 * (k0 - k1);
  }
  // (those fallen asleep are handed out as sleepers: their energy from the held drift's start
  // to that, v = -a T / 2)
  for (size_t k = first_island; k < islands_.size(); k++)
    for (int i : islands_[k].spheres) {
      double vout[3];
      sleeper_velocity(i, vout);
      const double de = 0.5 * mass[i] * (dot3(sp_[i].v, sp_[i].v) - dot3(vout, vout));
      st.dissipated += de;
      st.contact_dissipated += de;
    }
  // the contacts held: no collisions between them in this step; their impulses remembered,
  // tallied (virial, the sources' forces) and reported
  for (size_t k = 0; k < cand.size(); k++) {
    const Cand &c = cand[k];
    const ContactPoint &cp = cps[k];
    Memo &m = memo_[c.key];
    copy3(cp.P, m.P);
    copy3(cp.M, m.M);
    m.captured = false;
    if (c.j >= 0) {
      exclude(c.i, c.j, c.img);
      exclude(c.j, c.i, negate_image(c.img));
      if (owned[c.i]) add_contact_virial(cp, cp.ra + cp.rb + cp.gap, st);    // (once over ranks)
    } else {
      st.wall_contacts++;
      exclude(c.i, c.j, c.img);
      sources_[-1 - c.j]->contact_impulse(static_cast<int>(c.img), cp.P);
    }
    ContactRecord r;
    r.a = c.key.a;
    r.b = c.key.b;
    r.which = c.j >= 0 ? 0 : static_cast<int>(c.img);
    r.key = c.key.c;
    copy3(cp.P, r.P);
    copy3(cp.M, r.M);
    copy3(cp.n, r.n);
    r.gap = cand[k].gap;
    const double pn = dot3(cp.P, cp.n);
    double pt[3];
    for (int d = 0; d < 3; d++) pt[d] = cp.P[d] - pn * cp.n[d];
    r.sliding = cp.rough && std::isfinite(cp.mu) &&
        std::sqrt(dot3(pt, pt)) >= cp.mu * pn * (1.0 - 1e-9) && pn > 0.0;
    records_.push_back(r);
  }
  // the new islands' own records (a record per contact, in the contacts' order)
  for (size_t q = 0; q < onset.size(); q++)
    for (int k : groups[onset[q]]) islands_[first_island + q].records.push_back(records_[k]);
  // the kicked spheres predicted again (after all of them changed); those that fell asleep
  // have no events (a shell about where they are held)
  for (int b = 0; b < nb; b++) {
    const int i = sphere_of[b];
    if (!asleep(i)) {
      predict_shell(i, t);
      continue;
    }
    double d[3];
    for (int q = 0; q < 3; q++) d[q] = x0_[3 * i + q] - c_[3 * i + q];
    const double hop = 0.25 * (gabs_ + std::sqrt(dot3(&a0_[3 * i], &a0_[3 * i]))) * T * T;
    if (std::sqrt(dot3(d, d)) + hop >= 0.5 * delta_) rebuild(i, t, st);
    clear_predictions(i);
  }
  for (int b = 0; b < nb; b++) {
    const int i = sphere_of[b];
    if (asleep(i)) continue;
    for (int s = 0; s < ns_; s++) predict_source(i, s, t);
    predict_pairs(i, t, -1, 0);
    update_key(i);
  }
}

void EventEngine::finish_phase(double t, const std::vector<int> &woken, size_t last_awake_records,
                               size_t ncand, StepStats &st)
{
  // spheres woken at the step start that joined no contact: predicted now
  for (int i : woken)
    if (!kicked_[i] && !asleep(i)) predict_shell(i, t);
  for (int i : woken)
    if (!kicked_[i] && !asleep(i)) {
      for (int s = 0; s < ns_; s++) predict_source(i, s, t);
      predict_pairs(i, t, -1, 0);
      update_key(i);
    }
  // the awake neighbours of sleeping spheres predict their pairs with them again (held, the
  // sleepers start a new drift each step)
  if (nasleep_ > 0) {
    update_border();
    for (int j : border_)
      if (!asleep(j) && !kicked_[j]) {
        predict_pairs(j, t, -1, 0);
        update_key(j);
      }
  }
  // the contact records: this step's awake contacts, then the islands' (kept as they are while
  // nothing changes)
  if (ncand > 0 || last_awake_records > 0 || records_dirty_) {
    if (ncand == 0) records_.clear();
    awake_records_ = records_.size();
    for (const Island &isl : islands_)
      if (!isl.awake) records_.insert(records_.end(), isl.records.begin(), isl.records.end());
    records_version_++;
    records_dirty_ = false;
  }
  st.sleeping = nasleep_;
}

}    // namespace HardSphere
