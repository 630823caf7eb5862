// In-process A/B comparison of two versions of the collision engine (bench/engine_ab.sh): the
// elastic smooth fluid of bench/engine_shell.cpp (packing fraction 0.25, N = 4000, periodic,
// dt = 0.1, shell 0.5), both versions linked into one program (each compiled with its own
// namespace, -DHardSphere=...) and run in short alternating rounds, so that the machine's
// changes of speed (on shared machines up to 40 % within seconds) fall on both alike. Reports
// the median of the per-round rate ratios B/A and whether both counted the same collisions.
// Not a test.

#ifndef AB_MAIN

#include "elastic_gas.h"
#include "hs_event_engine.h"

#include <chrono>

using namespace HardSphere;

namespace {
struct Gas {
  EventEngine e;
  double t = 0.0;
};
Gas *gas = nullptr;
}    // namespace

// phase 0: a fresh gas (melted from an fcc lattice); else nsteps steps, returns seconds
extern "C" double AB_RUN(int phase, int nsteps, long long *ncoll)
{
  const double dt = 0.1;
  if (phase == 0) {
    delete gas;
    gas = new Gas;
    EventEngine &e = gas->e;
    elastic_gas(e, 0.5);
    for (int s = 0; s < 20; s++, gas->t += dt) e.step(dt, nullptr, gas->t);
    return 0.0;
  }
  long long c = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < nsteps; s++, gas->t += dt) c += gas->e.step(dt, nullptr, gas->t).collisions;
  *ncoll = c;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

#else

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

extern "C" double run_A(int, int, long long *);
extern "C" double run_B(int, int, long long *);

int main(int argc, char **argv)
{
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 200;
  std::vector<double> ra, rb, ratio;
  long long ca = 0, cb = 0;
  for (int r = 0; r < rounds; r++) {
    if (r % 10 == 0) {    // a fresh gas every 10 rounds, the same for both
      run_A(0, 0, nullptr);
      run_B(0, 0, nullptr);
    }
    long long na = 0, nb = 0;
    double ta, tb;
    if (r % 2) {    // alternating which goes first
      ta = run_A(1, 25, &na);
      tb = run_B(1, 25, &nb);
    } else {
      tb = run_B(1, 25, &nb);
      ta = run_A(1, 25, &na);
    }
    ra.push_back(na / ta);
    rb.push_back(nb / tb);
    ratio.push_back((nb / tb) / (na / ta));
    ca += na;
    cb += nb;
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("A %.4g, B %.4g collisions/s (medians of %d rounds); B/A median ratio %.3f; "
              "collisions A %lld, B %lld (%s)\n",
              median(ra), median(rb), rounds, median(ratio), ca, cb,
              ca == cb ? "the same" : "DIFFERENT");
  return ca == cb ? 0 : 1;
}

#endif
