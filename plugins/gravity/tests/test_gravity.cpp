// gravity: weights and moments by hand, drive scaling, potential energy, the Jacobian
// against central differences and energy conservation together with rigid_body.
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
    {"label": "a", "position": [0, 0, 3]},
    {"label": "b", "position": [1, 0, 0], "orientation": {"axis": [0, 0, 1], "angle": "90*deg"}},
    {"label": "c", "position": [0, 1, 1]}
  ],
  "node_sets": {"all": ["a", "b", "c"]},
  "contributions": [
    {"type": "gravity", "label": "ga", "nodes": ["a"], "masses": [2], "offsets": [0.5, 0, 0]},
    {"type": "gravity", "label": "gb", "nodes": ["b"], "masses": [2], "offsets": [0.5, 0, 0]},
    {"type": "gravity", "label": "timed", "nodes": ["a"], "mass": 2, "drive": "2*t"},
    {"type": "gravity", "label": "set", "nodes": "all", "mass": 1.5,
     "offsets": [0.1, 0.2, -0.3, 0, 0, 0, -0.4, 0.1, 0.25], "acceleration": [1, -2, -9.81]}
  ],
  "analysis": {"type": "check"}
})";

ModelFixture fixture() {
  return ModelFixture({"gravity"}, kConfig);
}

ModelFixture single(const std::string& params) {
  return ModelFixture({"gravity"}, R"({"alula": 1,
    "nodes": [{"label": "a", "position": [0, 0, 0]}, {"label": "b", "position": [1, 0, 0]}],
    "contributions": [{"type": "gravity", )" +
                                       params + R"(}], "analysis": {"type": "check"}})");
}

double potential(ModelFixture& f, const std::string& label, const InstanceEvalInput& in,
                 double t, double lambda) {
  const alula_eval ev = in.eval(t, lambda, ALULA_ANALYSIS_DYNAMIC, 0);
  alula::kernel::Instance& inst = f.instance(label);
  double ke = -1.0, pe = 0.0;
  alula_message msg{};
  EXPECT_EQ(inst.vt().energy(inst.self, &ev, &ke, &pe, &msg), ALULA_OK) << msg.text;
  EXPECT_EQ(ke, 0.0);
  return pe;
}

}  // namespace

// 2 kg at 0.5 m along the node's x axis, node axes global: the weight W = (0, 0, -19.62)
// N enters as -W, its moment c x W = (0, 9.81, 0) N m as -(c x W). At lambda = 0.5 (the
// default drive) both halve.
TEST(Gravity, WeightAndMomentOfAnOffsetMass) {
  ModelFixture f = fixture();
  const InstanceEvalInput in = f.input("ga");
  const VectorXd r = f.residual("ga", in, 0.0, 1.0);
  const double expected[6] = {0, 0, 19.62, 0, -9.81, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r[i], expected[i], 1e-13) << "row " << i;
  const VectorXd half = f.residual("ga", in, 0.0, 0.5, ALULA_ANALYSIS_STATIC);
  EXPECT_LE((half - 0.5 * r).cwiseAbs().maxCoeff(), 1e-14);
}

// The offset turns with the node: 90 deg about z puts it at c = (0, 0.5, 0) m, so
// c x W = (-9.81, 0, 0) N m.
TEST(Gravity, OffsetTurnsWithTheNode) {
  ModelFixture f = fixture();
  const VectorXd r = f.residual("gb", f.input("gb"));
  const double expected[6] = {0, 0, 19.62, 9.81, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r[i], expected[i], 1e-13) << "row " << i;
}

// drive "2*t" at t = 0.25 s scales by 0.5; no offset, no moment.
TEST(Gravity, DriveScalesTheWeight) {
  ModelFixture f = fixture();
  const VectorXd r = f.residual("timed", f.input("timed"), 0.25, 1.0);
  EXPECT_NEAR(r[2], 0.5 * 19.62, 1e-13);
  EXPECT_LE(r.segment<3>(3).cwiseAbs().maxCoeff(), 0.0);
}

// One mass for a node set: three nodes, each 1.5 kg under g = (1, -2, -9.81).
TEST(Gravity, NodeSetWithOneMass) {
  ModelFixture f = fixture();
  const InstanceEvalInput in = f.input("set");
  ASSERT_EQ(in.nodes.size(), 3u);
  const VectorXd r = f.residual("set", in);
  for (int n = 0; n < 3; ++n) {
    EXPECT_NEAR(r[6 * n + 0], -1.5, 1e-14);
    EXPECT_NEAR(r[6 * n + 1], 3.0, 1e-14);
    EXPECT_NEAR(r[6 * n + 2], 14.715, 1e-13);
  }
  // Node c (axes global): c = (-0.4, 0.1, 0.25), W = 1.5 (1, -2, -9.81):
  // -(c x W) = W x c.
  const Vector3d W = 1.5 * Vector3d(1, -2, -9.81), c(-0.4, 0.1, 0.25);
  EXPECT_LE((r.segment<3>(15) - W.cross(c)).cwiseAbs().maxCoeff(), 1e-14);
}

