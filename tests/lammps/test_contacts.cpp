// Enduring contacts (fix nve/hardsphere contact yes): held by the contact-dynamics solve, tested
// against statics and closed forms.

#include "hs_state.h"
#include "hs_testing.h"

#include "atom.h"
#include "comm.h"
#include "fix.h"
#include "force.h"
#include "modify.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstdio>

namespace {

class ContactTest : public LAMMPSFixture {
 protected:
  double fixvec(const std::string &id, int k)
  {
    return lmp->modify->get_fix_by_id(id)->compute_vector(k - 1);
  }
  // the solve's contact list (fix nve/hardsphere's local array, listed by rank 0), on every rank
  std::vector<std::vector<double>> contacts(const std::string &id = "hs")
  {
    auto *fix = lmp->modify->get_fix_by_id(id);
    int rows = fix->size_local_rows, cols = fix->size_local_cols;
    MPI_Bcast(&rows, 1, MPI_INT, 0, lmp->world);
    std::vector<double> flat(static_cast<size_t>(rows) * cols, 0.0);
    int me;
    MPI_Comm_rank(lmp->world, &me);
    if (me == 0)
      for (int r = 0; r < rows; r++)
        for (int c = 0; c < cols; c++) flat[r * cols + c] = fix->array_local[r][c];
    MPI_Bcast(flat.data(), rows * cols, MPI_DOUBLE, 0, lmp->world);
    std::vector<std::vector<double>> out(rows);
    for (int r = 0; r < rows; r++)
      out[r].assign(flat.begin() + r * cols, flat.begin() + (r + 1) * cols);
    return out;
  }
  // normal force of the contact between atoms a and b (b = 0: with wall number w)
  double contact_force(int a, int b, int w = 0)
  {
    for (const auto &r : contacts())
      if (static_cast<int>(r[0]) == a && static_cast<int>(r[1]) == b && static_cast<int>(r[2]) == w)
        return r[3];
    return -1.0;
  }
  double min_pair_gap() { return smallest_pair_gap(lmp); }
  void unit_spheres()
  {
    commands({"set type 1 diameter 1.0", "set type 1 mass 1.0", "pair_style hardsphere"});
  }
  // a column of n unit spheres standing exactly on z = 0, in a box with room above
  void column(int n)
  {
    commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -3 3 -3 3 -1 12",
              "create_box 1 b"});
    for (int k = 0; k < n; k++)
      command(fmt::format("create_atoms 1 single 0 0 {} units box", 0.5 + k));
    unit_spheres();
  }
};

// A sphere at rest in a frictionless wedge: on two touching spheres on a floor between two side
// walls at x = -+2R. Statics: each upper contact carries W / sqrt(3), each side wall
// W / (2 sqrt(3)), the contact between the lower spheres nothing, the floor W + W / 2 under
// each lower sphere. The wedge holds still without a single collision.
TEST_F(ContactTest, WedgeHoldsWithItsStaticForces)
{
  const double s3 = std::sqrt(3.0), ztop = 0.5 + 0.5 * s3;
  commands({"units lj", "atom_style sphere", "atom_modify map array", "boundary f p f",
            "region b block -1 1 -2 2 0 5", "create_box 1 b",
            "create_atoms 1 single -0.5 0 0.5 units box",
            "create_atoms 1 single 0.5 0 0.5 units box",
            fmt::format("create_atoms 1 single 0 0 {:.17g} units box", ztop)});
  unit_spheres();
  commands({"pair_coeff 1 1 0.5 1.0", "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
            "fix floor all wall/hardsphere 0.5 1.0 plane 0 0 0 0 0 1",
            "fix left all wall/hardsphere 0.5 1.0 plane -1 0 0 1 0 0",
            "fix right all wall/hardsphere 0.5 1.0 plane 1 0 0 -1 0 0", "timestep 0.01",
            "run 1000"});
  const double W = 1.0, tol = 1e-6;
  EXPECT_NEAR(contact_force(1, 3), W / s3, tol);
  EXPECT_NEAR(contact_force(2, 3), W / s3, tol);
  EXPECT_NEAR(contact_force(1, 2), 0.0, tol);
  EXPECT_NEAR(contact_force(1, 0, 1), 1.5 * W, tol);    // the floor is the first wall
  EXPECT_NEAR(contact_force(2, 0, 1), 1.5 * W, tol);
  EXPECT_NEAR(contact_force(1, 0, 2), W / (2 * s3), tol);
  EXPECT_NEAR(contact_force(2, 0, 3), W / (2 * s3), tol);
  // the walls' own force output has them too
  EXPECT_NEAR(fixvec("floor", 5), -3.0 * W, 3 * tol);
  EXPECT_NEAR(fixvec("left", 3), -W / (2 * s3), tol);
  EXPECT_NEAR(fixvec("right", 3), W / (2 * s3), tol);
  EXPECT_EQ(fixvec("hs", 14), 7.0);    // enduring contacts
  EXPECT_EQ(fixvec("hs", 15), 1.0);    // in one group
  command("run 100000");
  auto s = global_state(lmp);
  const double x0[3][3] = {{-0.5, 0, 0.5}, {0.5, 0, 0.5}, {0, 0, ztop}};
  for (int k = 0; k < 3; k++)
    for (int d = 0; d < 3; d++) EXPECT_NEAR(s[9 * k + d], x0[k][d], 1e-9) << k << " " << d;
  EXPECT_EQ(fixvec("hs", 2), 0.0);    // no collision
  EXPECT_EQ(fixvec("hs", 4), 0.0);    // no wall contact event
  EXPECT_EQ(fixvec("floor", 2), 0.0);
  EXPECT_LT(lmp->atom->natoms > 0 ? value("ke") : 1.0, 1e-20);
}

