// Trajectory readers: LAMMPS dumps and tracked-particle tables, good and bad input.

#include "hs_trajectory.h"

#include <gtest/gtest.h>

#include <sstream>

using namespace HardSphere;

namespace {

std::string frame(long step, const std::string &atoms, int n,
                  const char *cols = "id type x y z ix iy iz")
{
  std::ostringstream o;
  o << "ITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ATOMS\n"
    << n << "\nITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n-1 1\nITEM: ATOMS " << cols << "\n"
    << atoms;
  return o.str();
}

}    // namespace

TEST(Trajectory, DumpUnwrapsSortsAndChecks)
{
  // ids out of order within frames; image flags unwrap
  std::istringstream in(frame(0, "2 1 5 5 0 0 0 0\n1 1 1 1 0 0 0 0\n", 2) +
                        frame(10, "1 1 9.5 1 0 -1 0 0\n2 1 5 5 0 0 0 0\n", 2));
  Trajectory t;
  std::string err;
  ASSERT_TRUE(read_lammps_dump(in, t, err)) << err;
  EXPECT_EQ(t.n, 2);
  EXPECT_EQ(t.nframes, 2);
  EXPECT_EQ(t.ids[0], 1);
  EXPECT_DOUBLE_EQ(t.pos[(1 * 2 + 0) * 3 + 0], -0.5);       // 9.5 - 10
  EXPECT_DOUBLE_EQ(t.wrapped[(1 * 2 + 0) * 3 + 0], 9.5);    // as dumped
  EXPECT_TRUE(t.periodic[0]);
  EXPECT_FALSE(t.periodic[2]);
  EXPECT_DOUBLE_EQ(t.time[1], 10.0);
}

TEST(Trajectory, DumpBadInputIsAnError)
{
  const std::string a = frame(0, "1 1 1 1 0 0 0 0\n2 1 2 2 0 0 0 0\n", 2);
  struct Case {
    std::string text, message;
  } cases[] = {
      {a + frame(10, "1 1 1 1 0 0 0 0\n3 1 2 2 0 0 0 0\n", 2),
       "particle 2 of the first frame is missing"},
      {a + frame(10, "1 1 1 1 0 0 0 0\n", 1), "has 1 particles, the first frame 2"},
      {a + frame(0, "1 1 1 1 0 0 0 0\n2 1 2 2 0 0 0 0\n", 2), "frames out of order"},
      {frame(0, "1 1 1 1 0 0 0 0\n1 1 2 2 0 0 0 0\n", 2), "atom id 1 appears twice"},
      {frame(0, "1 1 1 1\n", 1, "id type q r"), "needs columns"},
      {frame(0, "1 1 1 1 0 0 0 0\n", 2), "truncated frame"},
      {"", "no frames"},
  };
  for (const auto &c : cases) {
    std::istringstream in(c.text);
    Trajectory t;
    std::string err;
    EXPECT_FALSE(read_lammps_dump(in, t, err)) << c.message;
    EXPECT_NE(err.find(c.message), std::string::npos) << "got: " << err;
  }
}

TEST(Trajectory, TableWithHeaderAndErrors)
{
  std::istringstream in("# frame id x y radius\n0 7 1.0 2.0 0.5\n0 3 4.0 5.0 1.5\n1 3 4.5 5.0 1.5\n"
                        "1 7 1.5 2.0 0.5\n");
  Trajectory t;
  std::string err;
  ASSERT_TRUE(read_table(in, t, err)) << err;
  EXPECT_EQ(t.n, 2);
  EXPECT_EQ(t.nframes, 2);
  EXPECT_EQ(t.dim, 2);
  EXPECT_EQ(t.ids[0], 3);
  EXPECT_DOUBLE_EQ(t.radius[0], 1.5);
  EXPECT_DOUBLE_EQ(t.pos[(1 * 2 + 1) * 3], 1.5);
  std::istringstream bad("1 0 0 0\n2 0 1 1\n1 1 0 0\n");    // id frame x y
  EXPECT_FALSE(read_table(bad, t, err));
  EXPECT_NE(err.find("has 1 particles"), std::string::npos) << err;
  std::istringstream hdr("# id x y\n0 1 0\n");
  EXPECT_FALSE(read_table(hdr, t, err));
  EXPECT_NE(err.find("lacks column frame"), std::string::npos) << err;
}
