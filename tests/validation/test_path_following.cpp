// Path following through `alula run`: the von Mises truss (configs/mechanisms/
// snap_through_truss.json) has the analytic equilibrium path
//   lambda(z) = P(z) / P_ref,  P(z) = 2 k z (l0 / l - 1),  l = sqrt(a^2 + z^2),
// with a limit point at z ~ h / sqrt(3) and lambda = 1 only beyond the snap. Arc length
// must go through it to lambda = 1 exactly; displacement control must give the same
// path, including its falling branch and lambda < 0.
#include <gtest/gtest.h>

#include <cmath>

#include "run_alula.hpp"

using namespace alula::test;
namespace fs = std::filesystem;

namespace {

constexpr double kA = 1.0, kH = 0.2, kK = 1000.0, kPref = 40.0;

double lambda_of(double z) {
  const double l0 = std::hypot(kA, kH), l = std::hypot(kA, z);
  return 2.0 * kK * z * (l0 / l - 1.0) / kPref;
}

std::map<std::string, std::vector<double>> run_truss(const std::string& name,
                                                     const std::string& extra) {
  const fs::path out = scratch_dir("path") / name;
  const RunResult r =
      run_alula("run " + config_path("mechanisms/snap_through_truss.json") + " -o " +
                out.string() + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_summary(out)["status"], "ok");
  return read_probes(out);
}

// Every accepted step on the analytic path. Tolerance: Newton stops at a residual of
// 1e-9 of the load scale P_ref, so lambda errs by ~1e-9 at most (1e-8 leaves margin).
void expect_on_path(const std::map<std::string, std::vector<double>>& p) {
  const auto& L = p.at("lambda");
  const auto& Z = p.at("apex_z");
  ASSERT_EQ(L.size(), Z.size());
  for (std::size_t i = 0; i < L.size(); ++i)
    EXPECT_NEAR(L[i], lambda_of(Z[i]), 1e-8) << "row " << i << ", z = " << Z[i];
}

}  // namespace

TEST(PathFollowing, ArcLengthGoesThroughTheSnapToLambdaOne) {
  const auto p = run_truss("arc", "--set /analysis/steps=40");
  expect_on_path(p);
  const auto& L = p.at("lambda");
  const auto& Z = p.at("apex_z");
  bool fell = false;  // lambda decreases after the limit point
  for (std::size_t i = 1; i < L.size(); ++i) fell = fell || L[i] < L[i - 1];
  EXPECT_TRUE(fell) << "the path never passed the limit point";
  EXPECT_DOUBLE_EQ(L.back(), 1.0);  // last step adjusted to exactly 1
  EXPECT_LT(Z.back(), -kH);         // beyond the snap: the truss is inverted
  RecordProperty("steps", std::to_string(L.size() - 1));
}

// The predictor's sign rule: each step goes on along the previous one (the path is
// followed forward through the limit point, never turned back on). Followed forward, the
// apex only ever goes down: apex_z strictly decreases from h to the inverted branch. A
// wrong sign zig-zags (lambda 0, .023, -.015, .040, ...) and may still end at lambda = 1
// on the path, so the previous test alone does not see it.
TEST(PathFollowing, ArcLengthGoesForwardAlongThePath) {
  const auto p = run_truss("arc_forward", "--set /analysis/steps=40");
  const auto& Z = p.at("apex_z");
  ASSERT_GE(Z.size(), 2u);
  for (std::size_t i = 1; i < Z.size(); ++i)
    EXPECT_LT(Z[i], Z[i - 1]) << "row " << i << ": the apex went back up";
}