// A sphere placed exactly on a floor, and a column of 10 on it, under gravity with no guard
// (tc 0): the floor carries the weight, nothing sinks, no event happens. Gravity as the fix's
// keyword (exact drift), in linear drift mode (kicks), and as LAMMPS's fix gravity (a force).
TEST_F(ContactTest, FloorAndColumnCarryTheirWeight)
{
  const std::vector<std::string> forms = {"gravity 0 0 -1", "drift linear gravity 0 0 -1", ""};
  for (const std::string &form : forms)
    for (int n : {1, 10}) {
      destroy();
      create();
      column(n);
      commands({"pair_coeff 1 1 0.5 1.0", "fix hs all nve/hardsphere contact yes " + form});
      if (form.empty()) command("fix g all gravity 1.0 vector 0 0 -1");
      commands(
          {"fix floor all wall/hardsphere 0.5 1.0 plane 0 0 0 0 0 1", "timestep 0.01", "run 5000"});
      SCOPED_TRACE(form.empty() ? "fix gravity" : form);
      EXPECT_NEAR(-fixvec("floor", 5), n, 1e-9 * n) << n;
      auto s = global_state(lmp);
      for (int k = 0; k < n; k++) {
        EXPECT_NEAR(s[9 * k + 2], 0.5 + k, 1e-9) << n << " " << k;
        EXPECT_LT(std::fabs(s[9 * k + 5]), 1e-9) << n << " " << k;
      }
      for (int k = 1; k < n; k++) EXPECT_NEAR(contact_force(k, k + 1), n - k, 1e-9 * n) << k;
      EXPECT_EQ(fixvec("hs", 2), 0.0) << n;
      EXPECT_EQ(fixvec("floor", 2), 0.0) << n;
      EXPECT_EQ(fixvec("hs", 8) + fixvec("hs", 9) + fixvec("hs", 10), 0.0) << n;    // no guard
    }
}

// A sphere on a rough plane tilted by theta (wall e_t = 0, friction mu): while
// tan(theta) <= (7/2) mu it rolls without slipping, v = (5/7) g sin(theta) t, omega = v / R;
// above that it slides, v = g (sin(theta) - mu cos(theta)) t, and spins up at
// (5/2) mu g cos(theta) / R. A row of three touching spheres rolls the same way.
TEST_F(ContactTest, InclineRollsOrSlides)
{
  const double th = 0.3, R = 0.5, g = 1.0, dt = 0.01;
  const int steps = 300;
  const double t = steps * dt;
  const double n[3] = {std::sin(th), 0.0, std::cos(th)}, dn[3] = {std::cos(th), 0.0, -std::sin(th)};
  for (double mu : {0.2, 0.05})
    for (int row : {1, 3}) {
      destroy();
      create();
      commands({"units lj", "atom_style sphere", "boundary f f f",
                "region b block -5 20 -3 3 -15 5", "create_box 1 b"});
      for (int k = 0; k < row; k++)
        command(fmt::format("create_atoms 1 single {:.17g} 0 {:.17g} units box",
                            R * n[0] + 2 * R * k * dn[0], R * n[2] + 2 * R * k * dn[2]));
      unit_spheres();
      commands({"pair_coeff 1 1 0.5 1.0", "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
                fmt::format("fix slope all wall/hardsphere 0.5 0.0 plane 0 0 0 {:.17g} 0 {:.17g} "
                            "mu {}",
                            n[0], n[2], mu),
                fmt::format("timestep {}", dt), fmt::format("run {}", steps)});
      const bool rolls = std::tan(th) <= 3.5 * mu;
      EXPECT_EQ(rolls, mu == 0.2);
      const double a = rolls ? 5.0 / 7.0 * g * std::sin(th)
                             : g * (std::sin(th) - mu * std::cos(th));
      const double wdot = rolls ? a / R : 2.5 * mu * g * std::cos(th) / R;
      auto s = global_state(lmp);
      for (int k = 0; k < row; k++) {
        const double *v = &s[9 * k + 3], *w = &s[9 * k + 6];
        EXPECT_NEAR(v[0] * dn[0] + v[2] * dn[2], a * t, 1e-9) << mu << " " << row << " " << k;
        EXPECT_NEAR(v[0] * n[0] + v[2] * n[2], 0.0, 1e-9) << mu << " " << row;
        EXPECT_NEAR(w[1], wdot * t, 1e-9) << mu << " " << row << " " << k;
        // on the plane (positions follow the velocities to first order in the step)
        EXPECT_NEAR(s[9 * k] * n[0] + s[9 * k + 2] * n[2], R, 1e-9) << mu << " " << row;
      }
      EXPECT_EQ(fixvec("hs", 2), 0.0);
      EXPECT_EQ(fixvec("slope", 2), 0.0);
    }
}

