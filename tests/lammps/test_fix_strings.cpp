// Tests of fix strings through LAMMPS input against a hand-built string.

#include "hs_testing.h"

#include "atom.h"
#include "comm.h"
#include "fix.h"
#include "modify.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "atom.h"

TEST_F(LAMMPSFixture, FixStringsChainAndSingles)
{
  const std::string file = "hs_strings_" + std::to_string(nprocs()) + ".txt";
  // a chain of 4 atoms 1 apart along x moving at +1: over a lag of 1 time unit each one moves
  // into the next one's old place; one fast atom far away; two atoms at rest
  commands({"units lj", "atom_style sphere", "boundary p p p", "region b block -20 20 -20 20 -5 5",
            "create_box 1 b"});
  for (int k = 0; k < 4; k++) command(fmt::format("create_atoms 1 single {} 0 0 units box", k));
  commands({"create_atoms 1 single 10 10 0 units box", "create_atoms 1 single -10 5 0 units box",
            "create_atoms 1 single -10 -5 0 units box", "set group all diameter 1.0",
            "set group all mass 1.0", "group movers id 1:5", "velocity movers set 1 0 0",
            "pair_style zero 1.0", "pair_coeff * *", "fix nve all nve", "timestep 0.01",
            "fix st all strings 10 10 rstar 0.5 file " + file, "run 100 post no"});
  auto *f = lmp->modify->get_fix_by_id("st");
  EXPECT_EQ(f->compute_vector(0), 5.0);    // mobile
  EXPECT_EQ(f->compute_vector(1), 2.0);    // strings: the chain and the single fast atom
  EXPECT_EQ(f->compute_vector(2), 1.0);
  EXPECT_DOUBLE_EQ(f->compute_vector(3), 2.5);
  EXPECT_DOUBLE_EQ(f->compute_vector(4), (16.0 + 1.0) / 5.0);
  EXPECT_DOUBLE_EQ(f->compute_vector(5), 4.0);
  EXPECT_DOUBLE_EQ(f->compute_vector(6), 4.0);
  // per atom: the chain shares a string number, the resting atoms have 0
  std::map<int, double> sid;
  for (int i = 0; i < lmp->atom->nlocal; i++) sid[lmp->atom->tag[i]] = f->vector_atom[i];
  for (const auto &p : sid) {
    if (p.first <= 4 && sid.count(1)) EXPECT_EQ(p.second, sid[1]);
    if (p.first >= 6) EXPECT_EQ(p.second, 0.0);
    if (p.first <= 5) EXPECT_GT(p.second, 0.0);
  }
  // the pooled distribution: one origin (samples 0 and 10), a string of 4 and one of 1
  const auto lines = rank0_data_lines(file);
  std::map<int, long> dist;
  for (const auto &l : lines) {
    std::istringstream is(l);
    int L;
    long c;
    is >> L >> c;
    dist[L] = c;
  }
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me == 0) {
    EXPECT_EQ(dist[1], 1);
    EXPECT_EQ(dist[4], 1);
    EXPECT_EQ(dist[2] + dist[3], 0);
  }
}

