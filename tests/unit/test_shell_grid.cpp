// The moving-point cell grid of the collision engine against a brute-force search over all
// periodic images (LAMMPS-free).

#include "hs_shell_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>
#include <vector>

using namespace HardSphere;

namespace {

using Hit = std::array<int, 4>;    // point, image vector

// every (j, k) with |c_j + k L - p| < radius, k over a generous range of images
std::set<Hit> brute(const std::vector<double> &c, const double *p, double radius, const double *L,
                    const bool *per)
{
  std::set<Hit> out;
  const int n = static_cast<int>(c.size() / 3);
  for (int j = 0; j < n; j++)
    for (int a = -4; a <= 4; a++)
      for (int b = -4; b <= 4; b++)
        for (int e = -4; e <= 4; e++) {
          const int k[3] = {a, b, e};
          bool ok = true;
          double d2 = 0.0;
          for (int q = 0; q < 3; q++) {
            if (!per[q] && k[q] != 0) ok = false;
            const double d = c[3 * j + q] + k[q] * L[q] - p[q];
            d2 += d * d;
          }
          if (ok && d2 < radius * radius) out.insert({j, a, b, e});
        }
  return out;
}

// what the grid reports for a query, each hit once
std::set<Hit> grid_hits(const ShellGrid &g, const double *p, double radius)
{
  std::set<Hit> got;
  g.query(p, radius, [&](int j, const int *k, double d2) {
    EXPECT_TRUE(got.insert({j, k[0], k[1], k[2]}).second) << "reported twice";
    EXPECT_LT(d2, radius * radius);
  });
  return got;
}

// n points spread over the box (fractions ulo..uhi of each side, some outside), filed in g
std::vector<double> scatter(ShellGrid &g, int n, const double *lo, const double *L,
                            std::mt19937_64 &rng, double ulo, double uhi)
{
  std::uniform_real_distribution<double> u(ulo, uhi);
  std::vector<double> c(3 * n);
  for (int i = 0; i < n; i++) {
    for (int q = 0; q < 3; q++) c[3 * i + q] = lo[q] + u(rng) * L[q];
    g.insert(i, &c[3 * i]);
  }
  return c;
}

}    // namespace

TEST(ShellGrid, QueriesMatchBruteForceAsPointsMove)
{
  const double lo[3] = {-1.0, 0.0, 2.0}, hi[3] = {3.0, 5.0, 4.5};
  const double L[3] = {4.0, 5.0, 2.5};
  for (int mode = 0; mode < 2; mode++) {
    const bool per[3] = {true, mode == 0, true};    // y open in the second round
    const int n = 300;
    std::mt19937_64 rng(3 + mode);
    std::uniform_real_distribution<double> u(-0.3, 1.3);    // some points outside the box
    ShellGrid g;
    g.build(lo, hi, per, 0.9, n);
    std::vector<double> c = scatter(g, n, lo, L, rng, -0.3, 1.3);
    for (int round = 0; round < 40; round++) {
      // move some points (insert moves a filed point), remove and re-file others
      for (int m = 0; m < 20; m++) {
        const int i = static_cast<int>(rng() % n);
        for (int q = 0; q < 3; q++) c[3 * i + q] = lo[q] + u(rng) * L[q];
        if (m % 5 == 0) g.remove(i);
        g.insert(i, &c[3 * i]);
      }
      double p[3];
      for (int q = 0; q < 3; q++) p[q] = lo[q] + u(rng) * L[q];
      const double radius = 0.3 + 0.6 * (round % 4);    // up to wider than a cell
      EXPECT_EQ(grid_hits(g, p, radius), brute(c, p, radius, L, per))
          << "mode " << mode << " round " << round;
    }
  }
}

// A cloud collapsing in a corner of a large open box (the rubble pile): the grid, laid over the
// box, is laid anew over the points when its cells crowd, the queries stay exact, and the
// memory stays that of a grid over the points (a block per cell as large as the fullest cell
// needed, not 1000 entries per cell of a 400-wide box).
TEST(ShellGrid, LaysItselfAnewOverACollapsedCloud)
{
  const double lo[3] = {-200.0, -200.0, -200.0}, hi[3] = {200.0, 200.0, 200.0};
  const double L[3] = {400.0, 400.0, 400.0};
  const bool per[3] = {false, false, false};
  const int n = 1000;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> c(3 * n);
  ShellGrid g;
  g.build(lo, hi, per, 1.2, n);
  for (int i = 0; i < n; i++) {
    for (int q = 0; q < 3; q++) c[3 * i + q] = 11.0 * u(rng);
    g.insert(i, &c[3 * i]);
  }
  // the cloud shrinks to a third of its size, points moving one at a time
  for (int step = 0; step < 3; step++)
    for (int i = 0; i < n; i++) {
      for (int q = 0; q < 3; q++) c[3 * i + q] *= 0.7;
      g.insert(i, &c[3 * i]);
    }
  EXPECT_GE(g.regrids(), 1);
  EXPECT_LT(g.memory_bytes(), 4e6);    // 8000 cells of 8 to 16 entries, not 8000 x 1024
  for (int t = 0; t < 50; t++) {
    const double p[3] = {5.0 * u(rng), 5.0 * u(rng), 5.0 * u(rng)};
    EXPECT_EQ(grid_hits(g, p, 1.5), brute(c, p, 1.5, L, per));
  }
}

