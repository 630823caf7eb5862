/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Uniform cell grid over a box with per-dimension periodicity, for radius queries that return
// every periodic image of every point within a distance (LAMMPS-free).

#ifndef HS_CELL_GRID_H
#define HS_CELL_GRID_H

#include <cmath>
#include <vector>

namespace HardSphere {

class CellGrid {
 public:
  // lo/hi: extent of the points (for periodic dimensions the box, into which the points must be
  // wrapped); periodic: per dimension; cell: the smallest cell edge wanted.
  void build(const double *lo, const double *hi, const bool *periodic, double cell, const double *x,
             int n);

  // Calls f(j, off) for each point j and periodic image offset off (added to x_j) with
  // |x_j + off - p| < radius. The order is deterministic.
  template <class F> void query(const double *p, double radius, F &&f) const;

  const double *length() const { return len_; }

 private:
  int ncell_[3] = {1, 1, 1};
  double lo_[3] = {0, 0, 0}, len_[3] = {0, 0, 0}, width_[3] = {1, 1, 1};
  bool periodic_[3] = {false, false, false};
  // cell-sorted (CSR) storage: the points of cell c are entries start_[c] .. start_[c+1]-1, in
  // increasing index order, with their positions copied contiguously for locality
  std::vector<int> start_, index_;
  std::vector<double> xs_;

  int cell_coord(double p, int d) const;
};

inline int CellGrid::cell_coord(double p, int d) const
{
  int c = static_cast<int>((p - lo_[d]) / width_[d]);
  if (c < 0) c = 0;
  if (c >= ncell_[d]) c = ncell_[d] - 1;
  return c;
}

template <class F> void CellGrid::query(const double *p, double radius, F &&f) const
{
  int clo[3], chi[3];
  for (int d = 0; d < 3; d++) {
    // exactly the cells that overlap [p - radius, p + radius]
    clo[d] = static_cast<int>(std::floor((p[d] - radius - lo_[d]) / width_[d]));
    chi[d] = static_cast<int>(std::floor((p[d] + radius - lo_[d]) / width_[d]));
    if (!periodic_[d]) {
      if (clo[d] < 0) clo[d] = 0;
      if (chi[d] >= ncell_[d]) chi[d] = ncell_[d] - 1;
    }
  }
  const double r2 = radius * radius;
  // wrapped cell index and image offset of each cell coordinate in range, per dimension
  // (computed once per query: no divisions in the loops)
  constexpr int MAXR = 32;
  int wbuf[3][MAXR];
  double obuf[3][MAXR];
  std::vector<int> wbig[3];
  std::vector<double> obig[3];
  int *w[3];
  double *o[3];
  for (int d = 0; d < 3; d++) {
    const int span = chi[d] - clo[d] + 1;
    if (span <= MAXR) {
      w[d] = wbuf[d];
      o[d] = obuf[d];
    } else {    // a very long query (a fast sphere's grown budget): rare
      wbig[d].resize(span);
      obig[d].resize(span);
      w[d] = wbig[d].data();
      o[d] = obig[d].data();
    }
    int wc = clo[d], sh = 0;
    if (periodic_[d]) {
      sh = (wc >= 0) ? wc / ncell_[d] : -((-wc - 1) / ncell_[d]) - 1;
      wc -= sh * ncell_[d];
    }
    for (int c = 0; c < span; c++) {
      w[d][c] = wc;
      o[d][c] = sh * len_[d];
      if (++wc == ncell_[d] && periodic_[d]) {
        wc = 0;
        sh++;
      }
    }
  }
  for (int cz = clo[2]; cz <= chi[2]; cz++) {
    const int wz = w[2][cz - clo[2]];
    for (int cy = clo[1]; cy <= chi[1]; cy++) {
      const int wy = w[1][cy - clo[1]];
      const int row = (wz * ncell_[1] + wy) * ncell_[0];
      for (int cx = clo[0]; cx <= chi[0]; cx++) {
        const int wx = w[0][cx - clo[0]];
        const double off[3] = {o[0][cx - clo[0]], o[1][cy - clo[1]], o[2][cz - clo[2]]};
        const int cell = row + wx;
        const int kend = start_[cell + 1];
        for (int k = start_[cell]; k < kend; k++) {
          const double *xj = &xs_[3 * k];
          const double dx = xj[0] + off[0] - p[0];
          const double dy = xj[1] + off[1] - p[1];
          const double dz = xj[2] + off[2] - p[2];
          if (dx * dx + dy * dy + dz * dz < r2) f(index_[k], off);
        }
      }
    }
  }
}

}    // namespace HardSphere

#endif
