/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_psi6.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace HardSphere {

namespace {

  // 2D cell grid with periodic images.
  struct Grid2 {
    int nc[2] = {1, 1};
    double lo[2], len[2], w[2];
    bool per[2];
    std::vector<int> start, index;

    void build(const double *xy, int n, const double *blo, const double *bhi, const bool *periodic,
               double cell)
    {
      double total = 1.0;
      for (int d = 0; d < 2; d++) {
        per[d] = periodic[d];
        lo[d] = blo[d];
        len[d] = bhi[d] - blo[d];
        if (!per[d]) {
          // non-periodic: the extent of the points
          double a = 1e300, b = -1e300;
          for (int i = 0; i < n; i++) {
            a = std::min(a, xy[2 * i + d]);
            b = std::max(b, xy[2 * i + d]);
          }
          if (n == 0) a = b = 0.0;
          lo[d] = a;
          len[d] = b - a;
        }
        nc[d] = std::max(1, static_cast<int>(std::floor(std::max(len[d], cell) / cell)));
        nc[d] = std::min(nc[d], 4096);
        w[d] = (len[d] > 0.0 ? len[d] : cell) / nc[d];
        total *= nc[d];
      }
      start.assign(static_cast<size_t>(total) + 1, 0);
      std::vector<int> cellof(n);
      for (int i = 0; i < n; i++) {
        int c[2];
        for (int d = 0; d < 2; d++) {
          c[d] = static_cast<int>(std::floor((xy[2 * i + d] - lo[d]) / w[d]));
          c[d] = std::min(std::max(c[d], 0), nc[d] - 1);
        }
        cellof[i] = c[1] * nc[0] + c[0];
        start[cellof[i] + 1]++;
      }
      for (size_t c = 1; c < start.size(); c++) start[c] += start[c - 1];
      index.resize(n);
      std::vector<int> fill(start.begin(), start.end() - 1);
      for (int i = 0; i < n; i++) index[fill[cellof[i]]++] = i;
    }
    int coord(double p, int d) const { return static_cast<int>(std::floor((p - lo[d]) / w[d])); }
    // visit the points of cell (cx, cy) (may be out of range: periodic images or nothing)
    template <class F> void cell(int cx, int cy, F &&f) const
    {
      double off[2] = {0.0, 0.0};
      int c[2] = {cx, cy};
      for (int d = 0; d < 2; d++) {
        if (per[d]) {
          const int sh = (c[d] >= 0) ? c[d] / nc[d] : -((-c[d] - 1) / nc[d]) - 1;
          c[d] -= sh * nc[d];
          off[d] = sh * len[d];
        } else if (c[d] < 0 || c[d] >= nc[d])
          return;
      }
      const int id = c[1] * nc[0] + c[0];
      for (int k = start[id]; k < start[id + 1]; k++) f(index[k], off);
    }
  };

  struct Cand {
    double d2;
    int j;
    double dx, dy;
    bool operator<(const Cand &o) const { return d2 < o.d2 || (d2 == o.d2 && j < o.j); }
  };

  // The k nearest (or all within cutoff) of point i, sorted by distance, as bond vectors.
  void neighbours(const Grid2 &g, const double *xy, int n, int i, int k, double cutoff,
                  std::vector<Cand> &out)
  {
    out.clear();
    const double px = xy[2 * i], py = xy[2 * i + 1];
    const int cx = g.coord(px, 0), cy = g.coord(py, 1);
    const double wmin = std::min(g.w[0], g.w[1]);
    // rings of cells around (cx, cy) until the k-th candidate is closer than anything beyond
    const int maxring = std::max(g.nc[0], g.nc[1]) + 1;
    std::vector<Cand> &c = out;
    for (int r = 0; r <= maxring; r++) {
      auto take = [&](int ix, int iy) {
        g.cell(ix, iy, [&](int j, const double *off) {
          const double dx = xy[2 * j] + off[0] - px, dy = xy[2 * j + 1] + off[1] - py;
          if (j == i && dx == 0.0 && dy == 0.0) return;
          const double d2 = dx * dx + dy * dy;
          if (cutoff > 0.0 && d2 >= cutoff * cutoff) return;
          c.push_back({d2, j, dx, dy});
        });
      };
      if (r == 0)
        take(cx, cy);
      else {
        for (int ix = cx - r; ix <= cx + r; ix++) {
          take(ix, cy - r);
          take(ix, cy + r);
        }
        for (int iy = cy - r + 1; iy <= cy + r - 1; iy++) {
          take(cx - r, iy);
          take(cx + r, iy);
        }
      }
      // everything outside the searched square is at least r * wmin away
      const double reach = r * wmin;
      if (cutoff > 0.0) {
        if (reach >= cutoff) break;
      } else if (static_cast<int>(c.size()) >= k) {
        std::nth_element(c.begin(), c.begin() + (k - 1), c.end());
        if (c[k - 1].d2 <= reach * reach) break;
      }
      if (n <= 1) break;
    }
    std::sort(c.begin(), c.end());
    if (cutoff <= 0.0 && static_cast<int>(c.size()) > k) c.resize(k);
  }

}    // namespace

std::vector<int> nearest_neighbours(const double *xy, int n, int k, const double *lo,
                                    const double *hi, const bool *periodic)
{
  Grid2 g;
  double area = 1.0;
  for (int d = 0; d < 2; d++) area *= std::max(hi[d] - lo[d], 1e-300);
  g.build(xy, n, lo, hi, periodic, std::sqrt(area / std::max(n, 1)) * 1.5);
  std::vector<int> out(static_cast<size_t>(n) * k, -1);
  std::vector<Cand> c;
  for (int i = 0; i < n; i++) {
    neighbours(g, xy, n, i, k, 0.0, c);
    for (size_t m = 0; m < c.size(); m++) out[static_cast<size_t>(i) * k + m] = c[m].j;
  }
  return out;
}

Psi6Result psi6(const double *xy, const double *radius, int n, const Psi6Options &opt)
{
  Psi6Result r;
  r.re.assign(n, 0.0);
  r.im.assign(n, 0.0);
  r.mag.assign(n, 0.0);
  r.nneigh.assign(n, 0);
  if (n == 0) return r;
  Grid2 g;
  double ext[2] = {opt.hi[0] - opt.lo[0], opt.hi[1] - opt.lo[1]};
  const double spacing = std::sqrt(std::max(ext[0] * ext[1], 1e-300) / n);
  g.build(xy, n, opt.lo, opt.hi, opt.periodic,
          opt.cutoff > 0.0 ? std::max(opt.cutoff, 0.5 * spacing) : 1.5 * spacing);
  std::vector<Cand> c;
  double rmax = 0.0;
  for (int i = 0; i < n; i++) rmax = std::max(rmax, radius ? radius[i] : 1.0);
  double area_all = 0.0, area_gb = 0.0, sum = 0.0;
  int nsmall = 0, nsmall_gb = 0;
  for (int i = 0; i < n; i++) {
    neighbours(g, xy, n, i, opt.k, opt.cutoff, c);
    double re = 0.0, im = 0.0;
    for (const auto &b : c) {
      const double th = std::atan2(b.dy, b.dx);
      re += std::cos(6.0 * th);
      im += std::sin(6.0 * th);
    }
    const int m = static_cast<int>(c.size());
    if (m > 0) {
      re /= m;
      im /= m;
    }
    r.re[i] = re;
    r.im[i] = im;
    r.mag[i] = std::sqrt(re * re + im * im);
    r.nneigh[i] = m;
    sum += r.mag[i];
    const double ri = radius ? radius[i] : 1.0;
    const double a = M_PI * ri * ri;
    area_all += a;
    const bool gb = r.mag[i] < opt.threshold;
    const bool small = ri < 0.9 * rmax;
    if (gb) {
      area_gb += a;
      r.ngb++;
    }
    if (small) {
      nsmall++;
      if (gb) nsmall_gb++;
    }
  }
  r.mean_mag = sum / n;
  r.gb_area_fraction = area_all > 0.0 ? area_gb / area_all : 0.0;
  r.gb_small_fraction = nsmall > 0 ? static_cast<double>(nsmall_gb) / nsmall : 0.0;
  return r;
}

}    // namespace HardSphere
