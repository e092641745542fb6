// Checks every holonomic constraint plugin owes the kernel, measured from outside
// through the C boundary (shared by the tests of clamp, spherical_hinge, revolute_hinge
// and total_joint; it is test code, not part of any plugin):
//
//   - G = dg/d(x, theta_delta) by central differences, rotating a node's orientation as
//     R -> exp(h e_k) R (spatial virtual rotation, alula/abi.h);
//   - the level-0 Jacobian (and the level-1 one) against central differences of the
//     whole residual, reaction rows included, and their d/dy' (beta) parts zero;
//   - the node rows against G^T lambda;
//   - the level-1 and level-2 constraint rows against the first and second time
//     derivatives of g along a motion x(t) = x + v t + a t^2/2,
//     R(t) = exp(w t + w_dot t^2/2) R, estimated by Richardson-extrapolated central
//     differences. That R(t) has R'(0) = [w x] R and, since
//     exp(P) = I + P + P^2/2 + O(t^3) with P = [(w t + w_dot t^2/2) x],
//     R''(0) = ([w_dot x] + [w x]^2) R: the first two derivatives of a motion with
//     angular velocity w and angular acceleration w_dot, all that g' and g'' see.
//
// Tolerances (the constants below), for states with |x|, |offsets| ~ 1 and rates ~ 1:
//   - central differences with h = 1e-5: truncation h^2 |f'''| / 6 ~ 1e-10 |f'''|,
//     round-off ~ eps |f| / h ~ 1e-11 |f|; kGradientTol = 1e-7 (relative to the
//     largest entry, at least 1) leaves a wide margin for |f'''| ~ 10..100 (measured
//     errors: below 1e-9);
//   - time derivatives from steps h and h / 2 combined (Richardson, error
//     O((omega h)^4) relative for a motion or drive of angular frequency omega),
//     round-off ~ 4 eps |g| / (h/2)^2, and the kernel's drive derivatives
//     (Ridders-extrapolated differences, ~1e-10): with the default h = 3e-3 for
//     omega ~ 1 rad/s, (omega h)^4 ~ 1e-10 and round-off ~ 2e-10 |g|, so
//     kTimeTol = 1e-7 relative (measured: below 1e-9). A faster motion passes a
//     smaller h, omega h ~ 1e-2 (not much less: round-off grows as 1 / h^2).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string>

#include "alula/rotation.hpp"
#include "model_fixture.hpp"

namespace alula::test::constraints {

using kernel::InstanceEvalInput;

inline constexpr double kGradientTol = 1e-7;
inline constexpr double kTimeTol = 1e-7;

inline Vec3 x_of(const alula_node_state& s) {
  return Eigen::Map<const Vec3>(s.x);
}
inline Mat3 R_of(const alula_node_state& s) {
  return Eigen::Map<const Mat3>(s.R);
}
inline void set_pose(alula_node_state& s, const Vec3& x, const Mat3& R) {
  Eigen::Map<Vec3>(s.x) = x;
  Eigen::Map<Mat3>(s.R) = R;
}
inline void set_motion(alula_node_state& s, const Vec3& v, const Vec3& w, const Vec3& a,
                       const Vec3& w_dot) {
  Eigen::Map<Vec3>(s.v) = v;
  Eigen::Map<Vec3>(s.w) = w;
  Eigen::Map<Vec3>(s.a) = a;
  Eigen::Map<Vec3>(s.w_dot) = w_dot;
}

// One constraint instance of a fixture, evaluated at chosen states.
struct Probe {
  ModelFixture& fixture;
  std::string label;

  int nn(const InstanceEvalInput& in) const { return static_cast<int>(in.nodes.size()); }
  int m(const InstanceEvalInput& in) const { return static_cast<int>(in.q.size()); }

  Eigen::VectorXd residual(const InstanceEvalInput& in, double t, int level = 0) const {
    return fixture.residual(label, in, t, 1.0, ALULA_ANALYSIS_DYNAMIC, level);
  }
  Eigen::VectorXd g(const InstanceEvalInput& in, double t) const {
    return residual(in, t).tail(m(in));
  }
  Eigen::MatrixXd jacobian(const InstanceEvalInput& in, double t, int level,
                           double alpha = 1.0, double beta = 0.0) const {
    return fixture.jacobian(label, in, alpha, beta, t, 1.0, ALULA_ANALYSIS_DYNAMIC,
                            level);
  }

  // The state with column `col` (local numbering: 12 n + c, then 12 nn + k) moved by s.
  InstanceEvalInput perturbed(const InstanceEvalInput& in, int col, double s) const {
    InstanceEvalInput p = in;
    const int n_node_cols = 12 * nn(in);
    if (col >= n_node_cols) {
      p.q[static_cast<std::size_t>(col - n_node_cols)] += s;
      return p;
    }
    alula_node_state& nd = p.nodes[static_cast<std::size_t>(col / 12)];
    const int c = col % 12, k = c % 3;
    switch (c / 3) {
      case 0:
        nd.x[k] += s;
        break;
      case 1:
        set_pose(nd, x_of(nd), so3::exp(Vec3(s * Vec3::Unit(k))) * R_of(nd));
        break;
      case 2:
        nd.v[k] += s;
        break;
      default:
        nd.w[k] += s;
        break;
    }
    return p;
  }

