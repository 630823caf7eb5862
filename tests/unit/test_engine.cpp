// Event-loop tests against analytic and independent results (LAMMPS-free).

#include "hs_event_engine.h"
#include "hs_vec3.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace HardSphere;

namespace {

// Simple cubic lattice of m^3 unit-diameter spheres at packing fraction eta in a periodic cube,
// Maxwellian velocities with the centre-of-mass motion removed, scaled to kT = 1.
double make_gas(EventEngine &e, int m, double eta, unsigned seed, bool spin)
{
  const int n = m * m * m;
  const double L = std::cbrt(n * M_PI / (6.0 * eta));
  e.resize(n);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double a = L / m;
  int k = 0;
  double P[3] = {0, 0, 0};
  for (int ix = 0; ix < m; ix++)
    for (int iy = 0; iy < m; iy++)
      for (int iz = 0; iz < m; iz++, k++) {
        e.x[3 * k] = (ix + 0.5) * a;
        e.x[3 * k + 1] = (iy + 0.5) * a;
        e.x[3 * k + 2] = (iz + 0.5) * a;
        for (int d = 0; d < 3; d++) {
          e.v[3 * k + d] = g(rng);
          e.w[3 * k + d] = spin ? g(rng) : 0.0;
          P[d] += e.v[3 * k + d];
        }
        e.radius[k] = 0.5;
        e.mass[k] = 1.0;
        e.type[k] = 1;
      }
  double mv2 = 0.0;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) {
      e.v[3 * i + d] -= P[d] / n;
      mv2 += e.v[3 * i + d] * e.v[3 * i + d];
    }
  const double scale = std::sqrt(3.0 * n / mv2);
  for (double &c : e.v) c *= scale;
  const double lo[3] = {0, 0, 0}, hi[3] = {L, L, L};
  const bool per[3] = {true, true, true};
  e.set_box(lo, hi, per);
  return L;
}

double kinetic(const EventEngine &e)
{
  double k = 0.0;
  for (int i = 0; i < e.n; i++) {
    const double I = 0.4 * e.mass[i] * e.radius[i] * e.radius[i];
    k +=
        0.5 * e.mass[i] * dot3(&e.v[3 * i], &e.v[3 * i]) + 0.5 * I * dot3(&e.w[3 * i], &e.w[3 * i]);
  }
  return k;
}

// Smallest gap (in units of the contact distance) over all pairs, minimum image, brute force.
double min_gap(const EventEngine &e, const double *L)
{
  double worst = 1e300;
  for (int i = 0; i < e.n; i++)
    for (int j = i + 1; j < e.n; j++) {
      double d[3];
      for (int k = 0; k < 3; k++) {
        d[k] = e.x[3 * j + k] - e.x[3 * i + k];
        if (L) d[k] -= L[k] * std::round(d[k] / L[k]);
      }
      const double s = e.radius[i] + e.radius[j];
      worst = std::min(worst, (std::sqrt(dot3(d, d)) - s) / s);
    }
  return worst;
}

CoeffTable table(double en, double et)
{
  CoeffTable c;
  c.resize(1);
  c.en[1 * 2 + 1] = en;
  c.et[1 * 2 + 1] = et;
  return c;
}

// n unit-diameter, unit-mass smooth spheres in the cube [lo, hi]^3 with the coefficients c
// (which must outlive the engine's use) and spin off.
void unit_spheres(EventEngine &e, int n, double lo, double hi, bool periodic, const CoeffTable &c,
                  double shell = 0.5)
{
  e.resize(n);
  for (int i = 0; i < n; i++) {
    e.radius[i] = 0.5;
    e.mass[i] = 1.0;
    e.type[i] = 1;
  }
  const double blo[3] = {lo, lo, lo}, bhi[3] = {hi, hi, hi};
  const bool per[3] = {periodic, periodic, periodic};
  e.set_box(blo, bhi, per);
  e.set_coeffs(&c);
  EngineParams p;
  p.spin = false;
  p.shell = shell;
  e.set_params(p);
}

}    // namespace

