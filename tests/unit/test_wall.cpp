// Wall kernels (hs_root, hs_wall_motion, hs_wall) against analytic and independent results.

#include "hs_event_engine.h"
#include "hs_root.h"
#include "hs_vec3.h"
#include "hs_wall.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace HardSphere;

namespace {

// A wall that records every contact it resolves: absolute time, sphere, normal speeds.
class RecordingWall : public Wall {
 public:
  struct Hit {
    double t;
    int i;
    double x[3], v_in[3], v_out[3];
  };
  std::vector<Hit> hits;
  double t0 = 0.0;
  void begin_drift(double start, double T, const double *g) override
  {
    t0 = start;
    Wall::begin_drift(start, T, g);
  }
  SourceResult resolve(int i, double t, int which, const double *x, double *v, double *w,
                       double mass, double radius, const SourceContact &c) override
  {
    Hit h;
    h.t = t0 + t;
    h.i = i;
    for (int k = 0; k < 3; k++) {
      h.x[k] = x[k];
      h.v_in[k] = v[k];
    }
    SourceResult r = Wall::resolve(i, t, which, x, v, w, mass, radius, c);
    for (int k = 0; k < 3; k++) h.v_out[k] = v[k];
    hits.push_back(h);
    return r;
  }
};

WallSurface plane(double pz, double nz)
{
  WallSurface s;
  s.kind = WallSurface::PLANE;
  s.p[2] = pz;
  s.n[0] = s.n[1] = 0.0;
  s.n[2] = nz;
  return s;
}

void one_ball(EventEngine &e, double z, double R = 0.5)
{
  e.resize(1);
  e.x = {0.0, 0.0, z};
  e.v = {0.0, 0.0, 0.0};
  e.w = {0.0, 0.0, 0.0};
  e.radius[0] = R;
  e.mass[0] = 1.0;
  e.type[0] = 1;
  const double lo[3] = {-10, -10, -10}, hi[3] = {10, 10, 10};
  const bool per[3] = {false, false, false};
  e.set_box(lo, hi, per);
}

// spheres at pos (3 per sphere), velocities uniform in [-1, 1) from rng, no spin, type 1, in
// the non-periodic box [-5, 5]^2 x [-5, 6]; radius 0.5 and mass 1 (callers may change them)
void load_spheres(EventEngine &e, const std::vector<double> &pos, std::mt19937_64 &rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = static_cast<int>(pos.size() / 3);
  e.resize(n);
  for (int i = 0; i < n; i++) {
    for (int d = 0; d < 3; d++) {
      e.x[3 * i + d] = pos[3 * i + d];
      e.v[3 * i + d] = u(rng);
      e.w[3 * i + d] = 0.0;
    }
    e.radius[i] = 0.5;
    e.mass[i] = 1.0;
    e.type[i] = 1;
  }
  const double lo[3] = {-5, -5, -5}, hi[3] = {5, 5, 6};
  const bool per[3] = {false, false, false};
  e.set_box(lo, hi, per);
}

// the coefficients of one sphere type (e_n, e_t)
CoeffTable one_type(double en, double et)
{
  CoeffTable c;
  c.resize(1);
  c.en[3] = en;
  c.et[3] = et;
  return c;
}

}    // namespace

TEST(Root, QuadraticContactCases)
{
  // f = 1 - t^2 / 2 (falling from rest): contact at sqrt(2)
  EXPECT_NEAR(quadratic_contact(1.0, 0.0, -1.0, 10.0), std::sqrt(2.0), 1e-15);
  // closing linearly
  EXPECT_DOUBLE_EQ(quadratic_contact(2.0, -4.0, 0.0, 10.0), 0.5);
  // closed and closing: at once; closed and opening without acceleration: never
  EXPECT_EQ(quadratic_contact(-1e-12, -1.0, 0.0, 10.0), 0.0);
  EXPECT_LT(quadratic_contact(-1e-12, 1.0, 0.0, 10.0), 0.0);
  // touching and opening under acceleration towards the wall: back after 2 f1 / |f2|
  EXPECT_NEAR(quadratic_contact(0.0, 3.0, -2.0, 10.0), 3.0, 1e-15);
  // decelerated before touching
  EXPECT_LT(quadratic_contact(1.0, -1.0, 4.0, 10.0), 0.0);
  // beyond the window
  EXPECT_LT(quadratic_contact(1.0, 0.0, -1.0, 1.0), 0.0);
  // tiny gap, fast approach: no cancellation
  EXPECT_NEAR(quadratic_contact(1e-14, -1.0, -1.0, 1.0) / 1e-14, 1.0, 1e-12);
}

TEST(Root, BoundedSearchFindsFirstRootOfOscillatingGap)
{
  // f(t) = 2 - 0.3 t - sin(3 t): roots found by a fine scan plus bisection (independent)
  auto f = [](double t) {
    return 2.0 - 0.3 * t - std::sin(3.0 * t);
  };
  auto fd = [&](double t, double &v, double &d) {
    v = f(t);
    d = -0.3 - 3.0 * std::cos(3.0 * t);
  };
  double a = 0.0, ref = -1.0;
  for (double t = 0.0; t < 20.0; t += 1e-4)
    if (f(t) > 0.0 && f(t + 1e-4) <= 0.0) {
      double lo = t, hi = t + 1e-4;
      for (int k = 0; k < 100; k++) {
        const double m = 0.5 * (lo + hi);
        (f(m) > 0.0 ? lo : hi) = m;
      }
      ref = lo;
      break;
    }
  ASSERT_GT(ref, 0.0);
  RootSearch r = bounded_contact(fd, a, 20.0, 9.0, 1e-13);
  EXPECT_FALSE(r.recheck);
  EXPECT_NEAR(r.t, ref, 1e-12);
  // a window that ends before the root: no contact
  EXPECT_LT(bounded_contact(fd, 0.0, ref - 1e-3, 9.0, 1e-13).t, 0.0);
  // an iteration budget too small gives a recheck time before the root
  r = bounded_contact(fd, 0.0, 20.0, 9.0, 1e-13, 2);
  EXPECT_TRUE(r.recheck);
  EXPECT_LT(r.t, ref);
}

