// Sze, Liu & Lo (2004) tests 3.3, 3.5 and 3.6 on both meshes each (label "full": the
// fine meshes take minutes to an hour on two cores). Both meshes must go from lambda =
// 0 to 1 with every step converged, and their paths must agree.
//
// How the meshes are compared. Every reported displacement is a function of lambda on
// these paths (lambda increases along all of them, checked), so off the snap-through
// both meshes are evaluated at the fine mesh's accepted lambdas (the coarse path
// interpolated linearly) and must differ by less than 3% of that displacement's largest
// magnitude. Across the snap-through the path is nearly flat in lambda: a shift of the
// snap load by a fraction of a percent moves the displacements at equal lambda by tens
// of percent. The snap-through is where the fine path has lost more than half of its
// initial stiffness, i.e. its load point moves by more than twice its initial (linear)
// displacement per unit load over a step; there the meshes are compared at equal
// load-point displacement instead: the other displacements within the same 3%, and
// lambda within 0.01 of full load.
#include <gtest/gtest.h>

#include <cmath>

#include "sze2004_paths.hpp"

using namespace alula::test;

namespace {

struct Comparison {
  double worst = 0.0;  // largest difference / largest magnitude, off the snap-through
  double worst_snap = 0.0;         // the same at equal load-point displacement, on it
  double worst_snap_lambda = 0.0;  // largest lambda difference there
  int compared = 0, in_snap = 0;
};

Comparison compare(const Path& coarse, const Path& fine, const std::string& c,
                   const std::string& load_point) {
  const auto& Lc = coarse.at("lambda");
  const auto& Lf = fine.at("lambda");
  const auto& Pf = fine.at(load_point);
  EXPECT_TRUE(increasing(Lc));
  EXPECT_TRUE(increasing(Lf));
  double largest = 0.0;
  for (double v : fine.at(c)) largest = std::max(largest, std::abs(v));
  const double initial_slope = std::abs(Pf[1] / Lf[1]);
  // The coarse path as a function of the load point's displacement (moving away from
  // zero along these paths), for the snap-through.
  const double sign = Pf.back() < 0.0 ? -1.0 : 1.0;
  std::vector<double> sc;
  for (double v : coarse.at(load_point)) sc.push_back(sign * v);
  const bool monotonic = increasing(sc);
  Comparison r;
  for (std::size_t i = 1; i < Lf.size(); ++i) {
    const double slope = std::abs((Pf[i] - Pf[i - 1]) / (Lf[i] - Lf[i - 1]));
    const double next =
        i + 1 < Lf.size() ? std::abs((Pf[i + 1] - Pf[i]) / (Lf[i + 1] - Lf[i])) : 0.0;
    if (std::max(slope, next) > 2.0 * initial_slope) {
      EXPECT_TRUE(monotonic) << "the coarse load point turns back: no equal-displacement "
                                "comparison";
      const double s = sign * Pf[i];
      r.worst_snap =
          std::max(r.worst_snap,
                   std::abs(interpolate(sc, coarse.at(c), s) - fine.at(c)[i]) / largest);
      r.worst_snap_lambda =
          std::max(r.worst_snap_lambda, std::abs(interpolate(sc, Lc, s) - Lf[i]));
      ++r.in_snap;
      continue;
    }
    const double d = std::abs(interpolate(Lc, coarse.at(c), Lf[i]) - fine.at(c)[i]);
    r.worst = std::max(r.worst, d / largest);
    ++r.compared;
  }
  return r;
}

void expect_meshes_agree(const std::string& coarse_name, const std::string& fine_name,
                         const std::vector<std::string>& columns,
                         const std::string& load_point) {
  const Path coarse = run_sze(coarse_name);
  const Path fine = run_sze(fine_name);
  ASSERT_GT(fine.at("lambda").size(), 3u);
  for (const auto& c : columns) {
    const Comparison r = compare(coarse, fine, c, load_point);
    EXPECT_LT(r.worst, 0.03) << c;
    EXPECT_LT(r.worst_snap, 0.03) << c;
    EXPECT_LT(r.worst_snap_lambda, 0.01) << c;
    EXPECT_GT(r.compared, r.in_snap) << c;
    std::cout << fine_name << " vs " << coarse_name << ", " << c << ": worst "
              << 100 * r.worst << "% of max |" << c << "| at equal lambda over "
              << r.compared << " points; in the snap-through (" << r.in_snap
              << " points) " << 100 * r.worst_snap
              << "% at equal load-point displacement, lambda within "
              << r.worst_snap_lambda << "; final " << fine.at(c).back() << " vs "
              << coarse.at(c).back() << "\n";
    ::testing::Test::RecordProperty(c + "_worst_percent", std::to_string(100 * r.worst));
  }
}

}  // namespace

TEST(Sze2004Meshes, SlitAnnularPlate10x80Against6x30) {
  expect_meshes_agree("sze33_6x30", "sze33_10x80", {"A", "B"}, "A");
}

TEST(Sze2004Meshes, PullOut24x36Against16x24) {
  expect_meshes_agree("sze35_16x24", "sze35_24x36", {"wA", "B", "C"}, "wA");
}

TEST(Sze2004Meshes, PinchedCylinder48x48Against40x40) {
  expect_meshes_agree("sze36_40x40", "sze36_48x48", {"A", "B"}, "A");
}

// The paper's Fig. 4(c) case: the load point's displacement imposed on the 40x40 mesh
// gives the arc-length path of the same mesh, up to the arc-length path's first
// snap-back in W_A if any (tolerances as in test_sze2004_paths.cpp, with the
// controlled path sampled every 2 of W_A).
TEST(Sze2004Meshes, PinchedCylinder40x40DisplacementControlMatchesArcLength) {
  const Path arc = run_sze("sze36_40x40");
  const Path dc = run_sze("sze36_40x40_displacement", "", false);
  const int compared = expect_follows_arc_length(arc, dc, "A", "B", -1.0);
  EXPECT_GT(compared, 10);
}
