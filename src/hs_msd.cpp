/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_msd.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace HardSphere {

static constexpr int MAX_DIRECT = 256;         // lags summed directly at most
static constexpr double DIRECT_TOL = 1e-10;    // relative round-off bound wanted from the FFT

double alpha2_of(double msd, double m4, int dim)
{
  if (msd <= 0.0) return 0.0;
  return static_cast<double>(dim) / (dim + 2.0) * m4 / (msd * msd) - 1.0;
}

std::vector<int> log_lags(int nframes, int per_decade)
{
  std::vector<int> lags = {0};
  if (nframes < 2) return lags;
  const double step = std::pow(10.0, 1.0 / std::max(per_decade, 1));
  double l = 1.0;
  while (true) {
    const int m = static_cast<int>(std::lround(l));
    if (m >= nframes) break;
    if (m > lags.back()) lags.push_back(m);
    l = std::max(l * step, static_cast<double>(lags.back() + 1));
  }
  if (lags.back() != nframes - 1) lags.push_back(nframes - 1);
  return lags;
}

MsdResult msd_direct(const double *pos, int nframes, int n, int dim, const std::vector<int> &lags)
{
  MsdResult r;
  for (int m : lags) {
    if (m < 0 || m >= nframes) continue;
    double s2 = 0.0, s4 = 0.0;
    const long count = static_cast<long>(nframes - m) * n;
    for (int k = 0; k + m < nframes; k++)
      for (int i = 0; i < n; i++) {
        double d2 = 0.0;
        const double *u = &pos[((size_t) (k + m) * n + i) * dim];
        const double *v = &pos[((size_t) k * n + i) * dim];
        for (int a = 0; a < dim; a++) d2 += (u[a] - v[a]) * (u[a] - v[a]);
        s2 += d2;
        s4 += d2 * d2;
      }
    r.lag.push_back(m);
    r.msd.push_back(s2 / count);
    r.m4.push_back(s4 / count);
    r.alpha2.push_back(alpha2_of(r.msd.back(), r.m4.back(), dim));
  }
  return r;
}

namespace {

  // real-to-complex transforms of zero-padded series of length L
  struct Fft {
    int N, L;
    double *in;
    fftw_complex *out;
    fftw_plan fwd, bwd;
    explicit Fft(int n) : N(n), L(1)
    {
      while (L < 2 * N) L <<= 1;
      in = fftw_alloc_real(L);
      out = fftw_alloc_complex(L / 2 + 1);
      fwd = fftw_plan_dft_r2c_1d(L, in, out, FFTW_ESTIMATE);
      bwd = fftw_plan_dft_c2r_1d(L, out, in, FFTW_ESTIMATE);
    }
    ~Fft()
    {
      fftw_destroy_plan(fwd);
      fftw_destroy_plan(bwd);
      fftw_free(in);
      fftw_free(out);
    }
    // spectrum of the series s (length N), zero-padded
    void forward(const std::vector<double> &s, std::vector<std::complex<double>> &spec)
    {
      std::fill(in, in + L, 0.0);
      std::copy(s.begin(), s.end(), in);
      fftw_execute(fwd);
      spec.resize(L / 2 + 1);
      for (int q = 0; q <= L / 2; q++) spec[q] = {out[q][0], out[q][1]};
    }
    // C(m) = sum_k f(k) g(k + m) for m = 0 .. N-1, from the accumulated conj(F) G spectrum
    void inverse(const std::vector<std::complex<double>> &spec, std::vector<double> &c)
    {
      for (int q = 0; q <= L / 2; q++) {
        out[q][0] = spec[q].real();
        out[q][1] = spec[q].imag();
      }
      fftw_execute(bwd);
      c.resize(N);
      for (int m = 0; m < N; m++) c[m] = in[m] / L;
    }
  };

}    // namespace

MsdResult msd_fft(const double *pos, int nframes, int n, int dim)
{
  MsdResult r;
  const int N = nframes;
  if (N < 1 || n < 1) return r;
  Fft fft(N);
  const int H = fft.L / 2 + 1;
  // accumulated spectra (over particles) of the correlations needed
  std::vector<std::complex<double>> A_xx(H), A_qq(H), A_pp(H), A_xw(H), A_wx(H);
  // the S1-type sums, by lag
  std::vector<double> s1_2(N, 0.0), s1_4(N, 0.0);
  std::vector<double> q(N), x(N), w(N), p(N);
  std::vector<std::vector<double>> xa(dim, std::vector<double>(N));
  std::vector<std::complex<double>> X, Q, W, P;
  std::vector<std::vector<std::complex<double>>> Xa(dim);
  for (int i = 0; i < n; i++) {
    // relative to the first frame, then centred on the track's mean: displacements do not
    // change, and the FFT sums cancel least
    for (int a = 0; a < dim; a++) {
      double mean = 0.0;
      for (int k = 0; k < N; k++) {
        xa[a][k] = pos[((size_t) k * n + i) * dim + a] - pos[(size_t) i * dim + a];
        mean += xa[a][k];
      }
      mean /= N;
      for (int k = 0; k < N; k++) xa[a][k] -= mean;
    }
    for (int k = 0; k < N; k++) {
      double qq = 0.0;
      for (int a = 0; a < dim; a++) qq += xa[a][k] * xa[a][k];
      q[k] = qq;
    }
    // S1 terms: sum over origins of |r(k)|^2 + |r(k+m)|^2 and of |r|^4 likewise, by recursion
    {
      double t2 = 0.0, t4 = 0.0;
      for (int k = 0; k < N; k++) {
        t2 += 2.0 * q[k];
        t4 += 2.0 * q[k] * q[k];
      }
      // m = 0: sum_k (q_k + q_k) over N origins
      for (int m = 0; m < N; m++) {
        if (m > 0) {
          t2 -= q[m - 1] + q[N - m];
          t4 -= q[m - 1] * q[m - 1] + q[N - m] * q[N - m];
        }
        s1_2[m] += t2;
        s1_4[m] += t4;
      }
    }
    fft.forward(q, Q);
    for (int h = 0; h < H; h++) A_qq[h] += std::conj(Q[h]) * Q[h];
    for (int a = 0; a < dim; a++) {
      fft.forward(xa[a], Xa[a]);
      for (int h = 0; h < H; h++) A_xx[h] += std::conj(Xa[a][h]) * Xa[a][h];
      for (int k = 0; k < N; k++) w[k] = q[k] * xa[a][k];
      fft.forward(w, W);
      for (int h = 0; h < H; h++) {
        A_xw[h] += std::conj(Xa[a][h]) * W[h];    // sum_k x(k) w(k+m)
        A_wx[h] += std::conj(W[h]) * Xa[a][h];    // sum_k w(k) x(k+m)
      }
    }
    for (int a = 0; a < dim; a++)
      for (int b = a; b < dim; b++) {
        for (int k = 0; k < N; k++) p[k] = xa[a][k] * xa[b][k];
        fft.forward(p, P);
        const double wt = (a == b) ? 1.0 : 2.0;
        for (int h = 0; h < H; h++) A_pp[h] += wt * std::conj(P[h]) * P[h];
      }
  }
  std::vector<double> Cxx, Cqq, Cpp, Cxw, Cwx;
  fft.inverse(A_xx, Cxx);
  fft.inverse(A_qq, Cqq);
  fft.inverse(A_pp, Cpp);
  fft.inverse(A_xw, Cxw);
  fft.inverse(A_wx, Cwx);
  // Lags where the FFT sums cancel badly (short lags of particles that travel far: terms of
  // order |r|^4 for a fourth moment much smaller) are summed directly instead, up to a limit.
  const double eps = std::numeric_limits<double>::epsilon();
  int ndirect = 0;
  for (int m = 0; m < N; m++) {
    const double count = static_cast<double>(N - m) * n;
    // |u - v|^2 = |u|^2 + |v|^2 - 2 u.v
    const double s2 = (s1_2[m] - 2.0 * Cxx[m]) / count;
    // |u - v|^4 = |u|^4 + |v|^4 + 4 (u.v)^2 + 2 |u|^2 |v|^2 - 4 |u|^2 (u.v) - 4 |v|^2 (u.v)
    // with u = r(k+m), v = r(k): |u|^2 (u.v) = sum_a w_a(k+m) x_a(k) -> Cxw
    const double s4 = (s1_4[m] + 4.0 * Cpp[m] + 2.0 * Cqq[m] - 4.0 * Cxw[m] - 4.0 * Cwx[m]) / count;
    const double size4 = (s1_4[m] + 4.0 * std::fabs(Cpp[m]) + 2.0 * std::fabs(Cqq[m]) +
                          4.0 * std::fabs(Cxw[m]) + 4.0 * std::fabs(Cwx[m])) /
        count;
    const double size2 = (s1_2[m] + 2.0 * std::fabs(Cxx[m])) / count;
    if (m > 0 && ndirect < MAX_DIRECT &&
        (8.0 * eps * size4 > DIRECT_TOL * std::fabs(s4) ||
         8.0 * eps * size2 > DIRECT_TOL * std::fabs(s2))) {
      const MsdResult d = msd_direct(pos, nframes, n, dim, {m});
      r.lag.push_back(m);
      r.msd.push_back(d.msd[0]);
      r.m4.push_back(d.m4[0]);
      r.alpha2.push_back(d.alpha2[0]);
      ndirect++;
      continue;
    }
    r.lag.push_back(m);
    r.msd.push_back(m == 0 ? 0.0 : s2);
    r.m4.push_back(m == 0 ? 0.0 : s4);
    r.alpha2.push_back(m == 0 ? 0.0 : alpha2_of(s2, s4, dim));
  }
  return r;
}

int alpha2_peak(const MsdResult &r, int lo, int hi)
{
  int first = -1, last = -1, best = -1;
  for (size_t q = 0; q < r.lag.size(); q++) {
    if (r.lag[q] < lo || r.lag[q] > hi || !(r.alpha2[q] == r.alpha2[q])) continue;
    if (first < 0) first = static_cast<int>(q);
    last = static_cast<int>(q);
    if (best < 0 || r.alpha2[q] > r.alpha2[best]) best = static_cast<int>(q);
  }
  if (best < 0 || best == first || best == last) return -1;
  if (!(r.alpha2[best] > r.alpha2[first] && r.alpha2[best] > r.alpha2[last])) return -1;
  return best;
}

}    // namespace HardSphere