TEST(Engine, NewtonsCradle)
{
  EventEngine e;
  e.resize(5);
  for (int i = 0; i < 5; i++) {
    e.x[3 * i] = i;    // touching unit spheres
    e.x[3 * i + 1] = e.x[3 * i + 2] = 0.0;
    e.radius[i] = 0.5;
    e.mass[i] = 1.0;
    e.type[i] = 1;
  }
  e.x[0] = -0.25;    // a gap of 0.25 before the first impact
  e.v[0] = 1.0;
  const double lo[3] = {-10, -10, -10}, hi[3] = {10, 10, 10};
  const bool per[3] = {false, false, false};
  e.set_box(lo, hi, per);
  CoeffTable c = table(1.0, 1.0);
  e.set_coeffs(&c);
  EngineParams p;
  p.spin = false;
  e.set_params(p);
  StepStats st = e.step(1.0, nullptr, 0.0);
  EXPECT_EQ(st.collisions, 4);
  for (int i = 0; i < 4; i++) EXPECT_NEAR(e.v[3 * i], 0.0, 1e-15);
  EXPECT_NEAR(e.v[12], 1.0, 1e-15);
  // the last sphere has moved 1 - 0.25 after the first impact at t = 0.25
  EXPECT_NEAR(e.x[12], 4.75, 1e-14);
  EXPECT_NEAR(e.x[0], 0.0, 1e-14);
}

TEST(Engine, ElasticGasConservesOverMillionCollisions)
{
  for (double et : {1.0, -1.0}) {
    EventEngine e;
    const double L = make_gas(e, 8, 0.25, 11, et != 1.0);
    CoeffTable c = table(1.0, et);
    e.set_coeffs(&c);
    EngineParams p;
    p.spin = c.any_rough();
    e.set_params(p);
    const double k0 = kinetic(e);
    int64_t ncoll = 0;
    double t = 0.0;
    while (ncoll < 1000000) {
      StepStats st = e.step(0.05, nullptr, t);
      ASSERT_FALSE(st.aborted);
      ncoll += st.collisions;
      t += 0.05;
    }
    EXPECT_NEAR(kinetic(e) / k0 - 1.0, 0.0, 1e-10) << "e_t = " << et;
    double P[3] = {0, 0, 0};
    for (int i = 0; i < e.n; i++)
      for (int d = 0; d < 3; d++) P[d] += e.v[3 * i + d];
    for (int d = 0; d < 3; d++) EXPECT_NEAR(P[d], 0.0, 1e-10);
    const double Lb[3] = {L, L, L};
    EXPECT_GT(min_gap(e, Lb), -1e-10);
    if (et == -1.0) {
      // rough elastic spheres exchange energy between translation and rotation
      double krot = 0.0;
      for (int i = 0; i < e.n; i++) krot += 0.5 * 0.1 * dot3(&e.w[3 * i], &e.w[3 * i]);
      EXPECT_GT(krot, 0.0);
    }
  }
}

TEST(Engine, OpenClusterConservesAngularMomentum)
{
  // inelastic rough spheres in free space: total angular momentum about the origin is conserved
  EventEngine e;
  const int m = 6, n = m * m * m;
  e.resize(n);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  int k = 0;
  for (int ix = 0; ix < m; ix++)
    for (int iy = 0; iy < m; iy++)
      for (int iz = 0; iz < m; iz++, k++) {
        e.x[3 * k] = 1.05 * ix;
        e.x[3 * k + 1] = 1.05 * iy;
        e.x[3 * k + 2] = 1.05 * iz;
        for (int d = 0; d < 3; d++) {
          e.v[3 * k + d] = g(rng);
          e.w[3 * k + d] = g(rng);
        }
        e.radius[k] = 0.5 * (1.0 + 0.2 * (k % 3));
        e.mass[k] = std::pow(e.radius[k] / 0.5, 3);
        e.type[k] = 1;
      }
  // shrink radii where the lattice is too tight for the polydispersity
  for (int i = 0; i < n; i++) e.radius[i] = std::min(e.radius[i], 0.52);
  const double lo[3] = {-100, -100, -100}, hi[3] = {100, 100, 100};
  const bool per[3] = {false, false, false};
  e.set_box(lo, hi, per);
  CoeffTable c = table(0.7, 0.3);
  e.set_coeffs(&c);
  e.set_params(EngineParams());
  auto angmom = [&](double *Lt) {
    Lt[0] = Lt[1] = Lt[2] = 0.0;
    for (int i = 0; i < n; i++) {
      double r[3];
      cross3(&e.x[3 * i], &e.v[3 * i], r);
      const double I = 0.4 * e.mass[i] * e.radius[i] * e.radius[i];
      for (int d = 0; d < 3; d++) Lt[d] += e.mass[i] * r[d] + I * e.w[3 * i + d];
    }
  };
  double L0[3], L1[3];
  angmom(L0);
  int64_t ncoll = 0;
  for (int s = 0; s < 200; s++) ncoll += e.step(0.02, nullptr, s * 0.02).collisions;
  angmom(L1);
  EXPECT_GT(ncoll, 500);
  for (int d = 0; d < 3; d++) EXPECT_NEAR(L1[d], L0[d], 1e-10 * (1.0 + std::fabs(L0[d])));
  EXPECT_GT(min_gap(e, nullptr), -1e-10);
}

