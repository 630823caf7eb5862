// Tests of fix wall/hardsphere through LAMMPS input, against analytic and independent results.

#include "hs_state.h"
#include "hs_testing.h"

#include "atom.h"
#include "domain.h"
#include "fix.h"
#include "modify.h"
#include "update.h"

#include <cmath>
#include <cstdio>

namespace {

class WallTest : public LAMMPSFixture {
 protected:
  double fixvec(const std::string &id, int k)
  {
    return lmp->modify->get_fix_by_id(id)->compute_vector(k - 1);
  }
  // total momentum and mass of all atoms
  void momentum(double *p, double &mass)
  {
    auto *atom = lmp->atom;
    double loc[4] = {0, 0, 0, 0}, all[4];
    for (int i = 0; i < atom->nlocal; i++) {
      for (int d = 0; d < 3; d++) loc[d] += atom->rmass[i] * atom->v[i][d];
      loc[3] += atom->rmass[i];
    }
    MPI_Allreduce(loc, all, 4, MPI_DOUBLE, MPI_SUM, lmp->world);
    for (int d = 0; d < 3; d++) p[d] = all[d];
    mass = all[3];
  }
  // spheres on a jittered grid, IDs independent of the rank count, velocities from the IDs
  void grid_gas(double lo, double hi, double zlo, double zhi, double spacing, double diameter)
  {
    int k = 0;
    for (double z = zlo; z <= zhi + 1e-12; z += spacing)
      for (double y = lo; y <= hi + 1e-12; y += spacing)
        for (double x = lo; x <= hi + 1e-12; x += spacing, k++)
          command(fmt::format("create_atoms 1 single {} {} {} units box",
                              x + 0.05 * std::sin(3.1 * k), y + 0.05 * std::cos(1.7 * k), z));
    commands({fmt::format("set type 1 diameter {}", diameter), "set type 1 density 1.9",
              "variable vx atom sin(id*12.9898)", "variable vy atom cos(id*78.233)",
              "variable vz atom sin(id*37.719+1.0)", "velocity all set v_vx v_vy v_vz"});
  }
  // 75 unit spheres on a grid in the box [-1, 7]^3 (walls go at 0 and 6), e_n 0.8, e_t 0.5
  void gas_in_box()
  {
    commands({"units lj", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
              "region b block -1 7 -1 7 -1 7", "create_box 1 b", "atom_modify sort 0 0.0"});
    grid_gas(0.6, 5.4, 0.6, 3.0, 1.2, 1.0);
    commands({"pair_style hardsphere", "pair_coeff 1 1 0.8 0.5"});
  }
  double min_pair_gap() { return smallest_pair_gap(lmp); }
};

}    // namespace

// A ball dropped on a floor with e = 0.8, through LAMMPS: its state at t = 5 (after two
// impacts) equals the closed form to round-off in the ballistic drift mode.
TEST_F(WallTest, BouncingBallIsExact)
{
  commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -2 2 -2 2 -1 3",
            "create_box 1 b", "create_atoms 1 single 0 0 1.5 units box", "set type 1 diameter 1.0",
            "set type 1 mass 1.0", "pair_style hardsphere", "pair_coeff 1 1 1.0 1.0",
            "fix hs all nve/hardsphere gravity 0 0 -1",
            "fix floor all wall/hardsphere 0.8 1.0 plane 0 0 0 0 0 1", "timestep 0.01", "run 500"});
  const double e = 0.8, u1 = std::sqrt(2.0), t1 = std::sqrt(2.0);
  const double t2 = t1 + 2.0 * e * u1, u2 = e * e * u1, h = 5.0 - t2;
  auto s = global_state(lmp);
  EXPECT_NEAR(s[2], 0.5 + u2 * h - 0.5 * h * h, 1e-12);
  EXPECT_NEAR(s[5], u2 - h, 1e-12);
  EXPECT_EQ(fixvec("floor", 2), 2.0);
  EXPECT_EQ(fixvec("hs", 4), 2.0);
  // momentum received by the floor: (1 + e) u1 + (1 + e) e u1, downwards
  EXPECT_NEAR(fixvec("floor", 8), -(1.0 + e) * (u1 + e * u1), 1e-12);
  // it then comes to rest and stays on the floor, within the rest guard's height
  command("run 100000");
  s = global_state(lmp);
  EXPECT_GE(s[2] - 0.5, -1e-12);
  EXPECT_LE(s[2] - 0.5, 1e-4 * 0.5 * (1.0 + 1e-9));
}

