// clamp: g = [x - x0; log(R R0^T)], reactions G^T lambda, levels 1 and 2 (README.md).
// The generic checks and their tolerances are in tests/support/constraint_checks.hpp.
#include <gtest/gtest.h>

#include "constraint_checks.hpp"

namespace {

using alula::Vec3;
using alula::test::ModelFixture;
using alula::test::constraints::check_constraint;
using alula::test::constraints::close;
using alula::test::constraints::Probe;
using alula::test::constraints::set_motion;
using alula::test::constraints::set_pose;
namespace so3 = alula::so3;

// Node "a" has a reference rotation of 3.68 rad (beyond pi); clamp "held" keeps it at
// its reference, clamp "placed" at a given position and orientation (2.9 rad).
const char* kConfig = R"({
  "alula": 1,
  "nodes": [
    {"label": "a", "position": [0.4, -1.2, 2.5],
     "orientation": {"rotation_vector": [2.2, -2.6, 1.4]}}],
  "constraints": [
    {"type": "clamp", "label": "held", "node": "a"},
    {"type": "clamp", "label": "placed", "node": "a", "position": [1, 2, 3],
     "orientation": [-1.5, 2.0, 1.6]},
    {"type": "clamp", "label": "flap", "node": "a", "axis": [0.6, 2, -0.4],
     "pivot": [0.1, 0.2, -0.3], "angle": "0.8*sin(3*t) + 0.2*t^2"}],
  "analysis": {"type": "check"}})";

const Vec3 kTheta0(2.2, -2.6, 1.4);
const Vec3 kThetaPlaced(-1.5, 2.0, 1.6);

struct ClampTest : ::testing::Test {
  ModelFixture f{{"clamp"}, kConfig};
  Probe held{f, "held"}, placed{f, "placed"}, flap{f, "flap"};
};

TEST_F(ClampTest, DeclaresSixMultipliers) {
  const auto in = f.input("held");
  ASSERT_EQ(in.nodes.size(), 1u);
  ASSERT_EQ(in.q.size(), 6u);
}

TEST_F(ClampTest, VanishesAtTheClampedPose) {
  // Default: the reference pose; given: the "position" and exp("orientation").
  EXPECT_LT(held.g(f.input("held"), 0.0).norm(), 1e-14);
  auto in = f.input("placed");
  set_pose(in.nodes[0], Vec3(1, 2, 3), so3::exp(kThetaPlaced));
  EXPECT_LT(placed.g(in, 0.7).norm(), 1e-14);
  // The reference pose is not the placed one.
  EXPECT_GT(placed.g(f.input("placed"), 0.0).norm(), 1.0);
}

TEST_F(ClampTest, MeasuresDisplacementAndGlobalRotationVector) {
  auto in = f.input("held");
  const Vec3 dx(0.3, -0.1, 0.25), delta(0.9, -1.7, 1.1);  // |delta| = 2.2 rad
  set_pose(in.nodes[0], Vec3(0.4, -1.2, 2.5) + dx, so3::exp(delta) * so3::exp(kTheta0));
  const Eigen::VectorXd g = held.g(in, 0.0);
  // exp and log round-trip to a few ulps of the angle (condition ~1 below pi).
  EXPECT_TRUE(close(g.head(3), dx, 1e-14));
  EXPECT_TRUE(close(g.tail(3), delta, 1e-13));
}

TEST_F(ClampTest, ReactionsAreTheMultipliersAtAConsistentState) {
  // phi = 0: G = I, so the node rows are lambda itself (force, then moment).
  auto in = f.input("held");
  in.q = {1.5, -2.0, 0.5, 3.0, -0.7, 1.1};
  const Eigen::VectorXd r = held.residual(in, 0.0);
  EXPECT_TRUE(close(r.head(6), Eigen::Map<const Eigen::VectorXd>(in.q.data(), 6), 1e-14));
}

