// total_joint: selected relative position and rotation components held at drives,
// node 1 or the ground (README.md). The generic checks and their tolerances are in
// tests/support/constraint_checks.hpp.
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

// Nodes rotated beyond pi at the reference. "flap": the flapping clamp of a wing root
// b, turning about the ground frame's y axis by beta(t); "sym": a symmetry condition on
// the plane y = 0 (c lies on it); "two", "pos", "rot": partial joints with drives,
// between nodes or to the ground.
const char* kConfig = R"J({
  "alula": 1,
  "drives": {"beta": "17*deg*(1-cos(2*pi*5*t))"},
  "nodes": [
    {"label": "a", "position": [0.4, -1.2, 2.5],
     "orientation": {"rotation_vector": [2.2, -2.6, 1.4]}},
    {"label": "b", "position": [1.3, 0.2, 1.9],
     "orientation": {"rotation_vector": [-1.9, 1.2, 2.6]}},
    {"label": "c", "position": [1.2, 0, 0.4],
     "orientation": {"rotation_vector": [0.3, -2.9, 1.8]}}],
  "constraints": [
    {"type": "total_joint", "label": "flap", "node2": "b", "position1": [1.3, 0.2, 1.9],
     "orientation1": [0.2, -0.3, 0.5], "rotation_y": "beta"},
    {"type": "total_joint", "label": "sym", "node2": "c", "position_axes": "y",
     "rotation_axes": "xz"},
    {"type": "total_joint", "label": "two", "node1": "a", "node2": "b",
     "orientation1": [0.4, -0.3, 0.9], "offset2": [-0.4, 0.1, 0.6],
     "position_axes": "xz", "rotation_axes": "y",
     "position_x": "0.1*t^2", "position_z": "0.05*sin(t)", "rotation_y": "0.3*t"},
    {"type": "total_joint", "label": "pos", "node1": "a", "node2": "b",
     "offset1": [0.3, -0.2, 0.5], "offset2": [-0.4, 0.1, 0.6],
     "orientation2": [-1.0, 2.1, 0.3], "rotation_axes": "none",
     "position_y": "0.2*cos(3*t)"},
    {"type": "total_joint", "label": "rot", "node2": "b", "position_axes": "none",
     "rotation_axes": "xz",
     "orientation1": [0.2, -0.3, 0.5], "orientation2": [-1.0, 2.1, 0.3],
     "rotation_x": "0.5*sin(t)", "rotation_z": "-0.7*t"},
    {"type": "total_joint", "label": "held", "node2": "a"}],
  "analysis": {"type": "check"}})J";

const Vec3 kXa(0.4, -1.2, 2.5), kXb(1.3, 0.2, 1.9), kXc(1.2, 0, 0.4);
const Mat3 kRa = so3::exp(Vec3(2.2, -2.6, 1.4)), kRb = so3::exp(Vec3(-1.9, 1.2, 2.6)),
           kRc = so3::exp(Vec3(0.3, -2.9, 1.8));
const double kAmp = 17 * kPi / 180, kOmega = 2 * kPi * 5;
// Step of the differences in time with beta's omega = 31.4 rad/s: omega h ~ 1e-2
// (constraint_checks.hpp): Richardson truncation ~ beta^(6) h^4 / 1440 ~ 2e-9, round-off
// ~ 1e-8.
const double kFlapStep = 3e-4;
double beta(double t) {
  return kAmp * (1 - std::cos(kOmega * t));
}
double beta_rate(double t) {
  return kAmp * kOmega * std::sin(kOmega * t);
}
double beta_second_rate(double t) {
  return kAmp * kOmega * kOmega * std::cos(kOmega * t);
}

struct TotalJointTest : ::testing::Test {
  ModelFixture f{{"total_joint"}, kConfig};
  Probe flap{f, "flap"}, sym{f, "sym"}, two{f, "two"}, pos{f, "pos"}, rot{f, "rot"},
      held{f, "held"};

