// Run time against force error of the self-gravity kernels (src/hs_gravity.*): direct summation
// and the octree (quadrupoles, theta sweep; monopoles at theta 0.5) on a uniform sphere, N = 1e3
// to 1e6, one core. The error is measured against direct summation on up to 2000 sampled
// targets; the direct sum's full cost beyond 1e5 is extrapolated from those targets (N^2).
// Not a test: the numbers depend on the machine.

#include "hs_gravity.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using namespace HardSphere;

static double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int main(int argc, char **argv)
{
  const long nmax = argc > 1 ? std::atol(argv[1]) : 1000000;
  std::printf("| N | method | theta | seconds (all targets) | median error | 99 %% error | speed-up "
              "over direct |\n|---|---|---|---|---|---|---|\n");
  for (long n = 1000; n <= nmax; n *= 10) {
    std::mt19937_64 g(n);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> x, m, r;
    std::vector<long> id;
    while (static_cast<long>(m.size()) < n) {
      const double p[3] = {u(g), u(g), u(g)};
      if (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] > 1.0) continue;
      x.insert(x.end(), p, p + 3);
      m.push_back(1.0 / n);
      r.push_back(1e-9);
      id.push_back(static_cast<long>(m.size()));
    }
    // sampled targets and their exact field
    const int ns = static_cast<int>(std::min<long>(n, 2000));
    std::vector<int> pick(ns);
    for (int k = 0; k < ns; k++) pick[k] = static_cast<int>((static_cast<long>(k) * n) / ns);
    std::vector<double> xs(3 * ns), rs(ns), ad(3 * ns), pd(ns);
    std::vector<long> is(ns);
    for (int k = 0; k < ns; k++) {
      for (int c = 0; c < 3; c++) xs[3 * k + c] = x[3 * pick[k] + c];
      rs[k] = r[pick[k]];
      is[k] = id[pick[k]];
    }
    double t = now();
    gravity_direct(ns, xs.data(), rs.data(), is.data(), static_cast<int>(n), x.data(), m.data(),
                   r.data(), id.data(), ad.data(), pd.data());
    const double tdirect = (now() - t) * static_cast<double>(n) / ns;
    std::printf("| %ld | direct | | %.3g%s | 0 | 0 | 1 |\n", n, tdirect, ns < n ? " (extrapolated)" : "");
    struct Cfg {
      int order;
      double theta;
    };
    std::vector<Cfg> cfgs = {Cfg{0, 0.5}};
    if (argc > 2)
      for (int k = 2; k < argc; k++) cfgs.push_back(Cfg{2, std::atof(argv[k])});
    else
      for (double th : {0.7, 0.6, 0.5, 0.4, 0.3}) cfgs.push_back(Cfg{2, th});
    for (const Cfg cfg : cfgs) {
      std::vector<double> a(3 * n), p(n);
      t = now();
      GravityTree tree(cfg.order);
      tree.build(static_cast<int>(n), x.data(), m.data(), r.data(), id.data());
      tree.field(static_cast<int>(n), x.data(), r.data(), id.data(), cfg.theta, a.data(), p.data());
      const double ttree = now() - t;
      std::vector<double> err(ns);
      for (int k = 0; k < ns; k++) {
        double e2 = 0.0, a2 = 0.0;
        for (int c = 0; c < 3; c++) {
          const double d = a[3 * pick[k] + c] - ad[3 * k + c];
          e2 += d * d;
          a2 += ad[3 * k + c] * ad[3 * k + c];
        }
        err[k] = std::sqrt(e2 / a2);
      }
      std::sort(err.begin(), err.end());
      std::printf("| %ld | tree, %s | %.2g | %.3g | %.2e | %.2e | %.1f |\n", n,
                  cfg.order ? "quadrupole" : "monopole", cfg.theta, ttree, err[ns / 2],
                  err[static_cast<int>(0.99 * ns)], tdirect / ttree);
      std::fflush(stdout);
    }
  }
  return 0;
}
