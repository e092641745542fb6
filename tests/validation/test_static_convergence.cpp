// The static solver's residual tolerance, through `alula run`: Newton must not stop
// before |F|_inf <= residual_tolerance * F_scale (docs/solvers.md, Statics). Under full
// Newton the increment test binds first (the residual before the last, tiny increment
// is already far below the tolerance), so a residual test ten or a hundred times too
// loose passes every other check. Here the spring's Jacobian is 1.5 times the exact one
// (tests/plugins/scaled_jacobian.cpp): Newton converges linearly, the residual shrinking
// by 1/3 per iteration, and the increment test |dx| = |F| / (1.5 k) <= 1e-9 L admits
// |F| up to 1.5e-6 N while the residual test admits only 1e-9 P = 2e-9 N. The residual
// test alone decides where Newton stops.
#include <gtest/gtest.h>

#include "run_alula.hpp"

using namespace alula::test;
namespace fs = std::filesystem;

namespace {

// From tests/data/solvers/scaled_jacobian_static.json.
constexpr double kP = 2.0, kK = 1000.0;
constexpr double kResidualTolerance = 1e-9;  // the static analysis' default

std::string data_path(const std::string& rel) {
  return std::string(ALULA_SOURCE_DIR) + "/tests/data/" + rel;
}

}  // namespace

TEST(StaticConvergence, NewtonStopsAtTheResidualTolerance) {
  const fs::path out = scratch_dir("static_convergence") / "scaled_jacobian";
  const std::string env = std::string("ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR;
  const RunResult r = run_alula(
      "run " + data_path("solvers/scaled_jacobian_static.json") + " -o " + out.string(),
      env);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = read_summary(out);
  ASSERT_EQ(summary["status"], "ok") << summary.dump();
  const auto& s = summary["statistics"];
  // F_scale = max(|dF/dlambda|_inf, |F(0)|_inf) = P: the load is the only term in
  // lambda and F(0) = 0. dF/dlambda is a central difference (h = 1e-6) of a residual
  // linear in lambda, exact up to round-off of the residual (~1e-16 P) over h.
  EXPECT_NEAR(s["load_scale"].get<double>(), kP, 1e-9 * kP);
  // Against the known P, not the reported scale: a wrong scale must not hide a loose
  // test.
  const double final_residual = s["final_residual"].get<double>();
  EXPECT_LE(final_residual, kResidualTolerance * kP)
      << "Newton stopped at |F|_inf = " << final_residual << " N";
  EXPECT_GT(final_residual, 0.0);  // linear convergence: no exact zero
  // Linear convergence, factor 1/3: well over ten iterations per load step (full
  // Newton on this linear spring would take two).
  EXPECT_GE(s["newton_iterations"].get<long>(), 2 * 10);
  // And the answer: x = 1 + P / k, to the residual tolerance over the stiffness
  // (2e-12 m) and the 12 significant digits of probes.csv (5e-13 m here).
  const auto p = read_probes(out);
  EXPECT_NEAR(p.at("tip_x").back(), 1.0 + kP / kK, 1e-11);
}
