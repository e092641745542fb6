// spring_damper: forces and moments by hand, energy and outputs, the default length,
// exact Jacobians against central differences, and the declared flags.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "alula/rotation.hpp"
#include "model_fixture.hpp"

#include "plugin_checks.hpp"

namespace {

const char* kConfig = R"({
  "alula": 1,
  "nodes": [
    {"label": "p", "position": [0, 0, 0]},
    {"label": "q", "position": [3, 3, 0], "orientation": {"axis": [0, 0, 1], "angle": "90*deg"}}
  ],
  "contributions": [
    {"type": "spring_damper", "label": "hand", "node1": "p", "node2": "q",
     "offset2": [1, 0, 0], "stiffness": 10, "damping": 0.5, "length": 4},
    {"type": "spring_damper", "label": "ref", "node1": "p", "node2": "q",
     "offset1": [0.1, 0.2, -0.1], "offset2": [0.3, -0.2, 0.5], "stiffness": 100,
     "damping": 2}
  ],
  "analysis": {"type": "check"}
})";

ModelFixture fixture() {
  return ModelFixture({"spring_damper"}, kConfig);
}

void set_generic(InstanceEvalInput& in) {
  const Vector3d th[2] = {{2.9, -1.7, 1.2}, {-3.3, 0.4, 1.9}};  // beyond pi
  for (std::size_t n = 0; n < 2; ++n) {
    alula_node_state& s = in.nodes[n];
    const double k = n == 0 ? 1.0 : -0.7;
    x_of(s) += Vector3d(0.3, -0.2, 0.4) * k;
    R_of(s) = rot(th[n]);
    v_of(s) = Vector3d(0.4, 1.1, -0.6) * k;
    w_of(s) = Vector3d(-2.2, 1.3, 3.1) * k;
    a_of(s) = Vector3d(1.5, -0.3, 0.8);
    wd_of(s) = Vector3d(0.7, 2.4, -1.9);
  }
}

}  // namespace

// A 3-4-5 triangle: p1 = 0, node 2 at (3, 3, 0) turned 90 deg about z with its offset
// (1, 0, 0) -> R2 o2 = (0, 1, 0), p2 = (3, 4, 0): l = 5, e = (0.6, 0.8, 0). Node 2 spins
// at w2 = (0, 0, 2): p2_dot = w2 x (R2 o2) = (-2, 0, 0), dl/dt = e . p2_dot = -1.2.
// N = 10 (5 - 4) + 0.5 (-1.2) = 9.4 N, F = N e = (5.64, 7.52, 0) N;
// node 2 moment (R2 o2) x F = (0, 0, -5.64) N m; node 1: -F, no moment (no offset).
TEST(SpringDamper, ForceAndMomentsByHand) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("hand");
  w_of(in.nodes[1]) = Vector3d(0, 0, 2);
  const VectorXd r = f.residual("hand", in);
  const double expected[12] = {-5.64, -7.52, 0, 0, 0, 0, 5.64, 7.52, 0, 0, 0, -5.64};
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(r[i], expected[i], 1e-13) << "row " << i;
}

// V = 1/2 k (l - L0)^2 = 5 J; outputs N and l.
TEST(SpringDamper, EnergyAndOutputs) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("hand");
  w_of(in.nodes[1]) = Vector3d(0, 0, 2);
  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  alula::kernel::Instance& inst = f.instance("hand");
  alula_message msg{};
  double ke = -1, pe = -1, out[2];
  ASSERT_EQ(inst.vt().energy(inst.self, &ev, &ke, &pe, &msg), ALULA_OK) << msg.text;
  EXPECT_EQ(ke, 0.0);
  EXPECT_NEAR(pe, 5.0, 1e-13);
  ASSERT_EQ(inst.vt().output(inst.self, &ev, out, &msg), ALULA_OK) << msg.text;
  EXPECT_NEAR(out[0], 9.4, 1e-13);
  EXPECT_NEAR(out[1], 5.0, 1e-14);
}

// Without 'length' the reference distance between the attachment points is L0: the
// reference is unstressed, so the instance is rigid-invariant, and a given length that
// differs is not.
TEST(SpringDamper, DefaultLengthIsTheReferenceDistance) {
  ModelFixture f = fixture();
  EXPECT_LE(f.residual("ref", f.input("ref")).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(f.instance("ref").flags() & ALULA_FLAG_RIGID_INVARIANT);
  EXPECT_FALSE(f.instance("hand").flags() & ALULA_FLAG_RIGID_INVARIANT);
}

TEST(SpringDamper, JacobianMatchesCentralDifferences) {
  ModelFixture f = fixture();
  for (const char* label : {"hand", "ref"}) {
    SCOPED_TRACE(label);
    InstanceEvalInput in = f.input(label);
    set_generic(in);
    expect_jacobian_matches(f, label, in);
  }
}

// The declared flags, checked the way the conformance harness states them.
TEST(SpringDamper, ObjectiveBalancedRigidInvariant) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("ref");
  set_generic(in);
  expect_objective(f, "ref", in);

  // Balanced: forces and moments about the origin sum to zero.
  const VectorXd r = f.residual("ref", in);
  Vector3d F = Vector3d::Zero(), M = Vector3d::Zero();
  for (std::size_t n = 0; n < 2; ++n) {
    const Vector3d Fn = r.segment<3>(6 * static_cast<Eigen::Index>(n));
    F += Fn;
    M += r.segment<3>(6 * static_cast<Eigen::Index>(n) + 3) + x_of(in.nodes[n]).cross(Fn);
  }
  EXPECT_LE(F.norm() + M.norm(), 1e-12 * r.norm());

  // Rigid-invariant: the reference moved by a finite rotation and translation, with the
  // velocity field of a rigid motion, carries no force.
  InstanceEvalInput m = f.input("ref");
  const Matrix3d Q = rot(Vector3d(1.1, -2.3, 1.7));
  const Vector3d d(0.5, -1.0, 2.0), V(0.3, 0.2, -0.1), W(1.5, -0.7, 2.2);
  for (auto& s : m.nodes) {
    x_of(s) = Q * x_of(s) + d;
    R_of(s) = Q * R_of(s);
    v_of(s) = V + W.cross(Vector3d(x_of(s)));
    w_of(s) = W;
  }
  EXPECT_LE(f.residual("ref", m).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(SpringDamper, RefusesCoincidentNodes) {
  EXPECT_THROW(ModelFixture({"spring_damper"}, R"({"alula": 1,
    "nodes": [{"label": "p", "position": [0, 0, 0]}],
    "contributions": [{"type": "spring_damper", "node1": "p", "node2": "p", "stiffness": 1}],
    "analysis": {"type": "check"}})"),
               std::exception);
}
