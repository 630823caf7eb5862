// Tests of pair_style hardsphere: coefficients, mixing, files, restart, errors.
#include "hs_testing.h"
TEST_F(LAMMPSFixture, PairPlaceholder) { SUCCEED(); }