// Wall coefficients from a parameter file of potentials/: the seed's steel on wall, e_n = 0.9.
TEST_F(WallTest, CoefficientsFromParameterFile)
{
  const std::string pot = HARDSPHERE_SOURCE_DIR "/potentials/murdoch2012.hardsphere";
  commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -2 2 -2 2 -1 3",
            "create_box 1 b", "create_atoms 1 single 0 0 1.5 units box", "set type 1 diameter 1.0",
            "set type 1 mass 1.0", "pair_style hardsphere", "pair_coeff * * " + pot + " steel",
            "fix hs all nve/hardsphere gravity 0 0 -1",
            "fix floor all wall/hardsphere file " + pot + " steel wall plane 0 0 0 0 0 1",
            "timestep 0.01", "run 200"});
  // first impact at t = sqrt(2), rebound 0.9 sqrt(2); at t = 2 the ball rises
  const double u1 = std::sqrt(2.0), h = 2.0 - std::sqrt(2.0);
  auto s = global_state(lmp);
  EXPECT_NEAR(s[5], 0.9 * u1 - h, 1e-12);
  EXPECT_LMP_ERROR(
      "has no entry for materials steel glass",
      command("fix f2 all wall/hardsphere file " + pot + " steel glass plane 0 0 0 0 0 1"));
}

// Gas in a closed box shaken vertically under gravity: no sphere leaves, no overlap, and the
// momentum the walls receive balances gravity and the gas's momentum change exactly.
TEST_F(WallTest, ShakenBoxMomentumBalanceAndContainment)
{
  gas_in_box();
  commands({"fix hs all nve/hardsphere gravity 0 0 -1 vmin 1e-4",
            "fix box all wall/hardsphere 0.9 0.7 box 0 6 0 6 0 6 oscillate 0 0 1 0.1 1.0",
            "timestep 0.01", "run 0"});
  double p0[3], p1[3], mass;
  momentum(p0, mass);
  const double t0 = lmp->update->atime;
  double worst = 1e300;
  for (int k = 0; k < 20; k++) {
    command("run 1000");
    auto s = global_state(lmp);
    const double dz = fixvec("box", 11);
    const int n = static_cast<int>(lmp->atom->natoms);
    for (int i = 0; i < n; i++) {
      worst = std::min({worst, s[9 * i] - 0.5, 6.0 - 0.5 - s[9 * i], s[9 * i + 1] - 0.5,
                        6.0 - 0.5 - s[9 * i + 1], s[9 * i + 2] - 0.5 - dz,
                        6.0 + dz - 0.5 - s[9 * i + 2]});
    }
    EXPECT_GT(min_pair_gap(), -1e-10);
  }
  EXPECT_EQ(lmp->atom->natoms, 75);
  EXPECT_GT(worst, -1e-10);
  momentum(p1, mass);
  const double T =
      lmp->update->atime + (lmp->update->ntimestep - lmp->update->atimestep) * lmp->update->dt - t0;
  const double g[3] = {0.0, 0.0, -1.0};
  for (int d = 0; d < 3; d++) {
    const double expect = mass * g[d] * T - (p1[d] - p0[d]);
    EXPECT_NEAR(fixvec("box", 6 + d), expect, 1e-9 * mass * T) << "component " << d;
  }
  EXPECT_GT(fixvec("box", 2), 1000.0);
}

