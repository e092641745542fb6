// Mechanisms through `alula run`, against analytic solutions: the pendulum period with
// both constraint formulations, the damped oscillator, the static spring chain; and the
// failure paths (a NaN residual, a solver that gives up) leave summary.json and rows.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pendulum_period.hpp"
#include "run_alula.hpp"

using namespace alula::test;
namespace fs = std::filesystem;

namespace {

struct RunOutput {
  nlohmann::json summary;
  std::map<std::string, std::vector<double>> probes;
  RunResult result;
};

RunOutput run(const std::string& config, const std::string& name,
              const std::string& extra = "", const std::string& env = "") {
  const fs::path out = scratch_dir("mech") / name;
  RunOutput r;
  r.result = run_alula("run " + config + " -o " + out.string() + " " + extra, env);
  r.summary = read_summary(out);
  r.probes = read_probes(out);
  return r;
}

}  // namespace

class Pendulum : public ::testing::TestWithParam<std::string> {};

TEST_P(Pendulum, PeriodMatchesTheEllipticIntegral) {
  const std::string formulation = GetParam();
  RunOutput r = run(config_path("mechanisms/pendulum.json"), "pendulum_" + formulation,
                    "--set /analysis/formulation=" + formulation);
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  ASSERT_EQ(r.summary["status"], "ok");
  // Released at rest from 90 deg: T = 4 sqrt(L/g) K(sin 45 deg).
  const double T =
      4.0 * std::sqrt(1.0 / 9.81) * elliptic_K(std::sin(std::numbers::pi / 4));
  // Turning points are the sign changes of omega, half a period apart.
  const auto z = sign_changes(r.probes["t"], r.probes["omega"]);
  ASSERT_GE(z.size(), 4u);
  const double measured = (z[3] - z[1]);
  // Issue limit 1e-5: rtol 1e-9 and output every 1 ms (linear interpolation of omega
  // near its zero, where it is nearly linear in t, errs by ~1e-7 s).
  EXPECT_NEAR(measured / T, 1.0, 1e-5) << "T = " << T << ", measured " << measured;
  // Constraint drift: the hinge point stays at the pivot to round-off for GGL, within the
  // position tolerance times the step count for index 3 (velocities unchecked there).
  double drift = 0.0;
  for (double d : r.probes["drift"]) drift = std::max(drift, d);
  EXPECT_LT(drift, formulation == "ggl" ? 1e-12 : 1e-8) << "constraint drift " << drift;
  RecordProperty("period_relative_error", std::to_string(measured / T - 1.0));
  RecordProperty("constraint_drift", std::to_string(drift));
  RecordProperty("steps", r.summary["statistics"]["steps"].dump());
  std::printf(
      "pendulum %s: period error %.3e, drift %.3e, steps %s, Newton %s, wall %.3f s\n",
      formulation.c_str(), measured / T - 1.0, drift,
      r.summary["statistics"]["steps"].dump().c_str(),
      r.summary["statistics"]["newton_iterations"].dump().c_str(),
      r.summary["wall_time_s"].get<double>());
}

INSTANTIATE_TEST_SUITE_P(Formulations, Pendulum, ::testing::Values("ggl", "index3"));