TEST(WallMotion, TranslationStopsAndOscillationIsExact)
{
  WallMotion m;
  m.kind = WallMotion::TRANSLATE;
  m.vel[0] = 2.0;
  m.tstop = 1.5;
  double d[3], u[3];
  m.displacement(1.0, d);
  EXPECT_DOUBLE_EQ(d[0], 2.0);
  m.displacement(10.0, d);
  EXPECT_DOUBLE_EQ(d[0], 3.0);
  m.velocity(2.0, u);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_DOUBLE_EQ(m.kink(1.0, 2.0), 1.5);
  WallMotion o;
  o.kind = WallMotion::OSCILLATE;
  o.axis[2] = 1.0;
  o.amplitude = 0.1;
  o.omega = 5.0;
  o.phase = 0.3;
  o.displacement(0.7, d);
  EXPECT_DOUBLE_EQ(d[2], 0.1 * std::sin(5.0 * 0.7 + 0.3));
  o.velocity(0.7, u);
  EXPECT_DOUBLE_EQ(u[2], 0.5 * std::cos(5.0 * 0.7 + 0.3));
  const double n[3] = {0.0, 0.6, 0.8};
  EXPECT_NEAR(o.accel_bound(n), 0.1 * 25.0 * 0.8, 1e-15);
}

// A ball dropped on a static floor: impact times and rebound speeds follow the closed form to
// round-off; the flight times sum to sqrt(2 h0 / g) (1 + e) / (1 - e); the ball then stays on
// the floor, below the rest-guard height, for 1e6 steps.
// The engine predicts no contact with a wall that a sphere's shell cannot reach (a plane at
// rest, or oscillating anywhere in its stroke); the bounces below start beyond the shell, so
// they also check that such contacts are predicted once the shell comes near.
TEST(WallGate, ShellReachOfPlanes)
{
  Wall wall;
  wall.surfaces = {plane(0.0, 1.0)};
  wall.init_tallies();
  const double R = 0.5, margin = 0.25;
  const double far[3] = {0.0, 0.0, R + margin + 1e-6}, near[3] = {0.0, 0.0, R + margin - 1e-6};
  EXPECT_FALSE(wall.may_reach(far, R, margin));
  EXPECT_TRUE(wall.may_reach(near, R, margin));
  const double behind[3] = {0.0, 0.0, -3.0};
  EXPECT_TRUE(wall.may_reach(behind, R, margin));    // reported, never ignored
  wall.motion.kind = WallMotion::OSCILLATE;
  wall.motion.axis[2] = 1.0;
  wall.motion.amplitude = 0.2;
  wall.motion.omega = 3.0;
  EXPECT_TRUE(wall.may_reach(far, R, margin));    // the plate rises up to 0.2
  const double above[3] = {0.0, 0.0, R + margin + 0.2 + 1e-6};
  EXPECT_FALSE(wall.may_reach(above, R, margin));
  wall.motion.kind = WallMotion::TRANSLATE;
  EXPECT_TRUE(wall.may_reach(above, R, margin));    // (not bounded: always predicted)
  WallSurface cyl;
  cyl.kind = WallSurface::CYLINDER;
  cyl.radius = 100.0;
  wall.surfaces = {cyl};
  wall.init_tallies();
  wall.motion.kind = WallMotion::STATIC;
  EXPECT_TRUE(wall.may_reach(above, R, margin));
}

TEST(WallBounce, StaticFloorClosedForm)
{
  const double g = 1.0, e = 0.8, R = 0.5, h0 = 1.0;
  EventEngine eng;
  one_ball(eng, R + h0, R);
  RecordingWall wall;
  wall.surfaces = {plane(0.0, 1.0)};
  wall.en = e;
  eng.add_source(&wall);
  const double gv[3] = {0.0, 0.0, -g};
  const double dt = 0.37;
  double t = 0.0;
  int step = 0;
  while (wall.hits.size() < 60 && step < 100000) {
    eng.step(dt, gv, t);
    t += dt;
    step++;
  }
  ASSERT_GE(wall.hits.size(), 40u);
  const double u1 = std::sqrt(2.0 * g * h0);
  const double vrest = std::sqrt(2.0 * g * wall.rest * R);
  double tk = std::sqrt(2.0 * h0 / g), uk = u1;
  int k = 0;
  for (; k < static_cast<int>(wall.hits.size()) && e * uk >= vrest; k++) {
    const auto &h = wall.hits[k];
    EXPECT_NEAR(h.t, tk, 2e-14 * (k + 1) * tk) << "impact " << k;
    EXPECT_NEAR(-h.v_in[2], uk, 1e-13 * (k + 1)) << "impact " << k;
    EXPECT_NEAR(h.v_out[2], e * uk, 1e-13 * (k + 1)) << "impact " << k;
    // rebound height e^(2k) h0
    EXPECT_NEAR(h.v_out[2] * h.v_out[2] / (2.0 * g), std::pow(e, 2.0 * (k + 1)) * h0,
                1e-12 * (k + 1));
    tk += 2.0 * e * uk / g;
    uk *= e;
  }
  EXPECT_GT(k, 15);
  // the rest of the bounces is shorter than the remaining geometric tail
  const double total = std::sqrt(2.0 * h0 / g) * (1.0 + e) / (1.0 - e);
  EXPECT_NEAR(wall.hits[k].t, total, 2.0 * uk / g / (1.0 - e) + 1e-12);
  // resting: hops of at most the guard height h = rest R for 1e6 steps
  double zmax = 0.0, zmin = 1e300;
  wall.hits.clear();
  for (int s = 0; s < 1000000; s++) {
    eng.step(0.05, gv, t);
    t += 0.05;
    zmax = std::max(zmax, eng.x[2] - R);
    zmin = std::min(zmin, eng.x[2] - R);
  }
  EXPECT_GE(zmin, -1e-12);
  EXPECT_LE(zmax, wall.rest * R * (1.0 + 1e-9));
  // hops every 2 v_rest / g
  EXPECT_NEAR(static_cast<double>(wall.hits.size()), 0.05e6 / (2.0 * vrest / g), 2.0);
}

