/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_shell_grid.h"

#include <algorithm>

namespace HardSphere {

void ShellGrid::build(const double *lo, const double *hi, const bool *periodic, double cell, int n)
{
  long total = 1;
  for (int d = 0; d < 3; d++) {
    periodic_[d] = periodic[d];
    lo_[d] = lo[d];
    len_[d] = std::max(hi[d] - lo[d], 0.0);
    int nc = cell > 0.0 ? static_cast<int>(len_[d] / cell) : 1;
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
  head_.assign(total, -1);
  next_.assign(n, -1);
  prev_.assign(n, -1);
  cell_.assign(n, -1);
  cw_.assign(3 * static_cast<size_t>(n), 0.0);
  img_.assign(3 * static_cast<size_t>(n), 0);
}

void ShellGrid::remove(int i)
{
  const int c = cell_[i];
  if (c < 0) return;
  if (prev_[i] >= 0)
    next_[prev_[i]] = next_[i];
  else
    head_[c] = next_[i];
  if (next_[i] >= 0) prev_[next_[i]] = prev_[i];
  next_[i] = prev_[i] = cell_[i] = -1;
}

void ShellGrid::insert(int i, const double *c)
{
  remove(i);
  wrap(c, &cw_[3 * i], &img_[3 * i]);
  const int cell =
      (cell_coord(cw_[3 * i + 2], 2) * ncell_[1] + cell_coord(cw_[3 * i + 1], 1)) * ncell_[0] +
      cell_coord(cw_[3 * i], 0);
  cell_[i] = cell;
  prev_[i] = -1;
  next_[i] = head_[cell];
  if (next_[i] >= 0) prev_[next_[i]] = i;
  head_[cell] = i;
}

}    // namespace HardSphere