TEST_F(ClampTest, GenericChecksAwayFromTheClampedPose) {
  // Off the clamped pose by 2.2 rad and 0.4 m, moving and accelerating, with
  // multipliers: G = diag(I, Gamma^{-1}(phi)) is far from the identity here.
  auto in = f.input("held");
  set_pose(in.nodes[0], Vec3(0.7, -1.0, 2.1),
           so3::exp(Vec3(0.9, -1.7, 1.1)) * so3::exp(kTheta0));
  set_motion(in.nodes[0], Vec3(0.3, -0.8, 0.5), Vec3(1.2, 0.4, -0.9),
             Vec3(-0.6, 0.2, 1.0), Vec3(0.5, -1.1, 0.3));
  in.q = {1.5, -2.0, 0.5, 3.0, -0.7, 1.1};
  check_constraint(held, in, 0.3);
  check_constraint(placed, in, 0.3);
}

TEST_F(ClampTest, GenericChecksNearAHalfTurn) {
  // Relative rotation of 3.0 rad, where Gamma^{-1} is largest (|phi| < pi).
  auto in = f.input("held");
  set_pose(in.nodes[0], Vec3(0.4, -1.2, 2.5),
           so3::exp(Vec3(3.0 * Vec3(2, -1, 2).normalized())) * so3::exp(kTheta0));
  set_motion(in.nodes[0], Vec3(0.1, 0.2, 0.3), Vec3(-0.4, 0.3, 0.2), Vec3(0.2, 0.1, -0.3),
             Vec3(0.3, 0.2, -0.1));
  in.q = {0.5, 1.0, -1.5, 2.0, 0.4, -0.9};
  check_constraint(held, in, 0.0);
}

