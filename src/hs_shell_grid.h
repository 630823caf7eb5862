/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// A cell grid of points that move one at a time (the centres of the neighbour shells of the
// collision engine), with per-dimension periodicity (LAMMPS-free).
//
// Points are stored unwrapped; each is filed in the cell of its wrapped position. A query
// around an unwrapped point p returns every stored point j with the integer image vector k for
// which |c_j + k L - p| < radius, so that neighbour pairs carry exact lattice offsets. Points
// outside the grid in a non-periodic dimension are filed in the edge cells (correct, only
// slower when many are far outside).

#ifndef HS_SHELL_GRID_H
#define HS_SHELL_GRID_H

#include <cmath>
#include <vector>

namespace HardSphere {

class ShellGrid {
 public:
  // An empty grid over [lo, hi] with cells at least 'cell' wide, for point indices 0..n-1.
  void build(const double *lo, const double *hi, const bool *periodic, double cell, int n);
  // File point i at unwrapped position c (moves it when it is already filed).
  void insert(int i, const double *c);
  void remove(int i);
  bool filed(int i) const { return cell_[i] >= 0; }
  const double *length() const { return len_; }

  // Calls f(j, k) for each filed point j and integer image vector k (k[d] = 0 in non-periodic
  // dimensions) with |c_j + k L - p| < radius. The order is deterministic.
  template <class F> void query(const double *p, double radius, F &&f) const;

 private:
  int ncell_[3] = {1, 1, 1};
  double lo_[3] = {0, 0, 0}, len_[3] = {0, 0, 0}, width_[3] = {1, 1, 1};
  bool periodic_[3] = {false, false, false};
  std::vector<int> head_;                 // per cell: first point, -1 if empty
  std::vector<int> next_, prev_, cell_;    // per point: doubly linked lists of the cells
  std::vector<double> cw_;                // per point: wrapped position
  std::vector<int> img_;                  // per point: c = cw + img L

  void wrap(const double *c, double *cw, int *img) const;
  int cell_coord(double p, int d) const
  {
    int c = static_cast<int>(std::floor((p - lo_[d]) / width_[d]));
    if (c < 0) c = 0;
    if (c >= ncell_[d]) c = ncell_[d] - 1;
    return c;
  }
};

inline void ShellGrid::wrap(const double *c, double *cw, int *img) const
{
  for (int d = 0; d < 3; d++) {
    img[d] = 0;
    cw[d] = c[d];
    if (!periodic_[d]) continue;
    const double k = std::floor((c[d] - lo_[d]) / len_[d]);
    if (k != 0.0) {
      img[d] = static_cast<int>(k);
      cw[d] = c[d] - k * len_[d];
      // round-off at the upper edge
      if (cw[d] >= lo_[d] + len_[d]) cw[d] = lo_[d];
      if (cw[d] < lo_[d]) cw[d] = lo_[d];
    }
  }
}

template <class F> void ShellGrid::query(const double *p, double radius, F &&f) const
{
  double pw[3];
  int pimg[3];
  wrap(p, pw, pimg);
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
  const double r2 = radius * radius;
  for (int cz = clo[2]; cz <= chi[2]; cz++) {
    int wz = cz, sz = 0;
    if (periodic_[2]) {
      sz = static_cast<int>(std::floor(static_cast<double>(cz) / ncell_[2]));
      wz = cz - sz * ncell_[2];
    }
    for (int cy = clo[1]; cy <= chi[1]; cy++) {
      int wy = cy, sy = 0;
      if (periodic_[1]) {
        sy = static_cast<int>(std::floor(static_cast<double>(cy) / ncell_[1]));
        wy = cy - sy * ncell_[1];
      }
      const int row = (wz * ncell_[1] + wy) * ncell_[0];
      for (int cx = clo[0]; cx <= chi[0]; cx++) {
        int wx = cx, sx = 0;
        if (periodic_[0]) {
          sx = static_cast<int>(std::floor(static_cast<double>(cx) / ncell_[0]));
          wx = cx - sx * ncell_[0];
        }
        const double off[3] = {sx * len_[0], sy * len_[1], sz * len_[2]};
        for (int j = head_[row + wx]; j >= 0; j = next_[j]) {
          const double *c = &cw_[3 * j];
          const double dx = c[0] + off[0] - pw[0];
          const double dy = c[1] + off[1] - pw[1];
          const double dz = c[2] + off[2] - pw[2];
          if (dx * dx + dy * dy + dz * dz >= r2) continue;
          // c_j + k L = cw_j + off + pimg L  =>  k = s - img_j + pimg
          const int k[3] = {sx - img_[3 * j] + pimg[0], sy - img_[3 * j + 1] + pimg[1],
                            sz - img_[3 * j + 2] + pimg[2]};
          f(j, k);
        }
      }
    }
  }
}

}    // namespace HardSphere

#endif