// Spheres inside a cylinder shaken sideways under gravity, and a drum: a rotating cylinder
// with a rough wall that drags the bed round, under gravity normal to its axis.
TEST_F(WallTest, CylinderAndDrumContainSpheres)
{
  for (const std::string &scene : {"shaken", "drum"}) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary f f p", "comm_modify vel yes",
              "region b block -5 5 -5 5 0 4.4", "create_box 1 b", "atom_modify sort 0 0.0"});
    // (a column of spheres touching through the periodic boundary would be a touching ring:
    // an endless sequence of collisions at one instant, which the event cap reports)
    int k = 0;
    for (double z = 0.5; z < 4.0; z += 1.1)
      for (double y = -2.4; y <= 2.41; y += 1.2)
        for (double x = -2.4; x <= 2.41; x += 1.2, k++)
          if (x * x + y * y < 9.0)
            command(fmt::format("create_atoms 1 single {} {} {} units box", x, y, z));
    commands({"set type 1 diameter 1.0", "set type 1 density 1.9",
              "variable vx atom sin(id*12.9898)", "variable vy atom cos(id*78.233)",
              "variable vz atom sin(id*37.719+1.0)", "velocity all set v_vx v_vy v_vz",
              "pair_style hardsphere", "pair_coeff 1 1 0.8 0.5",
              "fix hs all nve/hardsphere gravity 0 -1 0 vmin 1e-4"});
    if (scene == "shaken")
      command("fix cyl all wall/hardsphere 0.9 1.0 cylinder z 0 0 4.0 inside oscillate 1 1 0 "
              "0.2 1.5");
    else
      command("fix cyl all wall/hardsphere 0.9 0.0 cylinder z 0 0 4.0 inside rotate 0.5");
    command("timestep 0.01");
    double worst = 1e300, lz = 0.0;
    for (int r = 0; r < 20; r++) {
      command("run 1000");
      auto s = global_state(lmp);
      const double dx = fixvec("cyl", 9), dy = fixvec("cyl", 10);
      const int n = static_cast<int>(lmp->atom->natoms);
      lz = 0.0;
      for (int i = 0; i < n; i++) {
        const double x = s[9 * i] - dx, y = s[9 * i + 1] - dy;
        worst = std::min(worst, 3.5 - std::sqrt(x * x + y * y));
        lz += x * s[9 * i + 4] - y * s[9 * i + 3];
      }
      EXPECT_GT(min_pair_gap(), -1e-10) << scene;
    }
    EXPECT_GT(worst, -1e-10) << scene;
    EXPECT_GT(fixvec("cyl", 2), 500.0) << scene;
    // the drum turns counter-clockwise about z and carries the bed with it
    if (scene == "drum") EXPECT_GT(lz, 0.0);
  }
}

// A closed can built from a tube and two disks (with a hole in the lid), turning and shaken
// along its axis under gravity: the spheres stay inside, contacts reach sides, rims and faces.
TEST_F(WallTest, CanOfTubeAndDisks)
{
  commands({"units lj", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
            "region b block -4 4 -4 4 -2 7", "create_box 1 b", "atom_modify sort 0 0.0"});
  for (double z = 0.8; z < 3.5; z += 1.1)
    for (double y = -1.1; y < 1.2; y += 1.1)
      for (double x = -1.1; x < 1.2; x += 1.1)
        if (x * x + y * y < 2.3)
          command(fmt::format("create_atoms 1 single {} {} {} units box", x, y, z));
  commands({"set type 1 diameter 1.0", "set type 1 density 1.9", "variable vx atom sin(id*12.9898)",
            "variable vy atom cos(id*78.233)", "variable vz atom sin(id*37.719+1.0)",
            "velocity all set v_vx v_vy v_vz", "pair_style hardsphere", "pair_coeff 1 1 0.8 0.5",
            "fix hs all nve/hardsphere gravity 0 0 -1 vmin 1e-4 tc 1e-3",
            "fix side all wall/hardsphere 0.9 0.5 tube z 0 0 2.5 0 4 rotate 0.5 oscillate 0 0 1 "
            "0.05 0.5",
            "fix bottom all wall/hardsphere 0.9 0.5 disk 0 0 0 0 0 1 2.6 0 oscillate 0 0 1 0.05 "
            "0.5",
            "fix lid all wall/hardsphere 0.9 0.5 disk 0 0 4 0 0 1 2.6 0.3 oscillate 0 0 1 0.05 0.5",
            "timestep 0.01"});
  double worst = 1e300;
  for (int r = 0; r < 10; r++) {
    command("run 1000");
    auto s = global_state(lmp);
    const double dz = fixvec("side", 11);
    for (int i = 0; i < static_cast<int>(lmp->atom->natoms); i++) {
      const double rr = std::hypot(s[9 * i], s[9 * i + 1]);
      worst = std::min({worst, 2.0 - rr, s[9 * i + 2] - dz - 0.5, 3.5 + dz - s[9 * i + 2]});
    }
    EXPECT_GT(min_pair_gap(), -1e-10);
  }
  EXPECT_GT(worst, -1e-10);
  EXPECT_GT(fixvec("side", 2), 100.0);
  EXPECT_GT(fixvec("bottom", 2), 100.0);
  EXPECT_GT(fixvec("lid", 2), 0.0);
}