TEST(Engine, EquationOfStateAndEnskogRate)
{
  // eta = 0.25: Carnahan-Starling Z = 3.074, Enskog collision rate 7.02 per particle (kT=m=1)
  EventEngine e;
  const double L = make_gas(e, 10, 0.25, 3, false);
  CoeffTable c = table(1.0, 1.0);
  e.set_coeffs(&c);
  EngineParams p;
  p.spin = false;
  e.set_params(p);
  const double dt = 0.05;
  double t = 0.0;
  for (int s = 0; s < 200; s++, t += dt) e.step(dt, nullptr, t);    // equilibrate
  double vir = 0.0;
  int64_t ncoll = 0;
  const int nsteps = 2000;
  for (int s = 0; s < nsteps; s++, t += dt) {
    StepStats st = e.step(dt, nullptr, t);
    vir += st.virial[0] + st.virial[1] + st.virial[2];
    ncoll += st.collisions;
  }
  const double time = nsteps * dt;
  const double mv2 = 2.0 * kinetic(e);
  const double Z = 1.0 + vir / (time * mv2);
  const double eta = 0.25;
  const double zcs = (1 + eta + eta * eta - eta * eta * eta) / std::pow(1 - eta, 3);
  EXPECT_NEAR(Z / zcs, 1.0, 0.01) << "Z = " << Z;
  const double kT = mv2 / (3.0 * e.n);
  const double ndens = e.n / (L * L * L);
  const double gs = (1 - eta / 2) / std::pow(1 - eta, 3);
  const double enskog = 4 * ndens * gs * std::sqrt(M_PI * kT);
  const double rate = 2.0 * ncoll / (e.n * time);
  EXPECT_NEAR(rate / enskog, 1.0, 0.02) << "rate = " << rate << " enskog = " << enskog;
}

TEST(Engine, FastLightSpheresNeverOverlap)
{
  // light fast spheres among heavy slow ones at a large step: budgets must grow mid-step
  EventEngine e;
  const double L = make_gas(e, 6, 0.35, 9, false);
  for (int i = 0; i < e.n; i++)
    if (i % 7 == 0) {
      e.mass[i] = 1e-3;
      e.radius[i] = 0.3;
      for (int d = 0; d < 3; d++) e.v[3 * i + d] *= 30.0;
    } else {
      e.mass[i] = 10.0;
    }
  CoeffTable c = table(0.9, 1.0);
  e.set_coeffs(&c);
  EngineParams p;
  p.spin = false;
  e.set_params(p);
  const double Lb[3] = {L, L, L};
  int64_t expansions = 0;
  for (int s = 0; s < 100; s++) {
    StepStats st = e.step(0.2, nullptr, 0.2 * s);
    ASSERT_FALSE(st.aborted);
    expansions += st.expansions;
    ASSERT_GT(min_gap(e, Lb), -1e-10) << "step " << s;
  }
  EXPECT_GT(expansions, 0);
}

