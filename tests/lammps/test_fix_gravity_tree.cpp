// Tests of fix gravity/tree through LAMMPS input. The oracle is built from LAMMPS's own styles
// only: pair_style coul/cut with charges q_i = m_i sqrt(G / qqr2e) and dielectric -1 is
// Newtonian gravity (attractive, 1/r^2), for spheres that do not overlap.

#include "hs_testing.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "fix.h"
#include "force.h"
#include "input.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace {

// forces of the local atoms by atom ID, gathered on every rank
std::map<int, std::array<double, 3>> forces_by_id(LAMMPS_NS::LAMMPS *lmp)
{
  const int n = static_cast<int>(lmp->atom->natoms);
  std::vector<double> loc(3 * n, 0.0), all(3 * n, 0.0);
  for (int i = 0; i < lmp->atom->nlocal; i++)
    for (int k = 0; k < 3; k++) loc[3 * (lmp->atom->tag[i] - 1) + k] = lmp->atom->f[i][k];
  MPI_Allreduce(loc.data(), all.data(), 3 * n, MPI_DOUBLE, MPI_SUM, lmp->world);
  std::map<int, std::array<double, 3>> out;
  for (int i = 0; i < n; i++) out[i + 1] = {all[3 * i], all[3 * i + 1], all[3 * i + 2]};
  return out;
}

// the largest component difference of two force sets, relative to each force of the second
double max_relative_difference(const std::map<int, std::array<double, 3>> &fa,
                               const std::map<int, std::array<double, 3>> &fb)
{
  double worst = 0.0;
  for (const auto &p : fa) {
    const auto &a = p.second, &b = fb.at(p.first);
    const double norm = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (int k = 0; k < 3; k++) worst = std::max(worst, std::fabs(a[k] - b[k]) / norm);
  }
  return worst;
}

}    // namespace

// N spheres of varied masses at hashed, nearly uniform positions in a cube (the same on any
// number of ranks), too small to overlap
std::vector<std::string> cloud_commands(int n)
{
  std::vector<std::string> c = {"units lj", "atom_style hybrid sphere charge",
                                "atom_modify map array", "boundary f f f",
                                "region b block -12 12 -12 12 -12 12", "create_box 1 b"};
  auto hash = [](double s) { return 20.0 * (s - std::floor(s)) - 10.0; };    // uniform
  for (int k = 1; k <= n; k++)
    c.push_back(fmt::format("create_atoms 1 single {:.17g} {:.17g} {:.17g} units box",
                            hash(std::sin(k * 12.9898) * 43758.5453),
                            hash(std::sin(k * 78.233) * 43758.5453),
                            hash(std::sin(k * 37.719) * 43758.5453)));
  for (const char *l : {"set group all diameter 0.01", "variable m atom 1.0+0.5*sin(id*3.1)",
                        "set group all mass v_m", "comm_modify cutoff 50"})
    c.push_back(l);
  return c;
}

// Two unit masses at +-1 on a circular orbit with G = 1 (w^2 = G m / (4 a^3): w = 1/2, period
// 4 pi), integrated by fix nve/hardsphere with fix gravity/tree (options 'gravity'), 2000 steps
// per period, up to 'run 0'
std::vector<std::string> orbit_commands(const std::string &gravity)
{
  const double w = 0.5, P = 2 * M_PI / w;
  return {"units lj", "atom_style sphere", "atom_modify map array", "boundary f f f",
          "region b block -5 5 -5 5 -5 5", "create_box 1 b", "create_atoms 1 single 1 0 0",
          "create_atoms 1 single -1 0 0", "set group all diameter 0.1", "set group all mass 1.0",
          "comm_modify vel yes cutoff 5", fmt::format("set atom 1 vx 0 vy {} vz 0", w),
          fmt::format("set atom 2 vx 0 vy {} vz 0", -w), "pair_style hardsphere",
          "pair_coeff * * 1.0 1.0", "fix hs all nve/hardsphere",
          "fix g all gravity/tree G 1 method direct " + gravity,
          fmt::format("timestep {}", P / 2000), "compute ke all ke", "run 0 post no"};
}

class GravityTest : public LAMMPSFixture {
 protected:
  void cloud(int n) { commands(cloud_commands(n)); }
};