// Side walls translating inward compress a bed to a target size and stop there.
TEST_F(WallTest, SideWallsCompressAndStop)
{
  commands({"units lj", "atom_style sphere", "boundary f f p", "comm_modify vel yes",
            "region b block -1 11 -1 11 0 1", "create_box 1 b", "atom_modify sort 0 0.0"});
  int k = 0;
  for (double y = 1.0; y < 9.5; y += 2.0)
    for (double x = 1.0; x < 9.5; x += 2.0, k++)
      command(fmt::format("create_atoms 1 single {} {} 0.5 units box", x, y));
  commands({"set type 1 diameter 1.0", "set type 1 density 1.9", "variable vx atom sin(id*12.9898)",
            "variable vy atom cos(id*78.233)", "velocity all set v_vx v_vy 0.0",
            "pair_style hardsphere", "pair_coeff 1 1 0.9 1.0", "fix hs all nve/hardsphere",
            "fix xlo all wall/hardsphere 1.0 1.0 plane 0 0 0 1 0 0 translate 0.2 0 0 stop "
            "distance 0.5",
            "fix xhi all wall/hardsphere 1.0 1.0 plane 10 0 0 -1 0 0 translate -0.2 0 0 stop "
            "distance 0.5",
            "fix ylo all wall/hardsphere 1.0 1.0 plane 0 0 0 0 1 0 translate 0 0.2 0 stop time "
            "2.5",
            "fix yhi all wall/hardsphere 1.0 1.0 plane 0 10 0 0 -1 0 translate 0 -0.2 0 stop time "
            "2.5",
            "timestep 0.01", "run 100"});
  EXPECT_NEAR(fixvec("xlo", 9), 0.2, 1e-12);
  EXPECT_NEAR(fixvec("xlo", 12), 0.2, 1e-12);
  command("run 400");
  EXPECT_NEAR(fixvec("xlo", 9), 0.5, 1e-12);
  EXPECT_NEAR(fixvec("xhi", 9), -0.5, 1e-12);
  EXPECT_NEAR(fixvec("ylo", 10), 0.5, 1e-12);
  EXPECT_NEAR(fixvec("yhi", 10), -0.5, 1e-12);
  EXPECT_EQ(fixvec("xlo", 12), 0.0);
  auto s = global_state(lmp);
  for (int i = 0; i < 25; i++)
    for (int d = 0; d < 2; d++) {
      EXPECT_GE(s[9 * i + d], 0.5 + 0.5 - 1e-10);
      EXPECT_LE(s[9 * i + d], 9.5 - 0.5 + 1e-10);
    }
  EXPECT_GT(fixvec("xlo", 2) + fixvec("xhi", 2) + fixvec("ylo", 2) + fixvec("yhi", 2), 5.0);
}

// The seed's confined vibrated monolayer (Murdoch et al. 2012): 3 mm and 2 mm steel spheres
// between a base and a lid 0.1 mm above the large spheres, both vibrating in phase at 125 Hz
// and 4.5 g, for 1e5 steps: nothing passes through the base or the lid, no pair overlaps.
TEST_F(WallTest, ConfinedVibratedMonolayer)
{
  const double A = 4.5 * 9.8 / std::pow(2.0 * M_PI * 125.0, 2);
  commands({"units si", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
            "region b block -0.012 0.012 -0.012 0.012 -0.001 0.004", "create_box 2 b",
            "atom_modify sort 0 0.0"});
  int k = 0;
  for (double y = -0.0085; y < 0.009; y += 0.0034)
    for (double x = -0.0085; x < 0.009; x += 0.0034, k++)
      command(fmt::format("create_atoms {} single {} {} {} units box", k % 5 == 2 ? 2 : 1, x, y,
                          k % 5 == 2 ? 0.00105 : 0.00155));
  commands({"set type 1 diameter 0.003", "set type 2 diameter 0.002", "set type 1 density 7000",
            "set type 2 density 7000", "variable vx atom 0.01*sin(id*12.9898)",
            "variable vy atom 0.01*cos(id*78.233)", "velocity all set v_vx v_vy 0.0",
            "pair_style hardsphere", "pair_coeff * * 0.5 0.9",
            "fix hs all nve/hardsphere gravity 0 0 -9.8",
            "fix side all wall/hardsphere 0.9 0.9 box -0.01 0.01 -0.01 0.01 NULL NULL",
            fmt::format("fix plates all wall/hardsphere 0.9 0.9 box NULL NULL NULL NULL 0 0.0031 "
                        "oscillate 0 0 1 {} 0.008",
                        A),
            "timestep 1.9e-4"});
  double worst_z = 1e300, worst_gap = 1e300;
  for (int r = 0; r < 20; r++) {
    command("run 5000");
    auto s = global_state(lmp);
    const double dz = fixvec("plates", 11);
    const int n = static_cast<int>(lmp->atom->natoms);
    for (int i = 0; i < n; i++) {
      int type = 1;
      for (int j = 0; j < lmp->atom->nlocal; j++)
        if (lmp->atom->tag[j] == i + 1) type = lmp->atom->type[j];
      (void) type;
    }
    std::vector<double> r_all(n, 0.0), r_loc(n, 0.0);
    for (int j = 0; j < lmp->atom->nlocal; j++) r_loc[lmp->atom->tag[j] - 1] = lmp->atom->radius[j];
    MPI_Allreduce(r_loc.data(), r_all.data(), n, MPI_DOUBLE, MPI_SUM, lmp->world);
    for (int i = 0; i < n; i++)
      worst_z = std::min({worst_z, (s[9 * i + 2] - r_all[i] - dz) / (2 * r_all[i]),
                          (0.0031 + dz - r_all[i] - s[9 * i + 2]) / (2 * r_all[i])});
    worst_gap = std::min(worst_gap, min_pair_gap());
  }
  EXPECT_EQ(lmp->atom->natoms, k);
  EXPECT_GT(worst_z, -1e-10);
  EXPECT_GT(worst_gap, -1e-10);
  EXPECT_GT(fixvec("plates", 2), 1e4);
  EXPECT_GT(fixvec("hs", 2), 100.0);
}

