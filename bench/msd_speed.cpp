// Benchmark: all-origins MSD with its fourth moment (hs_msd.h) for 5000 frames of 1300
// particles in 2d (the size of the seed study's tracked monolayer). Build and run with
// bench/msd_speed.sh. Not a test.
#include "hs_msd.h"

#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

int main()
{
  const int N = 5000, n = 1300, dim = 2;
  std::vector<double> pos(static_cast<size_t>(N) * n * dim);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 0.01);
  for (int i = 0; i < n; i++)
    for (int a = 0; a < dim; a++) {
      double x = 0.1 * i;
      for (int k = 0; k < N; k++) {
        pos[((size_t) k * n + i) * dim + a] = x;
        x += g(rng);
      }
    }
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = HardSphere::msd_fft(pos.data(), N, n, dim);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("BENCH msd_fft frames=%d particles=%d dim=%d seconds=%.3f msd[100]=%.6g "
              "alpha2[100]=%.3g\n",
              N, n, dim, s, r.msd[100], r.alpha2[100]);
  return 0;
}