TEST(WallBounce, ElasticBouncingConservesEnergy)
{
  const double g = 1.0, R = 0.5, h0 = 1.0;
  EventEngine eng;
  one_ball(eng, R + h0, R);
  Wall wall;
  wall.surfaces = {plane(0.0, 1.0)};
  eng.add_source(&wall);
  const double gv[3] = {0.0, 0.0, -g};
  double t = 0.0;
  const double period = 2.0 * std::sqrt(2.0 * h0 / g);
  const double dt = 37.3 * period;
  int64_t bounces = 0;
  while (bounces < 1000000) {
    bounces += eng.step(dt, gv, t).source_events;
    t += dt;
  }
  const double E = 0.5 * dot3(&eng.v[0], &eng.v[0]) + g * (eng.x[2] - R);
  // round-off accumulates over the ~1.5e7 sub-drifts of this run: about 1e-16 each
  EXPECT_NEAR(E / (g * h0), 1.0, 2e-9);
  EXPECT_NEAR(static_cast<double>(bounces), std::floor(t / period + 0.5), 1.0);
}

// A sliding, spinning ball against a rough floor that itself slides: the tangential impulse
// uses the contact-point velocity relative to the moving surface.
TEST(WallBounce, RoughMovingFloorClosedForm)
{
  const double R = 0.5, en = 0.7, et = -0.4, U = 0.3;
  const double vx = 1.3, vz = -2.0, wy = 4.0;
  EventEngine eng;
  one_ball(eng, R + 0.2, R);
  eng.v = {vx, 0.0, vz};
  eng.w = {0.0, wy, 0.0};
  EngineParams p;
  p.spin = true;
  eng.set_params(p);
  Wall wall;
  wall.surfaces = {plane(0.0, 1.0)};
  wall.motion.kind = WallMotion::TRANSLATE;
  wall.motion.vel[0] = U;    // moving in its own plane: the gap does not change
  wall.en = en;
  wall.et = et;
  eng.add_source(&wall);
  eng.step(0.2, nullptr, 0.0);
  // closed form: u_x = vx - U - R wy is multiplied by e_t, with I = 2/5 m R^2
  const double ux = vx - U - R * wy;
  EXPECT_NEAR(eng.v[0], vx - (2.0 / 7.0) * (1.0 - et) * ux, 1e-14);
  EXPECT_NEAR(eng.w[1], wy + (5.0 / (7.0 * R)) * (1.0 - et) * ux, 1e-14);
  EXPECT_NEAR(eng.v[2], -en * vz, 1e-14);
  EXPECT_NEAR(eng.v[0] - U - R * eng.w[1], et * ux, 1e-14);
  // momentum given to the wall
  EXPECT_NEAR(wall.impulse_total[2], (1.0 + en) * vz, 1e-14);
}

// A translation that stops within a step, at an absolute time where converting between the
// motion's clock (time since the wall's origin) and the step's loses the last bit: the search
// must still advance past the stop (it used to loop forever there, hanging the seed study's
// compression when the side walls stopped).
TEST(WallMotion, StopAtRoundOffEdgeOfTheStep)
{
  const double origin = 4.7991443953692876, U = 0.002, T = 2e-4;
  int checked = 0;
  for (int k = 0; k < 200; k++) {
    const double tstop = 0.001 + k * 1.37e-5;
    EventEngine eng;
    one_ball(eng, 0.5 + U * tstop + 1e-7, 0.5);    // just above the plate where it stops
    eng.v[2] = -1e-3;
    Wall wall;
    wall.surfaces = {plane(0.0, 1.0)};
    wall.motion.kind = WallMotion::TRANSLATE;
    wall.motion.vel[2] = U;
    wall.motion.tstop = tstop;
    wall.origin = origin;
    wall.en = 0.9;
    wall.et = 1.0;
    eng.add_source(&wall);
    const double t0 = origin + tstop;    // the stop at the start of the step, within round-off
    if ((t0 - origin) < tstop) checked++;
    eng.step(T, nullptr, t0);
    eng.step(T, nullptr, t0 + T);
    double d[3];
    wall.displacement(t0 + 2 * T, d);
    EXPECT_NEAR(d[2], U * tstop, 1e-15);
    EXPECT_GE(eng.x[2] - 0.5 - d[2], -1e-12);
  }
  EXPECT_GT(checked, 50);    // the round-off edge was hit
}

