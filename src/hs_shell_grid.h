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
// slower); when a cell overflows a block of 32 while points lie outside or the grid is coarser
// than needed in a non-periodic dimension (spheres gathered in a corner of a large box: a
// collapsing cloud), the grid is laid anew over the points. A query tests each cell's points
// first in single precision, four at once (relative to the cell's corner, with a margin for
// round-off that keeps every point within the radius), then the few that pass exactly, in
// double precision: the hits are those of an exact search, in a deterministic order.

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
  int regrids() const { return regrids_; }    // times the grid was laid anew over its points
  double memory_bytes() const
  {
    return static_cast<double>(groups_.capacity() * sizeof(Group) + pt_.capacity() * sizeof(Point) +
                               (cnt_.capacity() + cell_.capacity() + slot_.capacity()) *
                                   sizeof(int));
  }

  // Calls f(j, k, d2) for each filed point j and integer image vector k (k[d] = 0 in
  // non-periodic dimensions) with d2 = |c_j + k L - p|^2 < radius^2. The order is
  // deterministic. Not reentrant (f must not query the same grid).
  template <class F> void query(const double *p, double radius, F &&f) const;

 private:
  int ncell_[3] = {1, 1, 1};
  double lo_[3] = {0, 0, 0}, len_[3] = {0, 0, 0}, width_[3] = {1, 1, 1};
  bool periodic_[3] = {false, false, false};
  // Per cell a block of cap_ slots in groups of four (one cache line each), cnt_ of them used;
  // a slot holds a point's index and its wrapped position relative to the cell's lower corner
  // in single precision: a query's first, conservative test (four slots at once). The exact
  // test of the few that pass uses the point's wrapped position in double precision (pt_).
  typedef float v4f __attribute__((vector_size(16)));
  typedef int v4i __attribute__((vector_size(16)));
  struct alignas(64) Group {
    v4f x, y, z;
    v4i j;
  };
  // an empty slot: a point so far away that no query finds it (its squared distance stays
  // finite), so that the first group of every cell is scanned without a branch
  static constexpr float EMPTY = 1e18f;
  int cap_ = 8;              // slots per cell (a multiple of 4)
  double cell_min_ = 0.0;    // the smallest cell width asked for
  double reach3_ = 0.0;      // queries up to this radius need only a cell and its neighbours
  int regrids_ = 0;
  std::vector<Group> groups_;
  std::vector<int> cnt_;
  std::vector<int> cell_, slot_;    // per point: its cell (-1: not filed) and slot there
  // per point its wrapped position cw and image img (c = cw + img L), together for a hit
  struct Point {
    double cw[3];
    int img[3];
  };
  std::vector<Point> pt_;

  void set_slot(int cell, int k, int i, const double *cw);
  void clear_slot(int cell, int k);
  void blocks(long total, int cap);    // every block empty, cap slots each
  double corner(int c, int d) const { return lo_[d] + c * width_[d]; }

  // hits of the last query (first the candidates of the single-precision test): point and
  // the image shift of its cell
  struct Hit {
    double d2;
    int j;
    int s[3];
  };
  mutable std::vector<Hit> hits_;
  // groups of the last query with slots that passed the single-precision test: the group, its
  // slots that did (bit l: slot l), and the x and y, z indices of its cell in the query's range
  struct GroupHit {
    int g, bits, x, yz;
  };
  mutable std::vector<GroupHit> ghits_;
  mutable std::vector<int> wbig_[3], sbig_[3];    // cell ranges of very long queries
  mutable std::vector<float> obig_[3];
  // fills hits_ for a query (returns their number) and the image of p
  int collect(const double *p, double radius, int *pimg) const;

  void wrap(const double *c, double *cw, int *img) const;
  long layout(int n);
  bool misfit(const double *cw) const;
  void regrid(const double *c);
  int cell_of(const double *cw) const
  {
    return (cell_coord(cw[2], 2) * ncell_[1] + cell_coord(cw[1], 1)) * ncell_[0] +
        cell_coord(cw[0], 0);
  }
  int cell_coord(double p, int d) const
  {
    // truncation is the floor for u >= 0; below (and NaN) the edge cell
    const double u = (p - lo_[d]) / width_[d];
    if (!(u >= 0.0)) return 0;
    if (u >= ncell_[d]) return ncell_[d] - 1;
    return static_cast<int>(u);
  }
};

inline void ShellGrid::wrap(const double *c, double *cw, int *img) const
{
  for (int d = 0; d < 3; d++) {
    img[d] = 0;
    cw[d] = c[d];
    if (!periodic_[d]) continue;
    const double u = (c[d] - lo_[d]) / len_[d];
    if (u >= 0.0 && u < 1.0) continue;    // inside the box (the common case)
    const double k = std::floor(u);       // not 0 here
    img[d] = static_cast<int>(k);
    cw[d] = c[d] - k * len_[d];
    // round-off at the upper edge
    if (cw[d] >= lo_[d] + len_[d]) cw[d] = lo_[d];
    if (cw[d] < lo_[d]) cw[d] = lo_[d];
  }
}

template <class F> void ShellGrid::query(const double *p, double radius, F &&f) const
{
  int pimg[3];
  const int nh = collect(p, radius, pimg);
  for (int h = 0; h < nh; h++) {
    // c_j + k L = cw_j + s L + pimg L  =>  k = s - img_j + pimg
    const Hit &e = hits_[h];
    const int *ij = pt_[e.j].img;
    const int k[3] = {e.s[0] - ij[0] + pimg[0], e.s[1] - ij[1] + pimg[1], e.s[2] - ij[2] + pimg[2]};
    f(e.j, k, e.d2);
  }
}

}    // namespace HardSphere

#endif
