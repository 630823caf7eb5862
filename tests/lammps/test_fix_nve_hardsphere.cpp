// Tests of fix nve/hardsphere through LAMMPS input, against analytic and independent results.

#include "hs_state.h"
#include "hs_testing.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "fix.h"
#include "modify.h"

#include <cmath>
#include <cstdio>

namespace {

class FixTest : public LAMMPSFixture {
 protected:
  void open_box(double half = 20.0)
  {
    const std::string h = std::to_string(half);
    commands({"units lj", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
              "region b block -" + h + " " + h + " -" + h + " " + h + " -" + h + " " + h,
              "create_box 1 b", "atom_modify sort 0 0.0", "thermo_modify norm no"});
  }
  // simple cubic gas of unit spheres, m^3 of them, at packing fraction eta, kT = 1
  void cubic_gas(int m, double eta, double en, double et, int seed = 8721)
  {
    const double L = std::cbrt(m * m * m * M_PI / (6.0 * eta));
    const double a = L / m;
    commands(
        {"units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
         "lattice sc " + std::to_string(1.0 / (a * a * a)),
         "region b block 0 " + std::to_string(m) + " 0 " + std::to_string(m) + " 0 " +
             std::to_string(m),
         "create_box 1 b", "create_atoms 1 box", "set type 1 diameter 1.0", "set type 1 mass 1.0",
         "thermo_modify norm no", "compute myke all ke",
         "velocity all create 1.0 " + std::to_string(seed) + " dist gaussian mom yes loop geom",
         "pair_style hardsphere",
         "pair_coeff 1 1 " + std::to_string(en) + " " + std::to_string(et)});
  }
  double fixvec(int k) { return lmp->modify->get_fix_by_id("hs")->compute_vector(k - 1); }
};

double dot(const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
void cross(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

}    // namespace

TEST_F(FixTest, TwoSpheresObliqueWithSpin)
{
  // sphere 1 (d = 1, m = 1) at the origin moving +x, sphere 2 (d = 2, m = 8) at (3.5, 0.9, 0):
  // contact distance 1.5, so they touch when the x gap is sqrt(1.5^2 - 0.9^2) = 1.2, at t = 2.3
  const double en = 0.6, et = 0.2;
  open_box();
  commands({"create_atoms 1 single 0 0 0", "create_atoms 1 single 3.5 0.9 0",
            "set atom 1 diameter 1.0", "set atom 2 diameter 2.0", "set atom 1 mass 1.0",
            "set atom 2 mass 8.0", "velocity all set 0 0 0", "set atom 1 vx 1.0",
            "set atom 1 omega 0.3 -0.5 2.0", "set atom 2 omega -1.0 0.4 0.7",
            "pair_style hardsphere",
            "pair_coeff 1 1 " + std::to_string(en) + " " + std::to_string(et),
            "fix hs all nve/hardsphere", "timestep 4.0", "run 1"});
  auto s = global_state(lmp);
  ASSERT_EQ(fixvec(2), 1.0);
  const double n[3] = {1.2 / 1.5, 0.9 / 1.5, 0.0};
  const double r1 = 0.5, r2 = 1.0, m1 = 1.0, m2 = 8.0;
  const double v1[3] = {1, 0, 0}, v2[3] = {0, 0, 0}, w1[3] = {0.3, -0.5, 2.0},
               w2[3] = {-1.0, 0.4, 0.7};
  auto relvel = [&](const double *va, const double *wa, const double *vb, const double *wb,
                    double *u) {
    double rw[3] = {r1 * wa[0] + r2 * wb[0], r1 * wa[1] + r2 * wb[1], r1 * wa[2] + r2 * wb[2]};
    cross(rw, n, u);
    for (int k = 0; k < 3; k++) u[k] += va[k] - vb[k];
  };
  double u0[3], u1[3];
  relvel(v1, w1, v2, w2, u0);
  relvel(&s[3], &s[6], &s[12], &s[15], u1);
  const double un0 = dot(u0, n), un1 = dot(u1, n);
  EXPECT_NEAR(un1, -en * un0, 1e-13);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(u1[k] - un1 * n[k], et * (u0[k] - un0 * n[k]), 1e-13);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(m1 * s[3 + k] + m2 * s[12 + k], m1 * v1[k], 1e-13);
  // each sphere's angular momentum about the contact point is conserved
  const double pc[3] = {2.3 + r1 * n[0], r1 * n[1], 0.0};
  const double xa[3] = {2.3, 0, 0}, xb[3] = {3.5, 0.9, 0};
  auto L = [&](const double *x, const double *v, const double *w, double m, double r, double *out) {
    double d[3] = {x[0] - pc[0], x[1] - pc[1], x[2] - pc[2]},
           mv[3] = {m * v[0], m * v[1], m * v[2]};
    cross(d, mv, out);
    for (int k = 0; k < 3; k++) out[k] += 0.4 * m * r * r * w[k];
  };
  double La0[3], La1[3], Lb0[3], Lb1[3];
  L(xa, v1, w1, m1, r1, La0);
  L(xa, &s[3], &s[6], m1, r1, La1);
  L(xb, v2, w2, m2, r2, Lb0);
  L(xb, &s[12], &s[15], m2, r2, Lb1);
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(La1[k], La0[k], 1e-13);
    EXPECT_NEAR(Lb1[k], Lb0[k], 1e-13);
  }
  // positions: ballistic before and after the impact at t = 2.3
  EXPECT_NEAR(s[0], 2.3 + s[3] * 1.7, 1e-12);
  EXPECT_NEAR(s[9], 3.5 + s[12] * 1.7, 1e-12);
  // dissipated energy from the closed form
  const double mu = m1 * m2 / (m1 + m2);
  double ut2 = 0.0;
  for (int k = 0; k < 3; k++) ut2 += std::pow(u0[k] - un0 * n[k], 2);
  const double loss = 0.5 * mu * ((1 - en * en) * un0 * un0 + 2.0 / 7.0 * (1 - et * et) * ut2);
  EXPECT_NEAR(fixvec(6), loss, 1e-13);
}

TEST_F(FixTest, NewtonsCradle)
{
  open_box();
  for (int i = 0; i < 5; i++) command("create_atoms 1 single " + std::to_string(i) + " 0 0");
  commands({"set group all diameter 1.0", "set group all mass 1.0", "velocity all set 0 0 0",
            "set atom 1 x -0.5", "set atom 1 vx 2.0", "pair_style hardsphere",
            "pair_coeff 1 1 1.0 1.0", "fix hs all nve/hardsphere", "timestep 0.1", "run 10"});
  auto s = global_state(lmp);
  for (int i = 0; i < 4; i++) EXPECT_NEAR(s[9 * i + 3], 0.0, 1e-14) << "sphere " << i + 1;
  EXPECT_NEAR(s[9 * 4 + 3], 2.0, 1e-14);
  EXPECT_NEAR(s[9 * 4], 4.0 + 2.0 * (1.0 - 0.25), 1e-12);
  EXPECT_EQ(fixvec(2), 4.0);
}

TEST_F(FixTest, BallisticGravityIsExact)
{
  open_box(100.0);
  commands({"create_atoms 1 single 0 0 0", "set atom 1 diameter 1.0", "set atom 1 mass 1.0",
            "velocity all set 1.0 0 5.0", "pair_style hardsphere", "pair_coeff 1 1 0.5 1.0",
            "fix hs all nve/hardsphere gravity 0 0 -9.81", "timestep 0.0137", "run 200"});
  auto s = global_state(lmp);
  const double t = 200 * 0.0137;
  EXPECT_NEAR(s[2], 5.0 * t - 0.5 * 9.81 * t * t, 1e-11);
  EXPECT_NEAR(s[5], 5.0 - 9.81 * t, 1e-12);
  EXPECT_NEAR(s[0], t, 1e-12);
}

// Changes that other commands make to the atoms, during a run (a force on one sphere, through
// the kicks) and between runs (a new velocity), reach the engine; the fix hands it only the
// spheres that changed on a step after its own: the sphere pushed follows the constant-force
// parabola (exact for kick-drift-kick), the free one its straight line.
TEST_F(FixTest, ChangesFromOutsideReachTheEngine)
{
  open_box(100.0);
  commands({"create_atoms 1 single 0 0 0", "create_atoms 1 single 10 0 0",
            "set group all diameter 1.0", "set group all mass 1.0", "group one id 1",
            "velocity all set 1.0 0 5.0", "pair_style hardsphere", "pair_coeff 1 1 0.5 1.0",
            "fix hs all nve/hardsphere", "fix push one addforce 0 0 -9.81", "timestep 0.0137",
            "run 200"});
  auto s = global_state(lmp);
  const double t = 200 * 0.0137;
  EXPECT_NEAR(s[2], 5.0 * t - 0.5 * 9.81 * t * t, 1e-10);
  EXPECT_NEAR(s[5], 5.0 - 9.81 * t, 1e-11);
  EXPECT_NEAR(s[9], 10.0 + t, 1e-11);
  EXPECT_NEAR(s[11], 5.0 * t, 1e-11);
  commands({"velocity all set -2.0 0 0 sum yes", "unfix push", "run 100"});
  s = global_state(lmp);
  const double t2 = 100 * 0.0137;
  EXPECT_NEAR(s[9], 10.0 + t + (1.0 - 2.0) * t2, 1e-10);
  EXPECT_NEAR(s[11], 5.0 * t + 5.0 * t2, 1e-10);
  EXPECT_NEAR(s[2], 5.0 * t - 0.5 * 9.81 * t * t + (5.0 - 9.81 * t) * t2, 1e-9);
}

// A fix that moves atoms before this one each step, with no reneighboring in between (the
// one-rank hand-over then only compares each atom with the engine's copy): fix recenter puts
// the centre of mass back before every drift, so each sphere ends one drift from its start.
TEST_F(FixTest, MovesFromOutsideBetweenReneighboringsReachTheEngine)
{
  open_box(100.0);
  commands({"create_atoms 1 single 0 0 0", "create_atoms 1 single 10 0 0",
            "set group all diameter 1.0", "set group all mass 1.0", "velocity all set 1.0 0.5 0",
            "pair_style hardsphere", "pair_coeff 1 1 0.5 1.0",
            "neigh_modify every 1000 delay 1000 check no", "fix center all recenter INIT INIT INIT",
            "fix hs all nve/hardsphere", "timestep 0.01", "run 200"});
  const auto s = global_state(lmp);
  EXPECT_NEAR(s[0], 0.01, 1e-12);
  EXPECT_NEAR(s[1], 0.005, 1e-12);
  EXPECT_NEAR(s[9], 10.01, 1e-12);
  EXPECT_NEAR(s[3], 1.0, 1e-14);
}

TEST_F(FixTest, ElasticRoughGasConservesEnergyAndMomentum)
{
  cubic_gas(6, 0.3, 1.0, -1.0);
  commands({"set type 1 omega 0.0 0.0 0.0", "compute rot all erotate/sphere",
            "variable etot equal c_myke+c_rot", "fix hs all nve/hardsphere", "timestep 0.05",
            "thermo_style custom step v_etot", "run 0"});
  const double e0 = value("v_etot");
  command("run 1000");
  const double e1 = value("v_etot");
  EXPECT_GT(fixvec(2), 2e4);
  EXPECT_NEAR(e1 / e0 - 1.0, 0.0, 1e-10);
  EXPECT_GT(value("c_rot"), 0.1 * e0);    // rough spheres spin up
  for (const char *p : {"vcm(all,x)", "vcm(all,y)", "vcm(all,z)"})
    EXPECT_NEAR(value(p), 0.0, 1e-12);
  EXPECT_EQ(fixvec(7), 0.0);    // nothing dissipated
}

TEST_F(FixTest, PressureMatchesCarnahanStarling)
{
  // eta = 0.25, elastic: Z = 3.074 (Carnahan-Starling), Enskog collision rate 7.02 per particle
  const double eta = 0.25;
  cubic_gas(8, eta, 1.0, 1.0);
  commands({"fix hs all nve/hardsphere", "timestep 0.05", "thermo_style custom step press",
            "run 200", "reset_timestep 0", "variable p equal press",
            "fix avp all ave/time 1 2000 2000 v_p"});
  const double n0 = fixvec(2);
  command("run 2000");
  const double n1 = fixvec(2);
  const double ke = value("c_myke");
  const double vol = value("vol");
  const double Z = value("f_avp") * vol / (2.0 * ke / 3.0);
  const double zcs = (1 + eta + eta * eta - eta * eta * eta) / std::pow(1 - eta, 3);
  EXPECT_NEAR(Z / zcs, 1.0, 0.01) << "Z = " << Z;
  const double N = value("atoms");
  const double kT = 2.0 * ke / (3.0 * N);
  const double gs = (1 - eta / 2) / std::pow(1 - eta, 3);
  const double enskog = 4 * (N / vol) * gs * std::sqrt(M_PI * kT);
  const double rate = 2.0 * (n1 - n0) / (N * 2000 * 0.05);
  EXPECT_NEAR(rate / enskog, 1.0, 0.02) << "rate = " << rate << " enskog = " << enskog;
}

TEST_F(FixTest, HaffCooling)
{
  // dilute inelastic gas, e_n = 0.9: T(t) = T0 / (1 + t/t0)^2 in the early regime
  const double en = 0.9, eta = 0.05;
  commands({"units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
            "lattice fcc " + std::to_string(6 * eta / M_PI), "region b block 0 10 0 10 0 10",
            "create_box 1 b", "create_atoms 1 box", "set type 1 diameter 1.0",
            "set type 1 mass 1.0", "thermo_modify norm no", "compute myke all ke",
            "velocity all create 1.0 991 dist gaussian mom yes loop geom", "pair_style hardsphere",
            "pair_coeff 1 1 " + std::to_string(en) + " 1.0", "fix hs all nve/hardsphere",
            "timestep 0.02", "run 0"});
  const double N = value("atoms"), vol = value("vol");
  const double gs = (1 - eta / 2) / std::pow(1 - eta, 3);
  const double G0 = 4 * (N / vol) * gs * std::sqrt(M_PI);
  const double t0 = 6.0 / ((1 - en * en) * G0);
  for (int k = 1; k <= 4; k++) {
    command("run 250");
    const double t = k * 250 * 0.02;
    const double haff = 1.0 / std::pow(1 + t / t0, 2);
    EXPECT_NEAR(value("temp") / haff, 1.0, 0.035) << "t = " << t << " t0 = " << t0;
  }
  // energy bookkeeping: the dissipated energy is the kinetic energy lost
  EXPECT_NEAR(fixvec(7) / (1.5 * N * (1.0 - 1.0 / N) - value("c_myke")), 1.0, 1e-8);
}

TEST_F(FixTest, DensePackingNeverOverlaps)
{
  // fcc at packing fraction 0.5, e_n = 0.5, 1e5 steps
  commands({"units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
            "lattice fcc " + std::to_string(6 * 0.5 / M_PI), "region b block 0 3 0 3 0 3",
            "create_box 1 b", "create_atoms 1 box", "set type 1 diameter 1.0",
            "set type 1 mass 1.0", "velocity all create 1.0 17 dist gaussian mom yes loop geom",
            "pair_style hardsphere", "pair_coeff 1 1 0.5 1.0",
            "fix hs all nve/hardsphere vmin 1e-6", "timestep 0.01", "thermo 10000"});
  const double L = lmp->domain->xprd;
  for (int chunk = 0; chunk < 10; chunk++) {
    command("run 10000");
    auto s = global_state(lmp);
    const int n = static_cast<int>(lmp->atom->natoms);
    ASSERT_EQ(n, 108);
    double worst = 1e300;
    for (int i = 0; i < n; i++)
      for (int j = i + 1; j < n; j++) {
        double d[3];
        for (int k = 0; k < 3; k++) {
          d[k] = s[9 * j + k] - s[9 * i + k];
          d[k] -= L * std::round(d[k] / L);
        }
        worst = std::min(worst, std::sqrt(dot(d, d)) - 1.0);
      }
    ASSERT_GT(worst, -1e-10) << "after " << (chunk + 1) * 10000 << " steps";
  }
  EXPECT_GT(fixvec(2), 3000);
}

TEST_F(FixTest, SameResultOnAnyRankCount)
{
  auto run = [&](LAMMPS_NS::LAMMPS *l) {
    auto in = [&](const std::string &c) {
      l->input->one(c);
    };
    in("units lj");
    in("atom_style sphere");
    in("boundary p p p");
    in("comm_modify vel yes");
    in("lattice fcc 0.5");
    in("region b block 0 5 0 5 0 5");
    in("create_box 2 b");
    // one create_atoms per site, so that atom IDs do not depend on the rank count
    const double a = 2.0;    // fcc at number density 0.5
    const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = 0; i < 5; i++)
      for (int j = 0; j < 5; j++)
        for (int k = 0; k < 5; k++)
          for (const auto &b : basis)
            in(fmt::format("create_atoms 1 single {} {} {} units box", a * (i + b[0]),
                           a * (j + b[1]), a * (k + b[2])));
    in("group small id 1:500:3");
    in("set group small type 2");
    in("set type 1 diameter 1.0");
    in("set type 2 diameter 0.7");
    in("set type 1 density 1.9");
    in("set type 2 density 1.9");
    // velocities from atom IDs alone: no reduction whose round-off depends on the rank count
    in("variable vx atom sin(id*12.9898)");
    in("variable vy atom cos(id*78.233)");
    in("variable vz atom sin(id*37.719+1.0)");
    in("velocity all set v_vx v_vy v_vz");
    in("pair_style hardsphere");
    in("pair_coeff 1 1 0.8 0.5");
    in("pair_coeff 2 2 0.95 -0.4");
    in("pair_coeff 1 2 0.9 0.2");
    in("fix hs all nve/hardsphere tc 1e-3");
    in("timestep 0.02");
    in("run 300");
  };
  // the reference: the same scene on one rank (every rank runs its own copy); plugins are
  // registered per process, so only one instance may hold the plugin at a time
  auto *ref = serial_reference();
  run(ref);
  auto serial = global_state(ref);
  const double ncoll_ref = ref->modify->get_fix_by_id("hs")->compute_vector(1);
  delete ref;
  create();
  run(lmp);
  auto mine = global_state(lmp);
  const double ncoll = fixvec(2);
  EXPECT_GT(ncoll, 1000);
  EXPECT_EQ(ncoll, ncoll_ref);
  EXPECT_LT(max_abs_diff(mine, serial), 1e-10);
}

