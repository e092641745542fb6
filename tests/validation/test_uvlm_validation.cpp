// The unsteady vortex lattice (plugins/uvlm) on rigid, prescribed motion, against
// classical aerodynamics: configs/uvlm run through `alula run` as a user runs them,
// carried by a driven node through aero_coupling and rigid_attachment.
//
//   steady wings    lift slope below the elliptic lifting-line value 2 pi A / (A + 2),
//                   near Helmbold's rectangular-wing formula, rising with A
//   sudden start    C_L(t) rising monotonically to within 3% of the steady value of the
//                   same lattice by U t / c = 10 (Katz & Plotkin 13.12); here at
//                   U dt / c = 1/8, the configs' own 1/16 in test_uvlm_full.cpp
//                   at A = 100 against Wagner's function (R. T. Jones) within 5%
//   Galilean pair   a wing flying through still air against the same wing held in a
//                   stream, and the coupling's power against the model's own
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "run_alula.hpp"
#include "unsteady_aero.hpp"
#include "uvlm_cases.hpp"

using namespace alula::test::uvlm;

TEST(UvlmSteady, LiftSlopeBelowLiftingLineNearHelmboldAndRisingWithAspectRatio) {
  double previous = 0.0;
  for (int A : {4, 8, 12, 20}) {
    const Case c = run_case("steady_ar" + std::to_string(A));
    ASSERT_FALSE(c.p.empty());
    const double a = steady_slope(c);
    std::printf("A = %2d: lift slope %.4f /rad, lifting line %.4f, Helmbold %.4f\n", A, a,
                lifting_line(A), helmbold(A));
    EXPECT_LT(a, lifting_line(A)) << "A = " << A;
    // 4 x 13 panels per semispan, a coarse lattice: 3.0% (A = 20) to 4.8% (A = 4) below
    // Helmbold's curve, itself a fit good to a few per cent: a 6% band.
    EXPECT_NEAR(a / helmbold(A), 1.0, 0.06) << "A = " << A;
    EXPECT_GT(a, previous) << "A = " << A;
    EXPECT_LT(a, 2.0 * std::numbers::pi);
    previous = a;
  }
}

TEST(UvlmSuddenStart, RisesMonotonicallyToTheSteadyValue) {
  // U dt / c = 1/8 (80 wake rows to U t / c = 10) instead of the configs' 1/16: the
  // end value moves by 3e-4 of C_L between the two at A = 8.
  check_sudden_starts(
      "--set /constants/steps_per_chord=8 --set /aerodynamics/0/wake_rows=80");
}

// A = 100 (nearly two-dimensional) started suddenly, flat wake, U dt / c = 1/4 with the
// newest wake row 0.3 U dt behind the trailing edge (shed_fraction 0.05): C_L over the
// steady C_L of the same lattice (steady_ar100.json) against Wagner's function (R. T.
// Jones' approximation, within about 1% of it) for U t / c >= 1: measured within 2.0%,
// the limit 5%. With the newest row a full step behind (shed_fraction 1) the
// lattice is 10-15% above Wagner there (docs/validation/uvlm.md).
TEST(UvlmSuddenStart, NearlyTwoDimensionalWingFollowsWagner) {
  const Case s = run_case("sudden_start_ar100");
  const Case st = run_case("steady_ar100");
  ASSERT_FALSE(s.p.empty());
  ASSERT_FALSE(st.p.empty());
  const double steady = st.p.at("CL").back();
  const auto& CL = s.p.at("CL");
  const auto& sc = s.p.at("s_over_c");
  double worst = 0.0;
  for (std::size_t i = 0; i < CL.size(); ++i) {
    if (sc[i] < 1.0) continue;
    const double w = alula::test::wagner(2.0 * sc[i]);  // s = U t / b = 2 U t / c
    worst = std::max(worst, std::abs(CL[i] / steady / w - 1.0));
  }
  std::printf("A = 100: largest |C_L / C_L,steady / Wagner - 1| for U t / c >= 1: %.4f\n",
              worst);
  EXPECT_LT(worst, 0.05);
}

// A wing flying at U through still air (carried by a driven node through aero_coupling)
// and the same wing at rest in a free stream U: the relative geometry of lattice and
// wake is the same at every aerodynamic step, so the loads agree to round-off (1e-9 of
// the largest C_L; probes.csv keeps 12 digits). The kernel's power probe of the
// coupling (minus its node rows times the node velocities) equals the power uvlm
// reports from its own point velocities and loads (sum f . v) at every row: two paths,
// through the mapper's H for the velocities and H^T for the loads.
TEST(UvlmCoupling, FlyingThroughStillAirEqualsHeldInAStreamAndPowersAgree) {
  const Case still = run_case("galilean_still");
  const Case fly = run_case("galilean_flying");
  ASSERT_FALSE(still.p.empty());
  ASSERT_FALSE(fly.p.empty());
  const auto &a = still.p.at("CL"), &b = fly.p.at("CL");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 25u);  // t = 0 and 24 aerodynamic steps
  double scale = 0.0;
  for (double x : a) scale = std::max(scale, std::abs(x));
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i], b[i], 1e-9 * scale) << "C_L at row " << i;
    EXPECT_NEAR(still.p.at("CT")[i], fly.p.at("CT")[i], 1e-9 * scale)
        << "C_T at row " << i;
  }
  const auto &pk = fly.p.at("coupling_power"), &pu = fly.p.at("uvlm_power");
  double pmax = 0.0;
  for (double x : pu) pmax = std::max(pmax, std::abs(x));
  ASSERT_GT(pmax, 1.0);  // the drag times U: tens of watts
  for (std::size_t i = 0; i < pk.size(); ++i)
    EXPECT_NEAR(pk[i], pu[i], 1e-9 * pmax) << "power at row " << i;
}
