/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_shell_grid.h"

#include <algorithm>
#include <cfloat>
#include <cstring>
#if defined(__SSE2__) && !defined(HS_NO_LANES)
#include <emmintrin.h>
#define HS_GRID_SSE 1
#endif

namespace HardSphere {

void ShellGrid::build(const double *lo, const double *hi, const bool *periodic, double cell, int n)
{
  for (int d = 0; d < 3; d++) {
    periodic_[d] = periodic[d];
    lo_[d] = lo[d];
    len_[d] = std::max(hi[d] - lo[d], 0.0);
  }
  cell_min_ = cell;
  blocks(layout(n), 8);
  cell_.assign(n, -1);
  slot_.assign(n, -1);
  pt_.assign(n, Point{{0.0, 0.0, 0.0}, {0, 0, 0}});
}

void ShellGrid::blocks(long total, int cap)
{
  cap_ = cap;
  Group empty;
  empty.x = empty.y = empty.z = v4f{EMPTY, EMPTY, EMPTY, EMPTY};
  empty.j = v4i{-1, -1, -1, -1};
  // new vectors (assign would keep the capacity of a larger grid)
  std::vector<Group>(static_cast<size_t>(total) * (cap / 4), empty).swap(groups_);
  std::vector<int>(total, 0).swap(cnt_);
}

// point i at wrapped position cw into slot k of its cell
void ShellGrid::set_slot(int cell, int k, int i, const double *cw)
{
  Group &g = groups_[static_cast<size_t>(cell) * (cap_ / 4) + k / 4];
  const int l = k % 4;
  g.x[l] = static_cast<float>(cw[0] - corner(cell_coord(cw[0], 0), 0));
  g.y[l] = static_cast<float>(cw[1] - corner(cell_coord(cw[1], 1), 1));
  g.z[l] = static_cast<float>(cw[2] - corner(cell_coord(cw[2], 2), 2));
  g.j[l] = i;
  for (int d = 0; d < 3; d++) pt_[i].cw[d] = cw[d];
  cell_[i] = cell;
  slot_[i] = k;
}

void ShellGrid::clear_slot(int cell, int k)
{
  Group &g = groups_[static_cast<size_t>(cell) * (cap_ / 4) + k / 4];
  const int l = k % 4;
  g.x[l] = g.y[l] = g.z[l] = EMPTY;
  g.j[l] = -1;
}

// cells at least cell_min_ wide over lo_ .. lo_ + len_, about as many as points at most
long ShellGrid::layout(int n)
{
  long total = 1;
  for (int d = 0; d < 3; d++) {
    int nc = cell_min_ > 0.0 ? static_cast<int>(len_[d] / cell_min_) : 1;
    nc = std::max(1, std::min(nc, 1024));
    ncell_[d] = nc;
    width_[d] = len_[d] > 0.0 ? len_[d] / nc : 1.0;
    total *= nc;
  }
  // keep the number of cells near the number of points (memory and empty-cell visits)
  while (total > 8L * std::max(n, 1) + 64) {
    int dmax = 0;
    for (int d = 1; d < 3; d++)
      if (ncell_[d] > ncell_[dmax]) dmax = d;
    if (ncell_[dmax] == 1) break;
    total /= ncell_[dmax];
    ncell_[dmax] = std::max(1, ncell_[dmax] / 2);
    width_[dmax] = len_[dmax] > 0.0 ? len_[dmax] / ncell_[dmax] : 1.0;
    total *= ncell_[dmax];
  }
  // a query no wider than every cell finds its points in the cell of its centre and the two
  // next to it (in a periodic dimension, even with one or two cells: three images then); an
  // open dimension of one or two cells is covered whole (round-off of the cell arithmetic is
  // kept out by the margin)
  reach3_ = 1e300;
  for (int d = 0; d < 3; d++)
    if (periodic_[d] || ncell_[d] > 2) reach3_ = std::min(reach3_, width_[d] * (1.0 - 1e-12));
  return total;
}

// A crowded cell in a grid that is coarser than it needs to be in a non-periodic dimension (its
// points have gathered in a corner of a large box), or a point outside it there.
bool ShellGrid::misfit(const double *cw) const
{
  for (int d = 0; d < 3; d++) {
    if (periodic_[d]) continue;
    if (cw[d] < lo_[d] || cw[d] > lo_[d] + len_[d]) return true;
    if (len_[d] > 0.0 && width_[d] > 2.0 * cell_min_ && ncell_[d] < 1024) return true;
  }
  return false;
}

// The grid laid anew over the filed points (and c) in the non-periodic dimensions, and every
// point filed again; blocks as large as the fullest cell needs.
void ShellGrid::regrid(const double *c)
{
  // the filed points in the order of their cells and slots
  std::vector<int> pts;
  pts.reserve(cell_.size());
  for (size_t q = 0; q < cnt_.size(); q++)
    for (int k = 0; k < cnt_[q]; k++) pts.push_back(groups_[q * (cap_ / 4) + k / 4].j[k % 4]);
  for (int d = 0; d < 3; d++) {
    if (periodic_[d]) continue;
    double lo = c[d], hi = c[d];
    for (const int i : pts) {
      lo = std::min(lo, pt_[i].cw[d]);
      hi = std::max(hi, pt_[i].cw[d]);
    }
    lo_[d] = lo;
    len_[d] = hi - lo;
  }
  const long total = layout(static_cast<int>(cell_.size()));
  std::vector<int> count(total, 0), where(pts.size());
  int fullest = 1;
  for (size_t p = 0; p < pts.size(); p++) {
    where[p] = cell_of(pt_[pts[p]].cw);
    fullest = std::max(fullest, ++count[where[p]] + 1);
  }
  int cap = 8;
  while (cap < fullest) cap *= 2;
  blocks(total, cap);
  for (size_t p = 0; p < pts.size(); p++) {
    const double cw[3] = {pt_[pts[p]].cw[0], pt_[pts[p]].cw[1], pt_[pts[p]].cw[2]};
    set_slot(where[p], cnt_[where[p]]++, pts[p], cw);
  }
  regrids_++;
}

void ShellGrid::remove(int i)
{
  const int c = cell_[i];
  if (c < 0) return;
  const int last = --cnt_[c];
  const int k = slot_[i];
  if (k != last) {
    const Group &g = groups_[static_cast<size_t>(c) * (cap_ / 4) + last / 4];
    const int m = g.j[last % 4];
    const double cw[3] = {pt_[m].cw[0], pt_[m].cw[1], pt_[m].cw[2]};
    set_slot(c, k, m, cw);
  }
  clear_slot(c, last);
  cell_[i] = slot_[i] = -1;
}

void ShellGrid::insert(int i, const double *c)
{
  remove(i);
  double cw[3];
  wrap(c, cw, pt_[i].img);
  int cell = cell_of(cw);
  if (cnt_[cell] == cap_ && cap_ >= 32 && misfit(cw)) {
    regrid(cw);
    cell = cell_of(cw);
  }
  if (cnt_[cell] == cap_) {
    // a full cell: every block grows (rare; blocks stay contiguous for the queries)
    const std::vector<Group> old(groups_);
    const std::vector<int> count(cnt_);
    const int ocap = cap_;
    blocks(static_cast<long>(count.size()), 2 * ocap);
    // each cell's old groups (empty slots stay empty) at the start of its new block
    for (size_t q = 0; q < count.size(); q++) {
      cnt_[q] = count[q];
      std::copy_n(&old[q * (ocap / 4)], ocap / 4, &groups_[q * (cap_ / 4)]);
    }
  }
  set_slot(cell, cnt_[cell]++, i, cw);
}

}    // namespace HardSphere