// A vibrated run continued from a restart file equals the uninterrupted run: the oscillation
// keeps its phase, the translation its progress.
TEST_F(WallTest, RestartKeepsPhaseAndProgress)
{
  const std::string file = "hs_wall_restart_" + std::to_string(nprocs()) + ".rst";
  auto fixes = [&]() {
    commands({"comm_modify vel yes", "fix hs all nve/hardsphere gravity 0 0 -1 vmin 1e-4",
              "fix box all wall/hardsphere 0.9 0.5 box 0 6 0 6 0 6 oscillate 0 0 1 0.1 0.7",
              "fix push all wall/hardsphere 0.9 0.5 plane 0 0 0 1 0 0 translate 0.05 0 0 stop "
              "time 30",
              "timestep 0.01"});
  };
  gas_in_box();
  fixes();
  commands({"run 1000", "write_restart " + file, "run 1000"});
  auto straight = global_state(lmp);
  const double hits = fixvec("box", 2), imp = fixvec("box", 8), xpush = fixvec("push", 9);
  destroy();
  create();
  command("read_restart " + file);
  fixes();
  command("run 1000");
  auto resumed = global_state(lmp);
  EXPECT_LT(max_abs_diff(straight, resumed), 1e-10);
  EXPECT_EQ(fixvec("box", 2), hits);
  EXPECT_NEAR(fixvec("box", 8), imp, 1e-10 * std::fabs(imp));
  EXPECT_DOUBLE_EQ(fixvec("push", 9), xpush);
  MPI_Barrier(MPI_COMM_WORLD);
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me == 0) std::remove(file.c_str());
}

// A shaken container scene gives the same result on any number of ranks (walls cross every
// subdomain).
TEST_F(WallTest, SameResultOnAnyRankCount)
{
  auto run = [&](LAMMPS_NS::LAMMPS *l) {
    LAMMPS_NS::LAMMPS *keep = lmp;
    lmp = l;
    gas_in_box();
    commands({"fix hs all nve/hardsphere gravity 0 0 -1 vmin 1e-4",
              "fix box all wall/hardsphere 0.9 0.5 box 0 6 0 6 0 6 oscillate 0 0.3 1 0.1 0.7",
              "fix drum all wall/hardsphere 0.9 0.5 cylinder z 3 3 4.1 inside rotate 0.3",
              "timestep 0.01", "run 1500"});
    lmp = keep;
  };
  auto *ref = serial_reference();
  run(ref);
  auto serial = global_state(ref);
  const double hits_ref = ref->modify->get_fix_by_id("box")->compute_vector(1);
  delete ref;
  create();
  run(lmp);
  auto mine = global_state(lmp);
  EXPECT_GT(hits_ref, 500.0);
  EXPECT_EQ(fixvec("box", 2), hits_ref);
  EXPECT_LT(max_abs_diff(mine, serial), 1e-10);
}