TEST_F(FixTest, RestartReproducesUninterruptedRun)
{
  const std::string file = "hs_fix_restart_" + std::to_string(nprocs()) + ".rst";
  auto setup = [&]() {
    commands({"units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
              "lattice fcc 0.4", "region b block 0 4 0 4 0 4", "create_box 1 b",
              "create_atoms 1 box", "set type 1 diameter 1.0", "set type 1 mass 1.0",
              "velocity all create 1.0 5 dist gaussian mom yes loop geom", "pair_style hardsphere",
              "pair_coeff 1 1 0.7 0.3"});
  };
  setup();
  commands({"fix hs all nve/hardsphere tc 0.05", "timestep 0.02", "run 150",
            "write_restart " + file, "run 150"});
  auto straight = global_state(lmp);
  const double ncoll = fixvec(2), diss = fixvec(7);
  destroy();
  create();
  commands({"read_restart " + file, "comm_modify vel yes", "fix hs all nve/hardsphere tc 0.05",
            "timestep 0.02", "run 150"});
  auto resumed = global_state(lmp);
  EXPECT_LT(max_abs_diff(straight, resumed), 1e-10);
  EXPECT_EQ(fixvec(2), ncoll);
  EXPECT_NEAR(fixvec(7), diss, 1e-10 * diss);
  MPI_Barrier(MPI_COMM_WORLD);
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me == 0) std::remove(file.c_str());
}

