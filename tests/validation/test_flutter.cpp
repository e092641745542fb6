// The typical section's flutter (docs/coupling.md): the reference (Theodorsen's flutter
// determinant, tests/support/typical_section.hpp) checked against two independent
// limits, and configs/uvlm/flutter_mu20.json through `alula run` with the strong
// coupling at two speeds bracketing Theodorsen's flutter speed: the speed where the
// pitch response's growth rate changes sign, within 5% of Theodorsen's (CI variant:
// 4 cycles per speed; test_flutter_full.cpp has the long runs and the loose scheme).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>

#include "flutter_runs.hpp"
#include "typical_section.hpp"

namespace {

using alula::test::TypicalSection;

// The quasi-steady (C = 1) typical section as a time-domain ODE, M q'' + D q' + K q = 0
// with q = (h / b, alpha), in units m = b = omega_alpha = 1 (so pi rho b^2 = 1 / mu and
// U is U / (b omega_alpha)), written from the time-domain forms of L and M in
// typical_section.hpp independently of its frequency-domain coefficients. Its
// characteristic quartic det(M s^2 + D s + K) = c4 s^4 + ... + c0 and the Hurwitz
// determinant c3 c2 c1 - c1^2 c4 - c3^2 c0 (zero where a pair of roots crosses the
// imaginary axis, at s = +-i sqrt(c1 / c3)).
struct Quartic {
  double c[5];  // c[j]: coefficient of s^j
};
Quartic quasi_steady_quartic(const TypicalSection& p, double U) {
  const double e = 1.0 / p.mu, a = p.a, xa = p.x_alpha;
  // Row 1: (1 + e) h'' + (xa - e a) alpha'' + 2 e U h' + (e U + 2 e U (1/2 - a)) alpha'
  //        + sigma^2 h + 2 e U^2 alpha = 0  (the plunge equation with +L moved left).
  // Row 2: (xa - e a) h'' + (r2 + e (1/8 + a^2)) alpha'' - 2 e U (a + 1/2) h'
  //        + (e U (1/2 - a) - 2 e U (a + 1/2)(1/2 - a)) alpha'
  //        + (r2 - 2 e U^2 (a + 1/2)) alpha = 0  (the pitch equation with -M moved left).
  const double P11[3] = {p.sigma * p.sigma, 2.0 * e * U, 1.0 + e};
  const double P12[3] = {2.0 * e * U * U, e * U + 2.0 * e * U * (0.5 - a), xa - e * a};
  const double P21[3] = {0.0, -2.0 * e * U * (a + 0.5), xa - e * a};
  const double P22[3] = {p.r2 - 2.0 * e * U * U * (a + 0.5),
                         e * U * (0.5 - a) - 2.0 * e * U * (a + 0.5) * (0.5 - a),
                         p.r2 + e * (0.125 + a * a)};
  Quartic q{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) q.c[i + j] += P11[i] * P22[j] - P12[i] * P21[j];
  return q;
}
double hurwitz3(const Quartic& q) {
  return q.c[3] * q.c[2] * q.c[1] - q.c[1] * q.c[1] * q.c[4] - q.c[3] * q.c[3] * q.c[0];
}

// With C = 1 the flutter determinant describes the quasi-steady ODE exactly at g = 0
// (harmonic motion), so the V-g solver's first crossing must be where the ODE's
// Hurwitz determinant first changes sign, at the frequency sqrt(c1 / c3): two routes
// through the algebra that share no coefficient.
TEST(FlutterReference, QuasiSteadyDeterminantMatchesTheTimeDomainOde) {
  for (double mu : {50.0, 20.0, 5.0}) {
    SCOPED_TRACE("mu = " + std::to_string(mu));
    TypicalSection p;
    p.mu = mu;
    const auto f = alula::test::quasi_steady_flutter(p);
    ASSERT_TRUE(f.found);
    // First sign change of the Hurwitz determinant from U = 0 (stable there).
    double lo = 1e-3, hi = lo;
    ASSERT_GT(hurwitz3(quasi_steady_quartic(p, lo)), 0.0);
    while (hurwitz3(quasi_steady_quartic(p, hi)) > 0.0) hi += 1e-3;
    lo = hi - 1e-3;
    for (int it = 0; it < 60; ++it) {
      const double m = 0.5 * (lo + hi);
      (hurwitz3(quasi_steady_quartic(p, m)) > 0.0 ? lo : hi) = m;
    }
    const Quartic q = quasi_steady_quartic(p, lo);
    // Both are converged to ~1e-12 in k or U (bisection); the V-g sweep's first
    // crossing is refined on the tracked branch. 1e-8 relative is far below any error
    // of a wrong coefficient (a term of 1/mu = 0.02 moves U_F by percents).
    EXPECT_NEAR(f.speed, lo, 1e-8 * lo);
    EXPECT_NEAR(f.frequency, std::sqrt(q.c[1] / q.c[3]), 1e-8);
    EXPECT_GT(q.c[0], 0.0);  // a flutter (oscillatory) crossing, not divergence
  }
}

// As k -> 0 the aerodynamic stiffness dominates: one root's speed tends to the static
// divergence speed sqrt(mu r2 / (1 + 2 a)), with C -> 1.
TEST(FlutterReference, ZeroFrequencyLimitIsTheDivergenceSpeed) {
  TypicalSection p;
  const double k = 1e-5;
  const auto [z1, z2] = alula::test::flutter_roots(p, k, 1.0);
  const double U1 = 1.0 / (k * std::sqrt(z1.real())),
               U2 = 1.0 / (k * std::sqrt(z2.real()));
  const double UD = alula::test::divergence_speed(p);
  // The next term is O(k^2) relative: 1e-6 is loose for k = 1e-5 yet catches any
  // error in the stiffness terms (a factor (a + 1/2) wrong is 50%).
  EXPECT_NEAR(std::abs(U1 - UD) < std::abs(U2 - UD) ? U1 : U2, UD, 1e-6 * UD);
  EXPECT_NEAR(UD, std::sqrt(20.0 * 0.25 / 0.6), 1e-12);
}

// The values the validation runs compare with (docs/coupling.md lists them): recorded
// here so that a change of the reference shows. Bisection to 1e-12 in k; 1e-5.
TEST(FlutterReference, TheodorsenFlutterSpeedsOfTheCase) {
  struct Row {
    double mu, speed, k, frequency;
  };
  for (const Row& r :
       {Row{20.0, 2.21616, 0.29511, 0.65401}, Row{5.0, 1.33048, 0.51572, 0.68616}}) {
    SCOPED_TRACE("mu = " + std::to_string(r.mu));
    TypicalSection p;
    p.mu = r.mu;
    const auto f = alula::test::theodorsen_flutter(p);
    ASSERT_TRUE(f.found);
    EXPECT_NEAR(f.speed, r.speed, 1e-5);
    EXPECT_NEAR(f.k, r.k, 1e-5);
    EXPECT_NEAR(f.frequency, r.frequency, 1e-5);
  }
}

// configs/uvlm/flutter_mu20.json, strong scheme, 4 cycles of the flutter period at
// U / U_F,Theodorsen = 0.97 and 1.05: the pitch decays at the first and grows at the
// second, and the speed of the sign change (linear interpolation of the growth rate) is
// within 5% of Theodorsen's (the limit; measured +2.7%: the lattice's 3-D lift
// slope at A = 100 is ~2% below 2 pi, which acts as a larger mass ratio, and 4 chordwise
// panels with U dt / c = 1/4 shift C(k) by ~1%, docs/validation/uvlm.md). The flutter
// frequency likewise within 5% (measured -0.9%). The growth rates at rtol 1e-6 are
// converged to 0.3% (rtol 1e-7 gives the same 0.153 1/s at 1.05; rtol 1e-4 +10%, which
// is why the CI variant keeps the default tolerances). About 1.5 min per run on one
// core. Planted: the aerodynamic point velocities halved in aero_coupling (half the
// circulatory damping): U_F 0.993 (inside 5%: a speed alone does not catch it), the
// flutter frequency 0.873 of Theodorsen's (caught).
TEST(Flutter, StrongSchemeFluttersAtTheodorsenSpeedMu20) {
  TypicalSection p;
  const auto ref = alula::test::theodorsen_flutter(p);
  const double omega_alpha = 9.0;  // the config's constant
  const double r0 = 0.97, r1 = 1.05;
  auto run = [&](double ratio) {
    return alula::test::run_flutter(
        "uvlm/flutter_mu20.json", "mu20_" + std::to_string(ratio),
        "--set /constants/cycles=4 --set /constants/U_ratio=" + std::to_string(ratio),
        1.5);
  };
  const auto lo = run(r0), hi = run(r1);
  ASSERT_TRUE(lo.ok) << lo.why;
  ASSERT_TRUE(hi.ok) << hi.why;
  std::printf(
      "U/U_T %.2f: sigma %.4f 1/s, omega %.4f rad/s (%d extrema, %ld steps, %.0f s)\n",
      r0, lo.decay.sigma, lo.decay.omega, lo.decay.extrema, lo.steps, lo.wall_s);
  std::printf(
      "U/U_T %.2f: sigma %.4f 1/s, omega %.4f rad/s (%d extrema, %ld steps, %.0f s)\n",
      r1, hi.decay.sigma, hi.decay.omega, hi.decay.extrema, hi.steps, hi.wall_s);
  EXPECT_LT(lo.decay.sigma, 0.0);
  EXPECT_GT(hi.decay.sigma, 0.0);
  const double UF = alula::test::zero_crossing(r0, lo.decay.sigma, r1, hi.decay.sigma);
  const double wF = alula::test::zero_crossing(lo.decay.omega, lo.decay.sigma,
                                               hi.decay.omega, hi.decay.sigma) /
                    omega_alpha;
  std::printf(
      "U_F / U_F,Theodorsen = %.4f, omega_F / omega_alpha = %.4f (Theodorsen "
      "%.4f)\n",
      UF, wF, ref.frequency);
  EXPECT_NEAR(UF, 1.0, 0.05);
  EXPECT_NEAR(wF / ref.frequency, 1.0, 0.05);
}

// The loose scheme (the same configs with /contributions/0/scheme=loose; each run takes
// seconds, no loads per Newton iteration). Its failure is the explicit added-mass
// instability: a saw-tooth in the loads of period two aerodynamic steps, whose growth per
// step does not depend on the speed (1.095 at 0.9 U_F, 1.100 at 0.8 U_D for mu = 2.25),
// so it is measured below both the flutter and the divergence speed, U = 0.8 U_D
// (U_D = sqrt(mu r2 / (1 + 2 a)) b omega_alpha; below mu ~ 4 the section diverges before
// it flutters). Measured growth per step, U dt / c = 1/4: mu = 2: 1.276, 2.25: 1.100,
// 2.5: 0.966, 3: 0.882 (the last third of 3 cycles): the loose scheme fails between
// mu = 2.25 and 2.5. Limits: > 1.05 and < 1 (the measured values are 0.05 and 0.034
// beyond them; a larger lag or a missing added-mass term moves them by more). At mu = 20
// and U = 0.97 U_F it is stable (its lag damps: sigma -0.84 1/s against the strong
// scheme's -0.37, and the frequency is 15% low: docs/coupling.md).
TEST(Flutter, LooseSchemeFailsBetweenMassRatios2p25And2p5WhereStrongHolds) {
  auto loose = [](const std::string& name, double mu, double U) {
    TypicalSection p;
    p.mu = mu;
    const double UD = alula::test::divergence_speed(p);
    return alula::test::run_flutter(
        "uvlm/flutter_mu5.json", name,
        "--set /contributions/0/scheme=loose --set /constants/cycles=3 "
        "--set /analysis/max_steps=200000 --set /constants/U_F_theodorsen=1 "
        "--set /constants/mu=" +
            std::to_string(mu) + " --set /constants/U_ratio=" + std::to_string(U * UD),
        1.5);
  };
  const auto fails = loose("loose_225", 2.25, 0.8), holds = loose("loose_25", 2.5, 0.8);
  ASSERT_TRUE(fails.ran) << fails.why;
  ASSERT_TRUE(holds.ran) << holds.why;
  std::printf(
      "loose, 0.8 U_D: mu 2.25 growth per step %.4f (max pitch %.3g rad), mu 2.5 "
      "%.4f (max pitch %.3g rad)\n",
      fails.cl_alternating_growth, fails.max_pitch, holds.cl_alternating_growth,
      holds.max_pitch);
  EXPECT_GT(fails.cl_alternating_growth, 1.05);
  EXPECT_LT(holds.cl_alternating_growth, 1.0);
  // The strong scheme at the failing mass ratio and speed: the response decays (measured
  // sigma -0.81 1/s, saw-tooth factor 0.941; 16 s).
  {
    TypicalSection p;
    p.mu = 2.25;
    const double UD = alula::test::divergence_speed(p);
    const auto strong = alula::test::run_flutter(
        "uvlm/flutter_mu5.json", "strong_225",
        "--set /constants/cycles=3 --set /constants/U_F_theodorsen=1 "
        "--set /constants/mu=2.25 --set /constants/U_ratio=" +
            std::to_string(0.8 * UD),
        1.5);
    ASSERT_TRUE(strong.ok) << strong.why;
    std::printf("strong, mu 2.25, 0.8 U_D: sigma %.4f 1/s, growth per step %.4f\n",
                strong.decay.sigma, strong.cl_alternating_growth);
    EXPECT_LT(strong.decay.sigma, 0.0);
    EXPECT_LT(strong.cl_alternating_growth, 1.0);
  }
  // mu = 20 at 0.97 U_F: stable, decaying.
  const auto high = alula::test::run_flutter(
      "uvlm/flutter_mu20.json", "loose_20",
      "--set /contributions/0/scheme=loose --set /constants/cycles=4 "
      "--set /constants/U_ratio=0.97",
      1.5);
  ASSERT_TRUE(high.ok) << high.why;
  std::printf(
      "loose, mu 20, 0.97 U_F: sigma %.4f 1/s, omega %.4f rad/s, growth per step "
      "%.4f\n",
      high.decay.sigma, high.decay.omega, high.cl_alternating_growth);
  EXPECT_LT(high.decay.sigma, 0.0);
  EXPECT_LT(high.cl_alternating_growth, 1.0);
}

}  // namespace
