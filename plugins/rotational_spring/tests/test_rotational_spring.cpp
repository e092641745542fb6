// rotational_spring: moments by hand (with the tangent operator), the seed pitch spring,
// work conjugacy (left form), the relative rate, exact Jacobians, flags and user laws.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "alula/rotation.hpp"
#include "model_fixture.hpp"

#include "plugin_checks.hpp"

namespace {

const char* kConfig = R"({
  "alula": 1,
  "nodes": [{"label": "p", "position": [0, 0, 0]}, {"label": "q", "position": [1, 0, 0]}],
  "contributions": [
    {"type": "rotational_spring", "label": "z", "node1": "p", "node2": "q", "axes": "z",
     "stiffness": [2]},
    {"type": "rotational_spring", "label": "x", "node1": "p", "node2": "q", "axes": "x",
     "stiffness": [5], "damping": [1]},
    {"type": "rotational_spring", "label": "xyz", "node1": "p", "node2": "q",
     "stiffness": [1, 1, 2]},
    {"type": "rotational_spring", "label": "pitch", "node1": "p", "node2": "q", "axes": "y",
     "stiffness": [1.0], "damping": [5e-3]},
    {"type": "rotational_spring", "label": "offsets", "node1": "p", "node2": "q",
     "orientation1": [0.3, -0.2, 0.5], "orientation2": [-0.4, 0.1, 0.2], "axes": "xz",
     "stiffness": [3, 1.5], "damping": [0.2, 0.05]},
    {"type": "rotational_spring", "label": "unstressed", "node1": "p", "node2": "q",
     "orientation1": [0.3, -0.2, 0.5], "orientation2": [0.3, -0.2, 0.5],
     "stiffness": [3, 2, 1], "damping": [0.1]}
  ],
  "analysis": {"type": "check"}
})";

ModelFixture fixture() {
  return ModelFixture({"rotational_spring"}, kConfig);
}

// The inverse tangent operator and its transpose, written out independently of the SDK:
// Gamma^{-1} u = u - 1/2 phi x u + e phi x (phi x u), e = (1 - (t/2) cot(t/2)) / t^2.
double coef_e(const Vector3d& phi) {
  const double t = phi.norm();
  return (1.0 - 0.5 * t / std::tan(0.5 * t)) / (t * t);
}
Vector3d gamma_inv(const Vector3d& phi, const Vector3d& u) {
  return u - 0.5 * phi.cross(u) + coef_e(phi) * phi.cross(phi.cross(u));
}
Vector3d gamma_inv_T(const Vector3d& phi, const Vector3d& u) {
  return u + 0.5 * phi.cross(u) + coef_e(phi) * phi.cross(phi.cross(u));
}

// Node rotations beyond pi with a relative hinge rotation phi (no offsets).
void set_pair(InstanceEvalInput& in, const Vector3d& phi) {
  const Matrix3d R1 = rot(Vector3d(2.9, -1.7, 1.2));  // |theta| = 3.58 rad
  R_of(in.nodes[0]) = R1;
  R_of(in.nodes[1]) = R1 * rot(phi);
}

// A generic state: both nodes beyond pi, relative rotation of 2.4 rad in hinge axes.
void set_generic(InstanceEvalInput& in, const Vector3d& q1 = Vector3d(0.3, -0.2, 0.5),
                 const Vector3d& q2 = Vector3d(-0.4, 0.1, 0.2)) {
  const Matrix3d R1 = rot(Vector3d(2.9, -1.7, 1.2));
  R_of(in.nodes[0]) = R1;
  R_of(in.nodes[1]) = R1 * rot(q1) * rot(Vector3d(1.2, -1.6, 1.3)) * rot(q2).transpose();
  for (std::size_t n = 0; n < 2; ++n) {
    const double k = n == 0 ? 1.0 : -0.7;
    x_of(in.nodes[n]) += Vector3d(0.3, -0.2, 0.4) * k;
    v_of(in.nodes[n]) = Vector3d(0.4, 1.1, -0.6) * k;
    w_of(in.nodes[n]) = Vector3d(-2.2, 1.3, 3.1) * k;
    a_of(in.nodes[n]) = Vector3d(1.5, -0.3, 0.8);
    wd_of(in.nodes[n]) = Vector3d(0.7, 2.4, -1.9);
  }
}

