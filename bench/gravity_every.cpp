// The error of fix gravity/tree's "every k": the field evaluated every k steps and held in
// between. A self-gravitating sphere of 1000 softened particles (G = M = R = 1, velocities
// Gaussian at virial equilibrium, free-fall time t_ff = 1/sqrt(G rho) = 2.05) is integrated
// with kick-drift-kick leapfrog, dt = t_ff / 1000, for 500 steps, with the field (direct sum)
// refreshed every k steps. Reported per k: k dt / t_ff, the median and 99th percentile over all
// particles and steps of the relative error of the held field against the exact field at the
// same step, and the relative energy error at the end (k = 1 is the leapfrog's own).
// Usage: bash bench/kernel.sh gravity_every [r]   Not a test.

#include "hs_gravity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using namespace HardSphere;

namespace {

struct Body {
  std::vector<double> x, v, m, r;
  std::vector<long> id;
};

void field(const Body &b, std::vector<double> &a, std::vector<double> &phi)
{
  const int n = static_cast<int>(b.m.size());
  gravity_direct(n, b.x.data(), b.r.data(), b.id.data(), n, b.x.data(), b.m.data(), b.r.data(),
                 b.id.data(), a.data(), phi.data());
}

double energy(const Body &b, const std::vector<double> &phi)
{
  double e = 0.0;
  for (size_t i = 0; i < b.m.size(); i++) {
    const double *v = &b.v[3 * i];
    e += 0.5 * b.m[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * b.m[i] * phi[i];
  }
  return e;
}

}    // namespace

int main(int argc, char **argv)
{
  const int n = 1000, nsteps = 500;
  const double radius = argc > 1 ? std::atof(argv[1]) : 0.05;
  const double tff = 1.0 / std::sqrt(3.0 / (4.0 * M_PI)), dt = tff / 1000.0;
  Body b0;
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, std::sqrt(0.2));
  while (static_cast<int>(b0.m.size()) < n) {
    const double p[3] = {u(g), u(g), u(g)};
    if (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] > 1.0) continue;
    b0.x.insert(b0.x.end(), p, p + 3);
    for (int k = 0; k < 3; k++) b0.v.push_back(gauss(g));
    b0.m.push_back(1.0 / n);
    b0.r.push_back(radius);
    b0.id.push_back(static_cast<long>(b0.m.size()));
  }
  std::printf("sphere radius %g (packing fraction %.3g)\n\n", radius, n * radius * radius * radius);
  std::printf("| mode | k | k dt / t_ff | median error of the held field | its 99th percentile | "
              "energy error after %d steps |\n|---|---|---|---|---|---|\n",
              nsteps);
  for (int impulse = 0; impulse < 2; impulse++)
    for (int every : {1, 2, 5, 10, 20, 50}) {
      if (impulse && every == 1) continue;
      Body b = b0;
      std::vector<double> held(3 * n), phi(n), exact(3 * n), ephi(n);
      field(b, exact, phi);
      const double e0 = energy(b, phi);
      // held: the field the kicks use. Held mode: the last evaluation, every step. Impulse mode
      // (multiple time stepping, as r-RESPA): k times the field at the steps where it is
      // evaluated, nothing in between, so that each block of k steps starts and ends with a
      // kick of k dt / 2 (symplectic)
      for (int i = 0; i < 3 * n; i++) held[i] = (impulse ? every : 1) * exact[i];
      std::vector<double> err;
      err.reserve(static_cast<size_t>(n) * nsteps);
      for (int s = 0; s < nsteps; s++) {
        for (int i = 0; i < 3 * n; i++) b.v[i] += 0.5 * dt * held[i];
        for (int i = 0; i < 3 * n; i++) b.x[i] += dt * b.v[i];
        std::vector<double> last = exact;
        field(b, exact, ephi);
        const bool eval = (s + 1) % every == 0;
        if (impulse)
          for (int i = 0; i < 3 * n; i++) held[i] = eval ? every * exact[i] : 0.0;
        else if (eval)
          held = exact;
        if (!eval && !impulse)
          for (int i = 0; i < n; i++) {
            double e2 = 0.0, a2 = 0.0;
            for (int k = 0; k < 3; k++) {
              const double d = held[3 * i + k] - exact[3 * i + k];
              e2 += d * d;
              a2 += exact[3 * i + k] * exact[3 * i + k];
            }
            err.push_back(std::sqrt(e2 / a2));
          }
        for (int i = 0; i < 3 * n; i++) b.v[i] += 0.5 * dt * held[i];
      }
      field(b, exact, ephi);
      const double e1 = energy(b, ephi);
      std::sort(err.begin(), err.end());
      if (err.empty())
        std::printf("| %s | %d | %.3g | | | %.2e |\n", impulse ? "impulse" : "held", every,
                    every * dt / tff, std::fabs(e1 - e0) / std::fabs(e0));
      else
        std::printf("| %s | %d | %.3g | %.2e | %.2e | %.2e |\n", impulse ? "impulse" : "held",
                    every, every * dt / tff, err[err.size() / 2],
                    err[static_cast<size_t>(0.99 * err.size())], std::fabs(e1 - e0) / std::fabs(e0));
      std::fflush(stdout);
    }
  return 0;
}
