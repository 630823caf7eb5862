/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Mobile particles and Donati strings (LAMMPS-free).
//
// Self van Hove function: the distribution P(r) of displacement lengths over a lag t*, as a
// histogram, against the Gaussian with the same <dr^2> in d dimensions,
//   2d: P(r) = (2 r / <dr^2>) exp(-r^2 / <dr^2>),
//   3d: P(r) = 4 pi r^2 (d / (2 pi <dr^2>))^(3/2) exp(-3 r^2 / (2 <dr^2>));
// r* is the last crossing of the measured and the Gaussian P(r) (seed paper, sec. 5.4), among
// bins holding at least 10 samples and at least 10 expected from the Gaussian.
//
// Strings (Donati et al. 1998, PRL 80, 2338): among mobile particles (displacement over t*
// above r*, or the top fraction), i and j are bonded when
//   min(|r_i(t + t*) - r_j(t)|, |r_j(t + t*) - r_i(t)|) < delta (default 0.6 large diameters);
// strings are the connected components (union-find), found with a cell search. Reported: the
// number of strings, the number-averaged and weight-averaged (sum n^2 P(n) / sum n P(n))
// lengths, each with and without single particles (the Berardi 2010 analysis kept singles as
// strings of length 1), the length distribution and a string id per particle (-1 if not mobile).

#ifndef HS_STRINGS_H
#define HS_STRINGS_H

#include <vector>

namespace HardSphere {

struct VanHove {
  std::vector<double> r, measured, gaussian;    // bin centres and the two densities P(r)
  double msd = 0.0;
  double rstar = 0.0;    // last crossing (0 if none)
};

// displacements dr (n vectors of dim components); nbins bins up to rmax (0: 4 sqrt(<dr^2>) or
// the largest displacement, whichever is larger)
VanHove van_hove(const double *dr, int n, int dim, int nbins, double rmax = 0.0);

struct Strings {
  std::vector<int> id;        // per particle: string index, -1 if not mobile
  std::vector<int> length;    // per string
  int nmobile = 0;
  int nstrings = 0, nstrings_multi = 0;           // all strings / strings of length >= 2
  double mean_number = 0.0, mean_weight = 0.0;    // with single particles
  double mean_number_multi = 0.0, mean_weight_multi = 0.0;    // without
  std::vector<int> histogram;    // histogram[L] = number of strings of length L
};

// x0, x1: positions at t and t + t* (n by dim, unwrapped); mobile: per particle flag; box for
// minimum images in periodic dimensions (periodic may be null)
Strings strings(const double *x0, const double *x1, const char *mobile, int n, int dim,
                double delta, const double *lo = nullptr, const double *hi = nullptr,
                const bool *periodic = nullptr);

// mobility flags: displacement above rstar, or (rstar <= 0) the top fraction of displacements
std::vector<char> mobile_particles(const double *dr, int n, int dim, double rstar,
                                   double fraction = 0.0);

}    // namespace HardSphere

#endif