TEST_F(WallTest, BadInput)
{
  auto fresh = [&]() {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary f f p", "region b block -5 5 -5 5 -5 5",
              "create_box 1 b", "create_atoms 1 single 0 0 0", "set group all diameter 1.0",
              "set group all mass 1.0", "pair_style hardsphere", "pair_coeff 1 1 1.0 1.0"});
  };
  fresh();
  const std::string f = "fix w all wall/hardsphere ";
  // parse errors: the expected message and the arguments after the style name
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"Unknown fix wall/hardsphere primitive sphere: use plane, box, cylinder, disk or tube",
       "0.9 0.9 sphere 0 0 0 1"},
      {"plane normal must not be zero", "0.9 0.9 plane 0 0 0 0 0 0"},
      {"cylinder radius -1 must be > 0", "0.9 0.9 cylinder z 0 0 -1 inside"},
      {"cylinder axis w must be x, y or z", "0.9 0.9 cylinder w 0 0 1 inside"},
      {"cylinder side middle must be inside or outside", "0.9 0.9 cylinder z 0 0 1 middle"},
      {"e_n = 1.5 must be between 0 and 1", "1.5 0.9 plane 0 0 0 0 0 1"},
      {"e_t = -2 must be between -1 and 1", "0.5 -2 plane 0 0 0 0 0 1"},
      {"translate and oscillate conflict",
       "0.9 0.9 plane 0 0 0 0 0 1 translate 1 0 0 oscillate 0 0 1 1 1"},
      {"stop requires translate", "0.9 0.9 plane 0 0 0 0 0 1 stop time 1"},
      {"oscillate period 0 must be > 0", "0.9 0.9 plane 0 0 0 0 0 1 oscillate 0 0 1 1 0"},
      {"Unknown fix wall/hardsphere keyword: wiggle", "0.9 0.9 plane 0 0 0 0 0 1 wiggle z 1 1"},
      {"disk radius -1 must be > 0", "0.9 0.9 disk 0 0 0 0 0 1 -1 0"},
      {"disk hole radius 2 must be >= 0 and less than the radius 1",
       "0.9 0.9 disk 0 0 0 0 0 1 1 2"},
      {"disk normal must not be zero", "0.9 0.9 disk 0 0 0 0 0 0 1 0"},
      {"tube: lo = 2 must be less than hi = 1", "0.9 0.9 tube z 0 0 1 2 1"},
      {"tube radius 0 must be > 0", "0.9 0.9 tube z 0 0 0 0 1"},
      {"rotate applies to a plane, cylinder, disk or tube", "0.9 0.9 box 0 1 0 1 0 1 rotate 1"},
      {"box: ylo = 2 must be less than yhi = 1", "0.9 0.9 box 0 1 2 1 0 1"},
      {"Illegal fix wall/hardsphere plane command: missing argument", "0.9 0.9 plane 0 0 0 0 1"},
  };
  for (const auto &b : bad) EXPECT_LMP_ERROR(b.first, command(f + b.second));
  // at run time
  command(f + "0.9 0.9 plane 0 -2 0 0 1 0");
  EXPECT_LMP_ERROR("requires fix nve/hardsphere", command("run 0"));
  fresh();
  commands({"fix hs all nve/hardsphere", f + "0.9 0.9 plane 0 0 0 0 0 1"});
  EXPECT_LMP_ERROR("normal has a component along periodic dimension z", command("run 0"));
  fresh();
  commands({"fix hs all nve/hardsphere", f + "0.9 0.9 plane 0 0.2 0 0 1 0"});
  EXPECT_LMP_ERROR("atom 1 .* is behind fix w by 0.7", command("run 0"));
  fresh();
  commands({"fix hs all nve/hardsphere", f + "0.9 0.9 tube z 0 0 2 -1 4.5"});
  EXPECT_LMP_ERROR("a disk or tube must stay inside the box in periodic dimension z",
                   command("run 0"));
  fresh();
  commands({"fix hs all nve/hardsphere", f + "0.9 0.9 plane 0 0.2 0 0 1 0", "unfix hs",
            "fix hs all nve/hardsphere overlap warn"});
  command("run 0");
  SUCCEED();
}

// A smooth sphere (every pair e_t = 1) sliding onto a rough wall (e_t = 0) under gravity: its
// contact point's tangential velocity is stopped, so vx drops to 5/7 of its value and it spins
// up to omega_y = vx' / R (closed form: the impulse J = (2/7) m u_t, I = 2/5 m R^2). The wall
// alone must switch the spins on.
TEST_F(WallTest, RoughWallSpinsSmoothSpheres)
{
  for (const std::string et_pair : {"1.0", "0.5"}) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -5 5 -5 5 -1 3",
              "create_box 1 b", "create_atoms 1 single 0 0 1 units box", "set type 1 diameter 0.5",
              "set type 1 density 1.0", "velocity all set 0.5 0 0", "pair_style hardsphere",
              "pair_coeff 1 1 1.0 " + et_pair, "fix hs all nve/hardsphere gravity 0 0 -1",
              "fix floor all wall/hardsphere 1.0 0.0 plane 0 0 0 0 0 1", "timestep 0.01",
              "run 200"});
    ASSERT_EQ(fixvec("floor", 2), 1.0) << "pair e_t " << et_pair;
    auto s = global_state(lmp);
    EXPECT_NEAR(s[3], 5.0 / 14.0, 1e-12) << "pair e_t " << et_pair;
    EXPECT_NEAR(s[7], 10.0 / 7.0, 1e-12) << "pair e_t " << et_pair;
    EXPECT_NEAR(s[6], 0.0, 1e-14);
    EXPECT_NEAR(s[8], 0.0, 1e-14);
  }
}