TEST(Engine, UniformGravityDriftIsExact)
{
  // two spheres under gravity: free fall is exact and their collision is the free-space one
  EventEngine e;
  e.resize(2);
  e.x = {0, 0, 10, 3, 0, 10};
  e.v = {1, 0, 2, -1, 0, 2};
  e.radius = {0.5, 0.5};
  e.mass = {1, 1};
  e.type = {1, 1};
  const double lo[3] = {-50, -50, -50}, hi[3] = {50, 50, 50};
  const bool per[3] = {false, false, false};
  e.set_box(lo, hi, per);
  CoeffTable c = table(1.0, 1.0);
  e.set_coeffs(&c);
  EngineParams p;
  p.spin = false;
  e.set_params(p);
  const double g[3] = {0, 0, -9.81};
  StepStats st = e.step(2.0, g, 0.0);
  EXPECT_EQ(st.collisions, 1);
  // they meet at t = 1 and exchange x velocities
  EXPECT_NEAR(e.x[0], 0.0, 1e-13);
  EXPECT_NEAR(e.x[3], 3.0, 1e-13);
  EXPECT_NEAR(e.x[2], 10 + 2 * 2.0 - 0.5 * 9.81 * 4.0, 1e-12);
  EXPECT_NEAR(e.v[2], 2 - 9.81 * 2.0, 1e-13);
}

TEST(Engine, CapMakesCollisionsElasticAndNeverHangs)
{
  // three spheres in a line with e_n far below the 1D collapse threshold 7 - 4 sqrt(3)
  EventEngine e;
  e.resize(3);
  e.x = {0, 0, 0, 1.1, 0, 0, 2.2, 0, 0};
  e.v = {1, 0, 0, 0, 0, 0, -1, 0, 0};
  e.radius = {0.5, 0.5, 0.5};
  e.mass = {1, 1, 1};
  e.type = {1, 1, 1};
  const double lo[3] = {-50, -50, -50}, hi[3] = {50, 50, 50};
  const bool per[3] = {false, false, false};
  e.set_box(lo, hi, per);
  CoeffTable c = table(0.05, 1.0);
  e.set_coeffs(&c);
  EngineParams p;
  p.spin = false;
  p.max_events_particle = 50;
  e.set_params(p);
  StepStats st = e.step(1.0, nullptr, 0.0);
  EXPECT_FALSE(st.aborted);
  EXPECT_GT(st.cap_hits, 0);
  EXPECT_LE(st.max_events, 60);
  EXPECT_GT(min_gap(e, nullptr), -1e-10);
}

TEST(Engine, VminMakesSlowCollisionsElastic)
{
  EventEngine e;
  e.resize(2);
  e.x = {0, 0, 0, 1.5, 0, 0};
  e.v = {0.05, 0, 0, -0.05, 0, 0};
  e.radius = {0.5, 0.5};
  e.mass = {1, 1};
  e.type = {1, 1};
  const double lo[3] = {-50, -50, -50}, hi[3] = {50, 50, 50};
  const bool per[3] = {false, false, false};
  e.set_box(lo, hi, per);
  CoeffTable c = table(0.5, 1.0);
  e.set_coeffs(&c);
  EngineParams p;
  p.spin = false;
  p.vmin = 0.2;    // approach speed 0.1 is below it
  e.set_params(p);
  StepStats st = e.step(10.0, nullptr, 0.0);
  EXPECT_EQ(st.vmin_hits, 1);
  EXPECT_NEAR(e.v[0], -0.05, 1e-15);
  EXPECT_NEAR(st.dissipated, 0.0, 1e-18);
}

