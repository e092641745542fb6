// The generalized-alpha integrator (analysis.integrator = generalized_alpha) through
// `alula run` on the mechanisms configs, against analytic solutions: the undamped
// oscillator's energy at rho_inf = 1 (the trapezoidal rule conserves a linear system's
// energy exactly), the damped oscillator to second order in h, the pendulum's period and
// its constraint held with both formulations, rows exactly at the output times, and the
// config error without a step. The flapping plate runs it in test_flap_plate.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pendulum_period.hpp"
#include "run_alula.hpp"

using namespace alula::test;

namespace {

const std::string kAlpha = " --set /analysis/integrator=generalized_alpha";

struct AlphaRun {
  RunResult result;
  nlohmann::json summary;
  std::map<std::string, std::vector<double>> probes;
};

AlphaRun run(const std::string& config, const std::string& name,
             const std::string& extra) {
  const auto out = scratch_dir("alpha") / name;
  AlphaRun r;
  r.result = run_alula("run " + config_path(config) + " -o " + out.string() + kAlpha +
                       " " + extra);
  r.summary = read_summary(out);
  r.probes = read_probes(out);
  return r;
}

// Largest deviation of the spring-mass-damper's response from the analytic one
// (the config: m = 2, k = 200, c = 4, released from A = 0.05 at rest).
double oscillator_error(const AlphaRun& r) {
  const double m = 2.0, k = 200.0, c = 4.0, A = 0.05;
  const double wn = std::sqrt(k / m), zeta = c / (2.0 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  double worst = 0.0;
  const auto& t = r.probes.at("t");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double x = A * std::exp(-zeta * wn * t[i]) *
                     (std::cos(wd * t[i]) + zeta * wn / wd * std::sin(wd * t[i]));
    worst = std::max(worst, std::abs(r.probes.at("u")[i] + A - x));
  }
  return worst;
}

TEST(GeneralizedAlphaRuns, TheTrapezoidalMemberConservesTheOscillatorsEnergy) {
  AlphaRun r = run("mechanisms/spring_mass_damper.json", "undamped",
                   "--set /constants/c=0 --set /analysis/step=0.01 "
                   "--set /analysis/rho_infinity=1");
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  const auto& e = r.probes.at("energy");
  double drift = 0.0;
  for (double v : e) drift = std::max(drift, std::abs(v - e.front()));
  // Exact for a linear system up to Newton's tolerance (rtol 1e-9 of |x| ~ 1 m against
  // a stored energy of 0.25 J) and round-off over 300 steps.
  EXPECT_LT(drift / e.front(), 1e-8) << "energy drift " << drift;
  EXPECT_EQ(r.summary["statistics"]["steps"], 300);
  EXPECT_EQ(r.summary["dynamic"]["integrator"]["kind"], "generalized_alpha");
}

TEST(GeneralizedAlphaRuns, TheDampedOscillatorConvergesAtSecondOrder) {
  AlphaRun coarse =
      run("mechanisms/spring_mass_damper.json", "smd_2e-3", "--set /analysis/step=2e-3");
  AlphaRun fine =
      run("mechanisms/spring_mass_damper.json", "smd_1e-3", "--set /analysis/step=1e-3");
  ASSERT_EQ(coarse.result.exit_code, 0) << coarse.result.err;
  ASSERT_EQ(fine.result.exit_code, 0) << fine.result.err;
  const double e2 = oscillator_error(coarse), e1 = oscillator_error(fine);
  // The phase error of a second-order method, ~ omega^3 h^2 t / 12 = 2.5e-4 rad at
  // h = 1e-3 over 3 s, times A = 0.05: ~1.3e-5 m.
  EXPECT_LT(e1, 3e-5) << "largest deviation " << e1;
  EXPECT_NEAR(e2 / e1, 4.0, 0.3) << e2 << " / " << e1;
  std::printf("spring-mass-damper, generalized-alpha: %.3e m at h = 2e-3, %.3e at 1e-3\n",
              e2, e1);
}

// Turning points are the sign changes of omega, half a period apart.
double pendulum_period(const AlphaRun& r) {
  const auto z = sign_changes(r.probes.at("t"), r.probes.at("omega"));
  return z.size() >= 4 ? z[3] - z[1] : NAN;
}

class GeneralizedAlphaPendulum : public ::testing::TestWithParam<std::string> {};

TEST_P(GeneralizedAlphaPendulum, PeriodConvergesAtSecondOrderWithTheConstraintHeld) {
  const std::string f = GetParam();
  const double T =
      4.0 * std::sqrt(1.0 / 9.81) * elliptic_K(std::sin(std::numbers::pi / 4));
  double err[2];
  for (int k = 0; k < 2; ++k) {
    const double h = k == 0 ? 2e-3 : 1e-3;
    AlphaRun r = run("mechanisms/pendulum.json", "pendulum_" + f + std::to_string(k),
                     "--set /analysis/formulation=" + f +
                         " --set /analysis/step=" + std::to_string(h) +
                         " --set /output/interval=" + std::to_string(h));
    ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
    err[k] = pendulum_period(r) / T - 1.0;
    // Every row is the end of a step; the constraints are solved there (Arnold and
    // Bruls), so the hinge stays at the pivot to Newton's tolerance (1e-11 m).
    double drift = 0.0;
    for (double d : r.probes.at("drift")) drift = std::max(drift, d);
    EXPECT_LT(drift, 1e-12) << f << " h " << h;
  }
  // Measured 7.2e-7 at h = 1e-3 (about 2400 steps a period); the limit for the
  // pendulum is 1e-5. A row every step (the config's 1 ms would cap the coarse step);
  // the turning points are interpolated linearly between rows, where omega is nearly
  // linear in t (~1e-8 of the period at 2 ms), well below the ~3e-6 of the coarse run.
  EXPECT_LT(std::abs(err[1]), 1e-5) << f;
  EXPECT_NEAR(err[0] / err[1], 4.0, 0.4) << f << ": " << err[0] << " / " << err[1];
}

INSTANTIATE_TEST_SUITE_P(Formulations, GeneralizedAlphaPendulum,
                         ::testing::Values("ggl", "index3"));

TEST(GeneralizedAlphaRuns, StepsLandOnEveryOutputTime) {
  // A step of 0.7 ms against rows every 10 ms: each interval is split into 15 equal
  // steps, so there is no sliver step and every row is a step's end at its exact time.
  AlphaRun r =
      run("mechanisms/spring_mass_damper.json", "landing", "--set /analysis/step=7e-4");
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  const auto& t = r.probes.at("t");
  ASSERT_EQ(t.size(), 301u);
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(t[i], 0.01 * static_cast<double>(i), 1e-12) << i;
  EXPECT_EQ(r.summary["statistics"]["steps"], 300 * 15);
}

TEST(GeneralizedAlphaRuns, NewtonStepControlHalvesTheFailuresOfATooLargeStep) {
  // The flapping plate (16x6, one cycle) at 50 steps a cycle, a step Newton often
  // cannot take from the predictor: fixed, 33 of its 161 steps failed and were halved
  // (measured); with step_control "newton" the step shrinks where Newton labours
  // (16 of 194 measured). Both balance the clamp work (no dissipation in the model) to
  // well within the 5 Hz test's 0.02.
  const std::string common =
      "--set /constants/cycles=1 --set /output/vtu=false --set '/analysis/step=1/(50*f)' "
      "--set '/output/interval=1/(50*f)' --set /analysis/step_control=";
  AlphaRun fixed = run("flap_plate/case4_5hz_16x6.json", "plate_fixed", common + "fixed");
  AlphaRun newton =
      run("flap_plate/case4_5hz_16x6.json", "plate_newton", common + "newton");
  ASSERT_EQ(fixed.result.exit_code, 0) << fixed.result.err;
  ASSERT_EQ(newton.result.exit_code, 0) << newton.result.err;
  const auto failures = [](const AlphaRun& r) {
    return r.summary["statistics"]["convergence_failures"].get<double>() /
           r.summary["statistics"]["steps"].get<double>();
  };
  EXPECT_LT(failures(newton), 0.5 * failures(fixed))
      << "failed steps: " << failures(newton) << " against " << failures(fixed);
  for (const AlphaRun* r : {&fixed, &newton}) {
    const auto& W = r->probes.at("clamp_work");
    const auto& K = r->probes.at("kinetic");
    const auto& U = r->probes.at("strain");
    double largest = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < W.size(); ++i) {
      largest = std::max(largest, std::abs(W[i]));
      worst = std::max(worst, std::abs(W[i] - (K[i] - K[0] + U[i] - U[0])));
    }
    EXPECT_LT(worst, 0.01 * largest);  // measured 0.0034 and 0.0043
  }
}

TEST(GeneralizedAlphaRuns, WithoutAStepTheConfigIsRefused) {
  const auto out = scratch_dir("alpha") / "no_step";
  const RunResult r = run_alula("run " + config_path("mechanisms/pendulum.json") +
                                " -o " + out.string() + kAlpha);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("/analysis/step"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("generalized_alpha"), std::string::npos) << r.err;
}

}  // namespace
