// Tests of pair_style hardsphere: coefficients, mixing, parameter files, restart, errors.

#include "hs_testing.h"

#include "comm.h"
#include "fix.h"
#include "force.h"
#include "modify.h"
#include "pair.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace {

class PairTest : public LAMMPSFixture {
 protected:
  void box(int ntypes, const char *style = "sphere")
  {
    commands({"units lj", std::string("atom_style ") + style, "region b block 0 10 0 10 0 10",
              "create_box " + std::to_string(ntypes) + " b"});
  }
  double coeff(const char *name, int i, int j)
  {
    int dim;
    auto **p = (double **) lmp->force->pair->extract(name, dim);
    return p[i][j];
  }
};

}    // namespace

TEST_F(PairTest, SetsCoefficients)
{
  box(2);
  commands({"pair_style hardsphere", "pair_coeff 1 1 0.5 0.9", "pair_coeff 1 2 0.7 -0.3",
            "pair_coeff 2 2 0.8 1.0", "create_atoms 1 single 1 1 1", "create_atoms 2 single 5 5 5",
            "set type 1 diameter 1.0", "set type 2 diameter 2.0", "fix hs all nve/hardsphere",
            "run 0"});
  EXPECT_DOUBLE_EQ(coeff("e_n", 1, 2), 0.7);
  EXPECT_DOUBLE_EQ(coeff("e_t", 2, 1), -0.3);
  // cutoff from the per-type maximum radii
  EXPECT_NEAR(lmp->force->pair->cutforce, 2.0, 1e-14);
}

TEST_F(PairTest, GeometricAndArithmeticMixing)
{
  box(2);
  commands({"pair_style hardsphere", "pair_coeff 1 1 0.4 0.9", "pair_coeff 2 2 0.9 0.4",
            "create_atoms 1 single 1 1 1", "set type 1 diameter 1.0", "fix hs all nve/hardsphere",
            "run 0"});
  EXPECT_NEAR(coeff("e_n", 1, 2), 0.6, 1e-14);
  EXPECT_NEAR(coeff("e_t", 1, 2), 0.6, 1e-14);
  commands({"pair_modify mix arithmetic", "run 0"});
  EXPECT_NEAR(coeff("e_n", 1, 2), 0.65, 1e-14);
}

TEST_F(PairTest, ParameterFile)
{
  box(2);
  const std::string file = HARDSPHERE_SOURCE_DIR "/potentials/murdoch2012.hardsphere";
  commands({"pair_style hardsphere", "pair_coeff * * " + file + " steel steel",
            "create_atoms 1 single 1 1 1", "set type 1 diameter 1.0", "fix hs all nve/hardsphere",
            "run 0"});
  EXPECT_DOUBLE_EQ(coeff("e_n", 1, 2), 0.5);
  EXPECT_DOUBLE_EQ(coeff("e_t", 2, 2), 0.9);
  EXPECT_LMP_ERROR("no entry for materials steel glass",
                   command("pair_coeff * * " + file + " steel glass"));
  EXPECT_LMP_ERROR("one material name per atom type", command("pair_coeff * * " + file + " steel"));
}

