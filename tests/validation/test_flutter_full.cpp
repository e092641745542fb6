// The long typical-section flutter runs (label full; docs/coupling.md): the strong
// scheme at mu = 20 over 6 cycles of the flutter period per speed (the CI variant in
// test_flutter.cpp uses 4), and at the low mass ratio mu = 5 bracketing its flutter
// speed on a finer lattice (16 chordwise panels, U dt / c = 1/16). About 4 min per
// mu = 20 run and 16 min per mu = 5 run on one core.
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
                double omega_alpha, const std::string& extra = "") {
  auto run = [&](double ratio) {
    return alula::test::run_flutter(
        config, "full_" + std::to_string(ratio),
        "--set /constants/cycles=" + std::to_string(cycles) +
            " --set /constants/U_ratio=" + std::to_string(ratio) + extra,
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

// mu = 5 (k_F = 0.516), 4 cycles at 0.97 and 1.05 on 16 chordwise panels with
// U dt / c = 1/16 (256 wake rows: the same 16 chords of wake): within 5% of
// Theodorsen. Measured: sigma -0.172 and +0.091 1/s, U_F +2.2%, omega_F -1.0% (fitted
// after 1.5 s; after 1 s +3.7%, after 2 s +4.9%: four to six extrema per fit). On the
// configs' 4 panels at U dt / c = 1/4 it is +6.4% (+11% fitted after 2 s): at k = 0.5
// the ring's quarter panel past the edge is then a full step behind it and the 2-D
// lattice +14% off Theodorsen's lift (docs/validation/uvlm.md), the discretisation
// error, not the coupling's.
TEST(FlutterFull, StrongSchemeMu5) {
  TypicalSection p;
  p.mu = 5.0;
  const auto ref = alula::test::theodorsen_flutter(p);
  const Bracket b = bracket("uvlm/flutter_mu5.json", 0.97, 1.05, 4, 9.0,
                            " --set /aerodynamics/0/surfaces/0/nc=16"
                            " --set /constants/steps_per_chord=16"
                            " --set /aerodynamics/0/wake_rows=256");
  std::printf("mu 5: U_F / U_T = %.4f, omega_F / omega_alpha = %.4f (Theodorsen %.4f)\n",
              b.U_F, b.omega_F, ref.frequency);
  EXPECT_NEAR(b.U_F, 1.0, 0.05);
  EXPECT_NEAR(b.omega_F / ref.frequency, 1.0, 0.05);
}

}  // namespace
