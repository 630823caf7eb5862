/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_cell_grid.h"

#include <algorithm>
#include <cmath>

namespace HardSphere {

// Cap on the number of cells, so that a tiny cell edge in a huge box cannot exhaust memory.
static constexpr double MAX_CELLS = 1 << 24;

void CellGrid::build(const double *lo, const double *hi, const bool *periodic, double cell,
                     const double *x, int n)
{
  double total = 1.0;
  for (int d = 0; d < 3; d++) {
    lo_[d] = lo[d];
    len_[d] = hi[d] - lo[d];
    periodic_[d] = periodic[d];
    const double ext = std::max(len_[d], cell);
    ncell_[d] = std::max(1, static_cast<int>(std::floor(ext / cell)));
    total *= ncell_[d];
  }
  // keep the cell count bounded (and not much above the point count)
  const double cap = std::min(MAX_CELLS, std::max(8.0 * n, 64.0));
  while (total > cap) {
    total = 1.0;
    for (int d = 0; d < 3; d++) {
      ncell_[d] = std::max(1, ncell_[d] / 2);
      total *= ncell_[d];
    }
  }
  for (int d = 0; d < 3; d++) width_[d] = (len_[d] > 0.0 ? len_[d] : cell) / ncell_[d];
  // counting sort of the points by cell, stable (increasing index within a cell)
  const int ncells = static_cast<int>(total);
  std::vector<int> cell_of(n);
  start_.assign(ncells + 1, 0);
  for (int i = 0; i < n; i++) {
    const int c =
        (cell_coord(x[3 * i + 2], 2) * ncell_[1] + cell_coord(x[3 * i + 1], 1)) * ncell_[0] +
        cell_coord(x[3 * i], 0);
    cell_of[i] = c;
    start_[c + 1]++;
  }
  for (int c = 0; c < ncells; c++) start_[c + 1] += start_[c];
  index_.resize(n);
  xs_.resize(3 * static_cast<size_t>(n));
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; i++) {
    const int k = fill[cell_of[i]]++;
    index_[k] = i;
    xs_[3 * k] = x[3 * i];
    xs_[3 * k + 1] = x[3 * i + 1];
    xs_[3 * k + 2] = x[3 * i + 2];
  }
}

}    // namespace HardSphere
