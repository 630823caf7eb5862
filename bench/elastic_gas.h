// The elastic smooth fluid of the engine benchmarks (bench/engine_shell.cpp,
// bench/engine_ab.cpp): packing fraction 0.25, N = 4000 on an fcc lattice with Maxwellian
// velocities (seed 5), periodic, unit diameter and mass. Not a test.

#ifndef HS_BENCH_ELASTIC_GAS_H
#define HS_BENCH_ELASTIC_GAS_H

#include "hs_event_engine.h"

#include <cmath>
#include <random>

inline void elastic_gas(HardSphere::EventEngine &e, double shell)
{
  const double eta = 0.25, rho = 6.0 * eta / M_PI, a = std::cbrt(4.0 / rho);
  const int nc = 10, n = 4 * nc * nc * nc;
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
  HardSphere::EngineParams p;
  p.shell = shell;
  p.spin = false;
  e.set_params(p);
}

#endif
