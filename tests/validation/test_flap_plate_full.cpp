// The flapping plate of seed 2.4.2 on the seed's 32x9 mesh (label full, not in CI):
// the checks of test_flap_plate.cpp with the limits against the reference.
#include <gtest/gtest.h>

#include "flap_plate.hpp"

namespace {

using namespace alula::test::flap_plate;

TEST(FlapPlateFull, FiveHertz32x9FollowsTheReferenceAndBalancesEnergy) {
  // The limits: 0.005 RMS and 0.012 largest (a rigid plate: 0.0112, 0.0234),
  // energy balance 0.02. Measured with generalized-alpha: 0.0037, 0.0099, 0.0017.
  expect_five_hertz(run("case4_5hz", "--threads 2"), 0.005, 0.012, 0.02);
}

TEST(FlapPlateFull, ThirtyHertz32x9RunsFourCyclesThroughTheRollUp) {
  expect_thirty_hertz(run("case4_30hz", "--threads 2"));
}

}  // namespace
