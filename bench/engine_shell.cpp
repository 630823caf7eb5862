// Collision throughput of the LAMMPS-free event engine against its neighbour-shell margin:
// elastic smooth fluid, packing fraction 0.25, N = 4000 (fcc start, Maxwellian velocities),
// periodic, one core, dt = 0.1 (about 0.35 collisions per sphere per step).
// Usage: bash bench/kernel.sh engine_shell [margins...]   Not a test.

#include "hs_event_engine.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using namespace HardSphere;

static void run(double shell)
{
  const double eta = 0.25, rho = 6.0 * eta / M_PI, a = std::cbrt(4.0 / rho);
  const int nc = 10, n = 4 * nc * nc * nc;
  EventEngine e;
  e.resize(n);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  int m = 0;
  for (int i = 0; i < nc; i++)
    for (int j = 0; j < nc; j++)
      for (int k = 0; k < nc; k++)
        for (int q = 0; q < 4; q++, m++) {
          const int c[3] = {i, j, k};
          for (int d = 0; d < 3; d++) {
            e.x[3 * m + d] = (c[d] + basis[q][d]) * a;
            e.v[3 * m + d] = gauss(rng);
          }
          e.radius[m] = 0.5;
          e.mass[m] = 1.0;
          e.type[m] = 1;
        }
  const double lo[3] = {0, 0, 0}, hi[3] = {nc * a, nc * a, nc * a};
  const bool per[3] = {true, true, true};
  e.set_box(lo, hi, per);
  EngineParams p;
  p.shell = shell;
  p.spin = false;
  e.set_params(p);
  const double dt = 0.1;
  double t = 0.0;
  for (int s = 0; s < 20; s++, t += dt) e.step(dt, nullptr, t);    // melt the lattice
  long long ncoll = 0, nshell = 0, nstale = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < 100; s++, t += dt) {
    const StepStats st = e.step(dt, nullptr, t);
    ncoll += st.collisions;
    nshell += st.expansions;
    nstale += st.stale;
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("| %.2f | %.2f | %.2f | %.1f | %.3g |\n", shell, double(nshell) / ncoll,
              double(nstale) / ncoll, e.mean_neighbours(), ncoll / sec);
}

int main(int argc, char **argv)
{
  std::printf("| shell (mean radii) | shell rebuilds per collision | dropped predictions per "
              "collision | neighbours per sphere | collisions/s |\n|---|---|---|---|---|\n");
  if (argc > 1)
    for (int k = 1; k < argc; k++) run(std::atof(argv[k]));
  else
    for (double s : {0.2, 0.3, 0.5, 0.8, 1.2}) run(s);
}
