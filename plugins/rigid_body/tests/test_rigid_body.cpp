// rigid_body: inertia forces by hand, energy and mass properties, the power identity,
// exact Jacobians against central differences, objectivity and parameter validation.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "alula/rotation.hpp"
#include "model_fixture.hpp"

#include "plugin_checks.hpp"

namespace {

const char* kConfig = R"({
  "alula": 1,
  "nodes": [{"label": "b", "position": [1, 2, 0],
             "orientation": {"axis": [0, 0, 1], "angle": "90*deg"}}],
  "contributions": [
    {"type": "rigid_body", "label": "body", "node": "b", "mass": 2.0,
     "offset": [0.1, 0, 0], "inertia": [0.01, 0.02, 0.03]},
    {"type": "rigid_body", "label": "full", "node": "b", "mass": 1.5,
     "offset": [0.2, -0.1, 0.3],
     "inertia": [0.05, 0.004, -0.003, 0.004, 0.04, 0.002, -0.003, 0.002, 0.06]}
  ],
  "analysis": {"type": "check"}
})";

ModelFixture body_fixture(const std::string& contributions = "") {
  if (contributions.empty()) return ModelFixture({"rigid_body"}, kConfig);
  return ModelFixture({"rigid_body"}, R"({"alula": 1,
    "nodes": [{"label": "b", "position": [0, 0, 0]}],
    "contributions": [)" + contributions + R"(], "analysis": {"type": "check"}})");
}

// A generic state: rotation beyond pi, every velocity and rate non-zero.
void set_generic(InstanceEvalInput& in) {
  alula_node_state& s = in.nodes[0];
  x_of(s) = Vector3d(0.3, -1.2, 2.1);
  R_of(s) = rot(Vector3d(2.9, -1.7, 1.2));  // |theta| = 3.58 rad
  v_of(s) = Vector3d(0.4, 1.1, -0.6);
  w_of(s) = Vector3d(-2.2, 1.3, 3.1);
  a_of(s) = Vector3d(1.5, -0.3, 0.8);
  wd_of(s) = Vector3d(0.7, 2.4, -1.9);
}

double kinetic(ModelFixture& f, const std::string& label, const InstanceEvalInput& in) {
  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  alula::kernel::Instance& inst = f.instance(label);
  double ke = -1.0, pe = -1.0;
  alula_message msg{};
  EXPECT_EQ(inst.vt().energy(inst.self, &ev, &ke, &pe, &msg), ALULA_OK) << msg.text;
  EXPECT_EQ(pe, 0.0);
  return ke;
}

}  // namespace

// Spinning about z with the centre of mass 0.1 m off the axis: the node must supply the
// centripetal force m w^2 |c| towards the axis; z is principal about the node, so no
// moment. (Node frame: 90 deg about z, so c = R c0 = (0, 0.1, 0) m.)
TEST(RigidBody, CentripetalForceOfAnOffsetMass) {
  ModelFixture f = body_fixture();
  InstanceEvalInput in = f.input("body");
  w_of(in.nodes[0]) = Vector3d(0, 0, 3);
  const VectorXd r = f.residual("body", in);
  // F = m w x (w x c) = 2 * (-9 * (0, 0.1, 0)) = (0, -1.8, 0) N.
  EXPECT_NEAR(r[0], 0.0, 1e-14);
  EXPECT_NEAR(r[1], -1.8, 1e-14);
  EXPECT_NEAR(r[2], 0.0, 1e-14);
  EXPECT_LE(r.segment<3>(3).cwiseAbs().maxCoeff(), 1e-14);
}

// Every term at once, by hand (see the README for the same numbers). Node frame 90 deg
// about z: c = (0, 0.1, 0) m; J_n (node frame) = J_cm + m(|c0|^2 I - c0 c0^T) =
// diag(0.01, 0.04, 0.05), in global axes diag(0.04, 0.01, 0.05) kg m^2.
// w = (1, 0, 2) rad/s, w_dot = (0, 0, 0.5) rad/s^2, a = (0, 0, 1) m/s^2:
//   w_dot x c = (-0.05, 0, 0), w x (w x c) = (0, -0.5, 0)  ->  F = 2 (-0.05, -0.5, 1)
//   m c x a = (0.2, 0, 0), J_n w_dot = (0, 0, 0.025), w x J_n w = (0, -0.02, 0).
TEST(RigidBody, GyroscopicAndOffsetTermsByHand) {
  ModelFixture f = body_fixture();
  InstanceEvalInput in = f.input("body");
  w_of(in.nodes[0]) = Vector3d(1, 0, 2);
  wd_of(in.nodes[0]) = Vector3d(0, 0, 0.5);
  a_of(in.nodes[0]) = Vector3d(0, 0, 1);
  const VectorXd r = f.residual("body", in);
  const double expected[6] = {-0.1, -1.0, 2.0, 0.2, -0.02, 0.025};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r[i], expected[i], 1e-14) << "row " << i;
}

