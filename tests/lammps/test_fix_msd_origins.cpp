// Tests of fix msd/origins through LAMMPS input against closed forms.

#include "hs_testing.h"

#include "comm.h"
#include "fix.h"
#include "modify.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace {

class MsdTest : public LAMMPSFixture {
 protected:
  double cell(int i, int j) { return lmp->modify->get_fix_by_id("m")->compute_array(i, j); }
  // free atoms with known velocities crossing a periodic box many times
  void ballistic()
  {
    commands({"units lj", "atom_style atomic", "boundary p p p", "region b block 0 5 0 5 0 5",
              "create_box 1 b", "mass 1 1.0"});
    for (int i = 0; i < 10; i++)
      command(fmt::format("create_atoms 1 single {} {} {} units box", 0.5 * i, 0.3 * i, 4.9));
    commands({"variable vx atom 0.3*id", "variable vy atom 0.1-0.05*id", "variable vz atom 0.2",
              "velocity all set v_vx v_vy v_vz", "pair_style zero 1.0", "pair_coeff * *",
              "neighbor 0.5 bin", "fix nve all nve", "timestep 0.1"});
  }
  // mean of v^2 and v^4 over the ten atoms (3d or the xy plane)
  void moments(bool plane, double &v2, double &v4)
  {
    v2 = v4 = 0.0;
    for (int id = 1; id <= 10; id++) {
      const double vx = 0.3 * id, vy = 0.1 - 0.05 * id, vz = 0.2;
      const double s = vx * vx + vy * vy + (plane ? 0.0 : vz * vz);
      v2 += s / 10;
      v4 += s * s / 10;
    }
  }
};

}    // namespace

TEST_F(MsdTest, BallisticAllLagsAcrossPeriodicBoundaries)
{
  ballistic();
  commands({"fix m all msd/origins 5 200 lags all", "run 500"});
  double v2, v4;
  moments(false, v2, v4);
  // 101 frames: lags 0..100, lag time = 5 steps * 0.1
  for (int q : {1, 10, 50, 100}) {
    const double t = q * 0.5;
    EXPECT_DOUBLE_EQ(cell(q, 0), q);
    EXPECT_NEAR(cell(q, 1), t, 1e-12);
    EXPECT_NEAR(cell(q, 2), v2 * t * t, 1e-9 * v2 * t * t) << q;
    EXPECT_NEAR(cell(q, 3), v4 * std::pow(t, 4), 1e-9 * v4 * std::pow(t, 4)) << q;
    EXPECT_NEAR(cell(q, 4), 0.6 * v4 / (v2 * v2) - 1.0, 1e-9) << q;
  }
}

TEST_F(MsdTest, PlaneLogLagsAndFile)
{
  ballistic();
  const std::string file = "hs_msd_" + std::to_string(nprocs()) + ".txt";
  commands({"fix m all msd/origins 2 1000 plane z lags 5 file " + file, "run 400"});
  double v2, v4;
  moments(true, v2, v4);
  int rows = 0;
  for (int q = 1; q < 100 && cell(q, 0) > 0; q++, rows++) {
    const double t = cell(q, 1);
    EXPECT_NEAR(cell(q, 2), v2 * t * t, 1e-9 * v2 * t * t);
    // 2d prefactor d/(d+2) = 1/2
    EXPECT_NEAR(cell(q, 4), 0.5 * v4 / (v2 * v2) - 1.0, 1e-9);
  }
  EXPECT_GT(rows, 8);
  EXPECT_LT(rows, 20);
  EXPECT_DOUBLE_EQ(cell(rows, 0), 200.0);    // the longest lag, 200 of 201 frames
  const auto lines = rank0_data_lines(file);
  if (!lines.empty() || nprocs() == 1) EXPECT_EQ(static_cast<int>(lines.size()), rows + 1);
}

TEST_F(MsdTest, BadInput)
{
  ballistic();
  EXPECT_LMP_ERROR("Nevery = 0 must be >= 1", command("fix m all msd/origins 0 10"));
  EXPECT_LMP_ERROR("Nframes = 1 must be >= 2", command("fix m all msd/origins 1 1"));
  EXPECT_LMP_ERROR("plane w must be x, y or z", command("fix m all msd/origins 1 10 plane w"));
  EXPECT_LMP_ERROR("lags 0 must be all or >= 1", command("fix m all msd/origins 1 10 lags 0"));
  EXPECT_LMP_ERROR("Unknown fix msd/origins keyword: every",
                   command("fix m all msd/origins 1 10 every 2"));
}

// Under rerun the first frame is taken once: a dump of 11 frames gives 11 frames (lags 0..10)
// and the ballistic MSD at every lag (a doubled first frame gave 12 and a wrong lag 1).
TEST_F(MsdTest, RerunTakesEachFrameOnce)
{
  ballistic();
  const std::string dump = "msd_rerun_" + std::to_string(nprocs()) + ".dump";
  commands({"dump d all custom 5 " + dump + " id type x y z ix iy iz", "run 50", "undump d",
            "unfix nve", "fix m all msd/origins 5 100 lags all",
            "rerun " + dump + " dump x y z ix iy iz"});
  auto *f = lmp->modify->get_fix_by_id("m");
  f->compute_array(0, 0);
  EXPECT_EQ(f->size_array_rows, 11);
  double v2, v4;
  moments(false, v2, v4);
  for (int q : {1, 5, 10}) {
    const double t = q * 0.5;
    EXPECT_NEAR(cell(q, 2), v2 * t * t, 1e-9 * v2 * t * t) << q;
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (lmp->comm->me == 0) std::remove(dump.c_str());
}