// A restart file written in the middle of a run (the restart command): the fix starts its
// predictions afresh at that step in both runs, so the continued run repeats the rest exactly.
TEST_F(FixTest, RestartWrittenMidRunReproduces)
{
  const std::string file = "hs_fix_midrun_" + std::to_string(nprocs()) + ".rst";
  commands({"units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
            "lattice fcc 0.4", "region b block 0 4 0 4 0 4", "create_box 1 b",
            "create_atoms 1 box", "set type 1 diameter 1.0", "set type 1 mass 1.0",
            "velocity all create 1.0 5 dist gaussian mom yes loop geom", "pair_style hardsphere",
            "pair_coeff 1 1 1.0 -1.0", "fix hs all nve/hardsphere", "timestep 0.02",
            "restart 600 " + file, "run 1200"});
  auto straight = global_state(lmp);
  const double ncoll = fixvec(2);
  destroy();
  create();
  // a single file name gets the time step appended
  commands({"read_restart " + file + ".600", "comm_modify vel yes",
            "fix hs all nve/hardsphere", "timestep 0.02", "run 600"});
  auto resumed = global_state(lmp);
  EXPECT_GT(ncoll, 1000);
  EXPECT_EQ(fixvec(2), ncoll);
  EXPECT_LT(max_abs_diff(straight, resumed), 1e-10);
  MPI_Barrier(MPI_COMM_WORLD);
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me == 0)
    for (const char *step : {".600", ".1200"}) std::remove((file + step).c_str());
}