// V = -s m g . (x + c): 2 kg at z = 3 m, g = 9.81 m/s^2 down: 58.86 J, half at lambda
// 0.5.
TEST(Gravity, PotentialEnergy) {
  ModelFixture f = fixture();
  const InstanceEvalInput in = f.input("ga");
  EXPECT_NEAR(potential(f, "ga", in, 0.0, 1.0), 58.86, 1e-12);
  EXPECT_NEAR(potential(f, "ga", in, 0.0, 0.5), 29.43, 1e-12);
}

// Only the moment rows depend on the state, through the rotation of the offsets; the
// hand-written Jacobian lies in the declared block-diagonal pattern (the kernel refuses
// entries outside it) and matches central differences at rotations beyond pi.
TEST(Gravity, JacobianMatchesCentralDifferences) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("set");
  const Vector3d th[3] = {{2.9, -1.7, 1.2}, {-3.3, 0.4, 1.9}, {0.2, 4.1, -0.8}};
  for (std::size_t n = 0; n < 3; ++n) {
    R_of(in.nodes[n]) = rot(th[n]);
    x_of(in.nodes[n]) += Vector3d(0.3, -0.1, 0.2);
    v_of(in.nodes[n]) = Vector3d(0.5, 1, -2);
    w_of(in.nodes[n]) = Vector3d(1, -2, 0.5);
  }
  expect_jacobian_matches(f, "set", in, 1e-7, 0.0, 0.8);
  const alula::kernel::Instance& inst = f.instance("set");
  EXPECT_EQ(inst.info.n_pattern, 27);
}

// With the inertia of rigid_body (same mass and offset) and accelerations solved from
// r_body + r_gravity = 0, T + V is constant: d(T + V)/dt = 0 along the motion, by central
// differences (O(h^2) ~ 1e-10 of the kinetic power here).
TEST(Gravity, EnergyIsConservedWithARigidBody) {
  ModelFixture f({"rigid_body", "gravity"}, R"({"alula": 1,
    "nodes": [{"label": "p", "position": [0.2, -0.3, 1.0]}],
    "contributions": [
      {"type": "rigid_body", "label": "body", "node": "p", "mass": 1.7,
       "offset": [0.3, -0.2, 0.1], "inertia": [0.04, 0.05, 0.03]},
      {"type": "gravity", "label": "weight", "nodes": ["p"], "masses": [1.7],
       "offsets": [0.3, -0.2, 0.1], "acceleration": [0.5, 0, -9.81]}
    ],
    "analysis": {"type": "check"}})");
  InstanceEvalInput in = f.input("body");
  alula_node_state& s = in.nodes[0];
  R_of(s) = rot(Vector3d(2.9, -1.7, 1.2));
  v_of(s) = Vector3d(0.4, 1.1, -0.6);
  w_of(s) = Vector3d(-2.2, 1.3, 3.1);
  // r_body is linear in (a, w_dot): mass matrix from the beta Jacobian.
  const MatrixXd Mm = f.jacobian("body", in, 0.0, 1.0).block(0, 6, 6, 6);
  const VectorXd rhs = f.residual("body", in) + f.residual("weight", in);
  const VectorXd y = Mm.lu().solve(-rhs);
  a_of(s) = y.head<3>();
  wd_of(s) = y.tail<3>();
  ASSERT_LE((f.residual("body", in) + f.residual("weight", in)).norm(), 1e-12);

  auto energy_at = [&](double h) {
    InstanceEvalInput p = in;
    alula_node_state& n = p.nodes[0];
    x_of(n) += h * v_of(n);
    R_of(n) = rot(h * Vector3d(w_of(n))) * R_of(n);
    v_of(n) += h * a_of(n);
    w_of(n) += h * wd_of(n);
    const alula_eval ev = p.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
    double total = 0.0;
    for (const char* label : {"body", "weight"}) {
      alula::kernel::Instance& inst = f.instance(label);
      double ke = 0, pe = 0;
      alula_message msg{};
      EXPECT_EQ(inst.vt().energy(inst.self, &ev, &ke, &pe, &msg), ALULA_OK);
      total += ke + pe;
    }
    return total;
  };
  const double h = 1e-5;
  const double dE = (energy_at(h) - energy_at(-h)) / (2 * h);
  const double power = 1.7 * 9.81 * 1.0;  // order of the weight's power, W
  EXPECT_LE(std::abs(dE), 1e-7 * power) << dE;
}

// Gravity is not balanced, not objective, not invariant: of the physics flags it
// declares none; like every SDK type it may be evaluated concurrently.
TEST(Gravity, DeclaresNoPhysicsFlags) {
  ModelFixture f = fixture();
  EXPECT_EQ(f.instance("set").flags(), ALULA_FLAG_CONCURRENT);
}

TEST(Gravity, RefusesInconsistentParameters) {
  auto refused = [](const std::string& params, const std::string& what) {
    try {
      single(params);
      ADD_FAILURE() << params << " accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(R"("nodes": ["a"], "mass": 1, "masses": [1])", "exactly one");
  refused(R"("nodes": ["a"])", "exactly one");
  refused(R"("nodes": ["a", "b"], "masses": [1])", "1 values for 2 nodes");
  refused(R"("nodes": ["a"], "mass": 1, "offsets": [1, 2])", "3 per node");
  refused(R"("nodes": ["a", "a"], "mass": 1)", "twice");
  EXPECT_NO_THROW(single(R"("nodes": ["a", "b"], "masses": [1, 2])"));
}