// A ball on a sinusoidally vibrated plate against the bouncing-ball map computed here with its
// own root finding (scan and bisection on the exact gap).
TEST(WallVibrated, BouncingBallMap)
{
  const double g = 1.0, R = 0.5, e = 0.6, w = 2.0 * M_PI, A = 3.0 * g / (w * w);    // Gamma 3
  const double phase = 0.4;
  EventEngine eng;
  one_ball(eng, R + 0.3, R);
  RecordingWall wall;
  wall.surfaces = {plane(0.0, 1.0)};
  wall.motion.kind = WallMotion::OSCILLATE;
  wall.motion.axis[2] = 1.0;
  wall.motion.amplitude = A;
  wall.motion.omega = w;
  wall.motion.phase = phase;
  wall.en = e;
  wall.rest = 0.0;
  eng.add_source(&wall);
  const double gv[3] = {0.0, 0.0, -g};
  double t = 0.0;
  const double dt = 0.0137;
  while (wall.hits.size() < 12 && t < 200.0) {
    eng.step(dt, gv, t);
    t += dt;
  }
  ASSERT_EQ(wall.hits.size(), 12u);
  // the map
  auto zp = [&](double s) {
    return A * std::sin(w * s + phase);
  };
  auto vp = [&](double s) {
    return A * w * std::cos(w * s + phase);
  };
  double tb = 0.0, zb = R + 0.3, vb = 0.0;
  for (int k = 0; k < 12; k++) {
    auto gapf = [&](double s) {
      const double h = s - tb;
      return zb + vb * h - 0.5 * g * h * h - R - zp(s);
    };
    const double hstep = 1e-4;
    double s = tb + 1e-9;
    while (!(gapf(s) > 0.0 && gapf(s + hstep) <= 0.0)) s += hstep;
    double lo = s, hi = s + hstep;
    for (int it = 0; it < 200; it++) {
      const double m = 0.5 * (lo + hi);
      (gapf(m) > 0.0 ? lo : hi) = m;
    }
    const double ti = 0.5 * (lo + hi);
    const double vin = vb - g * (ti - tb);
    const double vout = vp(ti) - e * (vin - vp(ti));
    const auto &h = wall.hits[k];
    EXPECT_NEAR(h.t, ti, 1e-9 * (1 << k)) << "impact " << k;
    EXPECT_NEAR(h.v_in[2], vin, 1e-8 * (1 << k)) << "impact " << k;
    EXPECT_NEAR(h.v_out[2], vout, 1e-8 * (1 << k)) << "impact " << k;
    tb = ti;
    zb = R + zp(ti);
    vb = vout;
  }
}

// Wall::predict bounds an oscillating plane's phase from a recent reference to rule planes out
// without a sine of its own, and says how long a sphere it ruled out stays clear. Neither may
// miss a contact: many successive predictions at times that reuse the reference (up to its
// span) for spheres just above a vibrated plate and just below a vibrated lid, against a fine
// scan of the exact gap over each window and up to each clear time.
TEST(WallVibrated, PredictionsNeverMissAContactOfAnOscillatingPlane)
{
  const double R = 0.5, w = 2.0 * M_PI * 3.0, A = 0.05, g = 1.0;
  Wall wall;
  wall.surfaces = {plane(0.0, 1.0), plane(2.0 * R + 0.1, -1.0)};
  wall.motion.kind = WallMotion::OSCILLATE;
  wall.motion.axis[2] = 1.0;
  wall.motion.amplitude = A;
  wall.motion.omega = w;
  wall.motion.phase = 0.7;
  const double gv[3] = {0.0, 0.0, -g}, t0 = 0.37;
  wall.begin_drift(t0, 0.01, gv);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto plate = [&](double tau) {    // base plate height at drift time tau
    return A * std::sin(w * (t0 + tau) + 0.7);
  };
  int contacts = 0, none = 0, beyond = 0, deferred = 0;
  double t = 0.0;
  for (int k = 0; k < 4000; k++) {
    t += u(rng) * 0.02 / w;    // a few per reference span
    const double L = (0.01 + 0.2 * u(rng)) / w;
    double x[3] = {0.0, 0.0, 0.0}, v[3] = {0.0, 0.0, 0.0};
    // just above the base or just below the lid, gaps up to 2 A, speeds up to 2 A w
    const bool base = u(rng) < 0.5;
    const double gap = 2.0 * A * u(rng) * u(rng);
    x[2] = base ? plate(t) + R + gap : plate(t) + 2.0 * R + 0.1 - R - gap;
    v[2] = (2.0 * u(rng) - 1.0) * 2.0 * A * w;
    int which = -99;
    const double tc = wall.predict(0, t, t + L, x, v, R, which);
    // the exact gaps over the window, scanned finely: the first closing crossing
    double first = -1.0, deepest = 1e300;
    const int nscan = 4000;
    for (int m = 0; m <= nscan; m++) {
      const double tau = t + L * m / nscan, h = tau - t;
      const double z = x[2] + v[2] * h - 0.5 * g * h * h;
      const double gb = z - R - plate(tau), gl = plate(tau) + 2.0 * R + 0.1 - z - R;
      const double gmin = std::min(gb, gl);
      deepest = std::min(deepest, gmin);
      if (first < 0.0 && gmin < -1e-9) first = tau;
    }
    // the same with the search allowed to wait for a next event within the window: either the
    // same contact or a re-check time before any contact
    {
      const double clear0 = wall.clear_until();
      wall.defer = t + u(rng) * L;
      int which2 = -99;
      const double tc2 = wall.predict(0, t, t + L, x, v, R, which2);
      wall.defer = 1e300;
      if (which2 == EventSource::RECHECK && which != EventSource::RECHECK) {
        deferred++;
        EXPECT_GT(tc2, t);
        if (first >= 0.0) EXPECT_LE(tc2, first) << "deferred past a contact, prediction " << k;
      } else {
        EXPECT_EQ(tc2, tc) << "prediction " << k;
        EXPECT_EQ(which2, which) << "prediction " << k;
      }
      wall.predict(0, t, t + L, x, v, R, which2);    // (clear_until as before)
      EXPECT_EQ(wall.clear_until(), clear0);
    }
    if (first >= 0.0) {
      contacts++;
      ASSERT_GE(tc, 0.0) << "missed contact, prediction " << k << " t " << t;
      if (which != EventSource::RECHECK) EXPECT_LE(tc, first + 1e-12);
    } else if (deepest > 1e-9) {
      none++;
      EXPECT_TRUE(tc < 0.0 || which == EventSource::RECHECK) << "prediction " << k;
    }
    // without contact the wall may say the sphere stays clear beyond the window: the exact gap
    // stays open until then
    if (tc < 0.0) {
      const double clear = wall.clear_until();
      ASSERT_GE(clear, t + L);
      if (clear > t + 1.5 * L) beyond++;
      const double span = std::min(clear, t + 5.0 / w) - t;
      for (int m = 0; m <= nscan; m++) {
        const double tau = t + span * m / nscan, h = tau - t;
        const double z = x[2] + v[2] * h - 0.5 * g * h * h;
        const double gb = z - R - plate(tau), gl = plate(tau) + 2.0 * R + 0.1 - z - R;
        ASSERT_GT(std::min(gb, gl), 0.0) << "closes before its clear time, prediction " << k;
      }
    }
  }
  EXPECT_GT(contacts, 300);
  EXPECT_GT(none, 500);
  EXPECT_GT(beyond, 200);
  EXPECT_GT(deferred, 100);
}