struct HingeOut {
  Vector3d phi, phi_dot, M;
};
HingeOut output(ModelFixture& f, const std::string& label, const InstanceEvalInput& in) {
  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  alula::kernel::Instance& inst = f.instance(label);
  double v[9];
  alula_message msg{};
  EXPECT_EQ(inst.vt().output(inst.self, &ev, v, &msg), ALULA_OK) << msg.text;
  return {Vector3d(v[0], v[1], v[2]), Vector3d(v[3], v[4], v[5]),
          Vector3d(v[6], v[7], v[8])};
}
double potential(ModelFixture& f, const std::string& label, const InstanceEvalInput& in) {
  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  alula::kernel::Instance& inst = f.instance(label);
  double ke = -1, pe = 0;
  alula_message msg{};
  EXPECT_EQ(inst.vt().energy(inst.self, &ev, &ke, &pe, &msg), ALULA_OK) << msg.text;
  EXPECT_EQ(ke, 0.0);
  return pe;
}

}  // namespace

// 0.3 rad about z: phi = (0, 0, 0.3) and Gamma^{-T} phi = phi, so node 2 supplies the
// restoring moment k phi = (0, 0, 0.6) N m and node 1 the opposite; a hinge sprung only
// about x carries nothing.
TEST(RotationalSpring, SingleAxisByHand) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("z");
  R_of(in.nodes[1]) = rot(Vector3d(0, 0, 0.3));
  const VectorXd r = f.residual("z", in);
  const double expected[12] = {0, 0, 0, 0, 0, -0.6, 0, 0, 0, 0, 0, 0.6};
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(r[i], expected[i], 1e-15) << "row " << i;
  EXPECT_EQ(f.residual("x", in).cwiseAbs().maxCoeff(), 0.0);
}

// phi = (0.6, 0, 0.8) (|phi| = 1), k = (1, 1, 2): M = (0.6, 0, 1.6) N m is not parallel
// to phi, and the node moment A Gamma^{-T} M = M + 1/2 phi x M + e phi x (phi x M),
// e = 1 - cot(1/2) / 2 = 0.0847561..., is (0.6325464, -0.24, 1.5755902) N m.
TEST(RotationalSpring, TangentOperatorByHand) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("xyz");
  const Vector3d phi(0.6, 0, 0.8);
  R_of(in.nodes[1]) = rot(phi);
  const VectorXd r = f.residual("xyz", in);
  const Vector3d M(0.6, 0, 1.6);
  const Vector3d m = gamma_inv_T(phi, M);
  EXPECT_NEAR(m[0], 0.63254636, 1e-8);
  EXPECT_NEAR(m[1], -0.24, 1e-15);
  EXPECT_NEAR(m[2], 1.57559023, 1e-8);
  EXPECT_LE((r.segment<3>(9) - m).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((r.segment<3>(3) + m).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE(r.segment<3>(0).norm() + r.segment<3>(6).norm(), 0.0);  // no forces
  // V = 1/2 (0.36 + 2 * 0.64) = 0.82 J.
  EXPECT_NEAR(potential(f, "xyz", in), 0.82, 1e-14);
}

// The seed's pitch spring (1 N m/rad, 5e-3 N m s/rad about y) pitched 0.2 rad at
// 0.4 rad/s, inside a common node rotation beyond pi: M_y = 0.2 + 5e-3 * 0.4 = 0.202
// N m in hinge axes, R1 (0, 0.202, 0) globally.
TEST(RotationalSpring, PitchSpringOfTheSeed) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("pitch");
  set_pair(in, Vector3d(0, 0.2, 0));
  const Matrix3d R1 = R_of(in.nodes[0]);
  w_of(in.nodes[1]) = R1 * Vector3d(0, 0.4, 0);
  const VectorXd r = f.residual("pitch", in);
  const Vector3d m = R1 * Vector3d(0, 0.202, 0);
  EXPECT_LE((r.segment<3>(9) - m).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((r.segment<3>(3) + m).cwiseAbs().maxCoeff(), 1e-14);
  const HingeOut h = output(f, "pitch", in);
  EXPECT_NEAR(h.phi[1], 0.2, 1e-14);
  EXPECT_NEAR(h.phi_dot[1], 0.4, 1e-14);
  EXPECT_NEAR(h.M[1], 0.202, 1e-14);
}

// Work conjugacy, the left (spatial) form: with w = 0 the node moments are the
// derivatives of V = 1/2 sum k_i phi_i^2 with respect to spatial rotations,
// dV/dtheta_2 = A Gamma^{-T}(phi) M = -dV/dtheta_1. The material-form alternative
// A Gamma^{-1}(phi) M is measurably different at this state, so the check decides.
// Central differences of V with h = 1e-6: error ~ 1e-10 of the moments.
TEST(RotationalSpring, MomentsAreWorkConjugateToSpatialRotations) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("offsets");
  set_generic(in);
  for (auto& s : in.nodes) w_of(s).setZero();
  const VectorXd r = f.residual("offsets", in);
  const double h = 1e-6;
  for (int n = 0; n < 2; ++n)
    for (int k = 0; k < 3; ++k) {
      auto V = [&](double s) {
        InstanceEvalInput p = in;
        R_of(p.nodes[static_cast<std::size_t>(n)]) =
            rot(s * Vector3d::Unit(k)) * R_of(p.nodes[static_cast<std::size_t>(n)]);
        return potential(f, "offsets", p);
      };
      EXPECT_NEAR(r[6 * n + 3 + k], (V(h) - V(-h)) / (2 * h), 1e-8) << n << " " << k;
    }
  const HingeOut o = output(f, "offsets", in);
  const Matrix3d A = R_of(in.nodes[0]) * rot(Vector3d(0.3, -0.2, 0.5));
  EXPECT_LE((A * gamma_inv_T(o.phi, o.M) - r.segment<3>(9)).norm(), 1e-13);
  EXPECT_GT((A * gamma_inv(o.phi, o.M) - r.segment<3>(9)).norm(), 0.1);
  EXPECT_GT(o.phi.norm(), 2.0);
}

