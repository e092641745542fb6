// nodal_force: dead and follower loads by hand, drive scaling, the follower stiffness
// against central differences and the per-instance objectivity flag.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "alula/rotation.hpp"
#include "model_fixture.hpp"

namespace {

using alula::kernel::InstanceEvalInput;
using alula::test::ModelFixture;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

Eigen::Map<Vector3d> x_of(alula_node_state& s) {
  return Eigen::Map<Vector3d>(s.x);
}
Eigen::Map<Vector3d> v_of(alula_node_state& s) {
  return Eigen::Map<Vector3d>(s.v);
}
Eigen::Map<Vector3d> w_of(alula_node_state& s) {
  return Eigen::Map<Vector3d>(s.w);
}
Eigen::Map<Vector3d> a_of(alula_node_state& s) {
  return Eigen::Map<Vector3d>(s.a);
}
Eigen::Map<Vector3d> wd_of(alula_node_state& s) {
  return Eigen::Map<Vector3d>(s.w_dot);
}
Eigen::Map<Matrix3d> R_of(alula_node_state& s) {
  return Eigen::Map<Matrix3d>(s.R);
}
Matrix3d rot(const Vector3d& theta) {
  return alula::so3::exp(theta);
}

// Central differences of an instance's residual: the columns of dF/dy (x, theta, v, w)
// or, with rates, of dF/dy' (a and w_dot, in the velocity columns). Orientation columns
// perturb spatially, R <- exp(h e_k) R, as the kernel's theta_delta.
MatrixXd central_differences(ModelFixture& f, const std::string& label,
                             const InstanceEvalInput& in, bool rates, double h,
                             double t = 0.0, double lambda = 1.0) {
  const VectorXd f0 = f.residual(label, in, t, lambda);
  const auto nn = static_cast<int>(in.nodes.size());
  MatrixXd J = MatrixXd::Zero(f0.size(), 12 * nn);
  for (int n = 0; n < nn; ++n) {
    for (int c = rates ? 6 : 0; c < 12; ++c) {
      auto at = [&](double s) {
        InstanceEvalInput p = in;
        alula_node_state& st = p.nodes[static_cast<std::size_t>(n)];
        const int k = c % 3;
        switch (c / 3) {
          case 0:
            x_of(st)[k] += s;
            break;
          case 1:
            R_of(st) = rot(s * Vector3d::Unit(k)) * R_of(st);
            break;
          case 2:
            (rates ? a_of(st) : v_of(st))[k] += s;
            break;
          default:
            (rates ? wd_of(st) : w_of(st))[k] += s;
            break;
        }
        return f.residual(label, p, t, lambda);
      };
      J.col(12 * n + c) = (at(h) - at(-h)) / (2.0 * h);
    }
  }
  return J;
}

// The exact (AD or hand-written) Jacobian against central differences, for dF/dy,
// dF/dy' and their combination alpha dF/dy + beta dF/dy'.
//
// Tolerance: with h = 1e-6 the truncation error is h^2/6 |F'''| ~ 1e-13 |F|-scale and
// the round-off eps |F| / h ~ 2e-10 |F|-scale, so 1e-7 of the largest entry (plus the
// same absolute floor) leaves a margin of 100 above both and still catches any wrong
// term, which is of the size of the entries themselves.
void expect_jacobian_matches(ModelFixture& f, const std::string& label,
                             const InstanceEvalInput& in, double tol = 1e-7,
                             double t = 0.0, double lambda = 1.0) {
  const double h = 1e-6;
  const MatrixXd Jy = f.jacobian(label, in, 1.0, 0.0, t, lambda);
  const MatrixXd Jr = f.jacobian(label, in, 0.0, 1.0, t, lambda);
  const MatrixXd Dy = central_differences(f, label, in, false, h, t, lambda);
  const MatrixXd Dr = central_differences(f, label, in, true, h, t, lambda);
  const double scale = 1.0 + std::max(Dy.cwiseAbs().maxCoeff(), Dr.cwiseAbs().maxCoeff());
  EXPECT_LE((Jy - Dy).cwiseAbs().maxCoeff(), tol * scale) << "dF/dy\n"
                                                          << Jy << "\nvs\n"
                                                          << Dy;
  EXPECT_LE((Jr - Dr).cwiseAbs().maxCoeff(), tol * scale) << "dF/dy'\n"
                                                          << Jr << "\nvs\n"
                                                          << Dr;
  const MatrixXd J = f.jacobian(label, in, 0.7, 3.0, t, lambda);
  EXPECT_LE((J - (0.7 * Jy + 3.0 * Jr)).cwiseAbs().maxCoeff(), 1e-12 * scale);
}

// Every node quantity rotated by Q (positions about the global origin).
InstanceEvalInput rotated(const InstanceEvalInput& in, const Matrix3d& Q) {
  InstanceEvalInput r = in;
  for (auto& s : r.nodes) {
    x_of(s) = Q * x_of(s);
    R_of(s) = Q * R_of(s);
    v_of(s) = Q * v_of(s);
    w_of(s) = Q * w_of(s);
    a_of(s) = Q * a_of(s);
    wd_of(s) = Q * wd_of(s);
  }
  return r;
}

// ALULA_FLAG_OBJECTIVE: r(Q state) = Q r(state), force and moment rows alike.
void expect_objective(ModelFixture& f, const std::string& label,
                      const InstanceEvalInput& in) {
  const Matrix3d Q = rot(Vector3d(1.1, -2.3, 1.7));  // 3.1 rad
  const VectorXd r = f.residual(label, in), rq = f.residual(label, rotated(in, Q));
  VectorXd expected = r;
  for (Eigen::Index k = 0; k + 3 <= r.size(); k += 3)
    expected.segment<3>(k) = Q * r.segment<3>(k);
  EXPECT_LE((rq - expected).cwiseAbs().maxCoeff(),
            1e-12 * (1.0 + r.cwiseAbs().maxCoeff()));
}

}  // namespace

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