TEST_F(PairTest, BadInput)
{
  box(2);
  command("pair_style hardsphere");
  EXPECT_LMP_ERROR("e_n = 1.5 is out of range", command("pair_coeff 1 1 1.5 1.0"));
  EXPECT_LMP_ERROR("e_n = -0.1 is out of range", command("pair_coeff 1 1 -0.1 1.0"));
  EXPECT_LMP_ERROR("e_t = -2 is out of range", command("pair_coeff 1 1 0.5 -2"));
  EXPECT_LMP_ERROR("expected I J e_n e_t", command("pair_coeff 1 1 0.5"));
  EXPECT_LMP_ERROR("Unknown pair_coeff hardsphere keyword 0.5: expected roll or twist",
                   command("pair_coeff 1 1 0.5 0.5 0.5 0.5"));
  EXPECT_LMP_ERROR("roll = -0.1 is out of range: it must be >= 0",
                   command("pair_coeff 1 1 0.5 0.5 0.5 roll -0.1"));
  EXPECT_LMP_ERROR("twist = x is not a number", command("pair_coeff 1 1 0.5 0.5 twist x"));
  EXPECT_LMP_ERROR("Illegal pair_coeff hardsphere roll command: missing argument",
                   command("pair_coeff 1 1 0.5 0.5 roll"));
  EXPECT_LMP_ERROR("Numeric index 3 is out of bounds", command("pair_coeff 1 3 0.5 0.5"));
  EXPECT_LMP_ERROR("unexpected argument", command("pair_style hardsphere 2.5"));
  // values that are not numbers are named as such (not taken for a parameter file)
  EXPECT_LMP_ERROR("e_n = nan is not a number", command("pair_coeff 1 1 nan 1.0"));
  EXPECT_LMP_ERROR("e_n = inf is not a number", command("pair_coeff 1 1 inf 1.0"));
  EXPECT_LMP_ERROR("e_n = abc is not a number", command("pair_coeff 1 2 abc 1.0"));
  EXPECT_LMP_ERROR("e_t = nan is not a number", command("pair_coeff 1 1 0.5 nan"));
  EXPECT_LMP_ERROR("e_n = nan is not a number", command("pair_coeff * * nan 1.0"));
  command("pair_coeff 1 1 0.5 1.0");
  command("create_atoms 1 single 1 1 1");
  command("fix hs all nve/hardsphere");
  EXPECT_LMP_ERROR("All pair coeffs are not set", command("run 0"));
}

TEST_F(PairTest, NeedsSphereAttributes)
{
  box(1, "atomic");
  command("pair_style hardsphere");
  command("pair_coeff 1 1 0.5 1.0");
  command("create_atoms 1 single 1 1 1");
  command("mass 1 1.0");
  EXPECT_LMP_ERROR("requires atom attributes radius and rmass", command("run 0"));
}

TEST_F(PairTest, RestartKeepsCoefficients)
{
  box(2);
  const std::string file = "hs_pair_restart_" + std::to_string(nprocs()) + ".rst";
  commands({"pair_style hardsphere", "pair_coeff 1 1 0.5 0.9", "pair_coeff 2 2 0.8 -0.5",
            "create_atoms 1 single 1 1 1", "set type 1 diameter 1.0", "fix hs all nve/hardsphere",
            "run 0", "write_restart " + file});
  destroy();
  create();
  commands({"read_restart " + file, "fix hs all nve/hardsphere", "run 0"});
  EXPECT_DOUBLE_EQ(coeff("e_n", 1, 1), 0.5);
  EXPECT_DOUBLE_EQ(coeff("e_t", 2, 2), -0.5);
  EXPECT_NEAR(coeff("e_n", 1, 2), std::sqrt(0.4), 1e-14);
  MPI_Barrier(MPI_COMM_WORLD);
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me == 0) std::remove(file.c_str());
}