  // d(residual at `level`)/d(column) by central differences, every local column.
  Eigen::MatrixXd residual_gradient_fd(const InstanceEvalInput& in, double t, int level,
                                       double h = 1e-5) const {
    const int rows = 6 * nn(in) + m(in), cols = 12 * nn(in) + m(in);
    Eigen::MatrixXd D(rows, cols);
    for (int c = 0; c < cols; ++c)
      D.col(c) = (residual(perturbed(in, c, h), t, level) -
                  residual(perturbed(in, c, -h), t, level)) /
                 (2 * h);
    return D;
  }

  // G (m x 6 nn, columns 6 n + c: position c < 3, spatial rotation c >= 3).
  Eigen::MatrixXd gradient_fd(const InstanceEvalInput& in, double t) const {
    const Eigen::MatrixXd D = residual_gradient_fd(in, t, 0);
    Eigen::MatrixXd G(m(in), 6 * nn(in));
    for (int n = 0; n < nn(in); ++n)
      G.middleCols(6 * n, 6) = D.block(6 * nn(in), 12 * n, m(in), 6);
    return G;
  }

  // The state moved along its motion by dt (second order, see the top of the file).
  static InstanceEvalInput moved(const InstanceEvalInput& in, double dt) {
    InstanceEvalInput s = in;
    for (auto& nd : s.nodes) {
      const Vec3 v = Eigen::Map<const Vec3>(nd.v), w = Eigen::Map<const Vec3>(nd.w);
      const Vec3 a = Eigen::Map<const Vec3>(nd.a), wd = Eigen::Map<const Vec3>(nd.w_dot);
      set_pose(nd, x_of(nd) + dt * v + 0.5 * dt * dt * a,
               so3::exp(Vec3(dt * w + 0.5 * dt * dt * wd)) * R_of(nd));
    }
    return s;
  }

  // dg/dt and d2g/dt2 along the motion at time t (Richardson on h, h/2).
  std::pair<Eigen::VectorXd, Eigen::VectorXd> time_derivatives_fd(
      const InstanceEvalInput& in, double t, double h = 3e-3) const {
    auto diffs = [&](double s) {
      const Eigen::VectorXd gp = g(moved(in, s), t + s), gm = g(moved(in, -s), t - s);
      const Eigen::VectorXd g0 = g(in, t);
      return std::make_pair(Eigen::VectorXd((gp - gm) / (2 * s)),
                            Eigen::VectorXd((gp - 2 * g0 + gm) / (s * s)));
    };
    const auto [d1h, d2h] = diffs(h);
    const auto [d1s, d2s] = diffs(h / 2);
    return {(4 * d1s - d1h) / 3, (4 * d2s - d2h) / 3};
  }
};

// |a - b| entrywise within tol (1 + max |b|).
inline ::testing::AssertionResult close(const Eigen::MatrixXd& a,
                                        const Eigen::MatrixXd& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "sizes differ";
  const double scale = 1.0 + b.cwiseAbs().maxCoeff();
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "max error " << err << " > " << tol * scale << "\nactual\n"
         << a << "\nexpected\n"
         << b;
}

// Every generic check at one state and time: the Jacobians of levels 0 and 1 against
// differences of the residual (and their d/dy' parts zero), the reaction rows against G^T
// lambda, the level-1 and level-2 rows against time derivatives along the motion, and the
// node rows unchanged across levels. h_time: the time step of the differences along the
// motion (see the tolerances above).
inline void check_constraint(const Probe& p, const InstanceEvalInput& in, double t,
                             double h_time = 3e-3) {
  const int nn = p.nn(in), m = p.m(in);
  SCOPED_TRACE(p.label + " at t = " + std::to_string(t));

  const Eigen::MatrixXd J0 = p.jacobian(in, t, 0);
  EXPECT_TRUE(close(J0, p.residual_gradient_fd(in, t, 0), kGradientTol)) << "level 0";
  const Eigen::MatrixXd J1 = p.jacobian(in, t, 1);
  EXPECT_TRUE(close(J1, p.residual_gradient_fd(in, t, 1), kGradientTol)) << "level 1";
  // No row depends on accelerations or multiplier rates: the beta part is exactly zero.
  EXPECT_EQ(p.jacobian(in, t, 0, 0.0, 1.0).cwiseAbs().maxCoeff(), 0.0)
      << "level 0, d/dy'";
  EXPECT_EQ(p.jacobian(in, t, 1, 0.0, 1.0).cwiseAbs().maxCoeff(), 0.0)
      << "level 1, d/dy'";

  const Eigen::MatrixXd G = p.gradient_fd(in, t);
  const Eigen::VectorXd lambda = Eigen::Map<const Eigen::VectorXd>(in.q.data(), m);
  const Eigen::VectorXd r0 = p.residual(in, t, 0);
  EXPECT_TRUE(close(r0.head(6 * nn), G.transpose() * lambda, kGradientTol))
      << "reactions";

  const auto [d1, d2] = p.time_derivatives_fd(in, t, h_time);
  const Eigen::VectorXd r1 = p.residual(in, t, 1), r2 = p.residual(in, t, 2);
  EXPECT_TRUE(close(r1.tail(m), d1, kTimeTol)) << "level 1 rows";
  EXPECT_TRUE(close(r2.tail(m), d2, kTimeTol)) << "level 2 rows";
  EXPECT_TRUE(close(r1.head(6 * nn), r0.head(6 * nn), 1e-14)) << "level 1 node rows";
  EXPECT_TRUE(close(r2.head(6 * nn), r0.head(6 * nn), 1e-14)) << "level 2 node rows";
}

}  // namespace alula::test::constraints