// Rolling and twisting resistance (a wall's roll and twist, the angular impulse capped at the
// coefficient times R P_n), against closed forms: a sphere rolling on a level floor slows at
// (5/7) mu_r g and stops for good, one spinning about the vertical slows at 2.5 mu_w g / R and
// stops; on an incline it stays at rest while tan(theta) <= mu_r and rolls with
// (5/7) g (sin(theta) - mu_r cos(theta)) above.
TEST_F(ContactTest, RollingAndTwistingResistance)
{
  const double R = 0.5, g = 1.0, dt = 0.01, v0 = 0.1, mr = 0.05, mw = 0.05, w0 = 1.0;
  auto floor_run = [&](const std::vector<std::string> &state) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -5 5 -5 5 -1 5",
              "create_box 1 b", "create_atoms 1 single 0 0 0.5 units box"});
    unit_spheres();
    commands(state);
    commands({"pair_coeff 1 1 0.5 0.5", "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
              fmt::format("fix floor all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 mu 1.0 roll {} "
                          "twist {}",
                          mr, mw),
              fmt::format("timestep {}", dt), "run 100"});
  };
  // rolling: v = v0 - (5/7) mu_r g t, spin v / R
  floor_run(
      {fmt::format("velocity all set {} 0 0", v0), fmt::format("set atom 1 omega 0 {} 0", v0 / R)});
  const double a = 5.0 / 7.0 * mr * g;
  auto s = global_state(lmp);
  EXPECT_NEAR(s[3], v0 - a * 100 * dt, 1e-12);
  EXPECT_NEAR(s[7], (v0 - a * 100 * dt) / R, 1e-11);
  command("run 500");    // (stops at t = v0 / a = 2.8)
  s = global_state(lmp);
  for (int d = 3; d < 9; d++) EXPECT_NEAR(s[d], 0.0, 1e-11) << d;    // (the solve's tolerance)
  // travelled v0^2 / (2 a), less v0 dt / 2 of the first-order drift
  EXPECT_NEAR(s[0], v0 * v0 / (2.0 * a) - 0.5 * v0 * dt, 2.0 * a * dt * dt + 1e-12);
  EXPECT_NEAR(-fixvec("floor", 5), 1.0, 1e-9);
  EXPECT_EQ(fixvec("hs", 2) + fixvec("hs", 4), 0.0);
  // twisting: w = w0 - 2.5 mu_w g t / R
  floor_run({fmt::format("set atom 1 omega 0 0 {}", w0)});
  s = global_state(lmp);
  const double wdot = 2.5 * mw * g / R;
  EXPECT_NEAR(s[8], w0 - wdot * 100 * dt, 1e-12);
  command("run 400");    // (stops at t = 4)
  s = global_state(lmp);
  for (int d = 3; d < 9; d++) EXPECT_NEAR(s[d], 0.0, 1e-11) << d;    // (the solve's tolerance)
  // the incline
  const double th = 0.3, n[3] = {std::sin(th), 0.0, std::cos(th)},
               dn[3] = {std::cos(th), 0.0, -std::sin(th)};
  for (double mu_r : {0.4, 0.1}) {
    destroy();
    create();
    commands(
        {"units lj", "atom_style sphere", "boundary f f f", "region b block -5 20 -3 3 -15 5",
         "create_box 1 b",
         fmt::format("create_atoms 1 single {:.17g} 0 {:.17g} units box", R * n[0], R * n[2])});
    unit_spheres();
    commands({"pair_coeff 1 1 0.5 0.5", "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
              fmt::format("fix slope all wall/hardsphere 0.5 0.0 plane 0 0 0 {:.17g} 0 {:.17g} "
                          "mu 1.0 roll {}",
                          n[0], n[2], mu_r),
              fmt::format("timestep {}", dt), "run 300"});
    const bool holds = std::tan(th) <= mu_r;
    EXPECT_EQ(holds, mu_r == 0.4);
    const double acc = holds ? 0.0 : 5.0 / 7.0 * g * (std::sin(th) - mu_r * std::cos(th));
    s = global_state(lmp);
    EXPECT_NEAR(s[3] * dn[0] + s[5] * dn[2], acc * 300 * dt, 1e-9) << mu_r;
    EXPECT_NEAR(s[3] * n[0] + s[5] * n[2], 0.0, 1e-9) << mu_r;
    EXPECT_NEAR(s[7], acc * 300 * dt / R, 1e-9) << mu_r;
  }
}

// Rolling and twisting resistance read from parameter files ("roll x", "twist y" after the
// optional mu column) by pair_coeff and by fix wall/hardsphere file. The pair's resistance
// length is mu_w R_eff (R_eff = R1 R2 / (R1 + R2)): a sphere spinning about the vertical on top
// of another one, which stands on a floor without twisting resistance, passes it the torque
// mu_w R_eff m g, until both spin at half the first rate (angular momentum).
TEST_F(ContactTest, ResistanceFromParameterFiles)
{
  const double R = 0.5, g = 1.0, dt = 0.01, v0 = 0.1, mw = 0.2, mr = 0.05, w0 = 1.0;
  const std::string pot = "hs_contact_resist_" + std::to_string(nprocs()) + ".hardsphere";
  if (lmp->comm->me == 0) {
    FILE *fp = fopen(pot.c_str(), "w");
    fprintf(fp,
            "# m1 m2 e_n e_t [mu] [roll x] [twist y]\n"
            "glass glass 0.5 0.5 1.0 twist %g\n"
            "glass floor 0.5 0.5 1.0 roll %g\n"
            "glass rim 0.5 0.5 twist 0.3 roll 0.1\n",
            mw, mr);
    fclose(fp);
    fp = fopen(("bad_" + pot).c_str(), "w");
    fprintf(fp, "glass bad 0.5 0.5 1.0 roll -0.1\n");
    fclose(fp);
    fp = fopen(("odd_" + pot).c_str(), "w");
    fprintf(fp, "glass odd 0.5 0.5 1.0 rol 0.1\n");
    fclose(fp);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  auto setup = [&](int n) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -5 5 -5 5 -1 5",
              "create_box 1 b"});
    for (int k = 0; k < n; k++)
      command(fmt::format("create_atoms 1 single 0 0 {} units box", R + 2 * R * k));
    commands({"set type 1 diameter 1.0", "set type 1 mass 1.0", "pair_style hardsphere",
              "pair_coeff * * " + pot + " glass",
              "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
              "fix floor all wall/hardsphere file " + pot + " glass floor plane 0 0 0 0 0 1",
              fmt::format("timestep {}", dt)});
  };
  // the wall's roll from the file: v = v0 - (5/7) mu_r g t
  setup(1);
  commands({fmt::format("velocity all set {} 0 0", v0),
            fmt::format("set atom 1 omega 0 {} 0", v0 / R), "run 100"});
  auto s = global_state(lmp);
  EXPECT_NEAR(s[3], v0 - 5.0 / 7.0 * mr * g * 100 * dt, 1e-12);
  int dim = 0;
  auto **twist = static_cast<double **>(lmp->force->pair->extract("twist", dim));
  ASSERT_NE(twist, nullptr);
  EXPECT_DOUBLE_EQ(twist[1][1], mw);
  // the pair's twist from the file, with R_eff = R / 2: each spin changes at mu_w (R/2) m g / I
  setup(2);
  commands({fmt::format("set atom 2 omega 0 0 {}", w0), "run 50"});
  const double alpha = mw * 0.5 * R * g / (0.4 * R * R);
  s = global_state(lmp);
  EXPECT_NEAR(s[9 + 8], w0 - alpha * 50 * dt, 1e-9);
  EXPECT_NEAR(s[8], alpha * 50 * dt, 1e-9);
  command("run 100");    // (the spins meet at t = w0 / (2 alpha) = 1)
  s = global_state(lmp);
  EXPECT_NEAR(s[9 + 8], 0.5 * w0, 1e-9);
  EXPECT_NEAR(s[8], 0.5 * w0, 1e-9);
  EXPECT_NEAR(s[9], 0.0, 1e-12);    // (the upper sphere stays on top)
  // bad values and keywords are named
  EXPECT_LMP_ERROR(
      "roll = -0.1 must be >= 0 for glass bad",
      command("fix w2 all wall/hardsphere file bad_" + pot + " glass bad plane 0 0 0 0 0 1"));
  EXPECT_LMP_ERROR("unknown keyword rol for glass odd: expected roll or twist",
                   command("pair_coeff * * odd_" + pot + " glass"));
  MPI_Barrier(MPI_COMM_WORLD);
  if (lmp->comm->me == 0)
    for (const std::string &f : {pot, "bad_" + pot, "odd_" + pot}) std::remove(f.c_str());
}