TEST_F(FixTest, BadInput)
{
  // a LAMMPS instance is not reused after an error raised during run setup
  auto fresh = [&]() {
    destroy();
    create();
    open_box();
    commands({"create_atoms 1 single 0 0 0", "create_atoms 1 single 0.5 0 0",
              "set group all diameter 1.0", "set group all mass 1.0"});
  };
  fresh();
  EXPECT_LMP_ERROR("Unknown fix nve/hardsphere keyword: bogus",
                   command("fix hs all nve/hardsphere bogus 1"));
  EXPECT_LMP_ERROR("vmin = -1 must be >= 0", command("fix hs all nve/hardsphere vmin -1"));
  EXPECT_LMP_ERROR("shell = 0 must be > 0 and <= 100", command("fix hs all nve/hardsphere shell 0"));
  EXPECT_LMP_ERROR("maxevents = 0 must be >= 1", command("fix hs all nve/hardsphere maxevents 0"));
  EXPECT_LMP_ERROR("Unknown fix nve/hardsphere drift mode curved",
                   command("fix hs all nve/hardsphere drift curved"));
  EXPECT_LMP_ERROR("Illegal fix nve/hardsphere gravity command: missing argument",
                   command("fix hs all nve/hardsphere gravity 0 0"));
  commands({"pair_style zero 1.0", "pair_coeff * *", "fix hs all nve/hardsphere"});
  EXPECT_LMP_ERROR("requires pair_style hardsphere", command("run 0"));
  fresh();
  commands({"pair_style hardsphere", "pair_coeff 1 1 0.5 1.0", "fix hs all nve/hardsphere"});
  EXPECT_LMP_ERROR("found overlapping spheres.*atoms 1 .* and 2 ", command("run 0"));
  fresh();
  commands({"pair_style hardsphere", "pair_coeff 1 1 0.5 1.0",
            "fix hs all nve/hardsphere overlap ignore gravity 0 0 -1",
            "fix g all gravity 1.0 vector 0 0 -1"});
  EXPECT_LMP_ERROR("would count gravity twice", command("run 0"));
  fresh();
  commands({"pair_style hardsphere", "pair_coeff 1 1 0.5 0.5",
            "fix hs all nve/hardsphere overlap warn"});
  command("run 0");    // warns, runs
  SUCCEED();
}

