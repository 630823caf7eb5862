/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Bond-orientational order psi6 in a plane (LAMMPS-free).
//
// psi6_i = (1/N_i) sum_j exp(6 i theta_ij), the sum over the k nearest neighbours j of i in the
// plane (default k = 6, as in Berardi et al. 2010 and the seed paper, eq. 1), or over all
// neighbours within a cutoff; theta_ij is the angle of the in-plane bond i->j. Neighbours are
// found on a cell grid of their own (independent of any force cutoff), with periodic images
// where the plane is periodic; ties at equal distance are broken by the lower index.
//
// Grain boundaries (seed, sec. 5.1): particles with |psi6| below a threshold (default 0.7). The
// grain-boundary coverage is the projected area (pi R^2) of those particles divided by the
// projected area of all particles; the small-particle fraction is the share of small particles
// (radius below 0.9 of the largest) that are in grain boundaries.

#ifndef HS_PSI6_H
#define HS_PSI6_H

#include <vector>

namespace HardSphere {

struct Psi6Options {
  int k = 6;              // neighbours per particle (when cutoff == 0)
  double cutoff = 0.0;    // > 0: all neighbours within this in-plane distance instead
  double lo[2] = {0, 0}, hi[2] = {1, 1};    // extent of the plane (the box for periodic axes)
  bool periodic[2] = {false, false};
  double threshold = 0.7;    // grain boundary: |psi6| < threshold
};

struct Psi6Result {
  std::vector<double> re, im, mag;    // per particle
  std::vector<int> nneigh;            // neighbours used per particle
  double mean_mag = 0.0;              // mean |psi6|
  double gb_area_fraction = 0.0;      // projected area of grain-boundary particles / all
  double gb_small_fraction = 0.0;     // small particles in grain boundaries / small particles
  int ngb = 0;                        // particles in grain boundaries
};

// xy: 2 n in-plane coordinates (already projected); radius: n (may be null: all equal).
Psi6Result psi6(const double *xy, const double *radius, int n, const Psi6Options &opt);

// The k nearest neighbours of every point in the plane (the same search psi6 uses), for tests
// and other analyses: neighbours of i are out[i * k .. i * k + k - 1] (fewer, -1 padded, when
// there are fewer than k other points).
std::vector<int> nearest_neighbours(const double *xy, int n, int k, const double *lo,
                                    const double *hi, const bool *periodic);

}    // namespace HardSphere

#endif
