// revolute_hinge: spherical hinge + axis alignment (+ driven angle), reactions, levels
// (README.md). The generic checks and their tolerances are in tests/support/constraint_checks.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "constraint_checks.hpp"

namespace {

using alula::Mat3;
using alula::Vec3;
using alula::kernel::InstanceEvalInput;
using alula::test::ModelFixture;
using alula::test::constraints::check_constraint;
using alula::test::constraints::close;
using alula::test::constraints::Probe;
using alula::test::constraints::R_of;
using alula::test::constraints::set_motion;
using alula::test::constraints::set_pose;
using alula::test::constraints::x_of;
namespace so3 = alula::so3;
constexpr double kPi = std::numbers::pi;

// Both nodes start rotated beyond pi. "free" and "driven" take the default node-2
// offset and hinge frame; "given" sets all four. The drive turns more than a
// revolution by t = 1.6: theta_d = 4 t + 0.8 sin(2 t).
const char* kConfig = R"J({
  "alula": 1,
  "nodes": [
    {"label": "a", "position": [0.4, -1.2, 2.5],
     "orientation": {"rotation_vector": [2.2, -2.6, 1.4]}},
    {"label": "b", "position": [1.3, 0.2, 1.9],
     "orientation": {"rotation_vector": [-1.9, 1.2, 2.6]}}],
  "constraints": [
    {"type": "revolute_hinge", "label": "free", "node1": "a", "node2": "b",
     "offset1": [0.3, -0.2, 0.5], "orientation1": [0.4, -0.3, 0.9]},
    {"type": "revolute_hinge", "label": "driven", "node1": "a", "node2": "b",
     "offset1": [0.3, -0.2, 0.5], "orientation1": [0.4, -0.3, 0.9],
     "angle": "4*t + 0.8*sin(2*t)"},
    {"type": "revolute_hinge", "label": "given", "node1": "a", "node2": "b",
     "offset1": [0.3, -0.2, 0.5], "orientation1": [0.4, -0.3, 0.9],
     "offset2": [-0.4, 0.1, 0.6], "orientation2": [-1.0, 2.1, 0.3]}],
  "analysis": {"type": "check"}})J";

const Vec3 kO1(0.3, -0.2, 0.5), kTheta1(0.4, -0.3, 0.9);
const Vec3 kO2(-0.4, 0.1, 0.6), kTheta2(-1.0, 2.1, 0.3);
double theta_d(double t) {
  return 4 * t + 0.8 * std::sin(2 * t);
}
double theta_d_rate(double t) {
  return 4 + 1.6 * std::cos(2 * t);
}
double theta_d_second_rate(double t) {
  return -3.2 * std::sin(2 * t);
}

struct RevoluteHingeTest : ::testing::Test {
  ModelFixture f{{"revolute_hinge"}, kConfig};
  Probe free{f, "free"}, driven{f, "driven"}, given{f, "given"};

  // Node 2's hinge data as the plugin defaults them (README): o2 = R2_0^T (x1_0 +
  // R1_0 o1 - x2_0), Q2 = R2_0^T R1_0 Q1.
  Vec3 o2_default() const {
    return so3::exp(Vec3(-1.9, 1.2, 2.6)).transpose() *
           (Vec3(0.4, -1.2, 2.5) + so3::exp(Vec3(2.2, -2.6, 1.4)) * kO1 -
            Vec3(1.3, 0.2, 1.9));
  }
  Mat3 Q2_default() const {
    return so3::exp(Vec3(-1.9, 1.2, 2.6)).transpose() * so3::exp(Vec3(2.2, -2.6, 1.4)) *
           so3::exp(kTheta1);
  }

  // A consistent pose: node 1 at (x1, R1), node 2 turned by theta about the axis.
  InstanceEvalInput hinged(const std::string& label, const Vec3& x1, const Mat3& R1,
                           double theta, const Vec3& o2, const Mat3& Q2) {
    auto in = f.input(label);
    const Mat3 R2 =
        R1 * so3::exp(kTheta1) * so3::exp(Vec3(theta * Vec3::UnitZ())) * Q2.transpose();
    set_pose(in.nodes[0], x1, R1);
    set_pose(in.nodes[1], x1 + R1 * kO1 - R2 * o2, R2);
    return in;
  }

