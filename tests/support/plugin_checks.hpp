// Checks shared by the plugin tests: state accessors, generic non-trivial states, the
// Jacobian against central differences (spatial rotation perturbations R <- exp(h e_k)
// R), and the objectivity check.
#pragma once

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

// Central differences of an instance's residual: the columns of dF/dy (x, theta, v, w,
// then the internal unknowns q) or, with rates, of dF/dy' (a and w_dot, in the
// velocity columns, and q_dot). Orientation columns
// perturb spatially, R <- exp(h e_k) R, as the kernel's theta_delta.
MatrixXd central_differences(ModelFixture& f, const std::string& label,
                             const InstanceEvalInput& in, bool rates, double h,
                             double t = 0.0, double lambda = 1.0) {
  const VectorXd f0 = f.residual(label, in, t, lambda);
  const auto nn = static_cast<int>(in.nodes.size());
  const auto ni = static_cast<int>(in.q.size());
  MatrixXd J = MatrixXd::Zero(f0.size(), 12 * nn + ni);
  // Internal unknowns: q (dF/dy) or q_dot (dF/dy').
  for (int k = 0; k < ni; ++k) {
    auto at = [&](double s) {
      InstanceEvalInput p = in;
      (rates ? p.q_dot : p.q)[static_cast<std::size_t>(k)] += s;
      return f.residual(label, p, t, lambda);
    };
    J.col(12 * nn + k) = (at(h) - at(-h)) / (2.0 * h);
  }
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
[[maybe_unused]] void expect_objective(ModelFixture& f, const std::string& label,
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