// The README's minimal input: thermo's pressure at step 0 (before any collision) is the ideal
// gas's, n kT, on any number of ranks (the collisional virial was read before it was set).
TEST_F(FixTest, PressureAtStepZeroIsKinetic)
{
  commands({"units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
            "lattice fcc 0.1", "region box block 0 10 0 10 0 10", "create_box 1 box",
            "create_atoms 1 box", "set type 1 diameter 1.0", "set type 1 mass 1.0",
            "velocity all create 1.0 4928459 dist gaussian mom yes", "pair_style hardsphere",
            "pair_coeff 1 1 0.9 1.0", "fix hs all nve/hardsphere", "timestep 0.02",
            "thermo_style custom step temp press f_hs[1] f_hs[2]", "run 0"});
  const double p = value("press"), T = value("temp"), V = value("vol");
  const double n = lmp->atom->natoms;
  ASSERT_TRUE(std::isfinite(p));
  EXPECT_NEAR(p, (n - 1.0) * T / V, 1e-12 * n * T / V);    // temp has 3n - 3 degrees
}

// fix adapt growing the diameters of two spheres at rest until they overlap: a warning names
// the pair at once (the next run's set-up check would otherwise be the first word of it).
TEST_F(FixTest, AdaptGrowingIntoOverlapWarnsAtOnce)
{
  const std::string logfile = "adapt_overlap_" + std::to_string(nprocs()) + ".log";
  commands({"units lj", "atom_style sphere 1", "boundary f f f", "comm_modify vel yes",
            "region b block -5 5 -5 5 -5 5", "create_box 1 b", "create_atoms 1 single 0 0 0", "create_atoms 1 single 1.05 0 0",
            "set group all diameter 1.0", "set group all density 1.0", "velocity all set 0 0 0",
            "pair_style hardsphere", "pair_coeff 1 1 0.5 1.0", "fix hs all nve/hardsphere",
            "variable d equal 1.0+0.001*elapsed", "fix ad all adapt 1 atom diameter v_d",
            "timestep 0.01", "log " + logfile, "run 100", "log none"});
  const std::string text = rank0_text(logfile);
  if (lmp->comm->me == 0) {
    EXPECT_TRUE(std::regex_search(text, std::regex("overlapping spheres at step (5[1-9]|6[0-9]): "
                                                   "atoms 1 \\(.*\\) and 2 \\(")))
        << text;
    EXPECT_NE(text.find("after fix ad changed the sizes"), std::string::npos);
  }
}

