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