TEST(SpringMassDamper, MatchesTheAnalyticResponse) {
  RunOutput r = run(config_path("mechanisms/spring_mass_damper.json"), "smd");
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  const double m = 2.0, k = 200.0, c = 4.0, A = 0.05;
  const double wn = std::sqrt(k / m), zeta = c / (2.0 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  double worst = 0.0;
  const auto& t = r.probes["t"];
  for (std::size_t i = 0; i < t.size(); ++i) {
    // x - L0 = A e^{-zeta wn t} (cos wd t + zeta wn / wd sin wd t); u is x - x(0).
    const double x = A * std::exp(-zeta * wn * t[i]) *
                     (std::cos(wd * t[i]) + zeta * wn / wd * std::sin(wd * t[i]));
    worst = std::max(worst, std::abs((r.probes["u"][i] + A) - x));
  }
  // The error test weighs absolute positions (|x| ~ 1 m) by rtol = 1e-9 with BDF order
  // <= 2 over ~7000 steps and 5 periods: measured ~1e-6 m; it falls with rtol (2.6e-7 m
  // at atol 1e-13, 4.7e-8 m at rtol 1e-11), so it is integration error, not model error.
  EXPECT_LT(worst, 2e-6) << "largest deviation " << worst;
  std::printf("spring-mass-damper: largest deviation %.3e m (A = %g)\n", worst, A);
}

TEST(SpringChainStatic, MatchesTheHandSolution) {
  RunOutput r = run(config_path("mechanisms/spring_chain_static.json"), "chain");
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  // Series springs, tension F = 10 in each: x_i = i + sum_j<=i F / k_j.
  const double F = 10.0;
  const double x1 = 1 + F / 100, x2 = x1 + 1 + F / 200, x3 = x2 + 1 + F / 400;
  const auto& lambda = r.probes["lambda"];
  ASSERT_EQ(lambda.back(), 1.0);
  // Linear problem solved by Newton to 1e-9 of the load scale: round-off level.
  EXPECT_NEAR(r.probes["x1"].back(), x1, 1e-10);
  EXPECT_NEAR(r.probes["x2"].back(), x2, 1e-10);
  EXPECT_NEAR(r.probes["x3"].back(), x3, 1e-10);
  // Every load step is a row: lambda = 0, 0.25, ..., 1; halfway, half the stretch.
  ASSERT_EQ(lambda.size(), 5u);
  EXPECT_NEAR(r.probes["x3"][2], 3 + 0.5 * (x3 - 3), 1e-10);
}

namespace {

const char* kFailing = R"({
  "alula": 1,
  "plugins": ["test_nan_residual"],
  "nodes": [{"label": "ground", "position": [0, 0, 0]},
            {"label": "mass", "position": [1.05, 0, 0]}],
  "constraints": [{"type": "clamp", "node": "ground"}],
  "contributions": [
    {"type": "rigid_body", "node": "mass", "mass": 2, "inertia": [0.01, 0.01, 0.01]},
    {"type": "spring_damper", "node1": "ground", "node2": "mass", "stiffness": 200, "length": 1},
    {"type": "nan_after", "label": "bad_element", "node": "mass", "t_nan": 0.5}],
  "analysis": {"type": "dynamic", "t_end": 1.0},
  "output": {"interval": 0.01,
             "probes": [{"name": "x", "node": "mass", "quantity": "position", "component": "x"}]}
})";

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path p = scratch_dir("mech") / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(FailurePaths, NanResidualStopsTheRunNamingTheContribution) {
  const fs::path cfg = write_config("nan.json", kFailing);
  const std::string env = std::string("ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR;
  RunOutput r = run(cfg.string(), "nan", "", env);
  EXPECT_NE(r.result.exit_code, 0);
  EXPECT_FALSE(r.result.signalled);
  EXPECT_EQ(r.summary["status"], "failed");
  const std::string reason = r.summary["reason"];
  EXPECT_NE(reason.find("'bad_element'"), std::string::npos) << reason;
  EXPECT_NE(reason.find("not finite"), std::string::npos) << reason;
  EXPECT_NEAR(r.summary["where"]["time"].get<double>(), 0.5, 0.05) << r.summary.dump();
  // The rows up to the failure are kept: t = 0 .. ~0.49 every 0.01.
  ASSERT_GE(r.probes["t"].size(), 45u);
  EXPECT_LT(r.probes["t"].back(), 0.5);
}

// summary.json's "where" comes from the hook error's fields, not from its message: a
// label with quotes, an apostrophe and a colon is reported intact, with the hook and
// the instance's config pointer.
TEST(FailurePaths, WhereNamesTheInstanceWhateverItsLabel) {
  std::string text = kFailing;
  const std::string label = R"("label": "bad_element")";
  const std::string odd = R"(it's: a \"bad\" element)";
  text.replace(text.find(label), label.size(), "\"label\": \"" + odd + "\"");
  const fs::path cfg = write_config("odd_label.json", text);
  const std::string env = std::string("ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR;
  RunOutput r = run(cfg.string(), "odd_label", "", env);
  EXPECT_EQ(r.summary["status"], "failed");
  const auto& where = r.summary["where"];
  EXPECT_EQ(where.value("instance", ""), "it's: a \"bad\" element") << where.dump();
  EXPECT_EQ(where.value("hook", ""), "residual") << where.dump();
  EXPECT_EQ(where.value("pointer", ""), "/contributions/2") << where.dump();
  EXPECT_NEAR(where["time"].get<double>(), 0.5, 0.05) << where.dump();
}

TEST(FailurePaths, SolverThatGivesUpReportsWhenAndWhere) {
  std::string text = kFailing;
  const std::string nan = R"(,
    {"type": "nan_after", "label": "bad_element", "node": "mass", "t_nan": 0.5})";
  text.replace(text.find(nan), nan.size(), "");
  const fs::path cfg = write_config("give_up.json", text);
  const std::string env = std::string("ALULA_PLUGIN_PATH=") + ALULA_TEST_PLUGIN_DIR;
  RunOutput r = run(cfg.string(), "give_up", "--set /analysis/max_steps=20", env);
  EXPECT_NE(r.result.exit_code, 0);
  EXPECT_EQ(r.summary["status"], "failed");
  const std::string reason = r.summary["reason"];
  EXPECT_NE(reason.find("max_steps (20)"), std::string::npos) << reason;
  const double t_fail = r.summary["where"]["time"].get<double>();
  EXPECT_GT(t_fail, 0.0);
  EXPECT_LT(t_fail, 1.0);
  EXPECT_EQ(r.summary["statistics"]["steps"], 20);
  EXPECT_GE(r.probes["t"].size(), 1u);
}