namespace HardSphere {

// four slots (a group's x, y and z, 16-byte aligned) at once: those within the threshold of the
// query point (bit l for slot l), from the offsets of their cell's corner from it
#ifdef HS_GRID_SSE
typedef __m128 V4;
static inline V4 splat(float f)
{
  return _mm_set1_ps(f);
}
static inline int passing(const float *x, const float *y, const float *z, V4 ox, V4 oy, V4 oz,
                          V4 thr)
{
  const __m128 dx = _mm_add_ps(_mm_load_ps(x), ox), dy = _mm_add_ps(_mm_load_ps(y), oy),
               dz = _mm_add_ps(_mm_load_ps(z), oz);
  const __m128 d2 =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
  return _mm_movemask_ps(_mm_cmple_ps(d2, thr));
}
#else
typedef float V4 __attribute__((vector_size(16)));
typedef int V4i __attribute__((vector_size(16)));
static inline V4 splat(float f)
{
  return V4{f, f, f, f};
}
static inline int passing(const float *x, const float *y, const float *z, V4 ox, V4 oy, V4 oz,
                          V4 thr)
{
  V4 gx, gy, gz;
  std::memcpy(&gx, x, sizeof gx);
  std::memcpy(&gy, y, sizeof gy);
  std::memcpy(&gz, z, sizeof gz);
  const V4 dx = gx + ox, dy = gy + oy, dz = gz + oz;
  const V4i in = (dx * dx + dy * dy + dz * dz) <= thr;
  return (in[0] & 1) | (in[1] & 2) | (in[2] & 4) | (in[3] & 8);
}
#endif

// The points of a query and their cells' image shifts, gathered before any is reported (the
// scan calls nothing, so that its pointers and offsets stay in registers).
int ShellGrid::collect(const double *p, double radius, int *pimg) const
{
  double pw[3];
  wrap(p, pw, pimg);
  const double r2 = radius * radius;
  // per dimension the wrapped cell coordinates in range and their image shifts
  constexpr int MAXR = 16;
  int wbuf[3][MAXR], sbuf[3][MAXR], span[3];
  int *wc[3], *sc[3];
  if (radius <= reach3_) {
    // cells at least as wide as the radius: the point's cell and its two neighbours (the
    // common case, without the general range arithmetic)
    for (int d = 0; d < 3; d++) {
      wc[d] = wbuf[d];
      sc[d] = sbuf[d];
      const int c = cell_coord(pw[d], d), nc = ncell_[d];
      if (periodic_[d]) {
        span[d] = 3;
        wc[d][0] = c > 0 ? c - 1 : nc - 1;
        sc[d][0] = c > 0 ? 0 : -1;
        wc[d][1] = c;
        sc[d][1] = 0;
        wc[d][2] = c + 1 < nc ? c + 1 : 0;
        sc[d][2] = c + 1 < nc ? 0 : 1;
      } else {
        const int a = c > 0 ? c - 1 : 0, b = c + 1 < nc ? c + 1 : nc - 1;
        span[d] = b - a + 1;
        for (int q = 0; q < span[d]; q++) {
          wc[d][q] = a + q;
          sc[d][q] = 0;
        }
      }
    }
  } else {
    int clo[3], chi[3];
    for (int d = 0; d < 3; d++) {
      clo[d] = static_cast<int>(std::floor((pw[d] - radius - lo_[d]) / width_[d]));
      chi[d] = static_cast<int>(std::floor((pw[d] + radius - lo_[d]) / width_[d]));
      if (!periodic_[d]) {
        if (clo[d] < 0) clo[d] = 0;
        if (chi[d] >= ncell_[d]) chi[d] = ncell_[d] - 1;
        if (clo[d] > chi[d]) {
          // the query lies beyond the grid: only the edge cell can hold anything near it
          clo[d] = chi[d] = clo[d] > ncell_[d] - 1 ? ncell_[d] - 1 : 0;
        }
      } else if (chi[d] - clo[d] + 1 > 3 * ncell_[d] + 2) {
        chi[d] = clo[d] + 3 * ncell_[d] + 1;    // never wider than needed for any image
      }
    }
    for (int d = 0; d < 3; d++) {
      span[d] = chi[d] - clo[d] + 1;
      if (span[d] <= MAXR) {
        wc[d] = wbuf[d];
        sc[d] = sbuf[d];
      } else {    // a very long query: rare
        wbig_[d].resize(span[d]);
        sbig_[d].resize(span[d]);
        wc[d] = wbig_[d].data();
        sc[d] = sbig_[d].data();
      }
      for (int c = 0; c < span[d]; c++) {
        int cc = clo[d] + c, sh = 0;
        if (periodic_[d]) {
          sh = cc >= 0 ? cc / ncell_[d] : -((-cc - 1) / ncell_[d]) - 1;
          cc -= sh * ncell_[d];
        }
        wc[d][c] = cc;
        sc[d][c] = sh;
      }
    }
  }
  // per dimension the offset of each cell's corner from the query point (single precision),
  // and the single-precision test's threshold: a point within the radius passes it whatever
  // the rounding (for such a point |c - corner| <= radius + |offset|; see ShellGrid::Group)
  float obuf[3][MAXR];
  float *of[3];
  double slack = 0.0;
  for (int d = 0; d < 3; d++) {
    if (span[d] <= MAXR) {
      of[d] = obuf[d];
    } else {
      obig_[d].resize(span[d]);
      of[d] = obig_[d].data();
    }
    double omax = 0.0;
    for (int q = 0; q < span[d]; q++) {
      const double o = (corner(wc[d][q], d) - pw[d]) + sc[d][q] * len_[d];
      of[d][q] = static_cast<float>(o);
      omax = std::max(omax, std::fabs(o));
    }
    slack += 4.0 * FLT_EPSILON * (radius + omax) + 1e-14 * (radius + omax + len_[d]);
  }
  const double reach = radius * (1.0 + 1e-12) + slack;
  const float thr = static_cast<float>(reach * reach * (1.0 + 8.0 * FLT_EPSILON));
  // room for every group the cells in range hold (counted only for very long queries)
  size_t most = static_cast<size_t>(span[0]) * span[1] * span[2] * (cap_ / 4);
  if (most > 1024) {
    most = 0;
    for (int z = 0; z < span[2]; z++)
      for (int y = 0; y < span[1]; y++) {
        const int row = (wc[2][z] * ncell_[1] + wc[1][y]) * ncell_[0];
        for (int xx = 0; xx < span[0]; xx++) most += cnt_[row + wc[0][xx]] / 4 + 1;
      }
  }
  if (ghits_.size() < most) ghits_.resize(most);
  if (hits_.size() < 4 * most) hits_.resize(4 * most);
  // the scan: four slots at once, without a branch; each group is written out with the slots
  // that pass (a bit each) and kept when any does
  GroupHit *gh = ghits_.data();
  int ngh = 0;
  const Group *groups = groups_.data();
  const int *cnt = cnt_.data();
  const int gpc = cap_ / 4;
  const V4 thr4 = splat(thr);
  for (int z = 0; z < span[2]; z++) {
    for (int y = 0; y < span[1]; y++) {
      const int row = (wc[2][z] * ncell_[1] + wc[1][y]) * ncell_[0], yz = y | z << 16;
      const V4 oy = splat(of[1][y]), oz = splat(of[2][z]);
      for (int xx = 0; xx < span[0]; xx++) {
        const int cell = row + wc[0][xx], g0 = cell * gpc;
        const V4 ox = splat(of[0][xx]);
        // the first group of every cell (empty slots hold a point far away), then the
        // further groups of the few cells with more than four points
        const int m = cnt[cell];
        int q = 0;
        do {
          const Group &G = groups[g0 + q];
          const int bits =
              passing(reinterpret_cast<const float *>(&G.x), reinterpret_cast<const float *>(&G.y),
                      reinterpret_cast<const float *>(&G.z), ox, oy, oz, thr4);
          GroupHit &r = gh[ngh];
          r.g = g0 + q;
          r.bits = bits;
          r.x = xx;
          r.yz = yz;
          ngh += bits != 0;
        } while (4 * ++q < m);
      }
    }
  }
  // the exact test of the slots that passed, in double precision from the wrapped positions,
  // in the order of the scan
  Hit *out = hits_.data();
  int nhit = 0;
  const Point *pt = pt_.data();
  for (int k = 0; k < ngh; k++) {
    const GroupHit &r = gh[k];
    const Group &G = groups[r.g];
    const int sx = sc[0][r.x], sy = sc[1][r.yz & 0xffff], sz = sc[2][r.yz >> 16];
    const double ox = sx * len_[0] - pw[0], oy = sy * len_[1] - pw[1], oz = sz * len_[2] - pw[2];
    for (int bits = r.bits; bits; bits &= bits - 1) {
      const int j = G.j[__builtin_ctz(bits)];
      if (j < 0) continue;    // an empty slot (only radii beyond 1e18 let one pass)
      const double *c = pt[j].cw;
      const double dx = c[0] + ox, dy = c[1] + oy, dz = c[2] + oz;
      const double d2 = dx * dx + dy * dy + dz * dz;
      Hit &h = out[nhit];
      h.d2 = d2;
      h.j = j;
      h.s[0] = sx;
      h.s[1] = sy;
      h.s[2] = sz;
      nhit += d2 < r2;
    }
  }
  return nhit;
}

}    // namespace HardSphere