// Sleeping (sleep N, default 10): a group whose spheres stay still for N steps among still
// walls is held without a solve or predictions, its contact forces still tallied; an impact, a
// force, a moving wall or a new run wakes it, and the run then goes on as without sleeping
// (to round-off: the sleepers' residual speeds, below the solve's tolerance, are taken as zero).
// A restart file continues a sleeping bed to the last bit.
TEST_F(ContactTest, SleepingGroupsHoldAndWake)
{
  // a column of three and a single sphere on a floor, a ball falling onto the column at t = 2.45
  auto scene = [&](const std::string &sleep, const std::vector<std::string> &extra) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -3 3 -3 3 -1 12",
              "create_box 1 b"});
    for (const char *at : {"0 0 0.5", "0 0 1.5", "0 0 2.5", "1.5 0 0.5", "0.2 0.1 6.5"})
      command(std::string("create_atoms 1 single ") + at + " units box");
    unit_spheres();
    commands({"pair_coeff 1 1 0.5 0.5 0.5",
              "fix hs all nve/hardsphere gravity 0 0 -1 contact yes sleep " + sleep,
              "fix floor all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 mu 0.5",
              "fix side all wall/hardsphere 0.5 0.5 box -3 3 -3 3 NULL NULL", "timestep 0.01",
              "compute rot all erotate/sphere", "thermo_style custom step ke c_rot pe",
              "thermo_modify norm no"});
    commands(extra);
  };
  scene("10", {"run 200"});
  EXPECT_EQ(fixvec("hs", 19), 4.0);    // (the falling ball is not in contact)
  EXPECT_EQ(fixvec("hs", 16), 0.0);    // no solve
  EXPECT_EQ(fixvec("hs", 14), 4.0);    // its contacts still held and reported
  EXPECT_NEAR(-fixvec("floor", 5), 4.0, 1e-12);
  EXPECT_NEAR(contact_force(1, 2), 2.0, 1e-12);
  auto s = global_state(lmp);
  for (int k = 0; k < 4; k++) {
    EXPECT_NEAR(s[9 * k + 2], k == 3 ? 0.5 : 0.5 + k, 1e-12) << k;
    for (int d = 3; d < 9; d++) EXPECT_LT(std::fabs(s[9 * k + d]), 1e-14) << k << " " << d;
  }
  const double e0 = value("ke+c_rot+pe+f_hs[7]");
  command("run 400");    // the ball knocks the column over
  EXPECT_LT(fixvec("hs", 19), 4.0);
  EXPECT_NEAR(value("ke+c_rot+pe+f_hs[7]"), e0, 1e-12 * std::fabs(e0));
  const auto woken = global_state(lmp);
  scene("0", {"run 200", "run 400"});
  EXPECT_EQ(fixvec("hs", 19), 0.0);
  EXPECT_LT(max_abs_diff(global_state(lmp), woken), 1e-8);

  // within one run (a new run wakes every group itself): a change at step 150 wakes the group
  // it touches, and the run goes on as without sleeping
  auto wake_by = [&](const std::vector<std::string> &change, int asleep_after) {
    std::vector<std::string> run = change;
    run.push_back("fix asleep all vector 1 f_hs[19]");    // (one entry per step from step 1)
    run.push_back("run 200");
    scene("10", run);
    EXPECT_EQ(value("f_asleep[140]"), 4.0);
    EXPECT_EQ(value("f_asleep[200]"), asleep_after);
    const auto woke = global_state(lmp);
    scene("0", run);
    EXPECT_LT(max_abs_diff(global_state(lmp), woke), 1e-8);
    return woke;
  };
  // a force (sphere 2 pushed sideways: the column wakes, sphere 4 sleeps on)
  auto s2 = wake_by(
      {"group two id 2", "variable f equal (step>150)*0.3", "fix push two addforce v_f 0 0"}, 1.0);
  EXPECT_GT(s2[9 + 3], 0.01);
  // another fix's change of a velocity (fix momentum takes the falling ball's momentum off it
  // and sphere 4, which it launches)
  auto s4 = wake_by({"group pair id 4 5", "fix mom pair momentum 150 linear 1 1 1"}, 3.0);
  EXPECT_GT(s4[27 + 2], 0.6);

  // a moving wall anywhere keeps every group awake; one that has stopped does not
  scene("10",
        {"fix lid all wall/hardsphere 0.5 0.5 plane 0 0 11 0 0 -1 translate 0 0 -0.01 stop time 2",
         "run 150"});
  EXPECT_EQ(fixvec("hs", 19), 0.0);
  command("run 70");    // (stopped at step 200, asleep 10 steps later)
  EXPECT_EQ(fixvec("hs", 19), 4.0);

  // a restart file written while asleep continues to the last bit
  const std::string file = "hs_contact_sleep_" + std::to_string(nprocs()) + ".rst";
  scene("10", {"run 150", "write_restart " + file, "run 200"});
  const auto straight = global_state(lmp);
  destroy();
  create();
  commands({"read_restart " + file, "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
            "fix floor all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 mu 0.5",
            "fix side all wall/hardsphere 0.5 0.5 box -3 3 -3 3 NULL NULL", "timestep 0.01",
            "run 200"});
  EXPECT_EQ(max_abs_diff(global_state(lmp), straight), 0.0);
  MPI_Barrier(MPI_COMM_WORLD);
  if (lmp->comm->me == 0) std::remove(file.c_str());
}

