// Unit tests of the pair contact-time solver.

#include "hs_contact.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace HardSphere;

TEST(Contact, HeadOn)
{
  const double dx[3] = {3.0, 0, 0}, dv[3] = {-2.0, 0, 0};
  EXPECT_DOUBLE_EQ(pair_contact_time(dx, dv, 1.0), 1.0);
}

TEST(Contact, ObliqueMatchesGeometry)
{
  // impact parameter b0 = 0.6 with s = 1: contact when along-track gap is sqrt(1 - 0.36) = 0.8
  const double dx[3] = {5.0, 0.6, 0}, dv[3] = {-1.0, 0, 0};
  EXPECT_NEAR(pair_contact_time(dx, dv, 1.0), 5.0 - 0.8, 1e-14);
}

TEST(Contact, MissAndRecede)
{
  const double dx[3] = {5.0, 1.2, 0}, dv[3] = {-1.0, 0, 0};
  EXPECT_LT(pair_contact_time(dx, dv, 1.0), 0.0);
  const double dx2[3] = {5.0, 0, 0}, dv2[3] = {1.0, 0, 0};
  EXPECT_LT(pair_contact_time(dx2, dv2, 1.0), 0.0);
}

TEST(Contact, OverlapRules)
{
  const double dx[3] = {0.9, 0, 0};
  const double in[3] = {-1.0, 0, 0}, out[3] = {1.0, 0, 0};
  EXPECT_EQ(pair_contact_time(dx, in, 1.0), 0.0);     // approaching overlap: at once
  EXPECT_LT(pair_contact_time(dx, out, 1.0), 0.0);    // receding overlap: left alone
}

TEST(Contact, NearContactIsAccurate)
{
  // gap of 1e-12 closing at unit speed: the naive formula loses all digits here
  const double dx[3] = {1.0 + 1e-12, 0, 0}, dv[3] = {-1.0, 0, 0};
  const double gap = dx[0] - 1.0;    // exact (Sterbenz)
  EXPECT_NEAR(pair_contact_time(dx, dv, 1.0), gap, 1e-24 + 1e-15 * gap);
  // grazing: nearly tangential approach from a distance; the accuracy is bounded by the
  // round-off of dx.dx (here about 1e-15 of 16), not by the root formula
  const double dx2[3] = {4.0, 1.0 - 1e-9, 0}, dv2[3] = {-1.0, 0, 0};
  const double t = pair_contact_time(dx2, dv2, 1.0);
  const double y = dx2[1];
  EXPECT_NEAR(t, 4.0 - std::sqrt((1.0 - y) * (1.0 + y)), 1e-10);
}