// Inputs that used to run with a wrong result and no error, and misleading messages.
TEST_F(FixTest, BadInputThatRanSilently)
{
  auto fresh = [&](const std::string &boundary = "f f f", double half = 5.0) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary " + boundary, "comm_modify vel yes",
              fmt::format("region b block -{0} {0} -{0} {0} -{0} {0}", half), "create_box 1 b",
              "create_atoms 1 single 0 0 0", "create_atoms 1 single 2 0 0",
              "set group all diameter 1.0", "set group all mass 1.0", "pair_style hardsphere",
              "pair_coeff 1 1 0.5 1.0"});
  };
  fresh();
  commands({"fix hs all nve/hardsphere", "timestep -0.01"});
  EXPECT_LMP_ERROR("needs a positive time step \\(timestep = -0.01\\)", command("run 10"));
  fresh();
  commands({"fix hs all nve/hardsphere", "fix hs2 all nve/hardsphere"});
  EXPECT_LMP_ERROR("fix hs2 is a second fix nve/hardsphere", command("run 10"));
  fresh();
  commands({"group one id 1", "fix hs all nve/hardsphere", "fix n one nve"});
  EXPECT_LMP_ERROR("1 of its atoms are also integrated by fix n \\(nve\\)", command("run 10"));
  // an integrator of other atoms is fine
  fresh();
  commands({"group one id 1", "group two id 2", "fix hs one nve/hardsphere", "fix n two nve",
            "run 10"});
  // one sphere wider than its periodic box
  fresh("p p p", 0.45);
  commands({"delete_atoms group all", "create_atoms 1 single 0 0 0", "set group all diameter 1.0",
            "fix hs all nve/hardsphere"});
  EXPECT_LMP_ERROR("the largest sphere \\(diameter 1\\) is wider than the periodic box in x "
                   "\\(0.9\\)",
                   command("run 10"));
  // a sphere that leaves through a fixed boundary is named at once
  fresh();
  commands({"set atom 1 vx 10", "fix hs all nve/hardsphere", "timestep 0.1"});
  EXPECT_LMP_ERROR("atom 2 left the box through its fixed x boundary at step 5 \\(at 5 0 0",
                   command("run 100"));
  // ... unless thermo_modify lost says otherwise
  fresh();
  commands({"set atom 2 vx 10", "fix hs all nve/hardsphere", "thermo_modify lost ignore",
            "timestep 0.1", "run 100"});
  EXPECT_EQ(lmp->atom->natoms, 1);
  // a run that cannot finish a step says how far the fastest sphere goes in one
  fresh("p p p", 5.0);
  commands({"set atom 1 vx 1e20", "fix hs all nve/hardsphere", "timestep 0.1"});
  EXPECT_LMP_ERROR("the fastest sphere, atom [12], travels [0-9.]+e\\+1[89] of its diameters "
                   "in a step: reduce the time step",
                   command("run 10"));
}

