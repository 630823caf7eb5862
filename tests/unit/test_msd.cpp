// MSD over all origins, fourth moment and alpha2 against closed forms and direct sums.

#include "hs_msd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace HardSphere;

namespace {

// random walks with Gaussian steps of variance D per coordinate per frame (population mix)
std::vector<double> walks(int nframes, int n, int dim, unsigned seed, double D1, double D2 = -1,
                          double f = 1.0, double origin = 0.0)
{
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> pos(static_cast<size_t>(nframes) * n * dim);
  for (int i = 0; i < n; i++) {
    const double D = (i < f * n || D2 < 0) ? D1 : D2;
    const double s = std::sqrt(D);
    for (int a = 0; a < dim; a++) {
      double x = origin + 10.0 * i;
      for (int k = 0; k < nframes; k++) {
        pos[((size_t) k * n + i) * dim + a] = x;
        x += s * g(rng);
      }
    }
  }
  return pos;
}

}    // namespace

TEST(Msd, BallisticTracksGiveV2Tau2AndAlpha2)
{
  const int N = 50, n = 7, dim = 3;
  std::vector<double> pos(N * n * dim);
  std::vector<double> v2(n);
  double mv2 = 0.0, mv4 = 0.0;
  for (int i = 0; i < n; i++) {
    const double v[3] = {0.3 * i, -0.1 * i + 0.2, 0.05};
    v2[i] = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    mv2 += v2[i] / n;
    mv4 += v2[i] * v2[i] / n;
    for (int k = 0; k < N; k++)
      for (int a = 0; a < dim; a++) pos[(k * n + i) * dim + a] = 1e6 + v[a] * k;
  }
  const auto r = msd_fft(pos.data(), N, n, dim);
  for (int m = 1; m < N; m++) {
    EXPECT_NEAR(r.msd[m], mv2 * m * m, 1e-9 * mv2 * m * m) << m;
    EXPECT_NEAR(r.m4[m], mv4 * std::pow(m, 4), 1e-9 * mv4 * std::pow(m, 4)) << m;
    EXPECT_NEAR(r.alpha2[m], 0.6 * mv4 / (mv2 * mv2) - 1.0, 1e-9) << m;
  }
}

TEST(Msd, FftAgreesWithDirectSumFarFromOrigin)
{
  for (int dim : {2, 3}) {
    const int N = 300, n = 20;
    const auto pos = walks(N, n, dim, 5 + dim, 0.7, 3.0, 0.4, 1e7);
    const auto f = msd_fft(pos.data(), N, n, dim);
    std::vector<int> lags;
    for (int m = 0; m < N; m += 7) lags.push_back(m);
    lags.push_back(N - 1);
    const auto d = msd_direct(pos.data(), N, n, dim, lags);
    for (size_t q = 0; q < lags.size(); q++) {
      const int m = lags[q];
      EXPECT_NEAR(f.msd[m], d.msd[q], 1e-10 * (1.0 + d.msd[q])) << "dim " << dim << " lag " << m;
      EXPECT_NEAR(f.m4[m], d.m4[q], 1e-10 * (1.0 + d.m4[q])) << "dim " << dim << " lag " << m;
      EXPECT_NEAR(f.alpha2[m], d.alpha2[q], 1e-9) << "dim " << dim << " lag " << m;
    }
  }
}

TEST(Msd, RandomWalksDiffuseAndAreGaussian)
{
  for (int dim : {2, 3}) {
    const int N = 400, n = 400;
    const double D = 0.5;    // variance per coordinate per frame: msd = dim * D * m
    const auto pos = walks(N, n, dim, 17 + dim, D);
    const auto r = msd_fft(pos.data(), N, n, dim);
    for (int m : {1, 10, 50}) {
      EXPECT_NEAR(r.msd[m] / (dim * D * m), 1.0, 0.03) << "dim " << dim << " lag " << m;
      // the 2d prefactor d/(d+2) = 1/2 makes alpha2 vanish for Gaussian steps (3d: 3/5)
      EXPECT_NEAR(r.alpha2[m], 0.0, 0.03) << "dim " << dim << " lag " << m;
    }
  }
}

TEST(Msd, TwoPopulationsGiveTheMixtureAlpha2)
{
  const int N = 300, n = 2000, dim = 2;
  const double f = 0.3, D1 = 4.0, D2 = 0.5;
  const auto pos = walks(N, n, dim, 29, D1, D2, f);
  const auto r = msd_fft(pos.data(), N, n, dim);
  const double expect = (f * D1 * D1 + (1 - f) * D2 * D2) / std::pow(f * D1 + (1 - f) * D2, 2) - 1;
  for (int m : {1, 5, 20}) EXPECT_NEAR(r.alpha2[m], expect, 0.05 * expect) << "lag " << m;
  EXPECT_EQ(r.alpha2[0], 0.0);    // defined at zero lag (no NaN)
}

TEST(Msd, LogLagsCoverTheRun)
{
  const auto l = log_lags(5000, 10);
  EXPECT_EQ(l.front(), 0);
  EXPECT_EQ(l.back(), 4999);
  for (size_t q = 1; q < l.size(); q++) EXPECT_GT(l[q], l[q - 1]);
  EXPECT_LT(l.size(), 50u);
}

// t* only at a genuine interior maximum of alpha2: a peak inside the range is found; a
// monotonic alpha2 (falling, rising) or one that peaks at an end of the range has none.
TEST(Msd, Alpha2PeakOnlyWhenInterior)
{
  MsdResult r;
  for (int m = 0; m <= 20; m++) {
    r.lag.push_back(m);
    r.msd.push_back(m);
    r.m4.push_back(m);
    r.alpha2.push_back(std::exp(-0.1 * (m - 7) * (m - 7)));    // peak at lag 7
  }
  EXPECT_EQ(alpha2_peak(r, 1, 20), 7);
  EXPECT_EQ(alpha2_peak(r, 1, 7), -1);     // the peak at the range's end
  EXPECT_EQ(alpha2_peak(r, 8, 20), -1);    // falling throughout
  EXPECT_EQ(alpha2_peak(r, 1, 5), -1);     // rising throughout
  for (auto &a : r.alpha2) a = 1.0;        // flat: no maximum
  EXPECT_EQ(alpha2_peak(r, 1, 20), -1);
  r.alpha2[3] = std::nan("");
  r.alpha2[10] = 2.0;
  EXPECT_EQ(alpha2_peak(r, 1, 20), 10);
  EXPECT_EQ(alpha2_peak(r, 30, 40), -1);    // no lag in range
}
