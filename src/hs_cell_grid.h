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
  std::vector<int> head_, next_;
  const double *x_ = nullptr;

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
    const int range = static_cast<int>(std::ceil(radius / width_[d]));
    const int c = cell_coord(p[d], d);
    clo[d] = c - range;
    chi[d] = c + range;
    if (!periodic_[d]) {
      if (clo[d] < 0) clo[d] = 0;
      if (chi[d] >= ncell_[d]) chi[d] = ncell_[d] - 1;
    }
  }
  const double r2 = radius * radius;
  for (int cz = clo[2]; cz <= chi[2]; cz++) {
    int wz = cz, sz = 0;
    if (periodic_[2]) {
      sz = (cz >= 0) ? cz / ncell_[2] : -((-cz - 1) / ncell_[2]) - 1;
      wz = cz - sz * ncell_[2];
    }
    for (int cy = clo[1]; cy <= chi[1]; cy++) {
      int wy = cy, sy = 0;
      if (periodic_[1]) {
        sy = (cy >= 0) ? cy / ncell_[1] : -((-cy - 1) / ncell_[1]) - 1;
        wy = cy - sy * ncell_[1];
      }
      for (int cx = clo[0]; cx <= chi[0]; cx++) {
        int wx = cx, sx = 0;
        if (periodic_[0]) {
          sx = (cx >= 0) ? cx / ncell_[0] : -((-cx - 1) / ncell_[0]) - 1;
          wx = cx - sx * ncell_[0];
        }
        const double off[3] = {sx * len_[0], sy * len_[1], sz * len_[2]};
        const int cell = (wz * ncell_[1] + wy) * ncell_[0] + wx;
        for (int j = head_[cell]; j >= 0; j = next_[j]) {
          const double *xj = x_ + 3 * j;
          const double dx = xj[0] + off[0] - p[0];
          const double dy = xj[1] + off[1] - p[1];
          const double dz = xj[2] + off[2] - p[2];
          if (dx * dx + dy * dy + dz * dz < r2) f(j, off);
        }
      }
    }
  }
}

}    // namespace HardSphere

#endif