// On one rank parallel domain gives the replicated result to the last bit, through the fresh
// starts of the predictions every 1000 steps too (they used to differ after step 1000: a fresh
// anchor of domain mode was not wrapped into the periodic box as the replicated engine wraps its
// positions). A dense inelastic rough gas, 1400 steps.
TEST_F(FixTest, SerialDomainEqualsReplicatedAcrossRefresh)
{
  if (nprocs() > 1) GTEST_SKIP() << "one rank";
  std::vector<double> out[2];
  int k = 0;
  for (const char *mode : {"replicated", "domain"}) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
              "lattice fcc 0.4", "region b block 0 5 0 5 0 5", "create_box 1 b",
              "create_atoms 1 box", "set type 1 diameter 1.0", "set type 1 mass 1.0",
              "velocity all create 1.0 5 dist gaussian mom yes loop geom",
              "pair_style hardsphere", "pair_coeff 1 1 0.9 0.5",
              std::string("fix hs all nve/hardsphere parallel ") + mode, "timestep 0.02",
              "run 1400"});
    out[k++] = global_state(lmp);
  }
  EXPECT_EQ(max_abs_diff(out[0], out[1]), 0.0);
}

// What a split run reproduces (doc/fix_nve_hardsphere.rst, Restart info): every run starts its
// predictions afresh, so 'run N; run N', 'run N; write_restart; run N' and a read_restart
// continuation of it give the same bits, in both parallel modes (a single 'run 2N' does not
// start afresh at N and differs by round-off).
TEST_F(FixTest, SplitRunsAndRestartContinuationAgree)
{
  const std::string file = "hs_split_" + std::to_string(nprocs()) + ".rst";
  for (const std::string mode : {"replicated", "domain"}) {
    auto scene = [&]() {
      destroy();
      create();
      commands({"units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
                "lattice fcc 0.4", "region b block 0 4 0 4 0 4", "create_box 1 b",
                "create_atoms 1 box", "set type 1 diameter 1.0", "set type 1 mass 1.0",
                "variable vx atom sin(id*12.9898)", "variable vy atom cos(id*78.233)",
                "variable vz atom sin(id*37.719+1.0)", "velocity all set v_vx v_vy v_vz",
                "pair_style hardsphere", "pair_coeff 1 1 0.8 0.5"});
    };
    const std::string fix = "fix hs all nve/hardsphere tc 0.02 parallel " + mode;
    scene();
    commands({fix, "timestep 0.02", "run 300", "run 300"});
    const auto two_runs = global_state(lmp);
    const double n_two = fixvec(2);
    scene();
    commands({fix, "timestep 0.02", "run 300", "write_restart " + file, "run 300"});
    const auto written = global_state(lmp);
    destroy();
    create();
    commands({"read_restart " + file, "comm_modify vel yes", fix, "timestep 0.02", "run 300"});
    const auto resumed = global_state(lmp);
    EXPECT_EQ(max_abs_diff(two_runs, written), 0.0) << mode;
    EXPECT_EQ(max_abs_diff(two_runs, resumed), 0.0) << mode;
    EXPECT_EQ(fixvec(2), n_two) << mode;
    EXPECT_GT(n_two, 1000) << mode;
    MPI_Barrier(MPI_COMM_WORLD);
    if (lmp->comm->me == 0) std::remove(file.c_str());
  }
}