// A sphere sliding round the inside of a still cylinder (radius Rc, smooth floor and wall) is
// held on its circle by the wall: a straight drift along the wall's tangent would leave it
// (v dt)^2 / (2 (Rc - R)) inside the wall every step (2e-5 here), which the held contact's gap
// takes into account, so it stays out of the wall to round-off while its speed is kept.
TEST_F(ContactTest, CurvedWallHoldsASlidingSphere)
{
  const double Rc = 3.0, R = 0.5, u = 0.5, dt = 0.02;
  commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -4 4 -4 4 -1 5",
            "create_box 1 b", fmt::format("create_atoms 1 single {} 0 0.5 units box", Rc - R)});
  unit_spheres();
  commands({"pair_coeff 1 1 0.5 1.0", fmt::format("velocity all set 0 {} 0", u),
            "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
            "fix floor all wall/hardsphere 0.5 1.0 plane 0 0 0 0 0 1",
            fmt::format("fix silo all wall/hardsphere 0.5 1.0 cylinder z 0 0 {} inside", Rc),
            fmt::format("timestep {}", dt), "run 0"});
  double worst = 0.0;
  for (int step = 0; step < 300; step++) {    // (a quarter of the way round)
    command("run 1 pre no post no");
    const auto s = global_state(lmp);
    worst = std::max(worst, std::hypot(s[0], s[1]) - (Rc - R));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(fixvec("hs", 14), 1.0);    // (held by the floor and the wall)
  const auto s = global_state(lmp);
  EXPECT_NEAR(std::hypot(s[0], s[1]), Rc - R, 1e-6);
  EXPECT_NEAR(std::hypot(s[3], s[4]), u, 1e-2 * u);
  EXPECT_GT(std::atan2(s[1], s[0]), 0.9 * u * 300 * dt / (Rc - R));
}

// Rough enduring contacts without a friction coefficient stick with unbounded friction, which
// has no solution where a moving wall wedges a sphere: the pairs and walls concerned are named in
// a warning (once); with mu everywhere there is none.
TEST_F(ContactTest, UnboundedFrictionIsNamed)
{
  for (const std::string mu : {"", " 0.5"}) {
    destroy();
    create();
    column(2);
    const std::string logfile = "contact_mu_" + std::to_string(nprocs()) + ".log";
    commands({"pair_coeff 1 1 0.5 0.5" + mu, "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
              "fix floor all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1" +
                  (mu.empty() ? std::string() : " mu" + mu),
              "timestep 0.01", "log " + logfile, "run 5", "run 5", "log none"});
    const std::string text = rank0_text(logfile);
    if (lmp->comm->me != 0) continue;
    const auto at = text.find("contact yes: type pair 1 1 and 1 more have e_t != 1 and no "
                              "friction coefficient");
    if (mu.empty()) {
      EXPECT_NE(at, std::string::npos);
      EXPECT_EQ(text.find("unbounded friction", at + 300), std::string::npos);    // (once)
    } else
      EXPECT_EQ(text.find("unbounded friction"), std::string::npos);
  }
}

// Bad input is named with its allowed range; contacts need replicated mode.
TEST_F(ContactTest, BadInput)
{
  commands({"units lj", "atom_style sphere", "region b block 0 4 0 4 0 4", "create_box 1 b",
            "create_atoms 1 single 1 1 1 units box"});
  unit_spheres();
  command("pair_coeff 1 1 0.5 1.0");
  EXPECT_LMP_ERROR("contact_gap = -1 must be >= 0 and <= 0.1",
                   command("fix hs all nve/hardsphere contact yes contact_gap -1"));
  EXPECT_LMP_ERROR("contact_tol = 0 must be >= 1e-15",
                   command("fix hs all nve/hardsphere contact yes contact_tol 0"));
  EXPECT_LMP_ERROR("contact_iter = 0 must be >= 1",
                   command("fix hs all nve/hardsphere contact yes contact_iter 0"));
  EXPECT_LMP_ERROR("contact_speed = -2 must be >= 0",
                   command("fix hs all nve/hardsphere contact yes contact_speed -2"));
  EXPECT_LMP_ERROR("capture = 0 must be >= 1",
                   command("fix hs all nve/hardsphere contact yes capture 0"));
  EXPECT_LMP_ERROR("Expected boolean parameter instead of 'maybe'",
                   command("fix hs all nve/hardsphere contact maybe"));
  EXPECT_LMP_ERROR("roll = -1 must be >= 0 and finite",
                   command("fix w all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 roll -1"));
  EXPECT_LMP_ERROR("twist = x is not a number",
                   command("fix w all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 twist x"));
  EXPECT_LMP_ERROR("contact yes works with parallel replicated only",
                   command("fix hs all nve/hardsphere contact yes parallel domain"));
}

}    // namespace

namespace {

// 36 spheres poured into a box with a rough floor and smooth side walls, without any guard
// (tc 0): they come to rest held by the solve. At rest no event happens, the floor carries the
// weight, no sphere sinks into the floor or overlaps another by more than 1e-9 D, the potential
// energy stays put, each step's solve converges well within contact_iter (at rest the warm
// start leaves only the contacts near a sphere that still rolls or spins to work on: 1 to 5
// sweeps' worth of updates per step on one rank, 45 on four, whose atom IDs, and so bed, differ),
// and the energy balance (kinetic, rotational, potential and dissipated) holds to round-off
// throughout.
TEST_F(ContactTest, PourComesToRest)
{
  commands({"units lj", "atom_style sphere", "boundary f f f", "region b block 0 4.3 0 4.3 -1 20",
            "create_box 1 b", "lattice sc 0.512 origin 0.5 0.5 0.5",
            "region src block 0 2.9 0 2.9 0.5 3.9 units lattice", "create_atoms 1 region src"});
  unit_spheres();
  commands({"velocity all create 1.0 4928 loop geom", "velocity all set NULL NULL 0 sum yes",
            "pair_coeff 1 1 0.5 0.5 0.5",
            // (while the bed settles, solves that reach contact_iter leave overlaps of up to
            // about 1e-7 D, which the next steps remove: the split runs' checks only warn)
            "fix hs all nve/hardsphere gravity 0 0 -1 contact yes overlap warn",
            "fix floor all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 mu 0.5",
            "fix side all wall/hardsphere 0.5 1.0 box 0 4.3 0 4.3 NULL NULL", "timestep 0.02",
            "compute rot all erotate/sphere", "thermo_style custom step ke c_rot pe",
            "thermo_modify norm no", "run 0"});
  const double e0 = value("ke+c_rot+pe+f_hs[7]");
  for (int block = 0; block < 10; block++) {
    command("run 100");
    EXPECT_NEAR(value("ke+c_rot+pe+f_hs[7]"), e0, 1e-9 * std::fabs(e0)) << block;
  }
  command("run 200");
  const double events = fixvec("hs", 2) + fixvec("hs", 4);
  command("run 200");
  EXPECT_EQ(fixvec("hs", 2) + fixvec("hs", 4), events);
  EXPECT_NEAR(-fixvec("floor", 5), 36.0, 1e-6);
  EXPECT_LE(fixvec("hs", 16), 100.0);
  // (what moves still rolls or spins freely on the floor: rigid spheres with Coulomb point
  // contacts have no rolling or twisting resistance)
  EXPECT_LT(value("ke") / 36.0, 1e-6);
  const double pe = value("pe");
  command("run 100");
  EXPECT_NEAR(value("pe"), pe, 1e-12 * std::fabs(pe));    // nothing settles or sinks any more
  EXPECT_GT(min_pair_gap(), -1e-9);
  EXPECT_GT(value("bound(all,zmin)") - 0.5, -1e-9);
  EXPECT_EQ(fixvec("hs", 8) + fixvec("hs", 9) + fixvec("hs", 10), 0.0);
  EXPECT_NEAR(value("ke+c_rot+pe+f_hs[7]"), e0, 1e-9 * std::fabs(e0));
}

}    // namespace

