// The flapping plate of seed 2.4.2 (Chimakurthi et al. 2009, Case 4) on the coarse 16x6
// mesh, through `alula run` (configs/flap_plate). The seed's 32x9 mesh is run by
// test_flap_plate_full.cpp (label full).
#include <gtest/gtest.h>

#include "flap_plate.hpp"

namespace {

using namespace alula::test::flap_plate;

TEST(FlapPlate, FiveHertz16x6FollowsTheReferenceAndBalancesEnergy) {
  // A rigid plate (z/L = sin beta) misses by 0.0112 RMS and 0.0234 at worst; the
  // reference is digitised (about 0.003 of the span in z/L, 0.005 cycles in t f).
  // The limits, 0.005 RMS and 0.012, are met by the seed's 32x9 mesh
  // (test_flap_plate_full.cpp), not by this one: its clamp patch is 5 x 4.5 mm instead
  // of 5 x 6 mm and its first frequency 25.66 Hz instead of 26.29 Hz, so its
  // first-mode ripple drifts in phase over the two reference cycles. Measured with
  // generalized-alpha (the config's integrator, 200 steps a cycle): 0.0077 and 0.0209
  // (IDA's BDF2: 0.0084 and 0.0219). The limits hold the RMS below 0.8 of the rigid
  // plate's, which an inelastic or wrongly tuned response does not reach. Energy: the
  // model dissipates nothing, so the balance measures the integrator: 0.0022 of the
  // largest clamp work measured (BDF2 0.093); the limit is 0.02.
  expect_five_hertz(run("case4_5hz_16x6"), 0.009, 0.022, 0.02);
}

TEST(FlapPlate, ThirtyHertz16x6RunsFourCyclesThroughTheRollUp) {
  expect_thirty_hertz(run("case4_30hz_16x6"));
}

}  // namespace
