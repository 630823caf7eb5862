// Collision throughput of the LAMMPS-free event engine against its neighbour-shell margin:
// elastic smooth fluid, packing fraction 0.25, N = 4000 (fcc start, Maxwellian velocities),
// periodic, one core, dt = 0.1 (about 0.35 collisions per sphere per step).
// Usage: bash bench/kernel.sh engine_shell [margins...]   Not a test.

#include "elastic_gas.h"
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
  EventEngine e;
  elastic_gas(e, shell);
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