  // A generic moving state with multipliers.
  InstanceEvalInput generic(const std::string& label) {
    auto in = f.input(label);
    set_pose(in.nodes[0], Vec3(0.5, -1.0, 2.2), so3::exp(Vec3(-2.9, 1.1, -2.0)));
    set_pose(in.nodes[1], Vec3(1.1, 0.4, 1.6), so3::exp(Vec3(1.5, 2.8, -1.3)));
    set_motion(in.nodes[0], Vec3(0.3, -0.8, 0.5), Vec3(1.2, 0.4, -0.9),
               Vec3(-0.6, 0.2, 1.0), Vec3(0.5, -1.1, 0.3));
    set_motion(in.nodes[1], Vec3(-0.2, 0.6, 0.1), Vec3(-0.7, 1.3, 0.6),
               Vec3(0.4, -0.9, 0.2), Vec3(-0.8, 0.2, 1.2));
    const double q[6] = {1.5, -2.0, 0.7, 0.9, -1.3, 2.2};
    for (std::size_t k = 0; k < in.q.size(); ++k) in.q[k] = q[k];
    return in;
  }
};

TEST_F(RevoluteHingeTest, FiveEquationsSixWhenDriven) {
  EXPECT_EQ(f.input("free").q.size(), 5u);
  EXPECT_EQ(f.input("driven").q.size(), 6u);
  EXPECT_EQ(f.input("given").q.size(), 5u);
}

TEST_F(RevoluteHingeTest, DefaultsHoldAtTheReference) {
  EXPECT_LT(free.g(f.input("free"), 0.0).norm(), 1e-14);
  EXPECT_LT(driven.g(f.input("driven"), 0.0).norm(), 1e-14);  // theta_d(0) = 0
}

TEST_F(RevoluteHingeTest, AnyHingeAngleIsConsistent) {
  const Vec3 x1(0.5, -1.0, 2.2);
  const Mat3 R1 = so3::exp(Vec3(-2.9, 1.1, -2.0));
  for (double theta : {0.0, 1.0, -2.5, 3.0, 7.5}) {
    EXPECT_LT(
        free.g(hinged("free", x1, R1, theta, o2_default(), Q2_default()), 0.0).norm(),
        1e-14)
        << theta;
    const Mat3 Q2 = so3::exp(kTheta2);
    EXPECT_LT(given.g(hinged("given", x1, R1, theta, kO2, Q2), 0.0).norm(), 1e-14)
        << theta;
  }
}

TEST_F(RevoluteHingeTest, DrivenAngleErrorIsWrappedToAHalfTurn) {
  // At t = 1.6 the drive has turned 6.4 + 0.8 sin(3.2) = 6.35 rad (past a revolution).
  const Vec3 x1(0.5, -1.0, 2.2);
  const Mat3 R1 = so3::exp(Vec3(-2.9, 1.1, -2.0));
  const double t = 1.6;
  for (double err : {0.0, 0.3, -1.2, 3.0, -3.0, 3.4}) {
    const auto in =
        hinged("driven", x1, R1, theta_d(t) + err, o2_default(), Q2_default());
    const Eigen::VectorXd g = driven.g(in, t);
    EXPECT_LT(g.head(5).norm(), 1e-14) << err;
    const double wrapped = err > kPi ? err - 2 * kPi : err;
    // The angle is recovered from unit vectors built by exp: a few ulps of 2 pi.
    EXPECT_NEAR(g[5], wrapped, 1e-14) << err;
  }
}