  // A generic moving state with multipliers (one or two nodes).
  InstanceEvalInput generic(const std::string& label) {
    auto in = f.input(label);
    const Vec3 x[2] = {Vec3(0.5, -1.0, 2.2), Vec3(1.1, 0.4, 1.6)};
    const Vec3 th[2] = {Vec3(-2.9, 1.1, -2.0), Vec3(1.5, 2.8, -1.3)};
    const Vec3 v[2] = {Vec3(0.3, -0.8, 0.5), Vec3(-0.2, 0.6, 0.1)};
    const Vec3 w[2] = {Vec3(1.2, 0.4, -0.9), Vec3(-0.7, 1.3, 0.6)};
    const Vec3 a[2] = {Vec3(-0.6, 0.2, 1.0), Vec3(0.4, -0.9, 0.2)};
    const Vec3 wd[2] = {Vec3(0.5, -1.1, 0.3), Vec3(-0.8, 0.2, 1.2)};
    const std::size_t first = in.nodes.size() == 1 ? 1 : 0;  // the ground: node 2 only
    for (std::size_t n = 0; n < in.nodes.size(); ++n) {
      set_pose(in.nodes[n], x[n + first], so3::exp(th[n + first]));
      set_motion(in.nodes[n], v[n + first], w[n + first], a[n + first], wd[n + first]);
    }
    const double q[6] = {1.5, -2.0, 0.7, 0.9, -1.3, 2.2};
    for (std::size_t k = 0; k < in.q.size(); ++k) in.q[k] = q[k];
    return in;
  }

  // flap: node 2 (o2 = 0) on position1, its frame B = A exp(angle e_y), with the
  // defaults A = exp(orientation1) and Q2 = R2_0^T A.
  InstanceEvalInput flapped(double angle) {
    auto in = f.input("flap");
    const Mat3 A = so3::exp(Vec3(0.2, -0.3, 0.5));
    const Mat3 Q2 = kRb.transpose() * A;
    set_pose(in.nodes[0], kXb,
             A * so3::exp(Vec3(angle * Vec3::UnitY())) * Q2.transpose());
    return in;
  }
};

TEST_F(TotalJointTest, EquationsAndNodesFollowTheSelection) {
  const std::pair<const char*, std::pair<std::size_t, std::size_t>> expect[] = {
      {"flap", {1, 6}},
      {"sym", {1, 3}},
      {"two", {2, 3}},
      {"pos", {2, 3}},
      {"rot", {1, 2}}};
  for (const auto& [label, sizes] : expect) {
    const auto in = f.input(label);
    EXPECT_EQ(in.nodes.size(), sizes.first) << label;
    EXPECT_EQ(in.q.size(), sizes.second) << label;
  }
}

TEST_F(TotalJointTest, DefaultsHoldAtTheReference) {
  // All drives vanish at t = 0 for these three.
  EXPECT_LT(flap.g(f.input("flap"), 0.0).norm(), 1e-14);
  EXPECT_LT(sym.g(f.input("sym"), 0.0).norm(), 1e-14);
  EXPECT_LT(two.g(f.input("two"), 0.0).norm(), 1e-14);
  // A ground joint without position1 holds node 2 where it is (a is off the origin):
  // g is its displacement from the reference, then its rotation vector.
  auto in = f.input("held");
  EXPECT_LT(held.g(in, 0.0).norm(), 1e-14);
  set_pose(in.nodes[0], kXa + Vec3(0.1, -0.2, 0.3), R_of(in.nodes[0]));
  Eigen::VectorXd expected(6);
  expected << 0.1, -0.2, 0.3, 0, 0, 0;
  EXPECT_TRUE(close(held.g(in, 0.0), expected, 1e-14)) << held.g(in, 0.0).transpose();
}