TEST_F(ClampTest, RatesOfAStillNodeVanish) {
  // A clamp has no explicit time dependence: dg/dt = G (v, w), d2g/dt2 = 0 at rest.
  auto in = f.input("held");
  set_motion(in.nodes[0], Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  EXPECT_LT(held.residual(in, 1.0, 1).tail(6).norm(), 1e-15);
  EXPECT_LT(held.residual(in, 1.0, 2).tail(6).norm(), 1e-15);
  // Moving through the clamped pose: dg/dt = (v, w), d2g/dt2 = (a, w_dot).
  const Vec3 v(0.3, -0.8, 0.5), w(1.2, 0.4, -0.9), a(-0.6, 0.2, 1.0), wd(0.5, -1.1, 0.3);
  set_motion(in.nodes[0], v, w, a, wd);
  const Eigen::VectorXd r1 = held.residual(in, 1.0, 1), r2 = held.residual(in, 1.0, 2);
  Eigen::VectorXd e1(6), e2(6);
  e1 << v, w;
  // phi' = Gamma^{-1}(phi) w, so phi'' = -(1/2) phi' x w + Gamma^{-1}(phi) w_dot, which
  // at phi = 0 (phi' = w) is w_dot.
  e2 << a, wd;
  EXPECT_TRUE(close(r1.tail(6), e1, 1e-14));
  EXPECT_TRUE(close(r2.tail(6), e2, 1e-13));
}

// The driven clamp "flap": beta(t) = 0.8 sin 3t + 0.2 t^2 about n through c.
const Vec3 kAxis = Vec3(0.6, 2, -0.4).normalized(), kPivot(0.1, 0.2, -0.3);
double beta(double t) {
  return 0.8 * std::sin(3 * t) + 0.2 * t * t;
}
double beta_rate(double t) {
  return 2.4 * std::cos(3 * t) + 0.4 * t;
}
double beta_second_rate(double t) {
  return -7.2 * std::sin(3 * t) + 0.4;
}

// Sets the node on the prescribed motion at time t: pose, velocity and acceleration of
// the rigid rotation about the axis (w = beta' n, a = w_dot x r + w x (w x r)).
void on_the_flap_motion(alula_node_state& n, double t) {
  const Vec3 x0(0.4, -1.2, 2.5);
  const alula::Mat3 Q = so3::exp(Vec3(beta(t) * kAxis));
  const Vec3 r = Q * (x0 - kPivot);
  set_pose(n, kPivot + r, Q * so3::exp(kTheta0));
  const Vec3 w = beta_rate(t) * kAxis, wd = beta_second_rate(t) * kAxis;
  set_motion(n, w.cross(r), w, wd.cross(r) + w.cross(w.cross(r)), wd);
}

TEST_F(ClampTest, DrivenClampFollowsTheRotationAboutItsAxis) {
  // On the motion, g and its first two time derivatives vanish (at t = 0.9 the angle is
  // 0.5 rad, the rate -2.0 rad/s). The drive's rates come from the kernel's
  // differences (~1e-10 relative), which bounds the level-1 and level-2 rows.
  auto in = f.input("flap");
  for (double t : {0.0, 0.9, 1.7}) {
    on_the_flap_motion(in.nodes[0], t);
    EXPECT_LT(flap.g(in, t).norm(), 1e-14) << "t = " << t;
    EXPECT_LT(flap.residual(in, t, 1).tail(6).norm(), 1e-8) << "t = " << t;
    EXPECT_LT(flap.residual(in, t, 2).tail(6).norm(), 1e-7) << "t = " << t;
  }
  // Held still at its t = 0 pose (beta(0) = 0) while the drive turns: the position
  // rows move at -w x r, the rotation rows at -w.
  on_the_flap_motion(in.nodes[0], 0.0);
  set_motion(in.nodes[0], Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  const Vec3 w = beta_rate(0.0) * kAxis, r = Vec3(0.4, -1.2, 2.5) - kPivot;
  Eigen::VectorXd e1(6);
  e1 << -w.cross(r), -w;
  EXPECT_TRUE(close(flap.residual(in, 0.0, 1).tail(6), e1, 1e-8));
}

TEST_F(ClampTest, DrivenClampGenericChecksOffTheMotion) {
  // Off the driven pose by about 1 rad and 0.3 m, moving, at a time the drive turns.
  auto in = f.input("flap");
  on_the_flap_motion(in.nodes[0], 0.9);
  set_pose(in.nodes[0],
           Vec3(in.nodes[0].x[0] + 0.2, in.nodes[0].x[1] - 0.1, in.nodes[0].x[2] + 0.2),
           so3::exp(Vec3(0.4, -0.8, 0.5)) * Eigen::Map<const alula::Mat3>(in.nodes[0].R));
  set_motion(in.nodes[0], Vec3(0.3, -0.8, 0.5), Vec3(1.2, 0.4, -0.9),
             Vec3(-0.6, 0.2, 1.0), Vec3(0.5, -1.1, 0.3));
  in.q = {1.5, -2.0, 0.5, 3.0, -0.7, 1.1};
  check_constraint(flap, in, 0.9);
}

TEST_F(ClampTest, RefusesAnIncompleteRotation) {
  const auto config = [](const char* keys) {
    return std::string(R"({"alula": 1, "nodes": [{"label": "a", "position": [0, 0, 0]}],
      "constraints": [{"type": "clamp", "node": "a", )") +
           keys + R"(}], "analysis": {"type": "check"}})";
  };
  for (const char* keys :
       {R"("angle": "t")", R"("axis": [0, 1, 0])", R"("axis": [0, 0, 0], "angle": "t")",
        R"("pivot": [1, 0, 0])"}) {
    EXPECT_ANY_THROW((ModelFixture{{"clamp"}, config(keys)})) << keys;
  }
}

TEST_F(ClampTest, RefusesAMalformedOrientation) {
  EXPECT_ANY_THROW((ModelFixture{{"clamp"}, R"({"alula": 1,
    "nodes": [{"label": "a", "position": [0, 0, 0]}],
    "constraints": [{"type": "clamp", "node": "a", "orientation": [1, 2]}],
    "analysis": {"type": "check"}})"}));
}

}  // namespace
