#include "hs_testing.h"
TEST_F(LAMMPSFixture, FixPlaceholder) { SUCCEED(); }
