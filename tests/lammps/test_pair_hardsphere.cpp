// Tests of pair_style hardsphere: coefficients, mixing, parameter files, restart, errors.

#include "hs_testing.h"

#include "force.h"
#include "pair.h"

#include <cstdio>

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
  EXPECT_LMP_ERROR("expected I J e_n e_t", command("pair_coeff 1 1 0.5 0.5 0.5"));
  EXPECT_LMP_ERROR("Numeric index 3 is out of bounds", command("pair_coeff 1 3 0.5 0.5"));
  EXPECT_LMP_ERROR("unexpected argument", command("pair_style hardsphere 2.5"));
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
