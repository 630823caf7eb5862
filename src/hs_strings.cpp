/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_strings.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace HardSphere {

static constexpr double MIN_COUNT = 10.0;

VanHove van_hove(const double *dr, int n, int dim, int nbins, double rmax)
{
  VanHove v;
  if (n <= 0 || nbins <= 0) return v;
  std::vector<double> len(n);
  double s2 = 0.0, lmax = 0.0;
  for (int i = 0; i < n; i++) {
    double d2 = 0.0;
    for (int a = 0; a < dim; a++) d2 += dr[i * dim + a] * dr[i * dim + a];
    len[i] = std::sqrt(d2);
    s2 += d2;
    lmax = std::max(lmax, len[i]);
  }
  v.msd = s2 / n;
  if (rmax <= 0.0) rmax = std::max(4.0 * std::sqrt(v.msd), lmax * (1.0 + 1e-12));
  const double w = rmax / nbins;
  std::vector<double> count(nbins, 0.0);
  for (double l : len) {
    const int b = static_cast<int>(l / w);
    if (b < nbins) count[b] += 1.0;
  }
  v.r.resize(nbins);
  v.measured.resize(nbins);
  v.gaussian.resize(nbins);
  const double m = v.msd;
  for (int b = 0; b < nbins; b++) {
    const double r = (b + 0.5) * w;
    v.r[b] = r;
    v.measured[b] = count[b] / (n * w);
    if (m <= 0.0)
      v.gaussian[b] = 0.0;
    else if (dim == 2)
      v.gaussian[b] = 2.0 * r / m * std::exp(-r * r / m);
    else if (dim == 3)
      v.gaussian[b] =
          4.0 * M_PI * r * r * std::pow(3.0 / (2.0 * M_PI * m), 1.5) * std::exp(-1.5 * r * r / m);
    else
      v.gaussian[b] = 2.0 / std::sqrt(2.0 * M_PI * m) * std::exp(-0.5 * r * r / m);
  }
  // last crossing: the largest r where the sign of measured - gaussian changes between two
  // adjacent bins that both hold enough data (MIN_COUNT samples measured and expected), so that
  // the sparse far tail cannot produce a crossing from counting noise; interpolated linearly
  auto significant = [&](int b) {
    return count[b] >= MIN_COUNT && v.gaussian[b] * n * w >= MIN_COUNT;
  };
  for (int b = nbins - 1; b > 0; b--) {
    const double d1 = v.measured[b] - v.gaussian[b], d0 = v.measured[b - 1] - v.gaussian[b - 1];
    if (!significant(b) || !significant(b - 1)) continue;
    if ((d0 > 0.0) != (d1 > 0.0)) {
      v.rstar = v.r[b - 1] + (v.r[b] - v.r[b - 1]) * d0 / (d0 - d1);
      break;
    }
  }
  return v;
}

std::vector<char> mobile_particles(const double *dr, int n, int dim, double rstar, double fraction)
{
  std::vector<char> mob(n, 0);
  std::vector<double> len(n);
  for (int i = 0; i < n; i++) {
    double d2 = 0.0;
    for (int a = 0; a < dim; a++) d2 += dr[i * dim + a] * dr[i * dim + a];
    len[i] = std::sqrt(d2);
  }
  if (rstar > 0.0) {
    for (int i = 0; i < n; i++) mob[i] = len[i] > rstar;
  } else if (fraction > 0.0) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return len[a] > len[b] || (len[a] == len[b] && a < b);
    });
    const int m = static_cast<int>(std::lround(fraction * n));
    for (int q = 0; q < m && q < n; q++) mob[order[q]] = 1;
  }
  return mob;
}

namespace {

  int find(std::vector<int> &p, int i)
  {
    while (p[i] != i) {
      p[i] = p[p[i]];
      i = p[i];
    }
    return i;
  }

}    // namespace