// r* from the van Hove function: a population of fast atoms among slow ones (two Gaussian
// speeds) makes the measured distribution cross its Gaussian; the fast ones are mobile.
TEST_F(LAMMPSFixture, FixStringsRstarAuto)
{
  commands({"units lj", "dimension 2", "atom_style sphere", "boundary p p p", "lattice sq 0.25",
            "region b block 0 30 0 30 -0.5 0.5", "create_box 1 b", "create_atoms 1 box",
            "set group all diameter 1.0", "set group all mass 1.0",
            // Gaussian velocities by Box-Muller from hashes of the atom ID (the same on any
            // number of ranks): speeds 10 times larger for every fifth atom
            "variable h1 atom sin(id*12.9898)*43758.5453", "variable u1 atom v_h1-floor(v_h1)",
            "variable h2 atom sin(id*78.233)*24634.6345", "variable u2 atom v_h2-floor(v_h2)",
            "variable g atom (0.2+1.8*(id%5==0))*sqrt(-2*ln(v_u1+1e-12))",
            "variable vx atom v_g*cos(2*PI*v_u2)", "variable vy atom v_g*sin(2*PI*v_u2)",
            "velocity all set v_vx v_vy 0", "pair_style zero 1.0", "pair_coeff * *",
            "fix nve all nve", "timestep 0.01",
            "fix st all strings 10 10 plane z" /* rstar auto by default */, "run 100 post no"});
  auto *f = lmp->modify->get_fix_by_id("st");
  const double rstar = f->compute_vector(7);
  // between the rms displacements over t* = 1 of the slow (0.28) and the fast (2.8) atoms
  EXPECT_GT(rstar, 0.28);
  EXPECT_LT(rstar, 2.8);
  // about the fifth of the atoms that are fast
  const double natoms = static_cast<double>(lmp->atom->natoms);
  EXPECT_GT(f->compute_vector(0), 0.1 * natoms);
  EXPECT_LT(f->compute_vector(0), 0.3 * natoms);
  // the van Hove array: normalised densities, and r* where measured and Gaussian cross
  double norm = 0.0;
  for (int b = 0; b < 50; b++)
    norm += f->compute_array(b, 1) * (f->compute_array(1, 0) - f->compute_array(0, 0));
  EXPECT_NEAR(norm, 1.0, 1e-9);
  int cross = -1;
  for (int b = 1; b < 50; b++)
    if (f->compute_array(b - 1, 0) <= rstar && rstar <= f->compute_array(b, 0)) cross = b;
  ASSERT_GT(cross, 0);
  const double d0 = f->compute_array(cross - 1, 1) - f->compute_array(cross - 1, 2);
  const double d1 = f->compute_array(cross, 1) - f->compute_array(cross, 2);
  EXPECT_LE(d0 * d1, 0.0);
}

TEST_F(LAMMPSFixture, FixStringsBadInput)
{
  commands({"units lj", "atom_style sphere", "region b block 0 5 0 5 0 5", "create_box 1 b"});
  EXPECT_LMP_ERROR("Nevery = 0 must be >= 1", command("fix s all strings 0 5 rstar 1"));
  EXPECT_LMP_ERROR("lag = 0 samples must be >= 1", command("fix s all strings 1 0 rstar 1"));
  EXPECT_LMP_ERROR("one of rstar or fraction, not both",
                   command("fix s all strings 1 5 rstar 1 fraction 0.2"));
  EXPECT_LMP_ERROR("fraction = 2 must be in", command("fix s all strings 1 5 fraction 2"));
  EXPECT_LMP_ERROR("Unknown fix strings keyword: cut", command("fix s all strings 1 5 cut 1"));
}

// Under rerun each frame of the dump is one sample (the first one used to be taken twice): 11
// frames and a lag of 5 samples give 6 origins, as the file's header says.
TEST_F(LAMMPSFixture, FixStringsRerunTakesEachFrameOnce)
{
  const std::string dump = "hs_strings_rerun_" + std::to_string(nprocs()) + ".dump";
  const std::string file = "hs_strings_rerun_" + std::to_string(nprocs()) + ".txt";
  commands({"units lj", "atom_style sphere", "boundary p p p", "region b block -20 20 -20 20 -5 5",
            "create_box 1 b"});
  for (int k = 0; k < 4; k++) command(fmt::format("create_atoms 1 single {} 0 0 units box", k));
  commands({"set group all diameter 1.0", "set group all mass 1.0", "velocity all set 1 0 0",
            "pair_style zero 1.0", "pair_coeff * *", "fix nve all nve", "timestep 0.01",
            "dump d all custom 10 " + dump + " id type x y z ix iy iz radius", "run 100 post no",
            "undump d", "unfix nve", "fix st all strings 10 5 rstar 0.5 file " + file,
            "rerun " + dump + " dump x y z ix iy iz"});
  const std::string text = rank0_text(file);
  if (lmp->comm->me == 0) {
    EXPECT_NE(text.find("pooled over 6 origins"), std::string::npos) << text;
    std::remove(dump.c_str());
  }
}
