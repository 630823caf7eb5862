// fix nve/hardsphere parallel domain: every rank resolves its own spheres' events; the result
// must not depend on the number of ranks (to the last bit), must agree with the replicated
// scheme and with closed forms, and chains of contacts across subdomain boundaries within one
// step must be resolved exactly in a bounded number of rounds.

#include "hs_state.h"
#include "hs_testing.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "fix.h"
#include "modify.h"

#include <cmath>

namespace {

class DomainTest : public LAMMPSFixture {
 protected:
  double fixvec(LAMMPS_NS::LAMMPS *l, const char *id, int k)
  {
    return l->modify->get_fix_by_id(id)->compute_vector(k - 1);
  }
};

void in(LAMMPS_NS::LAMMPS *l, const std::string &c)
{
  l->input->one(c);
}

// A rough, inelastic bidisperse gas (atom IDs independent of the rank count).
void gas(LAMMPS_NS::LAMMPS *l, const std::string &mode, int nsteps, const std::string &extra = "",
         bool tiled = false)
{
  if (tiled) in(l, "comm_style tiled");
  for (const char *c : {"units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
                        "region b block 0 10 0 10 0 10", "create_box 2 b"})
    in(l, c);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < 5; i++)
    for (int j = 0; j < 5; j++)
      for (int k = 0; k < 5; k++)
        for (const auto &b : basis)
          in(l,
             fmt::format("create_atoms 1 single {} {} {} units box", 2.0 * (i + b[0]),
                         2.0 * (j + b[1]), 2.0 * (k + b[2])));
  for (const char *c :
       {"group small id 1:500:3", "set group small type 2", "set type 1 diameter 1.0",
        "set type 2 diameter 0.7", "set type 1 density 1.9", "set type 2 density 1.9",
        "variable vx atom sin(id*12.9898)", "variable vy atom cos(id*78.233)",
        "variable vz atom sin(id*37.719+1.0)", "velocity all set v_vx v_vy v_vz",
        "pair_style hardsphere", "pair_coeff 1 1 0.8 0.5", "pair_coeff 2 2 0.95 -0.4",
        "pair_coeff 1 2 0.9 0.2"})
    in(l, c);
  // extra: commands, one per line
  for (size_t a = 0; a < extra.size();) {
    size_t b = extra.find('\n', a);
    if (b == std::string::npos) b = extra.size();
    if (b > a) in(l, extra.substr(a, b - a));
    a = b + 1;
  }
  if (tiled) in(l, "balance 1.0 rcb");
  in(l, "fix hs all nve/hardsphere tc 1e-3 parallel " + mode);
  in(l, "timestep 0.02");
  in(l, "variable px equal vcm(all,x)*mass(all)");
  in(l, "variable py equal vcm(all,y)*mass(all)");
  in(l, "run 0");
  in(l, "variable px0 equal $(v_px:%.17g)");
  in(l, "variable py0 equal $(v_py:%.17g)");
  in(l, "run " + std::to_string(nsteps));
}

// A vibrated bed: a dense monolayer of two sizes under gravity between an oscillating plate
// and a lid, inside four side walls.
void bed(LAMMPS_NS::LAMMPS *l, int nsteps)
{
  for (const char *c : {"units lj", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
                        "region b block -6 6 -6 6 -1 3", "create_box 2 b"})
    in(l, c);
  int id = 0;
  for (int i = 0; i < 10; i++)
    for (int j = 0; j < 10; j++) {
      id++;
      in(l,
         fmt::format("create_atoms {} single {} {} {} units box", id % 4 == 0 ? 2 : 1,
                     -4.95 + 1.1 * i + 0.02 * std::sin(id), -4.95 + 1.1 * j,
                     0.6 + 0.05 * std::cos(3.0 * id)));
    }
  for (const char *c :
       {"set type 1 diameter 1.0", "set type 2 diameter 0.7", "set group all density 1.9",
        "variable vx atom 0.3*sin(id*12.9898)", "variable vy atom 0.3*cos(id*78.233)",
        "velocity all set v_vx v_vy 0", "pair_style hardsphere", "pair_coeff * * 0.5 0.9",
        "fix hs all nve/hardsphere gravity 0 0 -1 tc 1e-4 vmin 1e-6 parallel domain",
        "fix sides all wall/hardsphere 0.9 0.9 box -5.6 5.6 -5.6 5.6 NULL NULL",
        "fix plates all wall/hardsphere 0.9 0.9 box NULL NULL NULL NULL 0 1.4 "
        "oscillate 0 0 1 0.08 1.0",
        "timestep 0.01"})
    in(l, c);
  in(l, "run " + std::to_string(nsteps));
}

