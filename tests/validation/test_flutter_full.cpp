// The long typical-section flutter runs (label full; docs/coupling.md): the strong
// scheme at mu = 20 over 6 cycles of the flutter period per speed (the CI variant in
// test_flutter.cpp uses 4), and at the low mass ratio mu = 5 bracketing its flutter
// speed. About 4 min per mu = 20 run and 1.5 min per mu = 5 run on one core.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "flutter_runs.hpp"
#include "typical_section.hpp"

namespace {

using alula::test::TypicalSection;

struct Bracket {
  double U_F = 0.0, omega_F = 0.0;
};

Bracket bracket(const std::string& config, double r0, double r1, int cycles,
                double omega_alpha) {
  auto run = [&](double ratio) {
    return alula::test::run_flutter(
        config, "full_" + std::to_string(ratio),
        "--set /constants/cycles=" + std::to_string(cycles) +
            " --set /constants/U_ratio=" + std::to_string(ratio),
        1.5);
  };
  const auto lo = run(r0), hi = run(r1);
  EXPECT_TRUE(lo.ok) << lo.why;
  EXPECT_TRUE(hi.ok) << hi.why;
  std::printf("%s U/U_T %.2f: sigma %.4f 1/s, omega %.4f rad/s (%d extrema, %.0f s)\n",
              config.c_str(), r0, lo.decay.sigma, lo.decay.omega, lo.decay.extrema,
              lo.wall_s);
  std::printf("%s U/U_T %.2f: sigma %.4f 1/s, omega %.4f rad/s (%d extrema, %.0f s)\n",
              config.c_str(), r1, hi.decay.sigma, hi.decay.omega, hi.decay.extrema,
              hi.wall_s);
  EXPECT_LT(lo.decay.sigma, 0.0);
  EXPECT_GT(hi.decay.sigma, 0.0);
  Bracket b;
  b.U_F = alula::test::zero_crossing(r0, lo.decay.sigma, r1, hi.decay.sigma);
  b.omega_F = alula::test::zero_crossing(lo.decay.omega, lo.decay.sigma, hi.decay.omega,
                                         hi.decay.sigma) /
              omega_alpha;
  return b;
}

// mu = 20, 6 cycles, 0.97 and 1.05: within 5% of Theodorsen (measured: sigma -0.367
// and +0.149 1/s, U_F +2.7%, omega_F -1.0%; the same reasons as the CI variant).
TEST(FlutterFull, StrongSchemeMu20SixCycles) {
  TypicalSection p;
  const auto ref = alula::test::theodorsen_flutter(p);
  const Bracket b = bracket("uvlm/flutter_mu20.json", 0.97, 1.05, 6, 9.0);
  std::printf("mu 20: U_F / U_T = %.4f, omega_F / omega_alpha = %.4f (Theodorsen %.4f)\n",
              b.U_F, b.omega_F, ref.frequency);
  EXPECT_NEAR(b.U_F, 1.0, 0.05);
  EXPECT_NEAR(b.omega_F / ref.frequency, 1.0, 0.05);
}

// mu = 5 (k_F = 0.516), 4 cycles at 1.05 and 1.15: the lattice's flutter speed is
// 6-11% above Theodorsen's (the fit window moves it: 1.064 after 1.5 s, 1.110 after
// 2 s). At k = 0.5 four chordwise panels with U dt / c = 1/4 put the ring's quarter
// panel past the edge a full step behind it, and the 2-D lattice is then +14% off
// Theodorsen's lift (docs/validation/uvlm.md): this is the known discretisation error,
// not the coupling (the loose and strong schemes share the lattice). Asserted within
// 15% until a finer lattice is run (docs/coupling.md, "What is left").
TEST(FlutterFull, StrongSchemeMu5) {
  TypicalSection p;
  p.mu = 5.0;
  const auto ref = alula::test::theodorsen_flutter(p);
  const Bracket b = bracket("uvlm/flutter_mu5.json", 1.05, 1.15, 4, 9.0);
  std::printf("mu 5: U_F / U_T = %.4f, omega_F / omega_alpha = %.4f (Theodorsen %.4f)\n",
              b.U_F, b.omega_F, ref.frequency);
  EXPECT_NEAR(b.U_F, 1.0, 0.15);
  EXPECT_NEAR(b.omega_F / ref.frequency, 1.0, 0.15);
}

}  // namespace