TEST_F(TotalJointTest, FlappingClampFollowsBeta) {
  // t = 0.05: beta = 17 deg exactly (cos(pi/2) = 0 up to round-off), beta'' = 0;
  // t = 1/30: beta = 8.5 deg, every derivative non-zero.
  for (double t : {0.05, 1.0 / 30.0}) {
    SCOPED_TRACE(t);
    auto in = flapped(beta(t));
    EXPECT_LT(flap.g(in, t).norm(), 1e-14);
    EXPECT_NEAR(beta(t), t == 0.05 ? 17 * kPi / 180 : 8.5 * kPi / 180, 1e-15);
    // At rest: only the y rotation row moves, at minus the drive's rates (the kernel
    // differentiates drives numerically to ~1e-10 relative).
    set_motion(in.nodes[0], Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
    Eigen::VectorXd e1 = Eigen::VectorXd::Zero(6), e2 = Eigen::VectorXd::Zero(6);
    e1[4] = -beta_rate(t);
    e2[4] = -beta_second_rate(t);
    EXPECT_TRUE(close(flap.residual(in, t, 1).tail(6), e1, 1e-9));
    EXPECT_TRUE(close(flap.residual(in, t, 2).tail(6), e2, 1e-9));
    // Turning with the drive about A's y axis (w = beta' a_y, w_dot = beta'' a_y): the
    // rates of g vanish.
    const Vec3 ay = so3::exp(Vec3(0.2, -0.3, 0.5)).col(1);
    set_motion(in.nodes[0], Vec3::Zero(), beta_rate(t) * ay, Vec3::Zero(),
               beta_second_rate(t) * ay);
    EXPECT_LT(flap.residual(in, t, 1).tail(6).norm(), 1e-9 * (1 + beta_rate(t)));
    EXPECT_LT(flap.residual(in, t, 2).tail(6).norm(), 1e-9 * (1 + beta_second_rate(t)));
    check_constraint(flap, in, t, kFlapStep);
  }
}

TEST_F(TotalJointTest, FlapMultipliersAtTheReference) {
  // B = A, phi = 0, o2 = 0: node rows are the force A lambda_p and moment A lambda_r.
  auto in = f.input("flap");
  in.q = {1.5, -2.0, 0.7, 0.9, -1.3, 2.2};
  const Mat3 A = so3::exp(Vec3(0.2, -0.3, 0.5));
  Eigen::VectorXd expected(6);
  expected << A * Vec3(1.5, -2.0, 0.7), A * Vec3(0.9, -1.3, 2.2);
  EXPECT_TRUE(close(flap.residual(in, 0.0).head(6), expected, 1e-14));
}

TEST_F(TotalJointTest, SymmetryConditionLocksOutOfPlaneMotion) {
  // In-plane motions (x, z translation, any turn about y) keep g = 0 ...
  auto in = f.input("sym");
  const Vec3 phi(0.1, 2.0, -0.2);
  set_pose(in.nodes[0], kXc + Vec3(0.4, 0, -0.7),
           so3::exp(Vec3(2.0 * Vec3::UnitY())) * kRc);
  EXPECT_LT(sym.g(in, 0.0).norm(), 1e-14);
  // ... out-of-plane ones are measured: y, and the x, z components of the rotation
  // vector from the reference (A = I, B = R R_0^T).
  set_pose(in.nodes[0], kXc + Vec3(0.4, 0.15, -0.7), so3::exp(phi) * kRc);
  EXPECT_TRUE(close(sym.g(in, 0.0), Eigen::Vector3d(0.15, 0.1, -0.2), 1e-14));
  check_constraint(sym, generic("sym"), 0.0);
}

TEST_F(TotalJointTest, TwoNodeJointFollowsItsDrives) {
  // Consistent state at t: x, z of p2 - p1 in A at their drives (y free), the y
  // component of log(A^T B) at its drive (x, z free).
  const double t = 0.8;
  auto in = f.input("two");
  const Vec3 o2(-0.4, 0.1, 0.6);
  const Mat3 Q1 = so3::exp(Vec3(0.4, -0.3, 0.9));
  const Vec3 o1 = kRa.transpose() * (kXb + kRb * o2 - kXa);  // default offset1
  const Mat3 Q2 = kRb.transpose() * kRa * Q1;                // default orientation2
  const Vec3 x1(0.5, -1.0, 2.2);
  const Mat3 R1 = so3::exp(Vec3(-2.9, 1.1, -2.0)), A = R1 * Q1;
  const Mat3 B = A * so3::exp(Vec3(0.4, 0.3 * t, -0.6));
  const Vec3 p2 = x1 + R1 * o1 + A * Vec3(0.1 * t * t, 0.5, 0.05 * std::sin(t));
  set_pose(in.nodes[0], x1, R1);
  set_pose(in.nodes[1], p2 - B * Q2.transpose() * o2, B * Q2.transpose());
  EXPECT_LT(two.g(in, t).norm(), 1e-14);
  // Multipliers there: F = l0 a_x + l1 a_z on node 2's rows at p2, and the moment
  // M = A Gamma^{-T}(phi) (0, l2, 0) (phi = log(A^T B) is not zero here).
  in.q = {1.5, -2.0, 0.7};
  const Vec3 F = 1.5 * A.col(0) - 2.0 * A.col(2);
  const Vec3 M =
      A * (so3::tangent_inverse(Vec3(0.4, 0.3 * t, -0.6)).transpose() * Vec3(0, 0.7, 0));
  const Vec3 r2 = R_of(in.nodes[1]) * o2;
  Eigen::VectorXd expected(12);
  expected << -F, -((p2 - x1).cross(F) + M), F, r2.cross(F) + M;
  EXPECT_TRUE(close(two.residual(in, t).head(12), expected, 1e-13));
  check_constraint(two, generic("two"), t);
}

TEST_F(TotalJointTest, TwoNodeReactionsBalance) {
  // Forces and moments about the origin sum to zero at any state (the type declares
  // ALULA_FLAG_BALANCED between two nodes): an independent check of node 1's moment.
  for (const Probe* p : {&two, &pos}) {
    const auto in = generic(p->label);
    const Eigen::VectorXd r = p->residual(in, 0.4);
    Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
    for (int n = 0; n < 2; ++n) {
      const Vec3 f_n = r.segment<3>(6 * n), m_n = r.segment<3>(6 * n + 3);
      force += f_n;
      moment += m_n + x_of(in.nodes[static_cast<std::size_t>(n)]).cross(f_n);
    }
    EXPECT_LT(force.norm(), 1e-14) << p->label;
    EXPECT_LT(moment.norm(), 1e-13) << p->label;
  }
}

TEST_F(TotalJointTest, GenericChecks) {
  check_constraint(flap, generic("flap"), 0.07, kFlapStep);
  check_constraint(pos, generic("pos"), 0.6);
  check_constraint(rot, generic("rot"), 1.2);
}

TEST_F(TotalJointTest, RefusesInconsistentParameters) {
  auto build = [](const std::string& joint) {
    return ModelFixture{{"total_joint"}, R"({"alula": 1,
      "nodes": [{"label": "a", "position": [0, 0, 0]}, {"label": "b", "position": [1, 0, 0]}],
      "constraints": [)" + joint + R"(], "analysis": {"type": "check"}})"};
  };
  EXPECT_NO_THROW(build(R"({"type": "total_joint", "node2": "b"})"));
  // A drive for a free axis, a ground position with a node 1, a node offset without
  // one, no equation at all, one node twice, an unknown axis set.
  for (
      const char* bad : {
          R"({"type": "total_joint", "node2": "b", "rotation_axes": "xz",
               "rotation_y": "t"})",
          R"({"type": "total_joint", "node2": "b", "position_axes": "x",
               "position_z": 1})",
          R"({"type": "total_joint", "node1": "a", "node2": "b", "position1": [0, 0, 0]})",
          R"({"type": "total_joint", "node2": "b", "offset1": [0, 0, 0]})",
          R"({"type": "total_joint", "node2": "b", "position_axes": "none",
               "rotation_axes": "none"})",
          R"({"type": "total_joint", "node1": "b", "node2": "b"})",
          R"({"type": "total_joint", "node2": "b", "position_axes": "yx"})"})
    EXPECT_ANY_THROW(build(bad)) << bad;
}

}  // namespace