TEST_F(DomainTest, GasIsTheSameOnAnyRankCount)
{
  auto *ref = serial_reference();
  gas(ref, "domain", 300);
  auto serial = global_state(ref);
  const double ncoll_ref = fixvec(ref, "hs", 2);
  delete ref;
  ref = serial_reference();
  gas(ref, "replicated", 300);
  auto replicated = global_state(ref);
  delete ref;
  create();
  gas(lmp, "domain", 300);
  auto mine = global_state(lmp);
  EXPECT_GT(fixvec(lmp, "hs", 2), 2000);
  EXPECT_EQ(fixvec(lmp, "hs", 2), ncoll_ref);
  EXPECT_EQ(max_abs_diff(mine, serial), 0.0);    // to the last bit
  // the replicated scheme does its arithmetic in another order: round-off, grown by chaos
  EXPECT_LT(max_abs_diff(mine, replicated), 1e-6);
  // collisions conserve momentum
  EXPECT_NEAR(value("v_px"), value("v_px0"), 1e-12);
  EXPECT_NEAR(value("v_py"), value("v_py0"), 1e-12);
  EXPECT_GE(fixvec(lmp, "hs", 11), 1);
}

// A force kicks every sphere every step (each is anchored afresh at every step start), and
// atoms migrate between ranks with their anchors
TEST_F(DomainTest, KickedGasIsTheSameOnAnyRankCount)
{
  const std::string force = "fix push all addforce 0.3 -0.2 0.1";
  auto *ref = serial_reference();
  gas(ref, "domain", 200, force);
  auto serial = global_state(ref);
  delete ref;
  create();
  gas(lmp, "domain", 200, force);
  auto mine = global_state(lmp);
  EXPECT_GT(fixvec(lmp, "hs", 2), 1000);
  EXPECT_EQ(max_abs_diff(mine, serial), 0.0);
}

// Recursive coordinate bisection (comm_style tiled, balance rcb): subdomains that are not a
// brick grid
TEST_F(DomainTest, RcbBalancedGasIsTheSameOnAnyRankCount)
{
  auto *ref = serial_reference();
  gas(ref, "domain", 200);
  auto serial = global_state(ref);
  delete ref;
  create();
  gas(lmp, "domain", 200, "", true);
  auto mine = global_state(lmp);
  EXPECT_GT(fixvec(lmp, "hs", 2), 1000);
  EXPECT_EQ(max_abs_diff(mine, serial), 0.0);
}

// Whether this rank's subdomain differs from the one recorded, on any rank.
bool moved(LAMMPS_NS::LAMMPS *l, const std::vector<double> &before)
{
  int mine = 0;
  for (int d = 0; d < 3; d++)
    if (l->domain->sublo[d] != before[d] || l->domain->subhi[d] != before[3 + d]) mine = 1;
  int any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return any != 0;
}

