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
//   physics         zero lift at zero incidence, half wing with its symmetry plane =
//                   full wing, coefficients independent of rho and U, loads unchanged
//                   under a rigid motion of the whole problem
//   Galilean pair   a wing flying through still air against the same wing held in a
//                   stream, and the coupling's power against the model's own
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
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

// ------------------------------------------------------------- physics checks
// configs/uvlm/galilean_still.json (free wake, 24 aerodynamic steps) varied through
// --set as a user would: every row of the variant against the same row of the base.

namespace {

using Mat = std::array<std::array<double, 3>, 3>;

Mat rotation(const std::array<double, 3>& v) {  // Rodrigues
  const double t = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double k[3] = {v[0] / t, v[1] / t, v[2] / t};
  const double K[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
  Mat R{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double kk = 0.0;
      for (int m = 0; m < 3; ++m) kk += K[i][m] * K[m][j];
      R[i][j] = (i == j ? 1.0 : 0.0) + std::sin(t) * K[i][j] + (1.0 - std::cos(t)) * kk;
    }
  return R;
}
Mat product(const Mat& A, const Mat& B) {
  Mat C{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int m = 0; m < 3; ++m) C[i][j] += A[i][m] * B[m][j];
  return C;
}
std::array<double, 3> log_of(const Mat& R) {  // angle below pi
  const double t =
      std::acos(std::clamp((R[0][0] + R[1][1] + R[2][2] - 1.0) / 2.0, -1.0, 1.0));
  const double s = t / (2.0 * std::sin(t));
  return {s * (R[2][1] - R[1][2]), s * (R[0][2] - R[2][0]), s * (R[1][0] - R[0][1])};
}
std::string vec(const std::array<double, 3>& v) {
  char b[160];
  std::snprintf(b, sizeof b, "[%.17g,%.17g,%.17g]", v[0], v[1], v[2]);
  return b;
}
std::array<double, 3> column(const Mat& R, int c) {
  return {R[0][c], R[1][c], R[2][c]};
}

// The full wing instead of the half wing with its symmetry plane y = 0 (twice the
// spanwise panels over twice the span: the same lattice and its mirror image).
const char* kFullWing =
    "--set /aerodynamics/0/symmetry=none --set /aerodynamics/0/surfaces/0/centered=true "
    "--set /aerodynamics/0/surfaces/0/span=4 --set /aerodynamics/0/surfaces/0/ns=12 "
    "--set /aerodynamics/0/reference_area=4";

void expect_same_rows(const Case& a, const Case& b, const char* col, double tol,
                      const char* what) {
  const auto &x = a.p.at(col), &y = b.p.at(col);
  ASSERT_EQ(x.size(), y.size()) << what;
  double scale = 0.0;
  for (double v : x) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(x[i], y[i], tol * scale) << what << ", " << col << " at row " << i;
}

}  // namespace

// A flat wing at zero incidence in a stream along its plane: no circulation anywhere,
// so C_L is exactly zero at every row (round-off only).
TEST(UvlmPhysics, ZeroLiftAtZeroIncidence) {
  const Case c =
      run_case("galilean_still", "--set /aerodynamics/0/surfaces/0/rotation=[0,0,0]");
  ASSERT_FALSE(c.p.empty());
  for (double cl : c.p.at("CL")) EXPECT_LT(std::abs(cl), 1e-12);
}

// The half wing with the symmetry plane and the full wing: the same loads (the mirror
// images are the other half's rings), to 1e-9 of the largest C_L.
TEST(UvlmPhysics, HalfWingWithSymmetryPlaneEqualsFullWing) {
  const Case half = run_case("galilean_still");
  const Case full = run_case("galilean_still", kFullWing);
  ASSERT_FALSE(half.p.empty());
  ASSERT_FALSE(full.p.empty());
  expect_same_rows(half, full, "CL", 1e-9, "full against half wing");
  expect_same_rows(half, full, "CT", 1e-9, "full against half wing");
}

// Density x 2 and speed x 2 (and so dt / 2, the same wake in chords): the coefficients do
// not change, to 1e-9 of the largest (the loads scale with rho U^2 = x 8).
TEST(UvlmPhysics, CoefficientsUnchangedWhenRhoAndUChange) {
  const Case base = run_case("galilean_still");
  const Case scaled = run_case(
      "galilean_still", "--set /aerodynamics/0/density=2.45 --set /constants/U=20");
  ASSERT_FALSE(base.p.empty());
  ASSERT_FALSE(scaled.p.empty());
  expect_same_rows(base, scaled, "CL", 1e-9, "rho x 2, U x 2");
  expect_same_rows(base, scaled, "CT", 1e-9, "rho x 2, U x 2");
}

// The whole problem (full wing, its node, the free stream, the lift and drag axes)
// rotated by Q (a skew rotation of 0.91 rad) and moved by (3, -2, 5) m: the same C_L and
// C_T at every row, to 1e-9 of the largest (free wake: the induced velocities rotate
// too).
TEST(UvlmPhysics, LoadsUnchangedUnderARigidMotionOfTheWholeProblem) {
  const Mat Q = rotation({0.3, -0.5, 0.7});
  const double alpha = 5.0 * std::numbers::pi / 180.0;
  const Mat wing = product(Q, rotation({0.0, alpha, 0.0}));
  const std::array<double, 3> c = {3.0, -2.0, 5.0};
  const auto qx = column(Q, 0), qz = column(Q, 2);
  const std::string moved =
      std::string(kFullWing) +
      " --set /aerodynamics/0/surfaces/0/rotation=" + vec(log_of(wing)) +
      " --set /aerodynamics/0/surfaces/0/origin=" + vec(c) +
      " --set /nodes/0/position=" + vec(c) + " --set '/aerodynamics/0/free_stream=" +
      vec({10.0 * qx[0], 10.0 * qx[1], 10.0 * qx[2]}) +
      "' --set /aerodynamics/0/lift_axis=" + vec(qz) +
      " --set /aerodynamics/0/drag_axis=" + vec(qx);
  const Case base = run_case("galilean_still", kFullWing);
  const Case turned = run_case("galilean_still", moved);
  ASSERT_FALSE(base.p.empty());
  ASSERT_FALSE(turned.p.empty());
  expect_same_rows(base, turned, "CL", 1e-9, "rigid motion");
  expect_same_rows(base, turned, "CT", 1e-9, "rigid motion");
}
