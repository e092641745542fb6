// nodal_force: dead and follower loads by hand, drive scaling, the follower stiffness
// against central differences and the per-instance objectivity flag.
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
  "nodes": [{"label": "p", "position": [1, 2, 3],
             "orientation": {"axis": [0, 0, 1], "angle": "90*deg"}}],
  "contributions": [
    {"type": "nodal_force", "label": "dead", "node": "p", "force": [10, -20, 5],
     "couple": [0, 1.5, -0.5]},
    {"type": "nodal_force", "label": "follower", "node": "p", "force": [10, 0, 0],
     "couple": [0, 0, 2], "follower": true},
    {"type": "nodal_force", "label": "timed", "node": "p", "force": [0, 0, -4],
     "drive": "3*t"},
    {"type": "nodal_force", "label": "none", "node": "p"}
  ],
  "analysis": {"type": "check"}
})";

ModelFixture fixture() {
  return ModelFixture({"nodal_force"}, kConfig);
}

void set_generic(InstanceEvalInput& in) {
  alula_node_state& s = in.nodes[0];
  x_of(s) = Vector3d(0.3, -1.2, 2.1);
  R_of(s) = rot(Vector3d(-3.3, 0.4, 1.9));  // |theta| = 3.83 rad
  v_of(s) = Vector3d(0.4, 1.1, -0.6);
  w_of(s) = Vector3d(-2.2, 1.3, 3.1);
  a_of(s) = Vector3d(1.5, -0.3, 0.8);
  wd_of(s) = Vector3d(0.7, 2.4, -1.9);
}

}  // namespace

// A dead load enters as -s F, -s C (default drive lambda), whatever the node does, and
// has a zero Jacobian.
TEST(NodalForce, DeadLoad) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("dead");
  set_generic(in);
  const VectorXd r = f.residual("dead", in, 0.0, 0.25, ALULA_ANALYSIS_STATIC);
  const double expected[6] = {-2.5, 5.0, -1.25, 0.0, -0.375, 0.125};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r[i], expected[i], 1e-15) << "row " << i;
  EXPECT_EQ(f.jacobian("dead", in, 1.0, 1.0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(f.residual("none", in).cwiseAbs().maxCoeff(), 0.0);
}

// A follower load turns with the node: 90 deg about z maps the node x axis to global y,
// so F = (0, 10, 0) N, and the node z axis stays z, C = (0, 0, 2) N m.
TEST(NodalForce, FollowerLoadTurnsWithTheNode) {
  ModelFixture f = fixture();
  const VectorXd r = f.residual("follower", f.input("follower"));
  const double expected[6] = {0, -10, 0, 0, 0, -2};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r[i], expected[i], 1e-14) << "row " << i;
}

// drive "3*t" at t = 0.5 s: s = 1.5.
TEST(NodalForce, DriveScalesTheLoad) {
  ModelFixture f = fixture();
  const VectorXd r = f.residual("timed", f.input("timed"), 0.5, 1.0);
  EXPECT_NEAR(r[2], 6.0, 1e-15);
}

// The follower stiffness s [(R F0) x] (and the couple's) against central differences,
// at a rotation beyond pi; the dead load's zero Jacobian likewise.
TEST(NodalForce, JacobianMatchesCentralDifferences) {
  ModelFixture f = fixture();
  for (const char* label : {"follower", "dead"}) {
    SCOPED_TRACE(label);
    InstanceEvalInput in = f.input(label);
    set_generic(in);
    expect_jacobian_matches(f, label, in, 1e-7, 0.0, 0.6);
  }
}

// Follower instances declare objectivity (and are); dead loads do not (and are not).
TEST(NodalForce, FollowerIsObjectiveDeadLoadIsNot) {
  ModelFixture f = fixture();
  EXPECT_TRUE(f.instance("follower").flags() & ALULA_FLAG_OBJECTIVE);
  EXPECT_FALSE(f.instance("dead").flags() & ALULA_FLAG_OBJECTIVE);
  InstanceEvalInput in = f.input("follower");
  set_generic(in);
  expect_objective(f, "follower", in);
  const Matrix3d Q = rot(Vector3d(0.3, 0.2, -0.4));
  InstanceEvalInput d = f.input("dead");
  EXPECT_LE((f.residual("dead", rotated(d, Q)) - f.residual("dead", d)).norm(), 0.0);
}

// The output is the applied (scaled, global) force and couple.
TEST(NodalForce, OutputIsTheAppliedLoad) {
  ModelFixture f = fixture();
  const InstanceEvalInput in = f.input("follower");
  const alula_eval ev = in.eval(0.0, 0.5, ALULA_ANALYSIS_STATIC, 0);
  alula::kernel::Instance& inst = f.instance("follower");
  double out[6];
  alula_message msg{};
  ASSERT_EQ(inst.vt().output(inst.self, &ev, out, &msg), ALULA_OK) << msg.text;
  const double expected[6] = {0, 5, 0, 0, 0, 1};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(out[i], expected[i], 1e-14) << i;
}