// pair_style hybrid hardsphere granular: the pairs hardsphere owns collide as hard spheres
// (e_n = 0.5: the head-on pair of type 1 separates at half its approach speed, one collision);
// the pair owned by granular (Hooke springs, no damping) is never predicted as a collision: its
// spheres overlap while in contact and bounce off elastically through the spring force alone.
TEST_F(PairTest, HybridLeavesOtherPairsToTheirStyle)
{
  commands({"units lj", "atom_style sphere", "atom_modify map array", "boundary f f f",
            "comm_modify vel yes", "region b block -6 6 -6 6 -6 6", "create_box 2 b",
            "create_atoms 1 single -1 3 0", "create_atoms 1 single 1 3 0",
            "create_atoms 2 single -1 -3 0", "create_atoms 2 single 1 -3 0",
            "set group all diameter 1.0", "set group all mass 1.0", "velocity all set 0 0 0",
            "set atom 1 vx 0.5", "set atom 2 vx -0.5", "set atom 3 vx 0.5", "set atom 4 vx -0.5",
            "pair_style hybrid hardsphere granular", "pair_coeff 1 1 hardsphere 0.5 1.0",
            "pair_coeff 1 2 hardsphere 0.5 1.0",
            "pair_coeff 2 2 granular hooke 1000.0 0.0 tangential linear_nohistory 0.0 0.0",
            "fix hs all nve/hardsphere", "timestep 0.001", "run 1000"});
  EXPECT_NEAR(value("vx[3]"), 0.5, 1e-12);    // just in contact at t = 1
  // half way through the spring's contact (pi sqrt(m_eff / k) = 0.070): overlapped by about
  // v_rel / omega = 1 / sqrt(2000) = 0.022
  command("run 35");
  EXPECT_LT(value("x[4]-x[3]-1.0"), -0.015);
  command("run 1965");
  EXPECT_EQ(lmp->modify->get_fix_by_id("hs")->compute_vector(1), 1.0);    // total collisions
  EXPECT_NEAR(value("vx[1]"), -0.25, 1e-12);
  EXPECT_NEAR(value("vx[2]"), 0.25, 1e-12);
  // the soft pair: elastic bounce through the spring (leapfrog error only), after an overlap
  EXPECT_NEAR(value("vx[3]"), -0.5, 1e-3);
  EXPECT_NEAR(value("vx[4]"), 0.5, 1e-3);
}

// A type pair given both to hardsphere and to another style (hybrid/overlay) cannot work.
TEST_F(PairTest, HybridOverlayOnOnePairIsAnError)
{
  commands({"units lj", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
            "region b block -6 6 -6 6 -6 6", "create_box 2 b", "create_atoms 1 single 0 0 0",
            "create_atoms 2 single 2 0 0", "set group all diameter 1.0", "set group all mass 1.0",
            "pair_style hybrid/overlay hardsphere granular", "pair_coeff * * hardsphere 0.5 1.0",
            "pair_coeff 2 2 granular hooke 1000.0 0.0 tangential linear_nohistory 0.0 0.0",
            "fix hs all nve/hardsphere"});
  EXPECT_LMP_ERROR("gives type pair 2 2 to hardsphere and to another style", command("run 0"));
}

