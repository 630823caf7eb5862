// psi6 against exact lattices, an independent brute-force calculation and reference values.

#include "hs_psi6.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

using namespace HardSphere;

namespace {

// triangular lattice of spacing a, m x m2 points (m2 even), commensurate with a periodic box
std::vector<double> triangular(int m, int m2, double a, double *L)
{
  std::vector<double> xy;
  const double h = a * std::sqrt(3.0) / 2.0;
  for (int j = 0; j < m2; j++)
    for (int i = 0; i < m; i++) {
      xy.push_back((i + 0.5 * (j % 2)) * a);
      xy.push_back(j * h);
    }
  L[0] = m * a;
  L[1] = m2 * h;
  return xy;
}

Psi6Options periodic_box(const double *L)
{
  Psi6Options o;
  o.lo[0] = o.lo[1] = 0.0;
  o.hi[0] = L[0];
  o.hi[1] = L[1];
  o.periodic[0] = o.periodic[1] = true;
  return o;
}

// independent: full sort of minimum-image distances, k nearest, psi6 magnitude
std::vector<double> brute_psi6(const std::vector<double> &xy, const double *L, int k)
{
  const int n = static_cast<int>(xy.size() / 2);
  std::vector<double> mag(n);
  for (int i = 0; i < n; i++) {
    std::vector<std::pair<double, int>> d;
    for (int j = 0; j < n; j++) {
      if (j == i) continue;
      double dx = xy[2 * j] - xy[2 * i], dy = xy[2 * j + 1] - xy[2 * i + 1];
      dx -= L[0] * std::round(dx / L[0]);
      dy -= L[1] * std::round(dy / L[1]);
      d.push_back({dx * dx + dy * dy, j});
    }
    std::sort(d.begin(), d.end());
    std::complex<double> s = 0.0;
    for (int m = 0; m < k; m++) {
      const int j = d[m].second;
      double dx = xy[2 * j] - xy[2 * i], dy = xy[2 * j + 1] - xy[2 * i + 1];
      dx -= L[0] * std::round(dx / L[0]);
      dy -= L[1] * std::round(dy / L[1]);
      s += std::polar(1.0, 6.0 * std::atan2(dy, dx));
    }
    mag[i] = std::abs(s) / k;
  }
  return mag;
}

std::vector<double> jitter(std::vector<double> xy, double sigma, const double *L, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  for (size_t i = 0; i < xy.size(); i++) {
    double &c = xy[i];
    c += g(rng);
    const double len = L[i % 2];
    c -= len * std::floor(c / len);
  }
  return xy;
}

}    // namespace

TEST(Psi6, PerfectTriangularLatticeIsOne)
{
  double L[2];
  auto xy = triangular(20, 20, 1.0, L);
  const Psi6Options o = periodic_box(L);
  const auto r = psi6(xy.data(), nullptr, 400, o);
  for (int i = 0; i < 400; i++) {
    EXPECT_NEAR(r.mag[i], 1.0, 1e-12);
    EXPECT_EQ(r.nneigh[i], 6);
  }
  EXPECT_NEAR(r.mean_mag, 1.0, 1e-12);
  EXPECT_EQ(r.ngb, 0);
  // the same with a cutoff between the first and second shells
  Psi6Options oc = o;
  oc.cutoff = 1.2;
  const auto rc = psi6(xy.data(), nullptr, 400, oc);
  for (int i = 0; i < 400; i++) EXPECT_NEAR(rc.mag[i], 1.0, 1e-12);
}

TEST(Psi6, SquareLatticeIsNearlyZero)
{
  std::vector<double> xy;
  for (int j = 0; j < 20; j++)
    for (int i = 0; i < 20; i++) xy.insert(xy.end(), {i + 0.0, j + 0.0});
  const double L[2] = {20.0, 20.0};
  Psi6Options o = periodic_box(L);
  // the 4 nearest cancel exactly; of the 6 nearest, 2 of the 4 tied diagonals add at most 1/3
  o.k = 4;
  auto r = psi6(xy.data(), nullptr, 400, o);
  for (int i = 0; i < 400; i++) EXPECT_NEAR(r.mag[i], 0.0, 1e-12);
  o.k = 6;
  r = psi6(xy.data(), nullptr, 400, o);
  for (int i = 0; i < 400; i++) EXPECT_LE(r.mag[i], 1.0 / 3.0 + 1e-12);
  EXPECT_EQ(r.ngb, 400);
}