// The engine keeps its predictions from step to step; velocities and positions changed between
// steps by the caller (a force's kick, a periodic wrap, a user command) must be seen.
TEST(Engine, PredictionsSeeChangesBetweenSteps)
{
  EventEngine e;
  const CoeffTable c = table(1.0, 1.0);
  unit_spheres(e, 3, -20.0, 20.0, false, c);
  // sphere 0 heads for sphere 1 (contact at t = 3); sphere 2 rests far away
  e.x = {0.0, 0.0, 0.0, 4.0, 0.0, 0.0, 0.0, 8.0, 0.0};
  e.v = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(e.step(1.0, nullptr, 0.0).collisions, 0);
  // a kick reverses sphere 0: the predicted contact at t = 3 must not happen
  e.v[0] = -1.0;
  int64_t n = 0;
  for (int s = 1; s < 6; s++) n += e.step(1.0, nullptr, s).collisions;
  EXPECT_EQ(n, 0);
  EXPECT_NEAR(e.x[0], 1.0 - 5.0, 1e-14);
  // a command moves sphere 2 into the path of sphere 0 (at x = -7, y = 0; sphere 0 is at -4):
  // contact at t = 8
  e.x[6] = -7.0;
  e.x[7] = 0.0;
  for (int s = 6; s < 10; s++) n += e.step(1.0, nullptr, s).collisions;
  EXPECT_EQ(n, 1);
  EXPECT_NEAR(e.v[0], 0.0, 1e-14);
  EXPECT_NEAR(e.v[6], -1.0, 1e-14);
  EXPECT_NEAR(e.x[6], -7.0 - 2.0, 1e-13);    // moving since t = 8
  EXPECT_NEAR(e.x[0], -6.0, 1e-13);          // at rest since t = 8
}

// A sphere crossing a periodic box many times, through many shell exits, meets a resting one
// exactly when the straight-line contact with the nearest image says (an oracle without any
// cells, shells or lists).
TEST(Engine, LongFlightThroughPeriodicImages)
{
  EventEngine e;
  const double L = 10.0;
  const CoeffTable c = table(1.0, 1.0);
  unit_spheres(e, 2, 0.0, L, true, c, 0.2);
  const double x0[3] = {0.3, 0.2, 5.0}, v0[3] = {1.0, 0.0777, 0.0};
  const double xb[3] = {5.0, 5.0, 5.0};
  e.x = {x0[0], x0[1], x0[2], xb[0], xb[1], xb[2]};
  e.v = {v0[0], v0[1], v0[2], 0.0, 0.0, 0.0};
  // oracle: earliest contact with any image of sphere 1
  double tbest = 1e300, nrm[3] = {0, 0, 0};
  for (int i = -2; i <= 30; i++)
    for (int j = -2; j <= 5; j++) {
      const double dx[3] = {xb[0] + i * L - x0[0], xb[1] + j * L - x0[1], 0.0};
      // relative velocity of sphere 1 seen from sphere 0: -v0
      const double b = -dot3(dx, v0), a = dot3(v0, v0), cc = dot3(dx, dx) - 1.0;
      const double disc = b * b - a * cc;
      if (b >= 0.0 || disc < 0.0) continue;
      const double t = (-b - std::sqrt(disc)) / a;
      if (t < tbest) {
        tbest = t;
        for (int k = 0; k < 3; k++) nrm[k] = dx[k] - v0[k] * t;
      }
    }
  ASSERT_LT(tbest, 250.0);
  ASSERT_GT(tbest, 3.0 * L);    // several crossings first
  const double dt = 0.7, tend = std::ceil(tbest / dt + 3.0) * dt;
  int64_t n = 0, shells = 0;
  for (double t = 0.0; t < tend - 0.5 * dt; t += dt) {
    const StepStats st = e.step(dt, nullptr, t);
    n += st.collisions;
    shells += st.expansions;
  }
  EXPECT_EQ(n, 1);
  EXPECT_GT(shells, 100);
  // equal masses, elastic and smooth: the normal components are exchanged
  const double vn = dot3(v0, nrm);
  double expect0[3], expect1[3];
  for (int k = 0; k < 3; k++) {
    const double va = v0[k] - vn * nrm[k], vb = vn * nrm[k];
    expect0[k] = x0[k] + v0[k] * tbest + va * (tend - tbest);
    expect1[k] = xb[k] + vb * (tend - tbest);
    EXPECT_NEAR(e.v[k], va, 1e-12);
    EXPECT_NEAR(e.v[3 + k], vb, 1e-12);
  }
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(e.x[k], expect0[k], 1e-9);
    EXPECT_NEAR(e.x[3 + k], expect1[k], 1e-9);
  }
}