// fix pour (polydisperse, with its overlap checks against the spheres already there) and fix
// deposit feed spheres to the integrator: the run completes (it used to hang in the pair
// style's init), every sphere arrives, none overlaps another or leaves the box.
TEST_F(WallTest, PourAndDepositInsertSpheres)
{
  commands({"units lj", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
            "region b block 0 6 0 6 0 12", "create_box 2 b", "pair_style hardsphere",
            "pair_coeff * * 0.5 1.0", "fix g all gravity 1.0 vector 0 0 -1",
            "fix hs all nve/hardsphere", "fix w all wall/hardsphere 0.5 1.0 box 0 6 0 6 0 NULL",
            "region ins block 0.6 5.4 0.6 5.4 6 10",
            "fix p all pour 40 1 4767548 region ins diam poly 2 0.8 0.5 1.0 0.5", "timestep 0.01",
            "run 400"});
  EXPECT_EQ(lmp->atom->natoms, 40);
  EXPECT_GT(min_pair_gap(), -1e-9);
  command("unfix p");
  commands({"region dep block 1 5 1 5 10 11",
            "fix d all deposit 5 2 50 7781 region dep near 1.0 vz -1 -1 attempt 50", "run 400"});
  EXPECT_EQ(lmp->atom->natoms, 45);
  EXPECT_GT(min_pair_gap(), -1e-9);
  auto s = global_state(lmp);
  for (int i = 0; i < static_cast<int>(lmp->atom->natoms); i++)
    for (int d = 0; d < 2; d++) {
      EXPECT_GT(s[9 * i + d], 0.0);
      EXPECT_LT(s[9 * i + d], 6.0);
    }
}

// The 'gravity' keyword's potential energy is the fix's energy in thermo's pe: in an inelastic
// rough gas falling in a closed box, kinetic (translational and rotational) plus potential plus
// dissipated energy stays at its initial value, to round-off.
TEST_F(WallTest, EnergyBalanceUnderGravity)
{
  gas_in_box();
  commands({"fix hs all nve/hardsphere gravity 0 0 -1",
            "fix w all wall/hardsphere 0.7 0.6 box 0 6 0 6 0 6", "compute rot all erotate/sphere",
            "thermo_style custom step ke pe etotal c_rot f_hs[7]", "thermo_modify norm no",
            "timestep 0.01", "run 0"});
  const double m_total = value("mass(all)"), zcm = value("xcm(all,z)");
  EXPECT_NEAR(value("pe"), m_total * zcm, 1e-12 * m_total * zcm);    // -sum m g.x, g = -z
  const double e0 = value("etotal+c_rot+f_hs[7]");
  for (int k = 0; k < 4; k++) {
    command("run 500");
    EXPECT_NEAR(value("etotal+c_rot+f_hs[7]"), e0, 1e-10 * std::fabs(e0)) << "after " << k;
  }
  EXPECT_GT(value("f_hs[7]"), 0.1 * std::fabs(e0));    // much was dissipated
  command("fix_modify hs energy no");
  command("run 0");
  EXPECT_EQ(value("pe"), 0.0);
}

// Wall inputs that ran with a wrong result (spheres behind an oscillating wall whose phase had
// lost its precision) or ended in LAMMPS's "Lost atoms".
TEST_F(WallTest, BadMotionInput)
{
  auto fresh = [&]() {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -5 5 -5 5 -5 5",
              "create_box 1 b", "create_atoms 1 single 0 0 0", "set group all diameter 1.0",
              "set group all mass 1.0", "pair_style hardsphere", "pair_coeff 1 1 1.0 1.0",
              "fix hs all nve/hardsphere gravity 0 0 -1"});
  };
  fresh();
  const std::string f = "fix w all wall/hardsphere 0.9 1.0 plane 0 0 -1 0 0 1 ";
  EXPECT_LMP_ERROR("start = -1e\\+300 is too far from the current time 0",
                   command(f + "oscillate 0 0 1 0.1 1.0 start -1e300"));
  command(f + "oscillate 0 0 1 0.1 1.0 start -1e3");    // a start well within range is fine
  // an oscillation far larger than the box pushes the sphere out through the top: said as such
  fresh();
  commands({f + "oscillate 0 0 1 100 1.0", "timestep 0.001"});
  EXPECT_LMP_ERROR("atom 1 left the box through its fixed z boundary", command("run 2000"));
}