// A source's search may wait until the sphere's next event (EngineParams::defer_sources); it
// only moves work, never a contact: a shaken monolayer between a vibrated base and lid (as the
// seed study's) with side walls, rough and inelastic, run with and without deferral, must give
// the same collisions and states to the last bit.
TEST(WallVibrated, DeferredSearchesChangeNoBit)
{
  const double R = 0.5, w = 2.0 * M_PI * 2.0, A = 4.5 / (w * w);    // Gamma 4.5 at g = 1
  std::vector<double> pos;
  for (double y = -3.9; y < 4.0; y += 1.04)
    for (double x = -3.9; x < 4.0; x += 1.04) pos.insert(pos.end(), {x, y, R + 0.02});
  int64_t coll[2] = {0, 0}, walls[2] = {0, 0};
  std::vector<double> xs[2], vs[2], ws[2];
  for (int k = 0; k < 2; k++) {
    EventEngine eng;
    std::mt19937_64 rng(3);
    load_spheres(eng, pos, rng);
    for (int i = 0; i < eng.n; i++) {
      eng.v[3 * i + 2] *= 0.1;
      if (i % 5 == 0) eng.radius[i] = 0.35;
    }
    CoeffTable coeffs = one_type(0.5, 0.9);
    eng.set_coeffs(&coeffs);
    EngineParams p;
    p.tc = 1e-3;
    p.defer_sources = k == 0;
    eng.set_params(p);
    Wall plates, sides;
    plates.surfaces = {plane(0.0, 1.0), plane(2.0 * R + 0.1, -1.0)};
    plates.motion.kind = WallMotion::OSCILLATE;
    plates.motion.axis[2] = 1.0;
    plates.motion.amplitude = A;
    plates.motion.omega = w;
    plates.en = 0.9;
    plates.et = 0.9;
    for (int d = 0; d < 2; d++)
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        WallSurface s;
        s.n[0] = s.n[1] = s.n[2] = 0.0;
        s.n[d] = -sgn;
        s.p[d] = 4.5 * sgn;
        sides.surfaces.push_back(s);
      }
    eng.add_source(&plates);
    eng.add_source(&sides);
    const double g[3] = {0.0, 0.0, -1.0}, dt = 0.01;
    for (int s = 0; s < 3000; s++) {
      const StepStats st = eng.step(dt, g, s * dt);
      coll[k] += st.collisions;
      walls[k] += st.source_events;
    }
    xs[k] = eng.x;
    vs[k] = eng.v;
    ws[k] = eng.w;
  }
  EXPECT_GT(coll[0], 500);
  EXPECT_GT(walls[0], 5000);
  EXPECT_EQ(coll[1], coll[0]);
  EXPECT_EQ(walls[1], walls[0]);
  EXPECT_EQ(xs[1], xs[0]);
  EXPECT_EQ(vs[1], vs[0]);
  EXPECT_EQ(ws[1], ws[0]);
}