std::vector<double> subdomain(LAMMPS_NS::LAMMPS *l)
{
  const double *lo = l->domain->sublo, *hi = l->domain->subhi;
  return {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
}

// A gas pulled into a slab by a harmonic force along x, rebalanced during the run by fix
// balance (RCB cuts on a tiled decomposition, or shifted brick planes): atoms change ranks with
// their anchors at every rebalance, and the result stays the serial one to the last bit.
// (The force depends on the wrapped x: neighbor lists are rebuilt, and atoms wrapped, at every
// step, so that it does not depend on when fix balance forces a rebuild.)
const char *TRAP = "neigh_modify every 1 delay 0 check no\nvariable fx atom -1.5*(x-3.5)\n"
                   "fix trap all addforce v_fx 0.0 0.0";

class BalanceTest : public DomainTest {
 protected:
  // The trapped gas, 200 steps, once serially without balancing and once here with fix
  // balance 'bal': the largest difference of the final states, and whether the subdomains moved.
  std::pair<double, bool> run_balanced(const std::string &bal, bool tiled)
  {
    auto *ref = serial_reference();
    gas(ref, "domain", 0, TRAP);
    in(ref, "run 200");
    auto serial = global_state(ref);
    delete ref;
    create();
    gas(lmp, "domain", 0, std::string(TRAP) + "\nfix bal all balance 20 1.0 " + bal, tiled);
    const auto start = subdomain(lmp);
    command("run 200");
    EXPECT_GT(fixvec(lmp, "hs", 2), 2000);
    return {max_abs_diff(global_state(lmp), serial), moved(lmp, start)};
  }
};

TEST_F(BalanceTest, FixBalanceRcbGasIsTheSameOnAnyRankCount)
{
  const auto [diff, cuts_moved] = run_balanced("rcb", true);
  EXPECT_EQ(diff, 0.0);
  if (nprocs() > 1) EXPECT_TRUE(cuts_moved);    // the cuts followed the atoms
}

// Shift balancing moves every atom by an ulp or so (LAMMPS converts to box coordinates and
// back): the fix sets the positions back, else this differs by about 1 after 300 steps.
TEST_F(BalanceTest, FixBalanceShiftGasIsTheSameOnAnyRankCount)
{
  const auto [diff, planes_moved] = run_balanced("shift x 10 1.0", false);
  EXPECT_EQ(diff, 0.0);
  // the planes move when x is split among the ranks
  if (lmp->comm->procgrid[0] > 1) EXPECT_TRUE(planes_moved);
}

TEST_F(DomainTest, VibratedBedIsTheSameOnAnyRankCount)
{
  auto *ref = serial_reference();
  bed(ref, 800);
  auto serial = global_state(ref);
  const double plates_ref = fixvec(ref, "plates", 2), sides_ref = fixvec(ref, "sides", 2);
  const double ncoll_ref = fixvec(ref, "hs", 2);
  delete ref;
  create();
  bed(lmp, 800);
  auto mine = global_state(lmp);
  EXPECT_GT(fixvec(lmp, "hs", 2), 500);
  EXPECT_GT(fixvec(lmp, "plates", 2), 1000);
  EXPECT_EQ(fixvec(lmp, "hs", 2), ncoll_ref);
  EXPECT_EQ(fixvec(lmp, "plates", 2), plates_ref);    // wall tallies summed over the ranks
  EXPECT_EQ(fixvec(lmp, "sides", 2), sides_ref);
  EXPECT_EQ(max_abs_diff(mine, serial), 0.0);
  // no sphere left the box between the walls
  for (int i = 0; i < 100; i++) {
    EXPECT_LT(std::fabs(mine[9 * i]), 5.6);
    EXPECT_LT(std::fabs(mine[9 * i + 1]), 5.6);
    EXPECT_GT(mine[9 * i + 2], 0.0);
  }
}

// Newton's cradle of 20 spheres with gaps of 0.1 across the box: the striker's momentum runs
// through every sphere, and across every subdomain boundary, within one step.
TEST_F(DomainTest, CradleAcrossBoundariesInOneStep)
{
  for (const char *c : {"units lj", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
                        "processors * 1 1", "region b block 0 40 -2 2 -2 2", "create_box 1 b"})
    command(c);
  command("create_atoms 1 single 8.9 0 0 units box");
  for (int j = 0; j < 20; j++)
    command(fmt::format("create_atoms 1 single {} 0 0 units box", 10.0 + 1.1 * j));
  commands({"set group all diameter 1.0", "set group all mass 1.0", "velocity all set 0 0 0",
            "set atom 1 vx 2.0", "pair_style hardsphere", "pair_coeff 1 1 1.0 1.0",
            "fix hs all nve/hardsphere parallel domain", "timestep 2.0", "run 1"});
  auto s = global_state(lmp);
  // each sphere moves 0.1 at speed 2 and stops; the last leaves at t = 1 with speed 2
  EXPECT_NEAR(s[0], 9.0, 1e-12);
  for (int j = 0; j < 20; j++) {
    const double x0 = 10.0 + 1.1 * j;
    const double *sj = &s[9 * (j + 1)];
    if (j < 19) {
      EXPECT_NEAR(sj[0], x0 + 0.1, 1e-12) << "sphere " << j + 2;
      EXPECT_NEAR(sj[3], 0.0, 1e-12) << "sphere " << j + 2;
    } else {
      EXPECT_NEAR(sj[0], x0 + 2.0, 1e-12);
      EXPECT_NEAR(sj[3], 2.0, 1e-12);
    }
  }
  EXPECT_EQ(fixvec(lmp, "hs", 2), 20.0);
  // one round per subdomain boundary the pulse crosses, and one to confirm, at most
  EXPECT_GE(fixvec(lmp, "hs", 11), 1.0);
  EXPECT_LE(fixvec(lmp, "hs", 11), nprocs() + 1.0);
  EXPECT_EQ(fixvec(lmp, "hs", 12), fixvec(lmp, "hs", 11));
}

// A compressed chain: spheres 1e-6 apart pushed from both ends at once, across the boundaries
// (both pulses run through the whole chain within a step).
void chain(LAMMPS_NS::LAMMPS *l, double gap)
{
  for (const char *c : {"units lj", "atom_style sphere", "boundary f f f", "comm_modify vel yes",
                        "processors * 1 1", "region b block 0 40 -2 2 -2 2", "create_box 1 b"})
    in(l, c);
  for (int j = 0; j < 30; j++)
    in(l, fmt::format("create_atoms 1 single {:.17g} 0 0 units box", 5.0 + (1.0 + gap) * j));
}

TEST_F(DomainTest, CompressedChainAcrossBoundaries)
{
  chain(lmp, 1e-6);
  commands({"set group all diameter 1.0", "set group all mass 1.0", "velocity all set 0 0 0",
            "set atom 1 vx 1.0", "set atom 30 vx -1.0", "pair_style hardsphere",
            "pair_coeff 1 1 1.0 1.0", "fix hs all nve/hardsphere parallel domain", "timestep 0.5",
            "run 4"});
  auto s = global_state(lmp);
  // elastic and equal: the two pulses pass through each other; the end spheres leave
  EXPECT_NEAR(s[3], -1.0, 1e-12);
  EXPECT_NEAR(s[9 * 29 + 3], 1.0, 1e-12);
  for (int j = 1; j < 29; j++) EXPECT_NEAR(s[9 * j + 3], 0.0, 1e-12) << "sphere " << j + 1;
  double px = 0.0;
  for (int j = 0; j < 30; j++) px += s[9 * j + 3];
  EXPECT_NEAR(px, 0.0, 1e-14);
  // no overlaps
  for (int j = 0; j + 1 < 30; j++) EXPECT_GE(s[9 * (j + 1)] - s[9 * j], 1.0 - 1e-12);
}

// Spheres exactly in contact: the pulse passes every sphere at the same instant, t = 0 of the
// step, across the boundaries (simultaneous events are taken in atom-ID order on every rank).
TEST_F(DomainTest, TouchingCradleAcrossBoundaries)
{
  chain(lmp, 0.0);
  commands({"set group all diameter 1.0", "set group all mass 1.0", "velocity all set 0 0 0",
            "set atom 1 vx 1.0", "pair_style hardsphere", "pair_coeff 1 1 1.0 1.0",
            "fix hs all nve/hardsphere parallel domain", "timestep 0.5", "run 4"});
  auto s = global_state(lmp);
  for (int j = 0; j < 29; j++) EXPECT_NEAR(s[9 * j + 3], 0.0, 1e-14) << "sphere " << j + 1;
  EXPECT_NEAR(s[9 * 29 + 3], 1.0, 1e-14);
  EXPECT_NEAR(s[9 * 29], 5.0 + 29.0 + 2.0, 1e-12);
  EXPECT_EQ(fixvec(lmp, "hs", 2), 29.0);
}

// Two pulses entering a touching chain from both ends at the same instant: the ranks may not
// agree on the order of such simultaneous events. Then the bound on rounds must report it (not
// hang, not give a wrong answer).
TEST_F(DomainTest, SimultaneousPulsesAreSolvedOrReported)
{
  chain(lmp, 0.0);
  commands({"set group all diameter 1.0", "set group all mass 1.0", "velocity all set 0 0 0",
            "set atom 1 vx 1.0", "set atom 30 vx -1.0", "pair_style hardsphere",
            "pair_coeff 1 1 1.0 1.0", "fix hs all nve/hardsphere parallel domain rounds 5",
            "timestep 0.5"});
  bool reported = false;
  try {
    command("run 4");
  } catch (LAMMPS_NS::LAMMPSException &e) {
    reported = true;
    EXPECT_TRUE(std::string(e.what()).find("did not agree on the events of step 1 after 5 "
                                           "rounds") != std::string::npos)
        << e.what();
  }
  if (nprocs() == 1) EXPECT_FALSE(reported);    // no ghosts, nothing to agree on
  if (!reported) {
    auto s = global_state(lmp);
    EXPECT_NEAR(s[3], -1.0, 1e-14);
    EXPECT_NEAR(s[9 * 29 + 3], 1.0, 1e-14);
    for (int j = 1; j < 29; j++) EXPECT_NEAR(s[9 * j + 3], 0.0, 1e-14) << "sphere " << j + 1;
  }
}

TEST_F(DomainTest, BadInput)
{
  commands({"units lj", "atom_style sphere", "region b block 0 4 0 4 0 4", "create_box 1 b"});
  EXPECT_LMP_ERROR("Unknown fix nve/hardsphere parallel mode bogus",
                   command("fix hs all nve/hardsphere parallel bogus"));
  EXPECT_LMP_ERROR("rounds = 1 must be >= 2", command("fix hs all nve/hardsphere rounds 1"));
  EXPECT_LMP_ERROR("ghost = -1 must be >= 0 and <= 100",
                   command("fix hs all nve/hardsphere ghost -1"));
}

}    // namespace