// phi_dot = Gamma^{-1}(phi) A^T (w2 - w1) is the rate of phi along the motion
// R_i(s) = exp(w_i s) R_i (central differences, O(h^2) ~ 1e-10).
TEST(RotationalSpring, RelativeRateIsTheDerivativeOfTheRelativeRotation) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("offsets");
  set_generic(in);
  auto phi_at = [&](double s) {
    InstanceEvalInput p = in;
    for (auto& st : p.nodes) R_of(st) = rot(s * Vector3d(w_of(st))) * R_of(st);
    return output(f, "offsets", p).phi;
  };
  const double h = 1e-5;
  const Vector3d rate = (phi_at(h) - phi_at(-h)) / (2 * h);
  const HingeOut o = output(f, "offsets", in);
  EXPECT_LE((o.phi_dot - rate).cwiseAbs().maxCoeff(), 1e-8) << o.phi_dot.transpose();
  // Sprung axes x, z: M = (3 phi_x + 0.2 phi_dot_x, 0, 1.5 phi_z + 0.05 phi_dot_z).
  EXPECT_NEAR(o.M[0], 3 * o.phi[0] + 0.2 * o.phi_dot[0], 1e-14);
  EXPECT_EQ(o.M[1], 0.0);
  EXPECT_NEAR(o.M[2], 1.5 * o.phi[2] + 0.05 * o.phi_dot[2], 1e-14);
}

TEST(RotationalSpring, JacobianMatchesCentralDifferences) {
  ModelFixture f = fixture();
  for (const char* label : {"offsets", "pitch", "xyz", "unstressed"}) {
    SCOPED_TRACE(label);
    InstanceEvalInput in = f.input(label);
    set_generic(in);
    expect_jacobian_matches(f, label, in);
  }
}