// A sphere placed exactly touching a floor (zero gap, at rest, under gravity) and a resting
// stack of three touching spheres on it: with the default rest guard and with rest 0, no
// sphere sinks into the floor (it used to end 45 % of its radius below it) and no pair
// overlaps; rest 0 is taken as 1e-9: a resting sphere hops 1e-9 of its radius (about 160
// contacts a step here), never meeting the floor again at the same instant without end.
TEST_F(WallTest, ZeroGapOnAFloorHolds)
{
  for (const std::string rest : {"", "rest 0"}) {
    for (int n : {1, 3}) {
      destroy();
      create();
      commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -2 2 -2 2 -1 6",
                "create_box 1 b"});
      for (int k = 0; k < n; k++)
        command(fmt::format("create_atoms 1 single 0 0 {} units box", 0.5 + k));
      commands({"set type 1 diameter 1.0", "set type 1 mass 1.0", "pair_style hardsphere",
                "pair_coeff 1 1 0.5 1.0", "fix hs all nve/hardsphere gravity 0 0 -1",
                "fix floor all wall/hardsphere 0.5 1.0 plane 0 0 0 0 0 1 " + rest,
                "timestep 0.01"});
      for (int block = 0; block < 10; block++) {
        command("run 300");
        auto s = global_state(lmp);
        for (int k = 0; k < n; k++) EXPECT_GE(s[9 * k + 2] - 0.5, -1e-12) << rest << " " << n;
        if (n == 3) EXPECT_GT(min_pair_gap(), -1e-12) << rest;
      }
      // a sphere at rest on the floor stays within the hop height of the guard
      auto s = global_state(lmp);
      EXPECT_LT(s[2] - 0.5, rest.empty() ? 1e-4 * 0.5 * (1 + 1e-9) : (n == 1 ? 1e-9 : 1e-6))
          << rest << " " << n;
      if (n == 1 && !rest.empty()) EXPECT_LE(fixvec("floor", 2), 200.0 * 3000);
      // no collision made elastic by the event cap (with rest 0 the stack's pair collisions
      // collapse inelastically on the 1e-9 R hops of its bottom sphere: the cap holds them)
      if (rest.empty() || n == 1) EXPECT_EQ(fixvec("hs", 10), 0.0) << rest << " " << n;
    }
  }
}

// A sphere sliding onto a floor with wall friction mu (Walton): where the sticking impulse that
// e_t = 0 asks for, (2/7) m vx, exceeds mu times the normal one, mu m (1 + e_n) |vz|, the
// sphere slides: vx' = vx - mu (1 + e_n) |vz| and omega_y = (5/2) mu (1 + e_n) |vz| / R; with
// a larger mu it sticks (vx' = 5 vx / 7), as without friction.
TEST_F(WallTest, FrictionalFloorSlidesOrSticks)
{
  const double R = 0.25, vx = 0.5, en = 0.5, vz = std::sqrt(1.5);    // falls 0.75 under g = 1
  for (const double mu : {0.05, 0.5}) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -5 5 -5 5 -1 3",
              "create_box 1 b", "create_atoms 1 single 0 0 1 units box", "set type 1 diameter 0.5",
              "set type 1 density 1.0", fmt::format("velocity all set {} 0 0", vx),
              "pair_style hardsphere", "pair_coeff 1 1 1.0 1.0",
              "fix hs all nve/hardsphere gravity 0 0 -1",
              fmt::format("fix floor all wall/hardsphere {} 0.0 plane 0 0 0 0 0 1 mu {}", en, mu),
              "timestep 0.01", "run 200"});
    ASSERT_EQ(fixvec("floor", 2), 1.0) << mu;
    auto s = global_state(lmp);
    const double jt = mu * (1.0 + en) * vz;    // per unit mass
    const bool slides = jt < 2.0 / 7.0 * vx;
    EXPECT_EQ(slides, mu == 0.05);
    EXPECT_NEAR(s[3], slides ? vx - jt : 5.0 / 7.0 * vx, 1e-12) << mu;
    EXPECT_NEAR(s[7], slides ? 2.5 * jt / R : 5.0 / 7.0 * vx / R, 1e-12) << mu;
  }
  EXPECT_LMP_ERROR("mu = -1 must be >= 0",
                   command("fix f2 all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 mu -1"));
}
