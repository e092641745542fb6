// spherical_hinge: g = x1 + R1 o1 - x2 - R2 o2, reactions, levels (README.md). The
// generic checks and their tolerances are in tests/support/constraint_checks.hpp.
#include <gtest/gtest.h>

#include "constraint_checks.hpp"

namespace {

using alula::Mat3;
using alula::Vec3;
using alula::test::ModelFixture;
using alula::test::constraints::check_constraint;
using alula::test::constraints::close;
using alula::test::constraints::Probe;
using alula::test::constraints::R_of;
using alula::test::constraints::set_motion;
using alula::test::constraints::set_pose;
using alula::test::constraints::x_of;
namespace so3 = alula::so3;

// Both nodes start rotated beyond pi (3.68 and 3.45 rad).
const char* kConfig = R"({
  "alula": 1,
  "nodes": [
    {"label": "a", "position": [0.4, -1.2, 2.5],
     "orientation": {"rotation_vector": [2.2, -2.6, 1.4]}},
    {"label": "b", "position": [1.3, 0.2, 1.9],
     "orientation": {"rotation_vector": [-1.9, 1.2, 2.6]}}],
  "constraints": [
    {"type": "spherical_hinge", "label": "default", "node1": "a", "node2": "b"},
    {"type": "spherical_hinge", "label": "one", "node1": "a", "node2": "b",
     "offset1": [0.3, -0.2, 0.5]},
    {"type": "spherical_hinge", "label": "both", "node1": "a", "node2": "b",
     "offset1": [0.3, -0.2, 0.5], "offset2": [-0.4, 0.1, 0.6]}],
  "analysis": {"type": "check"}})";

const Vec3 kO1(0.3, -0.2, 0.5), kO2(-0.4, 0.1, 0.6);

struct SphericalHingeTest : ::testing::Test {
  ModelFixture f{{"spherical_hinge"}, kConfig};
  Probe def{f, "default"}, one{f, "one"}, both{f, "both"};

  // A generic moving state with multipliers.
  alula::kernel::InstanceEvalInput generic(const std::string& label) {
    auto in = f.input(label);
    set_pose(in.nodes[0], Vec3(0.5, -1.0, 2.2), so3::exp(Vec3(-2.9, 1.1, -2.0)));
    set_pose(in.nodes[1], Vec3(1.1, 0.4, 1.6), so3::exp(Vec3(1.5, 2.8, -1.3)));
    set_motion(in.nodes[0], Vec3(0.3, -0.8, 0.5), Vec3(1.2, 0.4, -0.9),
               Vec3(-0.6, 0.2, 1.0), Vec3(0.5, -1.1, 0.3));
    set_motion(in.nodes[1], Vec3(-0.2, 0.6, 0.1), Vec3(-0.7, 1.3, 0.6),
               Vec3(0.4, -0.9, 0.2), Vec3(-0.8, 0.2, 1.2));
    in.q = {1.5, -2.0, 0.7};
    return in;
  }
};

TEST_F(SphericalHingeTest, DefaultOffsetsHoldAtTheReference) {
  // Without offset2 the hinge point of node 2 is placed on node 1's point.
  EXPECT_LT(def.g(f.input("default"), 0.0).norm(), 1e-14);
  EXPECT_LT(one.g(f.input("one"), 0.0).norm(), 1e-14);
  // Both offsets given: the user's point, not consistent at this reference.
  EXPECT_GT(both.g(f.input("both"), 0.0).norm(), 0.1);
}

TEST_F(SphericalHingeTest, RigidMotionsKeepTheDefaultHingeClosed) {
  // x -> Q x + c, R -> Q R (Q a 3.4 rad turn) moves the hinge point with both bodies.
  const Mat3 Q = so3::exp(Vec3(3.4 * Vec3(1, -2, 2).normalized()));
  const Vec3 c(0.7, -0.3, 1.1);
  for (const Probe* p : {&def, &one}) {
    auto in = f.input(p->label);
    for (auto& nd : in.nodes) set_pose(nd, Q * x_of(nd) + c, Q * R_of(nd));
    EXPECT_LT(p->g(in, 0.0).norm(), 1e-14) << p->label;
  }
}

TEST_F(SphericalHingeTest, VanishesWhenTheOffsetPointsMeet) {
  auto in = f.input("both");
  const Mat3 R1 = so3::exp(Vec3(-2.9, 1.1, -2.0)), R2 = so3::exp(Vec3(1.5, 2.8, -1.3));
  const Vec3 x1(0.5, -1.0, 2.2);
  set_pose(in.nodes[0], x1, R1);
  set_pose(in.nodes[1], x1 + R1 * kO1 - R2 * kO2, R2);
  EXPECT_LT(both.g(in, 0.0).norm(), 1e-14);
  // And measures the gap p1 - p2 otherwise.
  in.nodes[1].x[1] += 0.25;
  EXPECT_TRUE(close(both.g(in, 0.0), Vec3(0, -0.25, 0), 1e-15));
}

TEST_F(SphericalHingeTest, ReactionsAreForcesAtTheHingePoints) {
  // Node 1 rows: lambda and r1 x lambda; node 2 rows: -lambda and -r2 x lambda.
  const auto in = generic("both");
  const Vec3 lambda(1.5, -2.0, 0.7);
  const Vec3 r1 = R_of(in.nodes[0]) * kO1, r2 = R_of(in.nodes[1]) * kO2;
  Eigen::VectorXd expected(12);
  expected << lambda, r1.cross(lambda), -lambda, -r2.cross(lambda);
  EXPECT_TRUE(close(both.residual(in, 0.0).head(12), expected, 1e-15));
}

TEST_F(SphericalHingeTest, GenericChecks) {
  check_constraint(def, generic("default"), 0.0);
  check_constraint(both, generic("both"), 0.4);
}

TEST_F(SphericalHingeTest, RefusesOneNodeTwice) {
  EXPECT_ANY_THROW((ModelFixture{{"spherical_hinge"}, R"({"alula": 1,
    "nodes": [{"label": "a", "position": [0, 0, 0]}],
    "constraints": [{"type": "spherical_hinge", "node1": "a", "node2": "a"}],
    "analysis": {"type": "check"}})"}));
}

}  // namespace
