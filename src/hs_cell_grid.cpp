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
  x_ = x;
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
  head_.assign(static_cast<size_t>(total), -1);
  next_.assign(n, -1);
  // insert in reverse so that each cell lists its points in increasing index order
  for (int i = n - 1; i >= 0; i--) {
    const int c =
        (cell_coord(x[3 * i + 2], 2) * ncell_[1] + cell_coord(x[3 * i + 1], 1)) * ncell_[0] +
        cell_coord(x[3 * i], 0);
    next_[i] = head_[c];
    head_[c] = i;
  }
}

}    // namespace HardSphere
