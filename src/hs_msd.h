/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Mean-squared displacement over all time origins, its fourth moment and the non-Gaussian
// parameter (LAMMPS-free).
//
// Tracks: nframes frames of n particles in dim dimensions (frame-major: pos[(f * n + i) * dim
// + a]), unwrapped, equally spaced in time. Every particle is taken relative to its own first
// frame, in double precision, so positions far from the origin lose nothing.
// For each lag m (in frames), over all origins k = 0 .. nframes - 1 - m and all particles:
//   msd(m) = < |r(k+m) - r(k)|^2 >,  m4(m) = < |r(k+m) - r(k)|^4 >,
//   alpha2(m) = d / (d + 2) * m4 / msd^2 - 1   (0 for a Gaussian in d dimensions).
// msd_fft computes every lag with FFTs (FFTW): the autocorrelation method of Calandrini et al.
// (2011) for msd, extended to the fourth moment by expanding |u - v|^4 into correlations of
// |r|^2, r_a, r_a r_b and |r|^2 r_a; the spectra are summed over particles before the inverse
// transforms. Cost: O(n (d^2 + d) N log N); memory O(N) per transform. Lags at which the FFT
// sums would cancel to a relative round-off above 1e-10 (short lags of particles that travel
// far) are summed directly instead, for at most 256 lags. msd_direct sums the given
// lags directly, O(n N) per lag (the reference for tests, and cheap for a few log-spaced lags).

#ifndef HS_MSD_H
#define HS_MSD_H

#include <vector>

namespace HardSphere {

struct MsdResult {
  std::vector<int> lag;                   // in frames
  std::vector<double> msd, m4, alpha2;    // per lag
};

double alpha2_of(double msd, double m4, int dim);

MsdResult msd_direct(const double *pos, int nframes, int n, int dim, const std::vector<int> &lags);
MsdResult msd_fft(const double *pos, int nframes, int n, int dim);

// t*, the lag of the peak of alpha2 over the lags in [lo, hi] (in frames): the index in r of the
// largest alpha2 there when it is an interior maximum (above the values at both ends of the
// range); -1 when alpha2 has none (it falls or rises throughout, or peaks at an end): a caller
// must then say so rather than take an endpoint. NaN values are never a peak.
int alpha2_peak(const MsdResult &r, int lo, int hi);

// log-spaced lags 1 .. nframes - 1 (about per_decade per decade, each at least one apart), with 0
std::vector<int> log_lags(int nframes, int per_decade);

}    // namespace HardSphere

#endif
