// Van Hove, r*, mobile particles and strings against closed forms and hand-built patterns.

#include "hs_strings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace HardSphere;

// A mixture of two 2d Gaussian populations: the measured P(r) crosses the Gaussian of the same
// <dr^2> last where the mixture density does, computed here by bisection on the closed form.
TEST(VanHove, MixtureLastCrossing)
{
  const int n = 400000;
  const double f = 0.2, D1 = 6.0, D2 = 1.0;    // <dr^2> of each population
  std::mt19937_64 rng(4);
  std::vector<double> dr(2 * n);
  for (int i = 0; i < n; i++) {
    const double s = std::sqrt((i < f * n ? D1 : D2) / 2.0);
    std::normal_distribution<double> g(0.0, s);
    dr[2 * i] = g(rng);
    dr[2 * i + 1] = g(rng);
  }
  const VanHove v = van_hove(dr.data(), n, 2, 200);
  const double m = f * D1 + (1 - f) * D2;
  EXPECT_NEAR(v.msd, m, 0.01 * m);
  auto P = [](double r, double d) {
    return 2.0 * r / d * std::exp(-r * r / d);
  };
  auto diff = [&](double r) {
    return f * P(r, D1) + (1 - f) * P(r, D2) - P(r, m);
  };
  // the last sign change of diff: scan from far out inwards, then bisect
  double hi = 4.0 * std::sqrt(m), lo = hi;
  while (diff(lo) > 0.0 == diff(hi) > 0.0 && lo > 1e-3) lo -= 1e-3;
  for (int it = 0; it < 100; it++) {
    const double c = 0.5 * (lo + hi);
    ((diff(c) > 0.0) == (diff(hi) > 0.0) ? hi : lo) = c;
  }
  const double rstar = 0.5 * (lo + hi);
  EXPECT_NEAR(v.rstar, rstar, 0.03 * rstar);
  // a single Gaussian population crosses nowhere far out: r* stays where noise puts it,
  // below the tail
  std::vector<double> g1(2 * 20000);
  std::normal_distribution<double> g(0.0, 1.0);
  for (double &c : g1) c = g(rng);
  const VanHove v1 = van_hove(g1.data(), 20000, 2, 20);
  EXPECT_NEAR(v1.msd, 2.0, 0.05);
  for (size_t b = 0; b < v1.r.size(); b++) EXPECT_NEAR(v1.measured[b], v1.gaussian[b], 0.03);
}

TEST(Mobile, ThresholdAndTopFraction)
{
  const double dr[10] = {0.1, 0, 2.0, 0, 0.5, 0, 3.0, 0, 1.0, 0};
  auto m = mobile_particles(dr, 5, 2, 0.9);
  EXPECT_EQ(std::vector<char>(m.begin(), m.end()), (std::vector<char>{0, 1, 0, 1, 1}));
  m = mobile_particles(dr, 5, 2, 0.0, 0.4);
  EXPECT_EQ(std::vector<char>(m.begin(), m.end()), (std::vector<char>{0, 1, 0, 1, 0}));
}

// Hand-built patterns: a chain where each particle moves into its neighbour's old place, a
// ring, isolated movers, and immobile particles in between.
TEST(Strings, ChainsRingsAndSingles)
{
  std::vector<double> x0, x1;
  std::vector<char> mob;
  auto add = [&](double ax, double ay, double bx, double by, bool m) {
    x0.insert(x0.end(), {ax, ay});
    x1.insert(x1.end(), {bx, by});
    mob.push_back(m);
  };
  // chain of 4 along x at y = 0: particle k moves to k+1's old place (the last moves on)
  for (int k = 0; k < 4; k++) add(k, 0.0, k + 1.0, 0.05, true);
  // ring of 3 at y = 10: each moves into the next one's old place
  const double R = 1.0;
  for (int k = 0; k < 3; k++) {
    const double a = 2 * M_PI * k / 3, b = 2 * M_PI * (k + 1) / 3;
    add(20 + R * std::cos(a), 10 + R * std::sin(a), 20 + R * std::cos(b), 10 + R * std::sin(b),
        true);
  }
  // two isolated movers and one immobile particle at the chain's end
  add(50, 50, 50.3, 50, true);
  add(-30, 5, -29, 5, true);
  add(4.0, 0.0, 4.0, 0.0, false);
  const Strings s = strings(x0.data(), x1.data(), mob.data(), 10, 2, 0.6);
  EXPECT_EQ(s.nmobile, 9);
  EXPECT_EQ(s.nstrings, 4);
  EXPECT_EQ(s.nstrings_multi, 2);
  EXPECT_EQ(s.length[s.id[0]], 4);
  EXPECT_EQ(s.id[0], s.id[3]);
  EXPECT_EQ(s.length[s.id[4]], 3);
  EXPECT_EQ(s.id[4], s.id[6]);
  EXPECT_EQ(s.length[s.id[7]], 1);
  EXPECT_EQ(s.id[9], -1);
  EXPECT_NE(s.id[7], s.id[8]);
  EXPECT_DOUBLE_EQ(s.mean_number, 9.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.mean_weight, (16.0 + 9.0 + 1.0 + 1.0) / 9.0);
  EXPECT_DOUBLE_EQ(s.mean_number_multi, 7.0 / 2.0);
  EXPECT_DOUBLE_EQ(s.mean_weight_multi, (16.0 + 9.0) / 7.0);
  EXPECT_EQ(s.histogram[1], 2);
  EXPECT_EQ(s.histogram[4], 1);
}

TEST(Strings, PeriodicBoundaryAndThreeDimensions)
{
  // a chain crossing the periodic boundary of a box [0, 10) in unwrapped coordinates: particle
  // 1 moves from 9.7 to 10.55, the image of particle 2's old place 0.6
  const double lo[3] = {0, 0, 0}, hi[3] = {10, 10, 10};
  const bool per[3] = {true, false, false};
  const double x0[9] = {8.8, 1, 1, 9.7, 1, 1, 0.6, 1, 1};
  const double x1[9] = {9.65, 1, 1, 10.55, 1, 1, 1.5, 1, 1};
  const char mob[3] = {1, 1, 1};
  const Strings s = strings(x0, x1, mob, 3, 3, 0.6, lo, hi, per);
  EXPECT_EQ(s.nstrings, 1);
  EXPECT_EQ(s.length[0], 3);
  // without periodicity the chain breaks at the boundary
  const Strings t = strings(x0, x1, mob, 3, 3, 0.6);
  EXPECT_EQ(t.nstrings, 2);
}