// A completely inelastic ball on a vibrated plate lifts off only when A w^2 / g > 1.
TEST(WallVibrated, InelasticBallLiftsOffAboveGammaOne)
{
  auto max_height = [](double Gamma) {
    const double g = 1.0, R = 0.5, w = 2.0 * M_PI, A = Gamma * g / (w * w);
    EventEngine eng;
    one_ball(eng, R + 1e-3, R);
    Wall wall;
    wall.surfaces = {plane(0.0, 1.0)};
    wall.motion.kind = WallMotion::OSCILLATE;
    wall.motion.axis[2] = 1.0;
    wall.motion.amplitude = A;
    wall.motion.omega = w;
    wall.en = 0.0;
    wall.rest = 1e-9;
    eng.add_source(&wall);
    const double gv[3] = {0.0, 0.0, -g};
    double t = 0.0, hmax = 0.0;
    const double dt = 1e-3;
    for (int s = 0; s < 10000; s++) {
      eng.step(dt, gv, t);
      t += dt;
      double d[3];
      wall.displacement(t, d);
      if (t > 2.0) hmax = std::max(hmax, eng.x[2] - R - d[2]);
    }
    return hmax / A;
  };
  EXPECT_LT(max_height(0.98), 1e-5);
  EXPECT_LT(max_height(0.9), 1e-5);
  EXPECT_GT(max_height(1.05), 1e-3);
  EXPECT_GT(max_height(1.5), 1e-1);
}

// Containers under gravity and shaking hold their spheres for 1e6 steps: a closed box, a
// capped cylinder shaken sideways and a rotating rough drum. Checked every 1000 steps: no
// sphere behind a wall, no pair overlap beyond 1e-10 of a diameter.
TEST(WallContainers, HoldSpheresFor1e6Steps)
{
  for (int scene = 0; scene < 3; scene++) {
    EventEngine eng;
    std::mt19937_64 rng(17 + scene);
    std::vector<double> pos;
    for (double z = 1.0; z < 4.0; z += 1.1)
      for (double y = -1.65; y < 1.7; y += 1.1)
        for (double x = -1.65; x < 1.7; x += 1.1) {
          if (scene > 0 && x * x + y * y > 2.9 * 2.9) continue;
          pos.insert(pos.end(), {x, y, z});
        }
    load_spheres(eng, pos, rng);
    const int n = eng.n;
    for (int i = 0; i < n; i++) {
      eng.radius[i] = (i % 4 == 0) ? 0.35 : 0.5;
      eng.mass[i] = std::pow(eng.radius[i], 3);
    }
    CoeffTable coeffs = one_type(0.7, 0.4);
    eng.set_coeffs(&coeffs);
    // dense beds under gravity need a collapse guard for wedged spheres (a sphere squeezed
    // between a wall and its neighbours): the TC model keeps rapid sequences elastic
    EngineParams p;
    p.vmin = 1e-4;
    p.tc = 1e-3;
    p.spin = true;
    eng.set_params(p);
    Wall box, side;
    double g[3] = {0.0, 0.0, -1.0};
    WallSurface cyl;
    cyl.kind = WallSurface::CYLINDER;
    cyl.radius = 3.0;
    cyl.inside = true;
    if (scene == 0) {
      // closed box [-2.5, 2.5]^2 x [0, 5] shaken vertically at Gamma = 3
      for (int d = 0; d < 3; d++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
          WallSurface s;
          s.n[0] = s.n[1] = s.n[2] = 0.0;
          s.n[d] = -sgn;
          s.p[d] = d == 2 ? (sgn < 0 ? 0.0 : 5.0) : 2.5 * sgn;
          box.surfaces.push_back(s);
        }
      box.motion.kind = WallMotion::OSCILLATE;
      box.motion.axis[2] = 1.0;
      box.motion.omega = 2.0 * M_PI;
      box.motion.amplitude = 3.0 / (box.motion.omega * box.motion.omega);
    } else {
      // cylinder of radius 3 along z with a floor and a lid
      box.surfaces = {plane(0.0, 1.0), plane(5.0, -1.0)};
      side.surfaces = {cyl};
      if (scene == 1) {
        side.motion.kind = WallMotion::OSCILLATE;
        side.motion.axis[0] = 1.0;
        side.motion.omega = 2.0 * M_PI;
        side.motion.amplitude = 2.0 / (side.motion.omega * side.motion.omega);
        g[0] = -0.5;    // tilted gravity: presses the bed on the side wall too
      } else {
        // drum: the axis horizontal would need caps across x; here gravity lies in the
        // cross-section and the rough side wall turns
        side.surfaces[0].spin = 0.4;
        g[0] = 0.0;
        g[1] = -1.0;
        g[2] = 0.0;
        side.et = 0.2;
      }
      side.en = 0.8;
    }
    box.en = 0.8;
    box.et = 0.5;
    eng.add_source(&box);
    if (scene > 0) eng.add_source(&side);
    const int nsteps = getenv("HS_STEPS") ? atoi(getenv("HS_STEPS")) : 1000000;
    double t = 0.0, worst_wall = 1e300, worst_pair = 1e300;
    int64_t wall_events = 0;
    const double dt = 0.01;
    for (int s = 0; s < nsteps; s++) {
      StepStats st = eng.step(dt, g, t);
      ASSERT_FALSE(st.aborted) << "scene " << scene << " step " << s << " pairs " << st.collisions
                               << " walls " << st.source_events << " rechecks " << st.rechecks
                               << " busiest " << st.max_events_index << " with " << st.max_events;
      t += dt;
      wall_events += st.source_events;
      if (s % 1000 != 999) continue;
      for (int i = 0; i < n; i++) {
        worst_wall = std::min(worst_wall, -box.penetration(i, &eng.x[3 * i], eng.radius[i], t));
        if (scene > 0)
          worst_wall = std::min(worst_wall, -side.penetration(i, &eng.x[3 * i], eng.radius[i], t));
        for (int j = i + 1; j < n; j++) {
          double d[3] = {eng.x[3 * j] - eng.x[3 * i], eng.x[3 * j + 1] - eng.x[3 * i + 1],
                         eng.x[3 * j + 2] - eng.x[3 * i + 2]};
          const double c = eng.radius[i] + eng.radius[j];
          worst_pair = std::min(worst_pair, (std::sqrt(dot3(d, d)) - c) / c);
        }
      }
    }
    EXPECT_GE(worst_wall, 0.0) << "scene " << scene;
    EXPECT_GT(worst_pair, -1e-10) << "scene " << scene;
    EXPECT_GT(wall_events, 10000) << "scene " << scene;
    EXPECT_EQ(box.nviolations + side.nviolations, 0) << "scene " << scene;
  }
}