TEST_F(GravityTest, DirectSumEqualsCoulCutOracle)
{
  const double G = 2.5;
  cloud(400);
  commands({"pair_style zero 1.0", "pair_coeff * *",
            fmt::format("fix g all gravity/tree G {} method direct", G), "fix nve all nve",
            "thermo_style custom step pe", "run 0 post no"});
  const auto fg = forces_by_id(lmp);
  const double pe_g = lmp->modify->get_fix_by_id("g")->compute_scalar();
  EXPECT_EQ(lmp->modify->get_fix_by_id("g")->compute_vector(0), 0.0);    // direct
  // the oracle
  const double qqr2e = lmp->force->qqr2e;
  commands({"unfix g", fmt::format("variable q atom mass*sqrt({}/{})", G, qqr2e),
            "set group all charge v_q", "pair_style coul/cut 100.0", "pair_coeff * *",
            "dielectric -1.0", "compute pe all pe pair", "thermo_style custom step c_pe",
            "run 0 post no"});
  EXPECT_LT(max_relative_difference(fg, forces_by_id(lmp)), 1e-12);
  const double pe_c = lmp->modify->get_compute_by_id("pe")->compute_scalar();
  EXPECT_NEAR(pe_g, pe_c, 1e-12 * std::fabs(pe_c));
  EXPECT_LT(pe_g, 0.0);
}

TEST_F(GravityTest, TreeAgreesWithDirectSum)
{
  cloud(3000);
  commands({"pair_style zero 1.0", "pair_coeff * *", "fix g all gravity/tree G 1 method direct",
            "fix nve all nve", "run 0 post no"});
  const auto fd = forces_by_id(lmp);
  commands({"unfix g", "fix g all gravity/tree G 1 method tree theta 0.5", "run 0 post no"});
  EXPECT_EQ(lmp->modify->get_fix_by_id("g")->compute_vector(0), 1.0);    // tree
  const auto ft = forces_by_id(lmp);
  std::vector<double> err;
  double sum[3] = {0.0, 0.0, 0.0}, scale = 0.0;
  for (const auto &p : fd) {
    const auto &a = ft.at(p.first), &b = p.second;
    double e2 = 0.0, b2 = 0.0;
    for (int k = 0; k < 3; k++) {
      e2 += (a[k] - b[k]) * (a[k] - b[k]);
      b2 += b[k] * b[k];
      sum[k] += a[k];
    }
    err.push_back(std::sqrt(e2 / b2));
    scale += std::sqrt(b2);
  }
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2], 1e-3);
  EXPECT_LT(err[static_cast<size_t>(0.99 * err.size())], 5e-3);
  EXPECT_LT(std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) / scale, 1e-3);
}

TEST_F(GravityTest, TwoBodyOrbitWithHardSphereIntegrator)
{
  commands(orbit_commands(""));
  const double e0 = lmp->modify->get_compute_by_id("ke")->compute_scalar() +
      lmp->modify->get_fix_by_id("g")->compute_scalar();
  command("run 20000 post no");    // 10 orbits
  const double e1 = lmp->modify->get_compute_by_id("ke")->compute_scalar() +
      lmp->modify->get_fix_by_id("g")->compute_scalar();
  EXPECT_NEAR(e1 / e0, 1.0, 1e-5);
  // after 10 whole periods body 1 is back at (1, 0)
  for (int i = 0; i < lmp->atom->nlocal; i++)
    if (lmp->atom->tag[i] == 1) {
      EXPECT_NEAR(lmp->atom->x[i][0], 1.0, 1e-3);
      EXPECT_NEAR(lmp->atom->x[i][1], 0.0, 1e-2);
    }
}

// every k: the field applied as multiple time stepping (k times over at the evaluation steps)
// keeps the orbit's energy and period, also when runs end in the middle of a block
TEST_F(GravityTest, EveryKeepsTheOrbit)
{
  commands(orbit_commands("every 10"));
  auto energy = [&]() {
    return lmp->modify->get_compute_by_id("ke")->compute_scalar() +
        lmp->modify->get_fix_by_id("g")->compute_scalar();
  };
  const double e0 = energy();
  commands({"run 7003 post no", "run 12997 post no"});    // 10 orbits, split within a block
  // a symplectic scheme: the energy to round-off (a field held for k steps instead breaks energy
  // conservation: bench/gravity_every.cpp), the
  // phase error that of leapfrog with the outer step 10 dt (100 times that of every 1, 2e-4)
  EXPECT_NEAR(energy() / e0, 1.0, 1e-9);
  for (int i = 0; i < lmp->atom->nlocal; i++)
    if (lmp->atom->tag[i] == 1) {
      EXPECT_NEAR(lmp->atom->x[i][0], 1.0, 1e-3);
      EXPECT_NEAR(lmp->atom->x[i][1], 0.0, 3e-2);
    }
}