namespace {

// The restart file keeps the solve's warm start: a column of 10 continued from a file starts
// with its impulses and has nothing to update in its first step (from zero: a dozen sweeps), and
// carries the same floor force.
TEST_F(ContactTest, RestartKeepsTheWarmStart)
{
  const std::string file = "hs_contact_restart.bin";
  column(10);
  command("pair_coeff 1 1 0.5 1.0");
  commands({"fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
            "fix floor all wall/hardsphere 0.5 1.0 plane 0 0 0 0 0 1", "timestep 0.01", "run 1"});
  EXPECT_GT(fixvec("hs", 16), 1.0);    // from zero
  command("run 100");
  command("write_restart " + file);
  command("run 1");
  EXPECT_EQ(fixvec("hs", 16), 0.0);
  destroy();
  create();
  commands({"read_restart " + file, "pair_style hardsphere", "pair_coeff 1 1 0.5 1.0",
            "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
            "fix floor all wall/hardsphere 0.5 1.0 plane 0 0 0 0 0 1", "timestep 0.01", "run 1"});
  EXPECT_EQ(fixvec("hs", 16), 0.0);
  EXPECT_NEAR(-fixvec("floor", 5), 10.0, 1e-9);
  if (lmp->comm->me == 0) std::remove(file.c_str());
}

}    // namespace

namespace {

// A dilute gas in which no contact endures (no gravity: only contacts at rest would) runs to
// the last bit as without the solve.
TEST_F(ContactTest, DiluteGasUnchangedToTheLastBit)
{
  std::vector<double> ref;
  for (const std::string mode : {"no", "yes"}) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary p p p", "region b block 0 8 0 8 0 8",
              "create_box 1 b", "create_atoms 1 random 120 4821 NULL overlap 1.05 maxtry 200"});
    unit_spheres();
    commands({"velocity all create 1.0 2211 loop geom", "pair_coeff 1 1 0.8 0.6",
              "fix hs all nve/hardsphere contact " + mode, "timestep 0.01", "run 300"});
    auto s = global_state(lmp);
    if (ref.empty())
      ref = s;
    else
      EXPECT_EQ(max_abs_diff(s, ref), 0.0);
    EXPECT_GT(fixvec("hs", 2), 100.0);    // it did collide
    if (mode == "yes") {
      EXPECT_EQ(fixvec("hs", 14), 0.0);
      EXPECT_EQ(fixvec("hs", 18), 0.0);
    }
  }
}

}    // namespace

namespace {

// The solve's impulses enter the virial: a column of 10 at rest, each contact carrying the
// weight above it over one diameter, gives pzz = (1 + 2 + ... + 9) W D / V. A solve cut short
// by contact_iter is reported once per run, with its residual and an atom of its group, and
// counted in thermo.
TEST_F(ContactTest, VirialAndUnconvergedSolve)
{
  for (int iter : {1000, 1}) {
    destroy();
    create();
    column(10);
    const std::string logfile = "contact_iter_" + std::to_string(nprocs()) + ".log";
    commands(
        {"pair_coeff 1 1 0.5 1.0",
         fmt::format("fix hs all nve/hardsphere gravity 0 0 -1 contact yes contact_iter {}", iter),
         "fix floor all wall/hardsphere 0.5 1.0 plane 0 0 0 0 0 1",
         "compute p all pressure NULL virial", "thermo_style custom step c_p[3]", "timestep 0.01",
         "log " + logfile, "run 5", "log none"});
    const std::string text = rank0_text(logfile);
    const int me = lmp->comm->me;
    if (iter == 1) {
      if (me == 0) {
        EXPECT_NE(text.find("not solved to contact_tol = 1e-10 within contact_iter = 1 sweeps at "
                            "step 1"),
                  std::string::npos);
        EXPECT_EQ(text.find("not solved", text.find("not solved") + 1), std::string::npos);
      }
      EXPECT_GT(fixvec("hs", 17), 1e-6);    // the residual
      continue;
    }
    if (me == 0) EXPECT_EQ(text.find("not solved"), std::string::npos);
    command("run 100");
    EXPECT_NEAR(value("c_p[3]"), 45.0 / value("vol"), 1e-9);
  }
}

// An impact an instant before a step's end on a held sphere that overlaps a wall: sphere 1 is
// held against a side wall while it rises out of the floor it sinks into by 0.01 D (too fast to
// endure there), and sphere 2 strikes it sideways 1e-7 before the end of the first step. The
// impact's solve over the rest of the step pushes the overlap out at the speed of a whole step's
// solve (0.0096 / 0.02 = 0.48), not at overlap / 1e-8 (8.6e5: it launched spheres of a silo at
// 50 D per unit time, where an unconverged solve had let them sink into the wall); sphere 2
// rebounds from the held sphere with e_n (0.5).
TEST_F(ContactTest, ImpactAtAStepsEndPushesOutGently)
{
  const double T = 0.02, u = 1.0, t_hit = T - 1e-7, w = 0.02, sink = 0.01;
  commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -3 3 -3 3 -1 2",
            "create_box 1 b", fmt::format("create_atoms 1 single 0 0 {} units box", 0.5 - sink),
            fmt::format("create_atoms 1 single {} 0 {} units box", 0.9 + u * t_hit, 0.5 - sink)});
  unit_spheres();
  commands({"set atom 2 diameter 0.8", "pair_coeff 1 1 0.5 1.0", "group a id 1", "group b id 2",
            fmt::format("velocity a set 0 0 {}", w), fmt::format("velocity b set {} 0 0", -u),
            "fix hs all nve/hardsphere contact yes contact_speed 0.01 overlap warn",
            "fix floor all wall/hardsphere 0.5 1.0 plane 0 0 0 0 0 1",
            "fix side all wall/hardsphere 0.5 1.0 plane -0.5 0 0 1 0 0",
            fmt::format("timestep {}", T), "run 1 post no"});
  EXPECT_EQ(fixvec("hs", 1), 1.0);     // (the impact)
  EXPECT_EQ(fixvec("hs", 14), 1.0);    // (sphere 1 held by the side wall)
  const auto s = global_state(lmp);
  const double pushed = (sink - w * T) / T;
  EXPECT_NEAR(s[5], pushed, 1e-6);
  EXPECT_NEAR(s[9 + 3], 0.5 * u, 1e-3);
  for (int d : {0, 1, 2}) EXPECT_LT(std::fabs(s[9 + 3 + d]), 2.0 * u);
}