namespace {

WallSurface disk(double rout, double rin)
{
  WallSurface s;
  s.kind = WallSurface::DISK;
  s.radius = rout;
  s.rin = rin;
  return s;
}

WallSurface rim(double a, double z = 0.0)
{
  WallSurface s;
  s.kind = WallSurface::RIM;
  s.radius = a;
  s.p[2] = z;
  return s;
}

// a single sphere of radius R at x with velocity v, free flight (no gravity) for T
std::vector<RecordingWall::Hit> fly(RecordingWall &wall, const double *x, const double *v, double R,
                                    double T, const double *g = nullptr, double *xend = nullptr,
                                    double *vend = nullptr)
{
  EventEngine eng;
  one_ball(eng, 0.0, R);
  for (int k = 0; k < 3; k++) {
    eng.x[k] = x[k];
    eng.v[k] = v[k];
  }
  eng.add_source(&wall);
  const int n = 20;
  for (int s = 0; s < n; s++) eng.step(T / n, g, s * T / n);
  if (xend)
    for (int k = 0; k < 3; k++) xend[k] = eng.x[k];
  if (vend)
    for (int k = 0; k < 3; k++) vend[k] = eng.v[k];
  return wall.hits;
}

}    // namespace

// A disk with a hole: spheres over the annulus bounce off either face at the closed-form
// time; spheres over the hole or beyond the edge pass; a sphere grazing the edge bounces off
// the rim as off a point.
TEST(WallDisk, FacesHoleAndRim)
{
  const double R = 0.5, Rout = 3.0, Rin = 1.2;
  auto make = [&](RecordingWall &w) {
    w.surfaces = {disk(Rout, Rin), rim(Rout), rim(Rin)};
    w.rest = 0.0;
  };
  {
    // from above, over the annulus, under gravity: lands after sqrt(2 h / g)
    RecordingWall w;
    make(w);
    const double x[3] = {2.0, 0.3, R + 1.0}, v[3] = {0, 0, 0}, g[3] = {0, 0, -1};
    auto hits = fly(w, x, v, R, 2.0, g);
    ASSERT_GE(hits.size(), 1u);
    EXPECT_NEAR(hits[0].t, std::sqrt(2.0), 1e-14);
    EXPECT_NEAR(hits[0].v_out[2], std::sqrt(2.0), 1e-14);
  }
  {
    // from below, moving up: touches the lower face at z = -R
    RecordingWall w;
    make(w);
    const double x[3] = {0.0, -2.1, -R - 0.7}, v[3] = {0.1, 0, 2.0};
    auto hits = fly(w, x, v, R, 1.0);
    ASSERT_EQ(hits.size(), 1u);
    EXPECT_NEAR(hits[0].t, 0.35, 1e-14);
    EXPECT_NEAR(hits[0].v_out[2], -2.0, 1e-14);
  }
  {
    // through the hole and past the outer edge: no contact at all
    RecordingWall w1, w2;
    make(w1);
    make(w2);
    const double x1[3] = {0.2, 0.1, 2.0}, x2[3] = {Rout + R + 0.01, 0.0, 2.0}, v[3] = {0, 0, -2.0};
    double xe[3];
    EXPECT_EQ(fly(w1, x1, v, R, 3.0, nullptr, xe).size(), 0u);
    EXPECT_NEAR(xe[2], -4.0, 1e-12);
    EXPECT_EQ(fly(w2, x2, v, R, 3.0).size(), 0u);
  }
  {
    // grazing the outer edge: contact with the rim when the centre is R from the circle
    RecordingWall w;
    make(w);
    const double off = 0.3 * R, z0 = 2.0, speed = 2.0;
    const double x[3] = {Rout + off, 0.0, z0}, v[3] = {0, 0, -speed};
    auto hits = fly(w, x, v, R, 2.0);
    ASSERT_GE(hits.size(), 1u);
    const double zc = std::sqrt(R * R - off * off);
    EXPECT_NEAR(hits[0].t, (z0 - zc) / speed, 1e-12);
    // elastic reflection about the rim normal n = (-off, 0, -zc) / R
    const double n[3] = {-off / R, 0.0, -zc / R};
    const double vn = dot3(v, n);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(hits[0].v_out[k], v[k] - 2.0 * vn * n[k], 1e-12);
  }
}