// With max_increment 1 the arc length never grows beyond the first one, ds0, so the
// step count is fixed by geometry. Only the apex z moves (the guide holds x, y and the
// rotations, the supports are clamped), so in the solver's weighted norm (positions / L)
// each step's length is |dz| / L and the whole path from z = h to z_end (lambda(z_end) =
// 1 on the inverted branch, z_end = -0.39306) has length (h - z_end) / L. The first
// increment is the tangent of a load step 1/steps: ds0 = |dz/dlambda|(h) / (L steps),
// with dlambda/dz(h) = -(2 k / P_ref) h^2 / l0^2 = -1.9231 (l = l0 there). Hence
//   expected = steps (h - z_end) |dlambda/dz|(h) = 40 * 0.59306 * 1.9231 = 45.6,
// L cancelling; the last step is redone to exactly lambda = 1. Newton efforts above
// target_iterations shrink ds and add steps, hence the band 0.8 to 1.25. A predictor
// that turns back walks the branch to and fro and takes a different count.
TEST(PathFollowing, ArcLengthStepCountIsThePathLengthOverTheIncrement) {
  const fs::path out = scratch_dir("path") / "arc_sampled";
  // max_steps 100 (over twice the expected count): a path walked to and fro stops there
  // instead of at the default 10000, and its count fails the band below.
  const RunResult r = run_alula(
      "run " + config_path("mechanisms/snap_through_truss.json") + " -o " + out.string() +
      " --set /analysis/steps=40 --set /analysis/max_increment=1 "
      "--set /analysis/max_steps=100");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto summary = read_summary(out);
  EXPECT_EQ(summary["status"], "ok") << summary.value("reason", "");
  const auto p = read_probes(out);
  expect_on_path(p);
  const double l0 = std::hypot(kA, kH);
  double lo = -0.5, hi = -kH;  // lambda_of rises through 1 on [-0.5, -h]: bisect
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (lambda_of(mid) > 1.0)
      lo = mid;
    else
      hi = mid;
  }
  const double z_end = 0.5 * (lo + hi);
  const double slope = 2.0 * kK / kPref * kH * kH / (l0 * l0);
  const double expected = 40.0 * (kH - z_end) * slope;
  const double steps = summary["statistics"]["load_steps"].get<double>();
  EXPECT_NEAR(z_end, -0.39306, 1e-5);
  EXPECT_GE(steps, 0.8 * expected) << "expected about " << expected << " steps";
  EXPECT_LE(steps, 1.25 * expected) << "expected about " << expected << " steps";
  EXPECT_EQ(p.at("lambda").size(), static_cast<std::size_t>(steps) + 1);  // + lambda = 0
  EXPECT_NEAR(p.at("apex_z").back(), z_end, 1e-8);
  RecordProperty("steps", std::to_string(steps));
}

// The config as it is (10 arc-length steps, what config.* used to run for its exit
// code only): on the same analytic path, through the snap to lambda = 1.
TEST(PathFollowing, ArcLengthAsConfiguredEndsBeyondTheSnap) {
  const auto p = run_truss("arc_config", "");
  expect_on_path(p);
  EXPECT_DOUBLE_EQ(p.at("lambda").back(), 1.0);
  EXPECT_LT(p.at("apex_z").back(), -kH);
}

TEST(PathFollowing, DisplacementControlGivesTheSamePath) {
  const auto p =
      run_truss("displacement",
                "--set /analysis/path=displacement --set "
                "/analysis/control_node=apex --set /analysis/control_value=-0.6 "
                "--set /analysis/steps=12");
  expect_on_path(p);
  const auto& Z = p.at("apex_z");
  ASSERT_EQ(Z.size(), 13u);  // the reference and 12 equal increments
  for (std::size_t i = 0; i < Z.size(); ++i)
    EXPECT_NEAR(Z[i], kH - 0.05 * static_cast<double>(i), 1e-12);
  double lowest = 1.0;
  for (double l : p.at("lambda")) lowest = std::min(lowest, l);
  EXPECT_LT(lowest, -0.07);  // the branch with the load reversed, which load control
                             // cannot reach
}

TEST(PathFollowing, DisplacementControlNeedsItsNode) {
  const RunResult r =
      run_alula("validate " + config_path("mechanisms/snap_through_truss.json") +
                " --set /analysis/path=displacement");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("/analysis"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("control_node"), std::string::npos) << r.err;
}