// The same forces on any number of ranks as on one (the tree's sums only change order), with
// fewer atoms moved between ranks than gathering them all
TEST_F(GravityTest, SameForcesOnAnyRankCount)
{
  const std::vector<std::string> run = {"pair_style zero 1.0", "pair_coeff * *", "fix nve all nve",
                                        "fix g all gravity/tree G 1 method tree theta 0.5",
                                        "run 0 post no"};
  auto *ref = serial_reference();
  for (const auto &l : cloud_commands(1500)) ref->input->one(l);
  for (const auto &l : run) ref->input->one(l);
  const auto fs = forces_by_id(ref);
  const double es = ref->modify->get_fix_by_id("g")->compute_scalar();
  delete ref;
  create();
  cloud(1500);
  commands(run);
  EXPECT_LT(max_relative_difference(forces_by_id(lmp), fs), 1e-12);
  EXPECT_NEAR(lmp->modify->get_fix_by_id("g")->compute_scalar(), es, 1e-12 * std::fabs(es));
  // the ranks exchange a locally essential tree: fewer atoms than gathering them all
  const double received = lmp->modify->get_fix_by_id("g")->compute_vector(3);
  const int nprocs = lmp->comm->nprocs;
  if (nprocs == 1)
    EXPECT_EQ(received, 0.0);
  else
    EXPECT_LT(received, 0.9 * (nprocs - 1) * 1500);
  std::printf("tree on %d ranks: %.0f atoms received (gathering all: %d)\n", nprocs, received,
              (nprocs - 1) * 1500);
}

TEST_F(GravityTest, BadInput)
{
  cloud(10);
  EXPECT_LMP_ERROR("G = -1 must be > 0", command("fix g all gravity/tree G -1"));
  EXPECT_LMP_ERROR("theta = 1.5 must be in \\(0, 1\\)", command("fix g all gravity/tree G 1 theta 1.5"));
  EXPECT_LMP_ERROR("method fast is unknown", command("fix g all gravity/tree G 1 method fast"));
  EXPECT_LMP_ERROR("needs the G keyword in units lj", command("fix g all gravity/tree"));
  EXPECT_LMP_ERROR("order = 1 must be 0", command("fix g all gravity/tree G 1 order 1"));
  EXPECT_LMP_ERROR("Unknown fix gravity/tree keyword soft", command("fix g all gravity/tree G 1 soft 1"));
}

// The uniform 'gravity' keyword of fix nve/hardsphere together with self-gravity (they are
// different forces, not gravity counted twice): the orbiting pair's centre of mass falls as
// z = -t^2 / 2 (the pair's own attraction sums to zero), and their separation keeps the
// circular orbit's 2 as without the keyword.
TEST_F(GravityTest, UniformGravityKeywordWithSelfGravity)
{
  auto c = orbit_commands("");
  auto hs = std::find(c.begin(), c.end(), "fix hs all nve/hardsphere");
  ASSERT_NE(hs, c.end());
  *hs = "fix hs all nve/hardsphere gravity 0 0 -1";
  commands(c);
  command("run 400");
  auto *atom = lmp->atom;
  double loc[2] = {0.0, 0.0}, all[2];
  for (int i = 0; i < atom->nlocal; i++) loc[atom->tag[i] - 1] = atom->x[i][2];
  MPI_Allreduce(loc, all, 2, MPI_DOUBLE, MPI_SUM, lmp->world);
  const double t = 400 * lmp->update->dt;
  EXPECT_NEAR(0.5 * (all[0] + all[1]), -0.5 * t * t, 1e-9);
  EXPECT_NEAR(all[0] - all[1], 0.0, 1e-9);
  const double d = std::sqrt(std::pow(value("x[1]-x[2]"), 2) + std::pow(value("y[1]-y[2]"), 2));
  EXPECT_NEAR(d, 2.0, 1e-4);
}