TEST(Psi6, JitteredLatticeMatchesBruteForceAndReferences)
{
  double L[2];
  const auto base = triangular(60, 60, 1.0, L);
  const Psi6Options o = periodic_box(L);
  // reference means (nearest 6, periodic): sigma/a 0.05 -> 0.919, 0.10 -> 0.713, 0.20 -> 0.410
  const double sig[3] = {0.05, 0.10, 0.20}, ref[3] = {0.919, 0.713, 0.410};
  for (int s = 0; s < 3; s++) {
    const auto xy = jitter(base, sig[s], L, 11 + s);
    const int n = static_cast<int>(xy.size() / 2);
    const auto r = psi6(xy.data(), nullptr, n, o);
    // (reference values from one realisation each: agreement to about 0.01; the exact check is
    // the brute-force comparison below)
    EXPECT_NEAR(r.mean_mag, ref[s], 0.015) << "sigma " << sig[s];
    if (s == 1) {
      // per particle, against the independent calculation on a 600-point subset
      const auto small = jitter(triangular(20, 30, 1.0, L), sig[s], L, 99);
      const Psi6Options os = periodic_box(L);
      const auto rs = psi6(small.data(), nullptr, 600, os);
      const auto bf = brute_psi6(small, L, 6);
      for (int i = 0; i < 600; i++) EXPECT_NEAR(rs.mag[i], bf[i], 1e-12) << i;
      triangular(60, 60, 1.0, L);    // restore L
    }
  }
}

TEST(Psi6, PoissonPointsAndOpenBoundaries)
{
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 60.0);
  std::vector<double> xy(2 * 3600);
  for (double &c : xy) c = u(rng);
  const double L[2] = {60.0, 60.0};
  Psi6Options o = periodic_box(L);
  const auto r = psi6(xy.data(), nullptr, 3600, o);
  EXPECT_NEAR(r.mean_mag, 0.365, 0.01);
  // open boundaries: the interior agrees with the periodic result
  Psi6Options open = o;
  open.periodic[0] = open.periodic[1] = false;
  const auto ro = psi6(xy.data(), nullptr, 3600, open);
  int same = 0, interior = 0;
  for (int i = 0; i < 3600; i++) {
    if (xy[2 * i] < 10 || xy[2 * i] > 50 || xy[2 * i + 1] < 10 || xy[2 * i + 1] > 50) continue;
    interior++;
    if (std::fabs(ro.mag[i] - r.mag[i]) < 1e-12) same++;
  }
  EXPECT_EQ(same, interior);
}

TEST(Psi6, GrainBoundaryBookkeepingBidisperse)
{
  // left half a perfect lattice of large particles, right half jittered strongly, with small
  // particles (radius 2/3) on every fifth site
  double L[2];
  auto xy = triangular(40, 40, 1.0, L);
  const int n = 1600;
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g(0.0, 0.25);
  std::vector<double> rad(n, 0.5);
  for (int i = 0; i < n; i++) {
    if (xy[2 * i] > 20.0) {
      xy[2 * i] += g(rng);
      xy[2 * i + 1] += g(rng);
      for (int d = 0; d < 2; d++) xy[2 * i + d] -= L[d] * std::floor(xy[2 * i + d] / L[d]);
    }
    if (i % 5 == 0) rad[i] = 1.0 / 3.0;
  }
  const Psi6Options o = periodic_box(L);
  const auto r = psi6(xy.data(), rad.data(), n, o);
  double a_all = 0, a_gb = 0;
  int ns = 0, nsg = 0, ngb = 0;
  for (int i = 0; i < n; i++) {
    const bool gb = r.mag[i] < 0.7;
    a_all += rad[i] * rad[i];
    if (gb) {
      a_gb += rad[i] * rad[i];
      ngb++;
    }
    if (i % 5 == 0) {
      ns++;
      nsg += gb;
    }
  }
  EXPECT_EQ(r.ngb, ngb);
  EXPECT_NEAR(r.gb_area_fraction, a_gb / a_all, 1e-12);
  EXPECT_NEAR(r.gb_small_fraction, static_cast<double>(nsg) / ns, 1e-12);
  // the ordered half is (nearly) free of grain boundary, the disordered half mostly in it
  EXPECT_GT(r.gb_area_fraction, 0.3);
  EXPECT_LT(r.gb_area_fraction, 0.7);
}

TEST(Psi6, NearestNeighboursAgreeWithBruteForce)
{
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<double> xy(2 * 300);
  for (double &c : xy) c = u(rng);
  const double lo[2] = {0, 0}, hi[2] = {10, 10};
  const bool per[2] = {true, false};
  const auto nn = nearest_neighbours(xy.data(), 300, 8, lo, hi, per);
  for (int i = 0; i < 300; i++) {
    std::vector<std::pair<double, int>> d;
    for (int j = 0; j < 300; j++) {
      if (j == i) continue;
      double dx = xy[2 * j] - xy[2 * i];
      dx -= 10.0 * std::round(dx / 10.0);
      const double dy = xy[2 * j + 1] - xy[2 * i + 1];
      d.push_back({dx * dx + dy * dy, j});
    }
    std::sort(d.begin(), d.end());
    for (int m = 0; m < 8; m++) EXPECT_EQ(nn[8 * i + m], d[m].second) << i << " " << m;
  }
}
