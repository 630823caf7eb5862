// Tests of compute psi6/atom through LAMMPS input, against exact lattices and an independent
// brute-force calculation.

#include "hs_state.h"
#include "hs_testing.h"

#include "atom.h"
#include "compute.h"
#include "modify.h"

#include <algorithm>
#include <cmath>
#include <complex>

namespace {

class Psi6Test : public LAMMPSFixture {
 protected:
  // per-atom column c of compute "p", indexed by atom ID, on every rank
  std::vector<double> column(int c)
  {
    auto *comp = lmp->modify->get_compute_by_id("p");
    comp->compute_peratom();
    const int n = static_cast<int>(lmp->atom->natoms);
    std::vector<double> loc(n, 0.0), all(n, 0.0);
    for (int i = 0; i < lmp->atom->nlocal; i++) loc[lmp->atom->tag[i] - 1] = comp->array_atom[i][c];
    MPI_Allreduce(loc.data(), all.data(), n, MPI_DOUBLE, MPI_SUM, lmp->world);
    return all;
  }
};

}    // namespace

TEST_F(Psi6Test, HexLatticeAndJitterAgainstBruteForce)
{
  commands({"units lj", "dimension 2", "atom_style sphere", "boundary p p p", "lattice hex 0.9",
            "region b block 0 12 0 8 -0.5 0.5", "create_box 1 b", "create_atoms 1 box",
            "compute p all psi6/atom", "run 0 post no"});
  auto mag = column(0);
  const int n = static_cast<int>(lmp->atom->natoms);
  ASSERT_EQ(n, 192);
  for (int i = 0; i < n; i++) EXPECT_NEAR(mag[i], 1.0, 1e-12);
  command("displace_atoms all random 0.12 0.12 0 4312 units lattice");
  command("run 0 post no");
  mag = column(0);
  auto re = column(1), im = column(2);
  // independent: minimum-image distances, full sort, 6 nearest
  auto s = global_state(lmp);
  const double L[2] = {lmp->domain->xprd, lmp->domain->yprd};
  double mean = 0.0;
  for (int i = 0; i < n; i++) {
    std::vector<std::pair<double, std::complex<double>>> d;
    for (int j = 0; j < n; j++) {
      if (j == i) continue;
      double dx = s[9 * j] - s[9 * i], dy = s[9 * j + 1] - s[9 * i + 1];
      dx -= L[0] * std::round(dx / L[0]);
      dy -= L[1] * std::round(dy / L[1]);
      d.push_back({dx * dx + dy * dy, std::polar(1.0, 6.0 * std::atan2(dy, dx))});
    }
    std::sort(d.begin(), d.end(), [](const auto &a, const auto &b) {
      return a.first < b.first;
    });
    std::complex<double> sum = 0.0;
    for (int m = 0; m < 6; m++) sum += d[m].second;
    sum /= 6.0;
    EXPECT_NEAR(mag[i], std::abs(sum), 1e-12) << "atom " << i + 1;
    EXPECT_NEAR(re[i], sum.real(), 1e-12);
    EXPECT_NEAR(im[i], sum.imag(), 1e-12);
    mean += std::abs(sum) / n;
  }
  auto *comp = lmp->modify->get_compute_by_id("p");
  comp->compute_vector();
  EXPECT_NEAR(comp->vector[0], mean, 1e-12);
  int ngb = 0;
  for (int i = 0; i < n; i++) ngb += mag[i] < 0.7;
  EXPECT_EQ(comp->vector[3], ngb);
  EXPECT_GT(ngb, 0);
}

// A 3d monolayer in the xz plane (axis y) with heights scattered: the same as the 2d lattice.
TEST_F(Psi6Test, MonolayerInAPlaneOf3d)
{
  commands({"units lj", "atom_style sphere", "boundary p f p",
            fmt::format("region b block 0 12 -1 1 0 {:.17g}", 12.0 * std::sqrt(3.0) / 2.0),
            "create_box 1 b"});
  for (int j = 0; j < 12; j++)
    for (int i = 0; i < 12; i++)
      command(fmt::format("create_atoms 1 single {} {} {} units box", i + 0.5 * (j % 2),
                          0.3 * std::sin(1.7 * (i + 12 * j)), j * std::sqrt(3.0) / 2.0));
  commands({"compute p all psi6/atom axis y", "run 0 post no"});
  auto mag = column(0);
  for (double m : mag) EXPECT_NEAR(m, 1.0, 1e-12);
}

TEST_F(Psi6Test, BadInput)
{
  commands({"units lj", "dimension 2", "atom_style sphere", "boundary p p p",
            "region b block 0 4 0 4 -0.5 0.5", "create_box 1 b", "create_atoms 1 single 1 1 0",
            "create_atoms 1 single 2 2 0"});
  EXPECT_LMP_ERROR("Unknown compute psi6/atom keyword: order",
                   command("compute p all psi6/atom order 6"));
  EXPECT_LMP_ERROR("k = 0 must be >= 1", command("compute p all psi6/atom k 0"));
  EXPECT_LMP_ERROR("axis w must be x, y or z", command("compute p all psi6/atom axis w"));
  EXPECT_LMP_ERROR("threshold = 2 must be in", command("compute p all psi6/atom threshold 2"));
  EXPECT_LMP_ERROR("cutoff = -1 must be > 0", command("compute p all psi6/atom cutoff -1"));
  EXPECT_LMP_ERROR("in 2d needs axis z", command("compute p all psi6/atom axis x"));
  command("compute p all psi6/atom");
  command("thermo_style custom step c_p[1]");
  EXPECT_LMP_ERROR("2 atoms in the group, fewer than k \\+ 1 = 7", command("run 0 post no"));
}
