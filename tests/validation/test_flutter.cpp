// The typical section's flutter (docs/coupling.md): the reference (Theodorsen's flutter
// determinant, tests/support/typical_section.hpp) checked against two independent
// limits, and configs/uvlm/flutter_mu20.json through `alula run` with the strong
// coupling at two speeds bracketing Theodorsen's flutter speed: the speed where the
// pitch response's growth rate changes sign, within 5% of Theodorsen's (CI variant:
// 4 cycles per speed; test_flutter_full.cpp has the long runs and the loose scheme).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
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

}  // namespace
