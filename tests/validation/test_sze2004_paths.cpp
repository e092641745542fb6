// Sze, Liu & Lo (2004) tests 3.3, 3.5 and 3.6 on their coarse meshes, through
// `alula run` (the fine meshes and the mesh comparisons are in
// test_sze2004_meshes_full.cpp, label "full"). What the coarse runs must show: the
// whole path from lambda = 0 to 1 with every step converged, the features of the path
// the benchmark is known for (the snap-throughs), and the same equilibria by other path
// controls where those work.
#include <gtest/gtest.h>

#include <cmath>

#include "sze2004_paths.hpp"

using namespace alula::test;

// 3.3 has no limit point: load stepping reaches lambda = 1 too, and must land on the
// same equilibrium as arc length. Tolerance: both stop at residuals of 1e-9 of the
// load scale; 1e-6 of the displacement leaves room for the conditioning of a thin plate
// (h / r = 0.003).
TEST(Sze33, SlitAnnularPlateArcLengthMeetsLoadControlAtFullLoad) {
  const Path arc = run_sze("sze33_6x30");
  const Path load =
      run_sze("sze33_6x30", "--set /analysis/path=load --set /analysis/steps=40");
  ASSERT_FALSE(arc.at("A").empty());
  ASSERT_FALSE(load.at("A").empty());
  EXPECT_TRUE(increasing(arc.at("lambda")));
  EXPECT_TRUE(increasing(arc.at("A")));  // the slit side rises all the way
  EXPECT_TRUE(increasing(arc.at("B")));
  for (const char* c : {"A", "B"})
    EXPECT_NEAR(arc.at(c).back(), load.at(c).back(), 1e-6 * std::abs(load.at(c).back()))
        << c;
  // Large rotation: the outer corner rises by more than the inner one (the plate
  // twists), by well over the plate's thickness.
  EXPECT_GT(arc.at("B").back(), arc.at("A").back());
  EXPECT_GT(arc.at("A").back(), 100 * 0.03);
  RecordProperty("W_A", std::to_string(arc.at("A").back()));
  RecordProperty("W_B", std::to_string(arc.at("B").back()));
}

// 3.5: the free end's generator through B first moves inwards with the pulled ring,
// then, when the ring snaps to its stretched shape, moves back out: -u_C has a maximum
// inside the path. The drop after it must be far above the Newton tolerance (5% of
// the largest |u_C| is ~30 times smaller than what the 16x24 mesh gives).
TEST(Sze35, PullOutPassesTheSnapThroughToFullLoad) {
  const Path p = run_sze("sze35_16x24");
  const auto& C = p.at("C");
  ASSERT_GT(C.size(), 10u);  // the path is sampled (max_increment 1)
  const double most_inwards = *std::min_element(C.begin(), C.end());
  EXPECT_GT(C.back() - most_inwards, 0.05 * std::abs(most_inwards))
      << "the free end never moved back out";
  EXPECT_TRUE(increasing(p.at("wA")));  // the load point moves out all the way
  RecordProperty("wA", std::to_string(p.at("wA").back()));
  RecordProperty("minus_uB", std::to_string(-p.at("B").back()));
  RecordProperty("minus_uC", std::to_string(-C.back()));
}

// 3.6: the pinched section first ovalises (B moves inwards), then snaps through and
// flattens (B moves outwards); the path is steepest in displacement per load near
// P/Pmax 0.15-0.2 (validation.md; where force control fails). The bounds 0.13-0.22
// allow for the 40x40 mesh and the path's sampling (about 0.01 in lambda there).
TEST(Sze36, PinchedCylinderSnapsThroughNearTheReportedLoad) {
  const Path p = run_sze("sze36_40x40");
  const auto& L = p.at("lambda");
  const auto& A = p.at("A");
  const auto& B = p.at("B");
  ASSERT_GT(L.size(), 10u);
  EXPECT_LT(*std::min_element(B.begin(), B.end()), 0.0);  // ovalising: B inwards
  EXPECT_GT(B.back(), 0.0);                               // flattened: B outwards
  double softest = 0.0, at = 0.0;  // largest |dA/dlambda| over a step
  for (std::size_t i = 1; i < L.size(); ++i) {
    const double s = std::abs((A[i] - A[i - 1]) / (L[i] - L[i - 1]));
    if (s > softest) {
      softest = s;
      at = 0.5 * (L[i] + L[i - 1]);
    }
  }
  EXPECT_GT(at, 0.13);
  EXPECT_LT(at, 0.22);
  RecordProperty("snap_lambda", std::to_string(at));
  RecordProperty("minus_WA", std::to_string(-A.back()));
  RecordProperty("UB", std::to_string(B.back()));
}

// Displacement control of the load point's radial displacement gives the path of arc
// length, snap-through included, where both exist: the arc-length path is compared up
// to its first snap-back in W_A, which a control of W_A cannot follow (the 16x16 variant
// of the same configs, for time, has several). At every arc-length point the
// displacement-controlled path (steps of 1 in W_A) is interpolated; tolerances in
// expect_follows_arc_length (sze2004_paths.hpp): Newton and the smooth part of the path
// err far less.
TEST(Sze36, DisplacementControlFollowsTheArcLengthPath) {
  const std::string mesh16 =
      "--set /constants/n=16 --set /contributions/1/node=cyl.16.16 "
      "--set /output/probes/0/node=cyl.16.16 --set /output/probes/1/node=cyl.16.0";
  const Path arc = run_sze("sze36_40x40", mesh16);
  const Path dc =
      run_sze("sze36_40x40_displacement",
              mesh16 +
                  " --set /analysis/control_node=cyl.16.16 "
                  "--set /analysis/control_value=-60 --set /analysis/steps=60",
              false);
  ASSERT_GT(dc.at("A").size(), 50u);
  EXPECT_NEAR(dc.at("A").back(), -60.0, 1e-9);
  const int compared = expect_follows_arc_length(arc, dc, "A", "B", -1.0);
  EXPECT_GT(compared, 20);  // through the snap-through near lambda 0.2
}