// Predictions kept across steps give the same dynamics as predictions started afresh at every
// step (as far as round-off lets two chaotic runs agree over a few collisions per sphere).
TEST(Engine, PersistentPredictionsMatchFreshOnes)
{
  EventEngine a, b;
  make_gas(a, 5, 0.05, 11, true);
  make_gas(b, 5, 0.05, 11, true);
  CoeffTable c = table(0.8, 0.5);
  a.set_coeffs(&c);
  b.set_coeffs(&c);
  int64_t na = 0, nb = 0;
  for (int s = 0; s < 30; s++) {
    b.invalidate();
    const StepStats sa = a.step(0.1, nullptr, 0.1 * s), sb = b.step(0.1, nullptr, 0.1 * s);
    EXPECT_FALSE(sa.reinit && s > 0);
    EXPECT_TRUE(sb.reinit);
    na += sa.collisions;
    nb += sb.collisions;
  }
  EXPECT_GT(na, 100);
  EXPECT_EQ(na, nb);
  double worst = 0.0;
  for (int k = 0; k < 3 * a.n; k++) {
    worst = std::max(worst, std::fabs(a.x[k] - b.x[k]));
    worst = std::max(worst, std::fabs(a.v[k] - b.v[k]));
    worst = std::max(worst, std::fabs(a.w[k] - b.w[k]));
  }
  EXPECT_LT(worst, 1e-8);
}

// The neighbour shells (their margin, and without gravity their centres placed ahead of the
// spheres) only decide which pairs are looked at: every contact is computed canonically from
// the two spheres' anchors, so the dynamics must not change by a single bit with the margin,
// in a rough inelastic gas and under gravity alike.
TEST(Engine, ShellMarginDoesNotChangeTheDynamics)
{
  for (int grav = 0; grav < 2; grav++) {
    const double gv[3] = {0.0, 0.0, -0.5};
    std::vector<EventEngine> e(3);
    const double margins[3] = {0.25, 0.5, 1.1};
    CoeffTable c = table(0.8, 0.5);
    int64_t coll[3] = {0, 0, 0}, rebuilt[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++) {
      make_gas(e[k], 6, 0.2, 5, true);
      e[k].set_coeffs(&c);
      EngineParams p;
      p.shell = margins[k];
      e[k].set_params(p);
      for (int s = 0; s < 40; s++) {
        const StepStats st = e[k].step(0.05, grav ? gv : nullptr, 0.05 * s);
        coll[k] += st.collisions;
        rebuilt[k] += st.expansions;
      }
    }
    EXPECT_GT(coll[0], 500);
    EXPECT_GT(rebuilt[0], 2 * rebuilt[2]);    // the margins did differ
    for (int k = 1; k < 3; k++) {
      EXPECT_EQ(coll[k], coll[0]) << "grav " << grav << " margin " << margins[k];
      EXPECT_EQ(e[k].x, e[0].x) << "grav " << grav << " margin " << margins[k];
      EXPECT_EQ(e[k].v, e[0].v) << "grav " << grav << " margin " << margins[k];
      EXPECT_EQ(e[k].w, e[0].w) << "grav " << grav << " margin " << margins[k];
    }
  }
}

// Each neighbour entry knows where its mirror lies in the other sphere's list (shell rebuilds
// remove a sphere from its neighbours' lists through it). A small periodic box with a wide
// margin, where a sphere meets some neighbours through two images, after every step.
TEST(Engine, NeighbourListsStayMirrored)
{
  EventEngine e;
  make_gas(e, 4, 0.35, 5, false);
  EngineParams p;
  p.shell = 1.5;
  e.set_params(p);
  int64_t rebuilds = 0;
  for (int s = 0; s < 200; s++) {
    rebuilds += e.step(0.05, nullptr, 0.05 * s).expansions;
    ASSERT_TRUE(e.neighbour_lists_consistent()) << "step " << s;
  }
  EXPECT_GT(rebuilds, 300);
  EXPECT_GT(e.mean_neighbours(), 20.0);
}