// Declared flags: objective and balanced everywhere; rigid-invariant only where the
// reference is unstressed (equal hinge frames), and there a rigid motion of the
// reference carries no moment.
TEST(RotationalSpring, ObjectiveBalancedRigidInvariant) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("offsets");
  set_generic(in);
  expect_objective(f, "offsets", in);
  const VectorXd r = f.residual("offsets", in);
  EXPECT_LE((r.segment<3>(3) + r.segment<3>(9)).norm(), 1e-14 * r.norm());

  EXPECT_FALSE(f.instance("offsets").flags() & ALULA_FLAG_RIGID_INVARIANT);
  EXPECT_TRUE(f.instance("unstressed").flags() & ALULA_FLAG_RIGID_INVARIANT);
  EXPECT_TRUE(f.instance("z").flags() & ALULA_FLAG_RIGID_INVARIANT);
  InstanceEvalInput m = f.input("unstressed");
  const Matrix3d Q = rot(Vector3d(1.1, -2.3, 1.7));
  for (auto& s : m.nodes) {
    x_of(s) = Q * x_of(s) + Vector3d(1, 2, 3);
    R_of(s) = Q * R_of(s);
    w_of(s) = Vector3d(1.5, -0.7, 2.2);
  }
  EXPECT_LE(f.residual("unstressed", m).cwiseAbs().maxCoeff(), 1e-13);
}

// A user law through the host's expression service: M_i = f(phi_i, phi_dot_i) on every
// chosen axis, its Jacobian exact to the service's gradient (Ridders, ~1e-10 relative:
// far inside the differences' 1e-7), and the potential of its elastic part f(theta, 0).
TEST(RotationalSpring, UserTorqueExpression) {
  const std::string config = R"({"alula": 1,
    "constants": {"k3": 0.3},
    "nodes": [{"label": "p", "position": [0, 0, 0]}, {"label": "q", "position": [1, 0, 0]}],
    "contributions": [{"type": "rotational_spring", "label": "law", "node1": "p",
      "node2": "q", "torque": "2*theta + k3*theta^3 + 0.01*theta_dot"}],
    "analysis": {"type": "check"}})";
  std::optional<ModelFixture> fx;
  try {
    fx.emplace(std::initializer_list<std::string>{"rotational_spring"}, config);
  } catch (const std::exception& e) {
    if (std::string(e.what()).find("user-expression service") != std::string::npos)
      GTEST_SKIP() << "the kernel provides no expression service yet: " << e.what();
    throw;
  }
  ModelFixture& f = *fx;
  InstanceEvalInput in = f.input("law");
  const Vector3d phi(0.6, 0, 0.8);
  R_of(in.nodes[1]) = rot(phi);
  // M = (2 0.6 + 0.3 0.216, 0, 2 0.8 + 0.3 0.512) = (1.2648, 0, 1.7536) N m.
  const VectorXd r = f.residual("law", in);
  const Vector3d M(1.2648, 0, 1.7536);
  EXPECT_LE((r.segment<3>(9) - gamma_inv_T(phi, M)).cwiseAbs().maxCoeff(), 1e-13);
  // V = sum (phi_i^2 + 0.075 phi_i^4) = 0.36972 + 0.67072 J (quadrature exact: cubic).
  EXPECT_NEAR(potential(f, "law", in), 1.04044, 1e-13);
  set_generic(in, Vector3d::Zero(), Vector3d::Zero());
  expect_jacobian_matches(f, "law", in);
}

TEST(RotationalSpring, RefusesInconsistentParameters) {
  auto refused = [](const std::string& params, const std::string& what) {
    try {
      ModelFixture({"rotational_spring"}, R"({"alula": 1,
        "nodes": [{"label": "p", "position": [0, 0, 0]}, {"label": "q", "position": [1, 0, 0]}],
        "contributions": [{"type": "rotational_spring", "node1": "p", "node2": "q", )" +
                                              params +
                                              R"(}], "analysis": {"type": "check"}})");
      ADD_FAILURE() << params << " accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(R"("axes": "xz", "stiffness": [1, 2, 3])", "takes 1 value or 2");
  refused(R"("axes": "xz", "stiffness": [1], "damping": [1, 2, 3])",
          "takes 1 value or 2");
  refused(R"("damping": [1])", "give 'stiffness'");
  refused(R"("stiffness": [1], "torque": "theta")", "not both");
}
