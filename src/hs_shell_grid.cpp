/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_shell_grid.h"

#include <algorithm>

namespace HardSphere {

void ShellGrid::build(const double *lo, const double *hi, const bool *periodic, double cell, int n)
{
  for (int d = 0; d < 3; d++) {
    periodic_[d] = periodic[d];
    lo_[d] = lo[d];
    len_[d] = std::max(hi[d] - lo[d], 0.0);
  }
  cell_min_ = cell;
  const long total = layout(n);
  cap_ = 8;
  entries_.assign(static_cast<size_t>(total) * cap_, empty_entry());
  cnt_.assign(total, 0);
  cell_.assign(n, -1);
  slot_.assign(n, -1);
  img_.assign(3 * static_cast<size_t>(n), 0);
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
  std::vector<Entry> pts;
  pts.reserve(cell_.size());
  for (size_t q = 0; q < cnt_.size(); q++)
    for (int k = 0; k < cnt_[q]; k++) pts.push_back(entries_[q * cap_ + k]);
  for (int d = 0; d < 3; d++) {
    if (periodic_[d]) continue;
    double lo = c[d], hi = c[d];
    for (const Entry &e : pts) {
      lo = std::min(lo, e.c[d]);
      hi = std::max(hi, e.c[d]);
    }
    lo_[d] = lo;
    len_[d] = hi - lo;
  }
  const long total = layout(static_cast<int>(cell_.size()));
  cnt_.assign(total, 0);
  std::vector<int> where(pts.size());
  int fullest = 1;
  for (size_t p = 0; p < pts.size(); p++) {
    where[p] = cell_of(pts[p].c);
    fullest = std::max(fullest, ++cnt_[where[p]] + 1);
  }
  cap_ = 8;
  while (cap_ < fullest) cap_ *= 2;
  entries_.assign(static_cast<size_t>(total) * cap_, empty_entry());
  std::fill(cnt_.begin(), cnt_.end(), 0);
  for (size_t p = 0; p < pts.size(); p++) {
    const int k = cnt_[where[p]]++;
    entries_[static_cast<size_t>(where[p]) * cap_ + k] = pts[p];
    cell_[pts[p].j] = where[p];
    slot_[pts[p].j] = k;
  }
  regrids_++;
}

void ShellGrid::remove(int i)
{
  const int c = cell_[i];
  if (c < 0) return;
  Entry *en = &entries_[static_cast<size_t>(c) * cap_];
  const int last = --cnt_[c];
  const int k = slot_[i];
  if (k != last) {
    en[k] = en[last];
    slot_[en[k].j] = k;
  }
  en[last] = empty_entry();
  cell_[i] = slot_[i] = -1;
}

void ShellGrid::insert(int i, const double *c)
{
  remove(i);
  double cw[3];
  wrap(c, cw, &img_[3 * i]);
  int cell = cell_of(cw);
  if (cnt_[cell] == cap_ && cap_ >= 32 && misfit(cw)) {
    regrid(cw);
    cell = cell_of(cw);
  }
  if (cnt_[cell] == cap_) {
    // a full cell: every block grows (rare; blocks stay contiguous for the queries)
    const int ncap = 2 * cap_;
    std::vector<Entry> grown(cnt_.size() * ncap, empty_entry());
    for (size_t q = 0; q < cnt_.size(); q++)
      for (int k = 0; k < cnt_[q]; k++) grown[q * ncap + k] = entries_[q * cap_ + k];
    entries_.swap(grown);
    cap_ = ncap;
  }
  const int k = cnt_[cell]++;
  Entry &e = entries_[static_cast<size_t>(cell) * cap_ + k];
  e.c[0] = cw[0];
  e.c[1] = cw[1];
  e.c[2] = cw[2];
  e.j = i;
  cell_[i] = cell;
  slot_[i] = k;
}

}    // namespace HardSphere

namespace HardSphere {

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
  // room for every point the cells in range hold (counted only for very long queries)
  size_t most = static_cast<size_t>(span[0]) * span[1] * span[2] * cap_;
  if (most > 4096) {
    most = 0;
    for (int z = 0; z < span[2]; z++)
      for (int y = 0; y < span[1]; y++) {
        const int row = (wc[2][z] * ncell_[1] + wc[1][y]) * ncell_[0];
        for (int xx = 0; xx < span[0]; xx++) most += cnt_[row + wc[0][xx]] + SCAN;
      }
  }
  if (hits_.size() < most) hits_.resize(most);
  Hit *out = hits_.data();
  int nhit = 0;
  const Entry *entries = entries_.data();
  const int *cnt = cnt_.data();
  const size_t cap = static_cast<size_t>(cap_);
  for (int z = 0; z < span[2]; z++) {
    const int sz = sc[2][z];
    const double oz = sz * len_[2] - pw[2];
    for (int y = 0; y < span[1]; y++) {
      const int sy = sc[1][y];
      const double oy = sy * len_[1] - pw[1];
      const int row = (wc[2][z] * ncell_[1] + wc[1][y]) * ncell_[0];
      for (int xx = 0; xx < span[0]; xx++) {
        const int sx = sc[0][xx];
        const double ox = sx * len_[0] - pw[0];
        const int cell = row + wc[0][xx];
        const Entry *en = entries + static_cast<size_t>(cell) * cap;
        const int m = cnt[cell];
        // at least the first SCAN slots (empty ones hold a point far away), without a branch:
        // a hit is written at every slot and kept when it is one
        const int qend = m > SCAN ? m : SCAN;
        for (int q = 0; q < qend; q++) {
          const double dx = en[q].c[0] + ox, dy = en[q].c[1] + oy, dz = en[q].c[2] + oz;
          const double d2 = dx * dx + dy * dy + dz * dz;
          Hit &h = out[nhit];
          h.d2 = d2;
          h.j = en[q].j;
          h.s[0] = sx;
          h.s[1] = sy;
          h.s[2] = sz;
          nhit += d2 < r2;
        }
      }
    }
  }
  return nhit;
}

}    // namespace HardSphere