// The pair predictions taken two neighbours at a time in SIMD lanes (EngineParams::lanes, the
// default) must give exactly the scalar loop's contact times: a dense bidisperse rough gas in a
// periodic box (neighbours across the boundaries, odd and even neighbour counts, touching
// pairs), with and without gravity, atom IDs in reverse order (both canonical orders of a
// pair), the same collisions and states to the last bit.
TEST(Engine, PairsInLanesMatchTheScalarLoopToTheLastBit)
{
  for (int grav = 0; grav < 2; grav++) {
    const double gv[3] = {0.0, 0.1, -0.5};
    EventEngine e[2];
    CoeffTable c = table(0.7, 0.4);
    int64_t coll[2] = {0, 0};
    for (int k = 0; k < 2; k++) {
      make_gas(e[k], 6, 0.35, 9, true);
      for (int i = 0; i < e[k].n; i++) {
        if (i % 3 == 0) e[k].radius[i] = 0.35;
        e[k].tag[i] = 1000 - i;
      }
      e[k].set_coeffs(&c);
      EngineParams p;
      p.lanes = k == 0;
      e[k].set_params(p);
      for (int s = 0; s < 80; s++)
        coll[k] += e[k].step(0.05, grav ? gv : nullptr, 0.05 * s).collisions;
    }
    EXPECT_GT(coll[0], 1000);
    EXPECT_EQ(coll[1], coll[0]) << "grav " << grav;
    EXPECT_EQ(e[1].x, e[0].x) << "grav " << grav;
    EXPECT_EQ(e[1].v, e[0].v) << "grav " << grav;
    EXPECT_EQ(e[1].w, e[0].w) << "grav " << grav;
  }
}