// Rolling and twisting resistance: the roll and twist keywords (with or without mu), mixing
// (like e_n: geometric, so a type without one gives the pair none; arithmetic means), restart
// files.
TEST_F(PairTest, RollingAndTwistingCoefficients)
{
  box(3);
  const std::string file = "hs_pair_roll_" + std::to_string(nprocs()) + ".rst";
  commands({"pair_style hardsphere", "pair_coeff 1 1 0.5 0.9 0.4 roll 0.04 twist 0.01",
            "pair_coeff 2 2 0.8 0.5 twist 0.04 roll 0.09", "pair_coeff 3 3 0.7 0.5",
            "create_atoms 1 single 1 1 1", "set type 1 diameter 1.0", "fix hs all nve/hardsphere",
            "run 0"});
  EXPECT_DOUBLE_EQ(coeff("roll", 1, 1), 0.04);
  EXPECT_DOUBLE_EQ(coeff("twist", 1, 1), 0.01);
  EXPECT_DOUBLE_EQ(coeff("mu", 1, 1), 0.4);
  EXPECT_DOUBLE_EQ(coeff("roll", 2, 2), 0.09);
  EXPECT_EQ(coeff("mu", 2, 2), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(coeff("roll", 1, 2), 0.06, 1e-15);
  EXPECT_NEAR(coeff("twist", 2, 1), 0.02, 1e-15);
  EXPECT_EQ(coeff("roll", 1, 3), 0.0);
  command("write_restart " + file);
  destroy();
  create();
  commands({"read_restart " + file, "fix hs all nve/hardsphere", "run 0"});
  EXPECT_DOUBLE_EQ(coeff("roll", 2, 2), 0.09);
  EXPECT_DOUBLE_EQ(coeff("twist", 1, 1), 0.01);
  EXPECT_NEAR(coeff("roll", 2, 1), 0.06, 1e-15);
  EXPECT_DOUBLE_EQ(coeff("mu", 1, 1), 0.4);
  command("pair_modify mix arithmetic");
  command("run 0");
  EXPECT_NEAR(coeff("roll", 1, 3), 0.02, 1e-15);
  MPI_Barrier(MPI_COMM_WORLD);
  if (lmp->comm->me == 0) std::remove(file.c_str());
}

// The optional Coulomb friction coefficient: pair_coeff's fifth value, a parameter file's fifth
// column, mixing (like e_n when both types give one, the one given otherwise, none: no cap),
// restart files, and its bad values.
TEST_F(PairTest, FrictionCoefficients)
{
  box(3);
  const double inf = std::numeric_limits<double>::infinity();
  const std::string file = "hs_pair_mu_" + std::to_string(nprocs()) + ".rst";
  commands({"pair_style hardsphere", "pair_coeff 1 1 0.5 0.9 0.4", "pair_coeff 2 2 0.8 0.5 0.1",
            "pair_coeff 3 3 0.7 0.5", "create_atoms 1 single 1 1 1", "set type 1 diameter 1.0",
            "fix hs all nve/hardsphere", "run 0"});
  EXPECT_DOUBLE_EQ(coeff("mu", 1, 1), 0.4);
  EXPECT_NEAR(coeff("mu", 1, 2), std::sqrt(0.04), 1e-15);
  EXPECT_DOUBLE_EQ(coeff("mu", 1, 3), 0.4);
  EXPECT_EQ(coeff("mu", 3, 3), inf);
  command("write_restart " + file);
  destroy();
  create();
  commands({"read_restart " + file, "fix hs all nve/hardsphere", "run 0"});
  EXPECT_DOUBLE_EQ(coeff("mu", 2, 2), 0.1);
  EXPECT_NEAR(coeff("mu", 2, 1), 0.2, 1e-15);
  EXPECT_EQ(coeff("mu", 3, 3), inf);
  MPI_Barrier(MPI_COMM_WORLD);
  if (lmp->comm->me == 0) std::remove(file.c_str());
  // a parameter file with a friction column
  const std::string pot = "hs_pair_mu_" + std::to_string(nprocs()) + ".hardsphere";
  if (lmp->comm->me == 0) {
    FILE *fp = fopen(pot.c_str(), "w");
    fprintf(fp, "# m1 m2 e_n e_t mu\nglass glass 0.9 0.3 0.25\nglass steel 0.8 0.4\n"
                "steel steel 0.5 0.9 0.1\n");
    fclose(fp);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  destroy();
  create();
  box(2);
  commands({"pair_style hardsphere", "pair_coeff * * " + pot + " glass steel"});
  EXPECT_DOUBLE_EQ(coeff("mu", 1, 1), 0.25);
  EXPECT_DOUBLE_EQ(coeff("mu", 2, 2), 0.1);
  EXPECT_EQ(coeff("mu", 1, 2), inf);
  EXPECT_LMP_ERROR("mu = -0.1 is out of range: it must be >= 0",
                   command("pair_coeff 1 1 0.5 0.5 -0.1"));
  EXPECT_LMP_ERROR("mu = abc is not a number", command("pair_coeff 1 1 0.5 0.5 abc"));
  EXPECT_LMP_ERROR("Unknown pair_coeff hardsphere keyword 0.2",
                   command("pair_coeff 1 1 0.5 0.5 0.1 0.2"));
  MPI_Barrier(MPI_COMM_WORLD);
  if (lmp->comm->me == 0) std::remove(pot.c_str());
}