// Collisions take the rolling and twisting resistance of the pair and the wall (pair_coeff and
// fix wall/hardsphere roll, twist), without contact yes: a sphere landing on a floor with slip
// u = 0.8 and no spin stops slipping and spinning together, its velocity along the floor
// e_t u (e_t = -0.55: sent back); two equal spheres meeting head-on with opposite spins about
// their line of centres (twisting) leave with the same spin (caps not reached).
TEST_F(ContactTest, CollisionsTakeTheResistance)
{
  const double et = -0.55;
  commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -4 4 -4 4 -1 4",
            "create_box 1 b", "create_atoms 1 single 0 0 0.6 units box"});
  unit_spheres();
  commands(
      {fmt::format("pair_coeff 1 1 0.5 {}", et), "velocity all set 0.8 0 -2",
       "fix hs all nve/hardsphere",
       fmt::format("fix floor all wall/hardsphere 0.5 {} plane 0 0 0 0 0 1 roll 10 twist 10", et),
       "timestep 0.1", "run 1 post no"});
  auto s = global_state(lmp);
  EXPECT_EQ(fixvec("hs", 4), 1.0);
  EXPECT_NEAR(s[3], et * 0.8, 1e-12);
  EXPECT_NEAR(s[5], 1.0, 1e-12);
  for (int d = 6; d < 9; d++) EXPECT_NEAR(s[d], 0.0, 1e-12) << d;
  destroy();
  create();
  commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -4 4 -4 4 -4 4",
            "create_box 1 b", "create_atoms 1 single -0.6 0 0 units box",
            "create_atoms 1 single 0.6 0 0 units box"});
  unit_spheres();
  commands({"pair_coeff 1 1 0.5 0.5 roll 10 twist 10", "group a id 1", "group b id 2",
            "velocity a set 1 0 0", "velocity b set -1 0 0", "set atom 1 omega 2 0 0",
            "set atom 2 omega -2 0 0", "fix hs all nve/hardsphere", "timestep 0.2",
            "run 1 post no"});
  s = global_state(lmp);
  EXPECT_EQ(fixvec("hs", 2), 1.0);
  EXPECT_NEAR(s[6], 0.0, 1e-12);    // (the relative spin stopped; the total was 0)
  EXPECT_NEAR(s[9 + 6], 0.0, 1e-12);
  EXPECT_NEAR(s[3], -0.5, 1e-12);
}

// Overlaps within contact_gap (an unconverged solve leaves such, 1e-9 to 1e-5 D, in a moving
// bed) are the solve's to push out, not bad input: a run that starts with a column of two
// spheres 1e-7 D into each other and 1e-7 D into the floor (a silo or heap filled batch by
// batch starts a run from each batch's end) runs and pushes them out; beyond contact_gap an
// overlap is still an error, and without contact yes every overlap is one.
TEST_F(ContactTest, SmallOverlapsAreTheSolvesToPushOut)
{
  const double d = 1e-7;
  auto setup = [&](double depth, const std::string &contact) {
    destroy();
    create();
    commands({"units lj", "atom_style sphere", "boundary f f f", "region b block -3 3 -3 3 -1 5",
              "create_box 1 b", fmt::format("create_atoms 1 single 0 0 {} units box", 0.5 - depth),
              fmt::format("create_atoms 1 single 0 0 {} units box", 1.5 - 2.0 * depth)});
    unit_spheres();
    commands({"pair_coeff 1 1 0.5 0.5 0.5",
              "fix hs all nve/hardsphere gravity 0 0 -1 contact " + contact,
              "fix floor all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 mu 0.5", "timestep 0.01"});
  };
  setup(d, "yes");
  command("run 20 post no");
  const auto s = global_state(lmp);
  EXPECT_GT(s[2], 0.5 - 1e-9);
  EXPECT_GT(s[9 + 2] - s[2], 1.0 - 1e-9);
  EXPECT_NEAR(-fixvec("floor", 5), 2.0, 1e-6);
  EXPECT_EQ(fixvec("hs", 2) + fixvec("hs", 4), 0.0);
  setup(0.01, "yes");    // (contact_gap 1e-3 of a radius: 5e-4 D)
  EXPECT_LMP_ERROR("behind walls", command("run 1 post no"));
  setup(d, "no");
  EXPECT_LMP_ERROR("behind walls", command("run 1 post no"));
}