// The domain-decomposition protocol of fix nve/hardsphere parallel domain without LAMMPS: two
// engines in local mode own the two halves of an open rough gas and each holds the other's
// spheres within 2 diameters as ghosts. After each step every ghost that could have touched an
// owned sphere must have moved as its owner says; otherwise the step is replayed with the
// ghosts following their owners' histories up to the earliest disagreement and on their own
// after it. The agreed result must be that of one engine owning everything, to the last bit.
TEST(Engine, TwoOwnersAgreeWithOneToTheLastBit)
{
  EventEngine src;
  const double L = make_gas(src, 5, 0.2, 7, true);
  const int n = src.n;
  CoeffTable c = table(0.8, 0.5);
  const double dt = 0.05, zero[3] = {0, 0, 0};
  // the shared state: every sphere's anchor (time, x, v), spin and last collision
  std::vector<double> at(n, 0.0), ax = src.x, av = src.v, aw = src.w, alc(n, -1e300);
  std::vector<int> owner(n);
  for (int i = 0; i < n; i++) owner[i] = src.x[3 * i] < 0.5 * L ? 0 : 1;

  // engine e (rank r, or -1: all) holds its own spheres and, as ghosts, those within 'ghost'
  auto load = [&](EventEngine &e, int r, double ghost, double tnow, std::vector<int> &ids) {
    ids.clear();
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i < n; i++)
      if (r < 0 || owner[i] == r) {
        const double x = ax[3 * i] + av[3 * i] * (tnow - at[i]);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    for (int i = 0; i < n; i++) {
      const double x = ax[3 * i] + av[3 * i] * (tnow - at[i]);
      if (r < 0 || owner[i] == r || (x > lo - ghost && x < hi + ghost)) ids.push_back(i);
    }
    // the engines hold their spheres in different orders: only atom IDs may order the arithmetic
    if (r == 1) std::reverse(ids.begin(), ids.end());
    e.resize(static_cast<int>(ids.size()));
    for (int k = 0; k < e.n; k++) {
      const int i = ids[k];
      e.tag[k] = i + 1;
      e.owned[k] = (r < 0 || owner[i] == r) ? 1 : 0;
      e.radius[k] = 0.5;
      e.mass[k] = 1.0;
      e.type[k] = 1;
      e.anchor_t[k] = at[i];
      e.last_collision[k] = alc[i];
      for (int d = 0; d < 3; d++) {
        e.x[3 * k + d] = ax[3 * i + d];
        e.v[3 * k + d] = av[3 * i + d];
        e.w[3 * k + d] = aw[3 * i + d];
        e.image[3 * k + d] = 0;
      }
    }
  };
  auto setup = [&](EventEngine &e) {
    const double lo[3] = {-50, -50, -50}, hi[3] = {50 + L, 50 + L, 50 + L};
    const bool per[3] = {false, false, false};
    e.set_box(lo, hi, per);
    e.set_local(true, zero);
    e.set_mean_radius(0.5);
    e.set_coeffs(&c);
    EngineParams p;
    p.spin = true;
    e.set_params(p);
  };
  auto save = [&](EventEngine &e, const std::vector<int> &ids, int r) {
    for (int k = 0; k < e.n; k++) {
      const int i = ids[k];
      if (r >= 0 && owner[i] != r) continue;
      e.anchor(k, at[i], &ax[3 * i], &av[3 * i]);
      for (int d = 0; d < 3; d++) aw[3 * i + d] = e.w[3 * k + d];
      alc[i] = e.last_collision[k];
    }
  };

  EventEngine ref, eng[2];
  setup(ref);
  setup(eng[0]);
  setup(eng[1]);
  const auto at0 = at, lc0 = alc;
  const auto ax0 = ax, av0 = av, aw0 = aw;
  // one owner for everything
  std::vector<int> ids;
  int64_t ncoll = 0;
  const int nsteps = 40;
  for (int s = 0; s < nsteps; s++) {
    load(ref, -1, 0.0, s * dt, ids);
    if (s == 0) ref.invalidate();
    ncoll += ref.step(dt, nullptr, s * dt).collisions;
    save(ref, ids, -1);
  }
  const auto rx = ax, rv = av, rw = aw;
  // two owners
  at = at0;
  alc = lc0;
  ax = ax0;
  av = av0;
  aw = aw0;
  std::vector<int> eids[2];
  int replayed = 0, worst_rounds = 0;
  for (int s = 0; s < nsteps; s++) {
    const double tnow = s * dt;
    for (int r = 0; r < 2; r++) {
      load(eng[r], r, 2.0, tnow, eids[r]);
      eng[r].refresh();
      if (s == 0) eng[r].invalidate();
    }
    double tau = -1.0;
    int rounds = 0;
    for (;;) {
      rounds++;
      ASSERT_LT(rounds, 50);
      // a collision with a ghost that its script lacks is a disagreement too
      double first = 1e300;
      for (int r = 0; r < 2; r++)
        first = std::min(first, eng[r].step(dt, nullptr, tnow).first_conflict);
      // each sphere's history by its owner
      std::vector<const std::vector<EventEngine::HistoryEvent> *> auth(n, nullptr);
      for (int r = 0; r < 2; r++)
        for (int k = 0; k < eng[r].n; k++)
          if (eng[r].owned[k]) auth[eids[r][k]] = &eng[r].history(k);
      for (int r = 0; r < 2; r++)
        for (int k = 0; k < eng[r].n; k++) {
          if (eng[r].owned[k]) continue;
          const auto &h = eng[r].history(k), &a = *auth[eids[r][k]];
          for (size_t q = 0; q < std::max(h.size(), a.size()); q++) {
            if (q < h.size() && q < a.size() && h[q] == a[q]) continue;
            first = std::min({first, q < h.size() ? h[q].t : 1e300, q < a.size() ? a[q].t : 1e300});
            break;
          }
        }
      if (first >= 1e300) break;
      tau = first > tau ? first : 1e300;
      // replay from the step start, ghosts scripted up to tau
      for (int r = 0; r < 2; r++) {
        load(eng[r], r, 2.0, tnow, eids[r]);
        eng[r].refresh();
        for (int k = 0; k < eng[r].n; k++) {
          if (eng[r].owned[k]) continue;
          std::vector<EventEngine::HistoryEvent> ev;
          for (const auto &e : *auth[eids[r][k]])
            if (e.t <= tau) ev.push_back(e);
          eng[r].set_script(k, ev.data(), static_cast<int>(ev.size()), tau);
        }
      }
    }
    replayed += rounds > 1;
    worst_rounds = std::max(worst_rounds, rounds);
    for (int r = 0; r < 2; r++) save(eng[r], eids[r], r);
  }
  EXPECT_GT(ncoll, 100);
  EXPECT_GT(replayed, 0);    // the replays were exercised
  for (int k = 0; k < 3 * n; k++) {
    ASSERT_EQ(ax[k], rx[k]) << "coordinate " << k;
    ASSERT_EQ(av[k], rv[k]) << "velocity " << k;
    ASSERT_EQ(aw[k], rw[k]) << "spin " << k;
  }
  RecordProperty("worst_rounds", worst_rounds);
}