// T = 1/2 m |v + w x c|^2 + 1/2 w_b . J_cm w_b: v = (0.3, 0, 0), w = (1, 0, 2):
// v_C = (0.1, 0, 0.1) -> 0.02 J; w_b = R^T w = (0, -1, 2) -> 1/2 (0.02 + 0.12) = 0.07 J.
// Mass properties at x = (1, 2, 0): x_C = (1, 2.1, 0), first moment 2 x_C; inertia about
// the origin R J_cm R^T + m (|x_C|^2 I - x_C x_C^T) with |x_C|^2 = 5.41.
TEST(RigidBody, KineticEnergyAndMassProperties) {
  ModelFixture f = body_fixture();
  InstanceEvalInput in = f.input("body");
  v_of(in.nodes[0]) = Vector3d(0.3, 0, 0);
  w_of(in.nodes[0]) = Vector3d(1, 0, 2);
  EXPECT_NEAR(kinetic(f, "body", in), 0.09, 1e-15);

  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  alula::kernel::Instance& inst = f.instance("body");
  double m = 0, first[3], I[9];
  alula_message msg{};
  ASSERT_EQ(inst.vt().mass(inst.self, &ev, &m, first, I, &msg), ALULA_OK) << msg.text;
  EXPECT_DOUBLE_EQ(m, 2.0);
  EXPECT_NEAR(first[0], 2.0, 1e-14);
  EXPECT_NEAR(first[1], 4.2, 1e-14);
  EXPECT_NEAR(first[2], 0.0, 1e-14);
  const Eigen::Map<const Matrix3d> In(I);
  Matrix3d expected;
  expected << 0.02 + 8.82, -4.2, 0,  //
      -4.2, 0.01 + 2.0, 0,           //
      0, 0, 0.03 + 10.82;
  EXPECT_LE((In - expected).cwiseAbs().maxCoeff(), 1e-13) << In;
}

// The inertia forces are the momentum rates, so their power is the rate of kinetic
// energy, F . v + M . w = dT/dt, for any accelerations: a check of every gyroscopic and
// offset term together. dT/dt by central differences along the motion (x + v s,
// exp(w s) R, v + a s, w + w_dot s); O(s^2) error, ~1e-10 of T here at s = 1e-5.
TEST(RigidBody, PowerOfTheInertiaForcesIsTheRateOfKineticEnergy) {
  ModelFixture f = body_fixture();
  InstanceEvalInput in = f.input("full");
  set_generic(in);
  const VectorXd r = f.residual("full", in);
  alula_node_state& s0 = in.nodes[0];
  const double power = r.segment<3>(0).dot(v_of(s0)) + r.segment<3>(3).dot(w_of(s0));
  auto T_at = [&](double s) {
    InstanceEvalInput p = in;
    alula_node_state& n = p.nodes[0];
    x_of(n) += s * v_of(n);
    R_of(n) = rot(s * Vector3d(w_of(n))) * R_of(n);
    v_of(n) += s * a_of(n);
    w_of(n) += s * wd_of(n);
    return kinetic(f, "full", p);
  };
  const double h = 1e-5, dT = (T_at(h) - T_at(-h)) / (2 * h);
  EXPECT_NEAR(power, dT, 1e-8 * (1.0 + std::abs(power)));
}

// The rate (beta) Jacobian is the mass matrix [m I, -m [c x]; m [c x], J_n]: symmetric
// and positive definite for a body with inertia.
TEST(RigidBody, MassMatrixIsSymmetricPositiveDefinite) {
  ModelFixture f = body_fixture();
  InstanceEvalInput in = f.input("full");
  set_generic(in);
  const MatrixXd Mm = f.jacobian("full", in, 0.0, 1.0).block(0, 6, 6, 6);
  EXPECT_LE((Mm - Mm.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(Mm).eigenvalues().minCoeff(), 0.0);
  EXPECT_NEAR(Mm(0, 0), 1.5, 1e-15);
}

TEST(RigidBody, JacobianMatchesCentralDifferences) {
  ModelFixture f = body_fixture();
  for (const char* label : {"body", "full"}) {
    SCOPED_TRACE(label);
    InstanceEvalInput in = f.input(label);
    set_generic(in);
    expect_jacobian_matches(f, label, in);
  }
}

TEST(RigidBody, ObjectiveAsDeclared) {
  ModelFixture f = body_fixture();
  EXPECT_TRUE(f.instance("full").flags() & ALULA_FLAG_OBJECTIVE);
  EXPECT_FALSE(f.instance("full").flags() & ALULA_FLAG_RIGID_INVARIANT);
  EXPECT_FALSE(f.instance("full").flags() & ALULA_FLAG_BALANCED);
  InstanceEvalInput in = f.input("full");
  set_generic(in);
  expect_objective(f, "full", in);
}

TEST(RigidBody, RefusesInvalidInertia) {
  auto refused = [](const std::string& inertia, const std::string& what) {
    try {
      body_fixture(R"({"type": "rigid_body", "node": "b", "mass": 1, "inertia": )" +
                   inertia + "}");
      ADD_FAILURE() << inertia << " accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused("[1, 2]", "3 principal values or 9");
  refused("[1, 0, 0, 0.5, 1, 0, 0, 0, 1]", "not symmetric");
  refused("[1, 0, 0, 0, 1, 0, 0, 0, -1]", "not positive semidefinite");
  refused("[1, 2, 0, 2, 1, 0, 0, 0, 1]", "not positive semidefinite");
  EXPECT_NO_THROW(body_fixture(
      R"({"type": "rigid_body", "node": "b", "mass": 1, "inertia": [0, 0, 0]})"));
}