// A finite open tube: contacts on the inner and outer sides at closed-form times, free passage
// out of its ends, and the rim of an end met head-on.
TEST(WallTube, SidesEndsAndRim)
{
  const double R = 0.5, Rc = 2.0, Lt = 4.0;
  auto make = [&](RecordingWall &w) {
    WallSurface t;
    t.kind = WallSurface::TUBE;
    t.radius = Rc;
    t.length = Lt;
    w.surfaces = {t, rim(Rc, 0.0), rim(Rc, Lt)};
    w.rest = 0.0;
  };
  {
    RecordingWall w;
    make(w);
    const double x[3] = {0.0, 0.0, 2.0}, v[3] = {1.5, 0.0, 0.0};
    auto hits = fly(w, x, v, R, 1.5);
    ASSERT_GE(hits.size(), 1u);
    EXPECT_NEAR(hits[0].t, (Rc - R) / 1.5, 1e-14);
    EXPECT_NEAR(hits[0].v_out[0], -1.5, 1e-14);
  }
  {
    RecordingWall w;
    make(w);
    const double x[3] = {0.0, 5.0, 1.0}, v[3] = {0.0, -2.0, 0.0};
    auto hits = fly(w, x, v, R, 1.5);
    ASSERT_GE(hits.size(), 1u);
    EXPECT_NEAR(hits[0].t, (5.0 - Rc - R) / 2.0, 1e-14);
    EXPECT_NEAR(hits[0].v_out[1], 2.0, 1e-14);
  }
  {
    // along the axis out of the open end, then sideways beyond it: no contact
    RecordingWall w;
    make(w);
    const double x[3] = {0.0, 0.0, 3.0}, v[3] = {1.0, 0.0, 2.0};
    auto hits = fly(w, x, v, R, 3.0);
    EXPECT_EQ(hits.size(), 0u);
  }
  {
    // head-on onto the rim of the upper end, centre on the tube wall's radius
    RecordingWall w;
    make(w);
    const double x[3] = {0.0, Rc, Lt + 2.0}, v[3] = {0.0, 0.0, -1.0};
    auto hits = fly(w, x, v, R, 3.0);
    ASSERT_GE(hits.size(), 1u);
    EXPECT_NEAR(hits[0].t, 2.0 - R, 1e-12);
    EXPECT_NEAR(hits[0].v_out[2], 1.0, 1e-12);
    EXPECT_NEAR(hits[0].v_out[1], 0.0, 1e-12);
  }
}

// A closed can (a tube capped by two disks) shaken sideways under gravity keeps its spheres.
TEST(WallContainers, CappedTubeHoldsSpheres)
{
  EventEngine eng;
  std::vector<double> pos;
  for (double z = 0.8; z < 3.5; z += 1.1)
    for (double y = -1.1; y < 1.2; y += 1.1)
      for (double x = -1.1; x < 1.2; x += 1.1)
        if (x * x + y * y < 1.5 * 1.5) pos.insert(pos.end(), {x, y, z});
  std::mt19937_64 rng(5);
  load_spheres(eng, pos, rng);
  const int n = eng.n;
  CoeffTable coeffs;
  coeffs.resize(1);
  coeffs.en[3] = 0.8;
  eng.set_coeffs(&coeffs);
  EngineParams p;
  p.vmin = 1e-4;
  p.tc = 1e-3;
  eng.set_params(p);
  Wall can;
  WallSurface tube;
  tube.kind = WallSurface::TUBE;
  tube.radius = 2.5;
  tube.length = 4.0;
  WallSurface bottom = disk(2.6, 0.0), top = disk(2.6, 0.0);
  top.p[2] = 4.0;
  can.surfaces = {tube, rim(2.5, 0.0), rim(2.5, 4.0), bottom, rim(2.6, 0.0), top, rim(2.6, 4.0)};
  can.motion.kind = WallMotion::OSCILLATE;
  can.motion.axis[0] = 1.0;
  can.motion.omega = 2.0 * M_PI;
  can.motion.amplitude = 2.0 / (can.motion.omega * can.motion.omega);
  can.en = 0.8;
  eng.add_source(&can);
  const double g[3] = {0.0, 0.0, -1.0};
  double t = 0.0, worst = 1e300;
  int64_t events = 0;
  for (int s = 0; s < 100000; s++) {
    const StepStats st = eng.step(0.01, g, t);
    ASSERT_FALSE(st.aborted) << "step " << s;
    events += st.source_events;
    t += 0.01;
    if (s % 100 != 99) continue;
    double d[3];
    can.displacement(t, d);
    for (int i = 0; i < n; i++) {
      const double xr = eng.x[3 * i] - d[0], yr = eng.x[3 * i + 1] - d[1], zr = eng.x[3 * i + 2];
      worst = std::min({worst, 2.5 - 0.5 - std::sqrt(xr * xr + yr * yr), zr - 0.5, 4.0 - 0.5 - zr});
    }
  }
  EXPECT_GT(worst, -1e-10);
  EXPECT_GT(events, 10000);
  EXPECT_EQ(can.nviolations, 0);
}

// A sphere resting in a hole smaller than itself, on the axis, under gravity: it sits on the
// rim (no stall at the non-smooth axis of the rim's gap, no fall through).
TEST(WallDisk, SphereRestsInSmallHole)
{
  const double R = 0.5, a = 0.3;
  EventEngine eng;
  const double zc = std::sqrt(R * R - a * a);
  one_ball(eng, zc + 0.2, R);
  Wall w;
  w.surfaces = {disk(2.0, a), rim(2.0), rim(a)};
  w.en = 0.5;
  eng.add_source(&w);
  const double g[3] = {0.0, 0.0, -1.0};
  double t = 0.0;
  for (int s = 0; s < 20000; s++) {
    const StepStats st = eng.step(0.01, g, t);
    ASSERT_FALSE(st.aborted);
    t += 0.01;
  }
  EXPECT_NEAR(eng.x[2], zc, 1e-3);
  EXPECT_GE(eng.x[2], zc - 1e-9);
  EXPECT_NEAR(eng.x[0], 0.0, 1e-9);
}