Strings strings(const double *x0, const double *x1, const char *mobile, int n, int dim,
                double delta, const double *lo, const double *hi, const bool *periodic)
{
  Strings s;
  s.id.assign(n, -1);
  std::vector<int> mob;
  for (int i = 0; i < n; i++)
    if (mobile[i]) mob.push_back(i);
  s.nmobile = static_cast<int>(mob.size());
  const int m = s.nmobile;
  std::vector<int> parent(m);
  std::iota(parent.begin(), parent.end(), 0);

  auto mind = [&](double d, int a) {
    if (periodic && periodic[a]) {
      const double L = hi[a] - lo[a];
      d -= L * std::round(d / L);
    }
    return d;
  };
  // cell search on the old positions x0 of the mobile particles: a bond needs x1_i near x0_j
  // or x1_j near x0_i, so each particle's new position is looked up among the old ones. Cells
  // are at least delta wide (in a periodic dimension a whole number of them spans the box).
  double width[3] = {delta, delta, delta};
  int ncell[3] = {0, 0, 0};
  for (int a = 0; a < dim; a++)
    if (periodic && periodic[a]) {
      const double L = hi[a] - lo[a];
      ncell[a] = std::max(1, static_cast<int>(std::floor(L / delta)));
      width[a] = L / ncell[a];
    }
  auto coord = [&](const double *p, int *c) {
    for (int a = 0; a < dim; a++) {
      if (ncell[a] > 0) {
        const double L = hi[a] - lo[a];
        double u = p[a] - lo[a];
        u -= L * std::floor(u / L);
        c[a] = std::min(static_cast<int>(u / width[a]), ncell[a] - 1);
      } else
        c[a] = static_cast<int>(std::floor(p[a] / width[a]));
    }
  };
  auto key = [&](const int *c) {
    long long k = 0;
    for (int a = 0; a < dim; a++) {
      int ca = c[a];
      if (ncell[a] > 0) ca = ((ca % ncell[a]) + ncell[a]) % ncell[a];
      k = k * 4000037LL + static_cast<long long>(ca) + 2000000LL;
    }
    return k;
  };
  std::unordered_map<long long, std::vector<int>> cells;
  for (int q = 0; q < m; q++) {
    int c[3];
    coord(&x0[(size_t) mob[q] * dim], c);
    cells[key(c)].push_back(q);
  }
  const double d2max = delta * delta;
  int total = 1;
  for (int a = 0; a < dim; a++) total *= 3;
  for (int q = 0; q < m; q++) {
    const double *p = &x1[(size_t) mob[q] * dim];
    int c0[3];
    coord(p, c0);
    std::vector<long long> seen;
    for (int c = 0; c < total; c++) {
      int cc = c, ci[3];
      for (int a = 0; a < dim; a++) {
        ci[a] = c0[a] + (cc % 3) - 1;
        cc /= 3;
      }
      const long long k = key(ci);
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) continue;    // tiny boxes
      seen.push_back(k);
      auto it = cells.find(k);
      if (it == cells.end()) continue;
      for (int r : it->second) {
        if (r == q) continue;    // i != j
        const double *o = &x0[(size_t) mob[r] * dim];
        double d2 = 0.0;
        for (int a = 0; a < dim; a++) {
          const double d = mind(p[a] - o[a], a);
          d2 += d * d;
        }
        if (d2 < d2max) {
          const int A = find(parent, q), B = find(parent, r);
          if (A != B) parent[std::max(A, B)] = std::min(A, B);
        }
      }
    }
  }
  // components, numbered in order of their lowest particle index
  std::vector<int> comp(m, -1);
  for (int q = 0; q < m; q++) {
    const int root = find(parent, q);
    if (comp[root] < 0) {
      comp[root] = static_cast<int>(s.length.size());
      s.length.push_back(0);
    }
    s.id[mob[q]] = comp[root];
    s.length[comp[root]]++;
  }
  s.nstrings = static_cast<int>(s.length.size());
  int lmax = 0;
  for (int L : s.length) lmax = std::max(lmax, L);
  s.histogram.assign(lmax + 1, 0);
  double n1 = 0, n2 = 0, n1m = 0, n2m = 0;
  for (int L : s.length) {
    s.histogram[L]++;
    n1 += L;
    n2 += static_cast<double>(L) * L;
    if (L >= 2) {
      s.nstrings_multi++;
      n1m += L;
      n2m += static_cast<double>(L) * L;
    }
  }
  if (s.nstrings > 0) {
    s.mean_number = n1 / s.nstrings;
    s.mean_weight = n2 / n1;
  }
  if (s.nstrings_multi > 0) {
    s.mean_number_multi = n1m / s.nstrings_multi;
    s.mean_weight_multi = n2m / n1m;
  }
  return s;
}

}    // namespace HardSphere