// An impact on a held group keeps the group's rolling and twisting resistance: a sphere B falls
// at speed u on a sphere A held on a rough floor (mu 0.8, rolling and twisting 0.5), striking
// it at alpha = 20 degrees from the vertical (the pair without resistance of its own, so that
// B's rebound has a closed form). Rigid statics hold A where it is (the floor's
// friction 0.39 of its cap 1.09, the rolling torque 0.146 of its cap 0.34, per unit of u), so B
// rebounds as from a fixed sphere: its normal velocity reversed times e_n = 0.5, its contact
// point stopped (the solve's sticking: a tangential impulse of u sin(alpha) / 3.5, m = 1,
// I = 1/10). Before, the impact's solve left the resistance out: A rolled away at 0.15 u and B
// spun at 0.84 u instead of 0.51 u.
TEST_F(ContactTest, ImpactOnAHeldGroupKeepsItsResistance)
{
  const double alpha = 20.0 * M_PI / 180.0, u0 = 1.0, d = 0.05, g = 1.0, T = 0.01, R = 0.5;
  const double n[3] = {std::sin(alpha), 0.0, std::cos(alpha)};
  commands(
      {"units lj", "atom_style sphere", "boundary f f f", "region b block -4 4 -4 4 -1 4",
       "create_box 1 b", "create_atoms 1 single 0 0 0.5 units box",
       fmt::format("create_atoms 1 single {:.17g} 0 {:.17g} units box", n[0], 0.5 + n[2] + d)});
  unit_spheres();
  commands({"pair_coeff 1 1 0.5 0.5 0.5", "group b id 2",
            fmt::format("velocity b set 0 0 {}", -u0),
            "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
            "fix floor all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 mu 0.8 roll 0.5 twist 0.5",
            fmt::format("timestep {}", T), "run 10 post no"});
  // B meets A at tau: d = u0 tau + g tau^2 / 2, at speed u
  const double tau = (-u0 + std::sqrt(u0 * u0 + 2.0 * g * d)) / g, u = u0 + g * tau;
  ASSERT_LT(tau, 10 * T);
  EXPECT_EQ(fixvec("hs", 2), 1.0);    // (the impact)
  const auto s = global_state(lmp);
  for (int k = 3; k < 9; k++) EXPECT_NEAR(s[k], 0.0, 1e-9) << "A, " << k;
  // B after the impact, then in free flight until the run's end (to the first order in the
  // step of the time integration of a sphere that takes part in a solve: g T)
  const double vin[3] = {0.0, 0.0, -u}, vn = -u * n[2];
  double vt[3], v[3], w[3];
  for (int k = 0; k < 3; k++) vt[k] = vin[k] - vn * n[k];
  const double jt = 1.0 / 3.5;    // (of the slip: the tangential impulse over the slip)
  for (int k = 0; k < 3; k++) v[k] = -0.5 * vn * n[k] + vt[k] * (1.0 - jt);
  // the impulse -jt vt at the contact point -R n: w = (-R n) x (-jt vt) / I
  w[0] = 10.0 * R * jt * (n[1] * vt[2] - n[2] * vt[1]);
  w[1] = 10.0 * R * jt * (n[2] * vt[0] - n[0] * vt[2]);
  w[2] = 10.0 * R * jt * (n[0] * vt[1] - n[1] * vt[0]);
  v[2] -= g * (10 * T - tau);
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(s[9 + 3 + k], v[k], g * T) << "B's velocity, " << k;
    EXPECT_NEAR(s[9 + 6 + k], w[k], g * T) << "B's spin, " << k;
  }
}

}    // namespace

namespace {

// The pour on any number of ranks (replicated mode: every rank solves every group, ordered by
// atom IDs and heights) gives the serial result, its enduring contacts and floor force included.
TEST_F(ContactTest, PourSameOnAnyRankCount)
{
  auto run = [&](LAMMPS_NS::LAMMPS *l) {
    LAMMPS_NS::LAMMPS *keep = lmp;
    lmp = l;
    commands({"units lj", "atom_style sphere", "boundary f f f", "region b block 0 4 0 4 -1 20",
              "create_box 1 b", "lattice sc 0.512 origin 0.5 0.5 0.5",
              "region src block 0 2.9 0 2.9 0.5 3.9 units lattice", "create_atoms 1 region src"});
    unit_spheres();
    commands({"variable vx atom sin(id*12.9898)", "variable vy atom cos(id*78.233)",
              "velocity all set v_vx v_vy 0", "pair_coeff 1 1 0.5 0.5 0.5",
              "fix hs all nve/hardsphere gravity 0 0 -1 contact yes",
              "fix floor all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 mu 0.5",
              "fix side all wall/hardsphere 0.5 1.0 box 0 4 0 4 NULL NULL", "timestep 0.02",
              "run 400"});
    lmp = keep;
  };
  auto *ref = serial_reference();
  run(ref);
  auto serial = global_state(ref);
  const double contacts_ref = ref->modify->get_fix_by_id("hs")->compute_vector(13);
  const double floor_ref = ref->modify->get_fix_by_id("floor")->compute_vector(4);
  delete ref;
  create();
  run(lmp);
  auto mine = global_state(lmp);
  EXPECT_GT(contacts_ref, 20.0);
  EXPECT_EQ(fixvec("hs", 14), contacts_ref);
  EXPECT_EQ(fixvec("floor", 5), floor_ref);
  EXPECT_EQ(max_abs_diff(mine, serial), 0.0);
}

}    // namespace

namespace {

// fix pour inserts spheres under LAMMPS's fix gravity (a force: the solve takes the half kick
// that follows the step from the accelerations): the 15 spheres settle, and at rest the floor
// carries their weight, mass(all) g, to round-off, with no event and nothing below the floor.
TEST_F(ContactTest, FixPourUnderFixGravitySettles)
{
  commands({"units lj", "atom_style sphere", "boundary f f f", "region b block 0 3.3 0 3.3 -1 12",
            "create_box 1 b", "region ins block 0.6 2.7 0.6 2.7 4 11", "pair_style hardsphere",
            "pair_coeff 1 1 0.5 0.5 0.5", "fix g all gravity 1.0 vector 0 0 -1",
            "fix hs all nve/hardsphere contact yes",
            "fix p all pour 15 1 4767 region ins diam one 1.0 dens 1.9 1.9 vel 0 0 0 0 -1",
            "fix floor all wall/hardsphere 0.5 0.5 plane 0 0 0 0 0 1 mu 0.5",
            "fix side all wall/hardsphere 0.5 1.0 box 0 3.3 0 3.3 NULL NULL", "timestep 0.02",
            "run 1200"});
  ASSERT_EQ(lmp->atom->natoms, 15);
  const double events = fixvec("hs", 2) + fixvec("hs", 4);
  command("run 200");
  EXPECT_EQ(fixvec("hs", 2) + fixvec("hs", 4), events);
  const double weight = value("mass(all)");
  EXPECT_NEAR(-fixvec("floor", 5), weight, 1e-9 * weight);
  EXPECT_GT(value("bound(all,zmin)") - 0.5, -1e-9);
  EXPECT_GT(min_pair_gap(), -1e-9);
  EXPECT_EQ(fixvec("hs", 8) + fixvec("hs", 9) + fixvec("hs", 10), 0.0);
}

}    // namespace
