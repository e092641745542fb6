// The long configs/uvlm runs, label "full": the sudden starts at their own step (Katz &
// Plotkin: U dt / c = 1/16, 160 wake rows, free wake; about 50 s each on one core) and
// the harmonic plunges against Theodorsen and Garrick (about 2, 4 and 16 min).
#include <gtest/gtest.h>

#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "run_alula.hpp"
#include "unsteady_aero.hpp"
#include "uvlm_cases.hpp"

TEST(UvlmSuddenStartFull, RisesMonotonicallyToTheSteadyValue) {
  alula::test::uvlm::check_sudden_starts("");
}

namespace {

// The last full cycle of C_L and h/b fitted to harmonics of omega; C_L / (h/b) against
// Theodorsen's pi k^2 - 2 pi i k C(k) (unsteady_aero.hpp), the cycle mean of C_T against
// Garrick.
struct PlungeResult {
  double amplitude_error, phase_error_deg, thrust_ratio;
};

PlungeResult plunge(const std::string& name, double k) {
  const alula::test::uvlm::Case c = alula::test::uvlm::run_case(name);
  EXPECT_FALSE(c.p.empty());
  if (c.p.empty()) return {1.0, 180.0, 0.0};
  const double U = 10.0, chord = 1.0, w = 2.0 * k * U / chord;
  const double period = 2.0 * std::numbers::pi / w;
  const auto& t = c.p.at("t");
  std::vector<double> tt, cl, hb, ct;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t.back() - period - 1e-9) continue;
    tt.push_back(t[i]);
    cl.push_back(c.p.at("CL")[i]);
    hb.push_back(c.p.at("h_over_b")[i]);
    ct.push_back(c.p.at("CT")[i]);
  }
  const auto L = alula::test::fit_harmonic(tt, cl, w);
  const auto H = alula::test::fit_harmonic(tt, hb, w);
  const std::complex<double> ratio = L.amplitude / H.amplitude;
  const std::complex<double> theory = alula::test::plunge_lift_per_amplitude(k);
  double mean_ct = 0.0;  // over one period: the first and last rows are the same phase
  for (std::size_t i = 0; i + 1 < ct.size(); ++i) mean_ct += ct[i];
  mean_ct /= static_cast<double>(ct.size() - 1);
  const double garrick = alula::test::garrick_plunge_thrust(k, std::abs(H.amplitude));
  const PlungeResult r{std::abs(ratio) / std::abs(theory) - 1.0,
                       std::arg(ratio / theory) * 180.0 / std::numbers::pi,
                       mean_ct / garrick};
  std::printf(
      "%s: |C_L/(h/b)| %.4f vs Theodorsen %.4f (%+.2f%%), phase %+.2f deg; "
      "C_T %.3e vs Garrick %.3e (%+.1f%%)\n",
      name.c_str(), std::abs(ratio), std::abs(theory), 100 * r.amplitude_error,
      r.phase_error_deg, mean_ct, garrick, 100 * (r.thrust_ratio - 1.0));
  return r;
}

}  // namespace

// Harmonic plunge of a wing of A = 100 with a flat prescribed wake, 4 x 12 panels per
// semispan, U dt / c = 1/4 (omega dt = 0.05 and 0.1): lift within 3% and 6 deg of
// Theodorsen, mean thrust within 10% of Garrick (the limits).
TEST(UvlmPlungeFull, TheodorsenAndGarrickAtReducedFrequencies01And02) {
  for (auto [name, k] : {std::pair{"plunge_k01", 0.1}, std::pair{"plunge_k02", 0.2}}) {
    const PlungeResult r = plunge(name, k);
    EXPECT_LT(std::abs(r.amplitude_error), 0.03) << name;
    EXPECT_LT(std::abs(r.phase_error_deg), 6.0) << name;
    EXPECT_NEAR(r.thrust_ratio, 1.0, 0.10) << name;
  }
}

// k = 0.5 (omega dt = 1/16): 16 panels per chord, so that the ring's quarter panel past
// the edge is 0.25 U dt and the newest row ends its step 0.3 U dt behind the edge. The
// issue's limits at this frequency: 10% and 5 deg; Garrick within 10%. About 16 min.
TEST(UvlmPlungeFull, TheodorsenAndGarrickAtReducedFrequency05) {
  const PlungeResult r = plunge("plunge_k05", 0.5);
  EXPECT_LT(std::abs(r.amplitude_error), 0.10);
  EXPECT_LT(std::abs(r.phase_error_deg), 5.0);
  EXPECT_NEAR(r.thrust_ratio, 1.0, 0.10);
}