// SI units with micrometre spheres and LAMMPS's default skin (1 mm, a thousand diameters): a
// warning says so before LAMMPS builds its bins and ghost layers (in a periodic box that set-up
// seemed to hang, with no word).
TEST_F(FixTest, SkinFarLargerThanSpheresWarns)
{
  const std::string logfile = "skin_warning_" + std::to_string(nprocs()) + ".log";
  commands({"units si", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
            "region b block 0 1e-4 0 1e-4 0 1e-4", "create_box 1 b",
            "create_atoms 1 single 2e-5 2e-5 2e-5", "create_atoms 1 single 6e-5 6e-5 6e-5",
            "set group all diameter 1e-6", "set group all density 2500", "pair_style hardsphere",
            "pair_coeff 1 1 0.5 1.0", "fix hs all nve/hardsphere", "timestep 1e-6",
            "log " + logfile, "run 0", "log none"});
  const std::string text = rank0_text(logfile);
  if (lmp->comm->me == 0)
    EXPECT_NE(text.find("the neighbor skin 0.001 is 1e+03 times the largest sphere diameter 1e-06"),
              std::string::npos)
        << text;
}

// Pair friction through the integrator (pair_coeff's mu): an oblique collision of two unit
// spheres with e_t = 0 slides under a small mu (Walton): u_t' = beta u_t with beta = 1 - (7/2)
// mu (1 + e_n) |u_n| / |u_t| = 0.6267, u_n' = -e_n u_n.
TEST_F(FixTest, PairFrictionSlidesObliqueCollision)
{
  const double en = 0.6, mu = 0.05;
  open_box();
  commands({"create_atoms 1 single 0 0 0", "create_atoms 1 single 3 0.6 0",
            "set group all diameter 1.0", "set group all mass 1.0", "velocity all set 0 0 0",
            "set atom 1 vx 1.0", "pair_style hardsphere",
            fmt::format("pair_coeff 1 1 {} 0.0 {}", en, mu), "fix hs all nve/hardsphere",
            "timestep 4.0", "run 1"});
  ASSERT_EQ(fixvec(2), 1.0);
  auto s = global_state(lmp);
  const double n[3] = {0.8, 0.6, 0.0};    // they touch at t = 2.2
  const double u0[3] = {1.0, 0.0, 0.0}, un0 = 0.8;
  const double ut0[3] = {u0[0] - un0 * n[0], u0[1] - un0 * n[1], 0.0};    // |u_t| = 0.6
  const double beta = 1.0 - 3.5 * mu * (1.0 + en) * un0 / 0.6;
  double rw[3], c[3], u1[3];
  for (int k = 0; k < 3; k++) rw[k] = 0.5 * s[6 + k] + 0.5 * s[15 + k];
  cross(rw, n, c);
  for (int k = 0; k < 3; k++) u1[k] = s[3 + k] - s[12 + k] + c[k];
  const double un1 = dot(u1, n);
  EXPECT_NEAR(un1, -en * un0, 1e-13);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(u1[k] - un1 * n[k], beta * ut0[k], 1e-13);
}