// Queries no wider than a cell take a shorter path (the cell of the centre and its two
// neighbours per dimension); boxes of one, two and many cells per dimension, periodic and open,
// radii on both sides of the cell width.
TEST(ShellGrid, NarrowQueriesMatchBruteForce)
{
  const double boxes[4][3] = {{6.0, 5.0, 7.0}, {6.0, 2.2, 1.0}, {1.0, 1.0, 3.5}, {2.1, 8.0, 4.0}};
  for (int b = 0; b < 4; b++)
    for (int mode = 0; mode < 3; mode++) {
      const bool per[3] = {mode != 1, true, mode != 2};
      const double lo[3] = {-2.0, 1.0, 0.5};
      double hi[3], L[3];
      for (int q = 0; q < 3; q++) {
        L[q] = boxes[b][q];
        hi[q] = lo[q] + L[q];
      }
      const int n = 400;
      std::mt19937_64 rng(17 + 3 * b + mode);
      std::uniform_real_distribution<double> u(-0.2, 1.2);
      ShellGrid g;
      g.build(lo, hi, per, 1.0, n);
      std::vector<double> c = scatter(g, n, lo, L, rng, -0.2, 1.2);
      for (int round = 0; round < 60; round++) {
        const int i = static_cast<int>(rng() % n);
        for (int q = 0; q < 3; q++) c[3 * i + q] = lo[q] + u(rng) * L[q];
        g.insert(i, &c[3 * i]);
        double p[3];
        for (int q = 0; q < 3; q++) p[q] = lo[q] + u(rng) * L[q];
        const double radius = 0.25 + 0.2 * (round % 6);    // 0.25 .. 1.25: cells are >= 1
        EXPECT_EQ(grid_hits(g, p, radius), brute(c, p, radius, L, per))
            << "box " << b << " mode " << mode << " round " << round << " radius " << radius;
      }
    }
}

// A query's first test runs in single precision with a margin for its round-off: points a hair
// inside the radius (1e-9 relative, far below float resolution) are all found and those a hair
// outside are not, also in a box far from the origin, across periodic boundaries, and in the
// long-query path (radius wider than a cell).
TEST(ShellGrid, PointsAHairInsideTheRadiusAreFound)
{
  const double lo[3] = {1.0e5, -3.0e4, 7.0}, L[3] = {20.0, 18.5, 21.0};
  const double hi[3] = {lo[0] + L[0], lo[1] + L[1], lo[2] + L[2]};
  const bool per[3] = {true, true, false};
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> gauss;
  for (const double radius : {1.5, 3.7}) {
    ShellGrid g;
    const int n = 600;
    g.build(lo, hi, per, 1.5, n);
    std::vector<double> c(3 * n), p(3 * n / 2);
    int in_found = 0, out_found = 0;
    for (int m = 0; m < n / 2; m++) {
      // a query point (near the periodic edges for a quarter of them) and two points on a
      // random direction from it: one 1e-9 inside the radius, one 1e-9 outside
      for (int q = 0; q < 3; q++) {
        const double f = m % 4 == 0 && q < 2 ? (u(rng) < 0.5 ? 0.01 : 0.99) : 0.1 + 0.8 * u(rng);
        p[3 * m + q] = lo[q] + f * L[q];
      }
      double e[3], s = 0.0;
      for (double &x : e) {
        x = gauss(rng);
        s += x * x;
      }
      for (int k = 0; k < 2; k++) {
        const double d = radius * (k == 0 ? 1.0 - 1e-9 : 1.0 + 1e-9) / std::sqrt(s);
        for (int q = 0; q < 3; q++) c[3 * (2 * m + k) + q] = p[3 * m + q] + d * e[q];
        g.insert(2 * m + k, &c[3 * (2 * m + k)]);
      }
    }
    for (int m = 0; m < n / 2; m++) {
      g.query(&p[3 * m], radius, [&](int j, const int *, double) {
        if (j == 2 * m) in_found++;
        if (j == 2 * m + 1) out_found++;
      });
    }
    EXPECT_EQ(in_found, n / 2) << "radius " << radius;
    EXPECT_EQ(out_found, 0) << "radius " << radius;
  }
}