TEST_F(RevoluteHingeTest, LevelsFollowTheDrive) {
  const Vec3 x1(0.5, -1.0, 2.2);
  const Mat3 R1 = so3::exp(Vec3(-2.9, 1.1, -2.0));
  const double t = 1.3;
  auto in = hinged("driven", x1, R1, theta_d(t), o2_default(), Q2_default());
  // Both nodes at rest: dg/dt = -theta_d', d2g/dt2 = -theta_d'' in the angle row only.
  // (The kernel differentiates the drive numerically, to ~1e-10.)
  for (auto& nd : in.nodes)
    set_motion(nd, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  Eigen::VectorXd e1 = Eigen::VectorXd::Zero(6), e2 = Eigen::VectorXd::Zero(6);
  e1[5] = -theta_d_rate(t);
  e2[5] = -theta_d_second_rate(t);
  EXPECT_TRUE(close(driven.residual(in, t, 1).tail(6), e1, 1e-9));
  EXPECT_TRUE(close(driven.residual(in, t, 2).tail(6), e2, 1e-9));
  // Node 2 turning with the drive about the (fixed) axis a3 through the hinge point:
  // w2 = theta_d' a3, w_dot2 = theta_d'' a3, v2 = w2 x (x2 - p), a2 = w_dot2 x (x2 - p)
  // + w2 x (w2 x (x2 - p)). Every rate of g vanishes.
  const Vec3 a3 = R1 * so3::exp(kTheta1).col(2);
  const Vec3 p = x1 + R1 * kO1, arm = x_of(in.nodes[1]) - p;
  const Vec3 w = theta_d_rate(t) * a3, wd = theta_d_second_rate(t) * a3;
  set_motion(in.nodes[1], w.cross(arm), w, wd.cross(arm) + w.cross(w.cross(arm)), wd);
  EXPECT_LT(driven.residual(in, t, 1).tail(6).norm(), 1e-9);
  EXPECT_LT(driven.residual(in, t, 2).tail(6).norm(), 1e-8);
}

TEST_F(RevoluteHingeTest, MultipliersAtAConsistentState) {
  // On a consistent pose the hinge applies to node 2 (minus its rows) the force l_s at
  // p2 and the moment l4 a1 - l3 a2 - l5 a3, node 1 the opposite.
  const Vec3 x1(0.5, -1.0, 2.2);
  const Mat3 R1 = so3::exp(Vec3(-2.9, 1.1, -2.0));
  const double t = 0.9;
  auto in = hinged("driven", x1, R1, theta_d(t), o2_default(), Q2_default());
  in.q = {1.5, -2.0, 0.7, 0.9, -1.3, 2.2};
  const Vec3 l_s(1.5, -2.0, 0.7);
  const Mat3 A = R1 * so3::exp(kTheta1);
  const Vec3 M = -1.3 * A.col(0) - 0.9 * A.col(1) - 2.2 * A.col(2);  // l3, l4, l5
  const Vec3 r1 = R1 * kO1, r2 = R_of(in.nodes[1]) * o2_default();
  Eigen::VectorXd expected(12);
  expected << l_s, r1.cross(l_s) + M, -l_s, -(r2.cross(l_s) + M);
  EXPECT_TRUE(close(driven.residual(in, t).head(12), expected, 1e-14));
}

TEST_F(RevoluteHingeTest, GenericChecks) {
  check_constraint(free, generic("free"), 0.0);
  check_constraint(given, generic("given"), 0.0);
  check_constraint(driven, generic("driven"), 1.1);
}

TEST_F(RevoluteHingeTest, GenericChecksOnAConsistentMovingState) {
  auto in = hinged("driven", Vec3(0.5, -1.0, 2.2), so3::exp(Vec3(-2.9, 1.1, -2.0)),
                   theta_d(1.6) + 0.2, o2_default(), Q2_default());
  const auto g = generic("driven");
  for (int n = 0; n < 2; ++n) {
    std::copy(g.nodes[n].v, g.nodes[n].v + 3, in.nodes[n].v);
    std::copy(g.nodes[n].w, g.nodes[n].w + 3, in.nodes[n].w);
    std::copy(g.nodes[n].a, g.nodes[n].a + 3, in.nodes[n].a);
    std::copy(g.nodes[n].w_dot, g.nodes[n].w_dot + 3, in.nodes[n].w_dot);
  }
  in.q = g.q;
  check_constraint(driven, in, 1.6);
}

}  // namespace
