// shell4: exact Jacobians against central differences, rigid invariance under finite
// rotations, objectivity, the patch tests on a distorted 2x2 mesh (linearised about the
// reference), the seed's lumped inertia scheme, parameter validation, and the first and
// second derivatives of the polar factor (the element's average triad), and the
// constitutive-law contract of ShellLaw.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "../orientation_field.hpp"
#include "../shell_material.hpp"
#include "alula/errors.hpp"
#include "alula/rotation.hpp"
#include "model_fixture.hpp"
#include "plugin_checks.hpp"
#include "warped_element.hpp"

namespace {

// A deformed state: every node moved and turned (relative rotations up to ~0.5 rad),
// then the whole element turned by 2.8 rad; velocities and rates non-zero; q random.
InstanceEvalInput deformed(ModelFixture& f) {
  InstanceEvalInput in = f.input("s");
  const Matrix3d Q = rot(Vector3d(1.3, -2.0, 1.1).normalized() * 2.8);
  for (std::size_t n = 0; n < in.nodes.size(); ++n) {
    alula_node_state& s = in.nodes[n];
    const double k = static_cast<double>(n) + 1.0;
    x_of(s) = Q * (x_of(s) + Vector3d(0.03 * k, -0.02 * k * k, 0.05 * std::sin(k)));
    R_of(s) =
        Q * rot(Vector3d(0.2 * std::cos(k), 0.3 * std::sin(2 * k), 0.1 * k)) * R_of(s);
    v_of(s) = Vector3d(0.3, -0.1 * k, 0.2);
    w_of(s) = Vector3d(-0.4 * k, 0.5, 0.1);
    a_of(s) = Vector3d(0.7, 0.2, -0.3 * k);
    wd_of(s) = Vector3d(0.1, -0.6, 0.2 * k);
  }
  for (std::size_t k = 0; k < in.q.size(); ++k) {
    in.q[k] = 0.01 * std::sin(1.0 + 3.0 * static_cast<double>(k));
    in.q_dot[k] = 0.1 * std::cos(static_cast<double>(k));
  }
  return in;
}

InstanceEvalInput at_rest_copy(InstanceEvalInput in) {
  for (auto& s : in.nodes) {
    v_of(s).setZero();
    w_of(s).setZero();
    a_of(s).setZero();
    wd_of(s).setZero();
  }
  return in;
}

class Formulations : public ::testing::TestWithParam<std::string> {};

// Tolerance: expect_jacobian_matches' 1e-7 of the largest entry (its comment derives
// it from h = 1e-6 central differences).
TEST_P(Formulations, JacobianMatchesCentralDifferencesAtADeformedState) {
  ModelFixture f({"shell4"}, warped_element_config(R"(, "formulation": ")" + GetParam() +
                                                   R"(", "density": 900)"));
  expect_jacobian_matches(f, "s", deformed(f));
}

TEST_P(Formulations, ConsistentMassJacobianMatchesCentralDifferences) {
  ModelFixture f({"shell4"},
                 warped_element_config(R"(, "formulation": ")" + GetParam() +
                                       R"(", "density": 900, "mass": "consistent")"));
  expect_jacobian_matches(f, "s", deformed(f));
}

INSTANTIATE_TEST_SUITE_P(Shell4, Formulations,
                         ::testing::Values("eas_ans", "eas", "ans", "displacement"));

// An unstrained element moved rigidly, by a finite rotation beyond pi: no forces. The
// bound is rounding: forces of a 1e-3 strain are ~1e-3 E h = 10, so 1e-9 absolute is
// 1e-10 of a small deformation's forces.
TEST(Shell4, RigidMotionOfTheUnstrainedElementGivesNoForces) {
  ModelFixture f({"shell4"}, warped_element_config(""));
  InstanceEvalInput in = f.input("s");
  const Matrix3d Q = rot(Vector3d(0.4, -0.8, 0.3).normalized() * 3.9);
  for (auto& s : in.nodes) {
    x_of(s) = Q * x_of(s) + Vector3d(2.0, -1.0, 0.5);
    R_of(s) = Q * R_of(s);
  }
  EXPECT_LE(f.residual("s", in).cwiseAbs().maxCoeff(), 1e-9);
}

// Objectivity: the nodal forces of a deformed element turn with a superposed rigid
// rotation, unchanged in magnitude (the EAS rows are scalars and do not change).
TEST(Shell4, ForcesOfADeformedElementRotateWithIt) {
  ModelFixture f({"shell4"}, warped_element_config(""));
  const InstanceEvalInput in = at_rest_copy(deformed(f));
  const Matrix3d Q = rot(Vector3d(1.1, -2.3, 1.7));  // 3.1 rad
  const VectorXd r = f.residual("s", in), rq = f.residual("s", rotated(in, Q));
  VectorXd expected = r;
  for (int k = 0; k < 24; k += 3) expected.segment<3>(k) = Q * r.segment<3>(k);
  ASSERT_GT(r.head<24>().norm(), 1.0);
  EXPECT_LE((rq - expected).cwiseAbs().maxCoeff(), 1e-10 * r.cwiseAbs().maxCoeff());
}

// ----------------------------------------------------------------- patch tests

using Vec6 = Eigen::Matrix<double, 6, 1>;

// A distorted 2x2 patch on [0,2]^2 (interior node off-centre, edge nodes off their
// midpoints): the 8 boundary nodes follow an exact linear field, the interior node and
// the EAS parameters are solved from the element stiffness at the reference.
struct Patch {
  static constexpr const char* kLabels[9] = {"n00", "n10", "n20", "n01", "n11",
                                             "n21", "n02", "n12", "n22"};
  static constexpr double kX[9][2] = {{0, 0},   {0.9, 0},    {2, 0},
                                      {0, 0.8}, {1.1, 0.85}, {2, 1.2},
                                      {0, 2},   {1.15, 2},   {2, 2}};
  static constexpr int kElements[4][4] = {
      {0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7, 6}, {4, 5, 8, 7}};
  static constexpr double kE = 1.0e6, kNu = 0.25, kH = 0.01;

  ModelFixture f;
  Patch() : f({"shell4"}, config()) {}

  static std::string config() {
    std::string s = R"({"alula": 1, "nodes": [)";
    for (int n = 0; n < 9; ++n)
      s += std::string(n ? "," : "") + R"({"label": ")" + kLabels[n] +
           R"(", "position": [)" + std::to_string(kX[n][0]) + "," +
           std::to_string(kX[n][1]) + ",0]}";
    s += R"(], "contributions": [)";
    for (int e = 0; e < 4; ++e) {
      s += std::string(e ? "," : "") + R"({"type": "shell4", "label": "e)" +
           std::to_string(e) + R"(", "nodes": [)";
      for (int k = 0; k < 4; ++k)
        s += std::string(k ? "," : "") + "\"" + kLabels[kElements[e][k]] + "\"";
      s += R"(], "thickness": 0.01, "young_modulus": 1e6, "poisson_ratio": 0.25,
            "material_axis": [1, 0, 0]})";
    }
    return s + R"(], "analysis": {"type": "check"}})";
  }

  // The patch's stiffness at the reference: 6 dofs per node (x, theta), then the 8 EAS
  // parameters of each element.
  MatrixXd stiffness() {
    const int n_dof = 9 * 6 + 4 * 8;
    MatrixXd K = MatrixXd::Zero(n_dof, n_dof);
    for (int e = 0; e < 4; ++e) {
      const std::string label = "e" + std::to_string(e);
      const MatrixXd J =
          f.jacobian(label, f.input(label), 1.0, 0.0, 0.0, 1.0, ALULA_ANALYSIS_STATIC);
      auto dof_row = [&](int r) {
        return r < 24 ? 6 * kElements[e][r / 6] + r % 6 : 54 + 8 * e + r - 24;
      };
      auto dof_col = [&](int c) {
        return c < 48 ? (c % 12 < 6 ? 6 * kElements[e][c / 12] + c % 12 : -1)
                      : 54 + 8 * e + c - 48;
      };
      for (int r = 0; r < J.rows(); ++r)
        for (int c = 0; c < J.cols(); ++c)
          if (dof_col(c) >= 0) K(dof_row(r), dof_col(c)) += J(r, c);
    }
    return K;
  }

  // Stress resultants of element e (membrane 3, moments 3, shears 2, in global axes:
  // material_axis x), linearised: the derivative at s = 0 of the outputs at the nodal
  // field s u(x, y) (positions + u[0..2], rotations exp(u[3..5]) R0). The odd part of
  // +-s removes the even geometric terms, Richardson with 2s the s^3 ones; with strains
  // ~1e-4 the remainder is ~1e-16 and the round-off eps / 1e-4 ~ 2e-12 relative.
  Eigen::Matrix<double, 8, 1> outputs(int e, const std::function<Vec6(double, double)>& u,
                                      double s) {
    auto at = [&](double k) {
      const std::string label = "e" + std::to_string(e);
      InstanceEvalInput in = f.input(label);
      for (auto& st : in.nodes) {
        const Vec6 d = k * s * u(x_of(st)[0], x_of(st)[1]);
        x_of(st) += d.head<3>();
        R_of(st) = rot(d.tail<3>()) * R_of(st);
      }
      const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_STATIC, 0);
      alula::kernel::Instance& inst = f.instance(label);
      Eigen::Matrix<double, 8, 1> out = Eigen::Matrix<double, 8, 1>::Zero();
      alula_message msg{};
      EXPECT_EQ(inst.vt().output(inst.self, &ev, out.data(), &msg), ALULA_OK) << msg.text;
      return out;
    };
    // odd(k) = s L + k^2 s^3 c + ...: (4 odd(1) - odd(2)) / 3 = s L + O(s^5).
    const auto odd = [&](double k) -> Eigen::Matrix<double, 8, 1> {
      return (0.5 / k) * (at(k) - at(-k));
    };
    return (4.0 * odd(1.0) - odd(2.0)) / (3.0 * s);
  }

  // Solves K u = f_ext for the interior node (6 dofs) and the 32 EAS parameters with
  // the boundary nodes at u_exact; returns the interior node's 6 values.
  Eigen::Matrix<double, 6, 1> solve(
      const std::function<Eigen::Matrix<double, 6, 1>(double, double)>& exact,
      const Eigen::Matrix<double, 6, 1>& interior_load) {
    const int n_dof = 9 * 6 + 4 * 8;
    const MatrixXd K = stiffness();
    VectorXd u = VectorXd::Zero(n_dof);
    std::vector<int> free;
    for (int n = 0; n < 9; ++n) {
      if (n == 4) {
        for (int c = 0; c < 6; ++c) free.push_back(24 + c);
        continue;
      }
      u.segment<6>(6 * n) = exact(kX[n][0], kX[n][1]);
    }
    for (int k = 54; k < n_dof; ++k) free.push_back(k);
    const auto nf = static_cast<int>(free.size());
    MatrixXd Kff(nf, nf);
    VectorXd rhs(nf);
    const VectorXd Ku = K * u;
    for (int i = 0; i < nf; ++i) {
      rhs[i] = (free[i] < 30 ? interior_load[free[i] - 24] : 0.0) - Ku[free[i]];
      for (int j = 0; j < nf; ++j) Kff(i, j) = K(free[i], free[j]);
    }
    const VectorXd uf = Kff.fullPivLu().solve(rhs);
    return uf.head<6>();
  }
};

// Tolerance 1e-10 relative: the solve is a dense LU of a 38x38 system with condition
// ~1e6 (EAS and drilling rows), so rounding stays near 1e-16 * 1e6.
// Also: every element's stress resultants are the exact constant ones (the plate
// conventions of shell4's README), to 1e-10 of the largest.
void expect_patch_exact(const std::function<Vec6(double, double)>& exact,
                        const Eigen::Matrix<double, 8, 1>& resultants) {
  Patch p;
  const Vec6 u = p.solve(exact, Vec6::Zero());
  const Vec6 ue = exact(Patch::kX[4][0], Patch::kX[4][1]);
  EXPECT_LE((u - ue).cwiseAbs().maxCoeff(), 1e-10 * ue.cwiseAbs().maxCoeff())
      << u.transpose() << "\n"
      << ue.transpose();
  for (int e = 0; e < 4; ++e) {
    const Eigen::Matrix<double, 8, 1> o = p.outputs(e, exact, 0.1);
    EXPECT_LE((o - resultants).cwiseAbs().maxCoeff(),
              1e-10 * resultants.cwiseAbs().maxCoeff())
        << "element " << e << "\n"
        << o.transpose() << "\n"
        << resultants.transpose();
  }
}

constexpr double kC = Patch::kE * Patch::kH / (1.0 - Patch::kNu * Patch::kNu);
constexpr double kD = kC * Patch::kH * Patch::kH / 12.0;
constexpr double kG = Patch::kE / (2.0 * (1.0 + Patch::kNu));

TEST(Shell4Patch, ConstantMembraneStrain) {
  const double a = 1e-3, b = 2e-4, c = -3e-4, d = 5e-4;
  auto exact = [&](double x, double y) {
    Vec6 u;
    u << a * x + b * y, c * x + d * y, 0, 0, 0, 0.5 * (c - b);
    return u;
  };
  Eigen::Matrix<double, 8, 1> n;
  n << kC * (a + Patch::kNu * d), kC * (d + Patch::kNu * a), kG * Patch::kH * (b + c), 0,
      0, 0, 0, 0;
  expect_patch_exact(exact, n);
}

TEST(Shell4Patch, ConstantBendingMoment) {
  const double kx = 1e-3, ky = -4e-4, kxy = 3e-4;
  auto exact = [&](double x, double y) {
    Vec6 u;
    const double w = 0.5 * (kx * x * x + ky * y * y) + kxy * x * y;
    u << 0, 0, w, ky * y + kxy * x, -(kx * x + kxy * y), 0;
    return u;
  };
  // Mxx = -D (w,xx + nu w,yy), Myy = -D (w,yy + nu w,xx), Mxy = -D (1 - nu) w,xy.
  Eigen::Matrix<double, 8, 1> m;
  m << 0, 0, 0, -kD * (kx + Patch::kNu * ky), -kD * (ky + Patch::kNu * kx),
      -kD * (1.0 - Patch::kNu) * kxy, 0, 0;
  expect_patch_exact(exact, m);
}

// A constant transverse shear gamma = (gx, gy) (w linear, no rotation): every element of
// the distorted patch reproduces it exactly, Q = alpha G h gamma at its Gauss points
// with no membrane force or moment, and the interior node feels no transverse force.
// A constant shear with no moment gradient is not an equilibrium of the plate (it needs
// a body couple, whose ANS-consistent nodal values are the element's own), so this is
// the exact-reproduction form of the test (outputs: Patch::outputs).
TEST(Shell4Patch, ConstantTransverseShear) {
  Patch p;
  const double gx = 1e-3, gy = -6e-4;
  const double G = Patch::kE / (2.0 * (1.0 + Patch::kNu));
  const double Qx = 5.0 / 6.0 * G * Patch::kH * gx, Qy = 5.0 / 6.0 * G * Patch::kH * gy;
  auto field = [&](double x, double y) {
    Vec6 u;
    u << 0, 0, gx * x + gy * y, 0, 0, 0;
    return u;
  };
  for (int e = 0; e < 4; ++e) {
    const Eigen::Matrix<double, 8, 1> o = p.outputs(e, field, 0.1);
    // membrane (3), moments (3), shears (2), element frame = global (material_axis x).
    EXPECT_LE(o.head<6>().cwiseAbs().maxCoeff(), 1e-10 * std::abs(Qx)) << o.transpose();
    EXPECT_NEAR(o[6], Qx, 1e-10 * std::abs(Qx)) << "element " << e;
    EXPECT_NEAR(o[7], Qy, 1e-10 * std::abs(Qx)) << "element " << e;
  }
  // Transverse force on the interior node from the linearised patch: zero.
  const int n_dof = 9 * 6 + 4 * 8;
  VectorXd u = VectorXd::Zero(n_dof);
  for (int n = 0; n < 9; ++n) u[6 * n + 2] = gx * Patch::kX[n][0] + gy * Patch::kX[n][1];
  const VectorXd r = p.stiffness() * u;
  EXPECT_LE(std::abs(r[6 * 4 + 2]), 1e-10 * std::abs(Qx)) << r.segment<6>(24).transpose();
}

// -------------------------------------------------------------- polar factor

// The polar factor of duals (the average triad) takes its derivative from Newton's
// iteration, exact once the value has converged (orientation_field.hpp): its first and
// second derivatives against central differences, h = 1e-5 (truncation ~h^2 |d3U| and
// rounding ~1e-16 / h, both ~1e-10 here). M is a rotation times a non-symmetric
// perturbation of the identity, det M > 0.
Matrix3d polar_test_matrix(double scale, int seed) {
  Matrix3d E;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) E(i, j) = std::sin(1.7 * (3 * j + i) + 0.9 * seed);
  return scale * E;
}

TEST(Shell4Polar, DualDerivativeMatchesCentralDifferences) {
  using D = alula::ad::Dual<9>;
  const Matrix3d M =
      rot(Vector3d(0.3, -1.1, 0.7)) * (Matrix3d::Identity() + polar_test_matrix(0.3, 0));
  shell4::M3<D> Md;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) Md(i, j) = D::variable(M(i, j), 3 * j + i);
  const shell4::M3<D> U = shell4::polar_rotation<D>(Md);
  const Matrix3d Uv = shell4::polar_rotation<double>(M);
  EXPECT_LE((alula::ad::values(U) - Uv).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((Uv.transpose() * Uv - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
  const Matrix3d P = Uv.transpose() * M;
  EXPECT_LE((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-14);
  const double h = 1e-5;
  for (int k = 0; k < 9; ++k) {
    Matrix3d dM = Matrix3d::Zero();
    dM(k % 3, k / 3) = h;
    const Matrix3d fd = (shell4::polar_rotation<double>(M + dM) -
                         shell4::polar_rotation<double>(M - dM)) /
                        (2.0 * h);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(U(i, j).grad[k], fd(i, j), 1e-9)
            << "entry " << i << j << " dir " << k;
  }
}

// Nested duals, M(eps, delta) = M + eps_k A_k + delta_l B_l with eps inner and delta
// outer: the mixed second derivatives against central differences along B of the
// first derivatives along A (single duals), and both kinds of first derivative.
TEST(Shell4Polar, NestedDualSecondDerivativesMatchDifferencesOfFirstDerivatives) {
  using Inner = alula::ad::Dual<2>;
  using D2 = alula::ad::Dual<3, Inner>;
  using D1 = alula::ad::Dual<3>;
  const Matrix3d M =
      rot(Vector3d(-0.8, 0.4, 1.9)) * (Matrix3d::Identity() + polar_test_matrix(0.25, 1));
  const Matrix3d A[3] = {polar_test_matrix(1.0, 2), polar_test_matrix(1.0, 3),
                         polar_test_matrix(1.0, 4)};
  const Matrix3d B[2] = {polar_test_matrix(1.0, 5), polar_test_matrix(1.0, 6)};
  // The polar factor at Mx and its first derivatives along A.
  auto first = [&](const Matrix3d& Mx) {
    shell4::M3<D1> Md;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        Md(i, j) = D1(Mx(i, j));
        for (int k = 0; k < 3; ++k) Md(i, j).grad[k] = A[k](i, j);
      }
    return shell4::polar_rotation<D1>(Md);
  };
  shell4::M3<D2> Md;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      Inner v(M(i, j));
      for (int l = 0; l < 2; ++l) v.grad[l] = B[l](i, j);
      Md(i, j) = D2(v);
      for (int k = 0; k < 3; ++k) Md(i, j).grad[k] = Inner(A[k](i, j));
    }
  const shell4::M3<D2> U = shell4::polar_rotation<D2>(Md);
  const shell4::M3<D1> U1 = first(M);
  const double h = 1e-5;
  for (int l = 0; l < 2; ++l) {
    const shell4::M3<D1> Up = first(M + h * B[l]), Um = first(M - h * B[l]);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(U(i, j).val.grad[l], (Up(i, j).val - Um(i, j).val) / (2.0 * h), 1e-9)
            << "entry " << i << j << " outer " << l;
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(U(i, j).grad[k].val, U1(i, j).grad[k], 1e-13);
          EXPECT_NEAR(U(i, j).grad[k].grad[l],
                      (Up(i, j).grad[k] - Um(i, j).grad[k]) / (2.0 * h), 1e-9)
              << "entry " << i << j << " inner " << k << " outer " << l;
        }
      }
  }
}

// The errors are recoverable for duals too.
TEST(Shell4Polar, ReflectedMeanIsRecoverableForDuals) {
  using D = alula::ad::Dual<2>;
  shell4::M3<D> M = shell4::M3<D>::Identity();
  M(2, 2) = D(-1.0);
  EXPECT_THROW(shell4::polar_rotation<D>(M), alula::Recoverable);
}

// ------------------------------------------------------------------- inertia

// The seed's lumped scheme (validation.md) on a structured 2x2 mesh of spacings dx, dy:
// the mass matrix block of each node, dF/d(a, w_dot) at rest, assembled over the
// elements around it, is that of a rigid body of mass rho h dX dY, centre offset dx/4
// (dy/4) inwards on a boundary, inertia m (dY^2, dX^2, dX^2 + dY^2) / 12 about it.
TEST(Shell4Inertia, LumpedMassIsTheSeedScheme) {
  const double dx = 0.4, dy = 0.3, rho = 2700.0, h = 2e-3;
  std::string cfg = R"({"alula": 1, "nodes": [)";
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      cfg += std::string(i + j ? "," : "") + R"({"label": "n)" + std::to_string(i) +
             std::to_string(j) + R"(", "position": [)" + std::to_string(i * dx) + "," +
             std::to_string(j * dy) + ",0]}";
  cfg += R"(], "contributions": [)";
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      auto n = [&](int a, int b) {
        return "\"n" + std::to_string(i + a) + std::to_string(j + b) + "\"";
      };
      cfg += std::string(i + j ? "," : "") + R"({"type": "shell4", "label": "e)" +
             std::to_string(i) + std::to_string(j) + R"(", "nodes": [)" + n(0, 0) + "," +
             n(1, 0) + "," + n(1, 1) + "," + n(0, 1) +
             R"(], "thickness": 2e-3, "young_modulus": 7e10, "poisson_ratio": 0.3,
              "density": 2700})";
    }
  cfg += R"(], "analysis": {"type": "check"}})";
  ModelFixture f({"shell4"}, cfg);
  // Node (i, j) -> its 6x6 mass block (rows F, M; columns a, w_dot).
  std::map<std::pair<int, int>, Eigen::Matrix<double, 6, 6>> M;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const std::string label = "e" + std::to_string(i) + std::to_string(j);
      const MatrixXd J = f.jacobian(label, f.input(label), 0.0, 1.0);
      const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      for (int k = 0; k < 4; ++k) {
        auto& B = M.try_emplace({i + corner[k][0], j + corner[k][1]},
                                Eigen::Matrix<double, 6, 6>::Zero())
                      .first->second;
        Eigen::Matrix<double, 6, 6> b;
        b << J.block<3, 3>(6 * k, 12 * k + 6), J.block<3, 3>(6 * k, 12 * k + 9),
            J.block<3, 3>(6 * k + 3, 12 * k + 6), J.block<3, 3>(6 * k + 3, 12 * k + 9);
        B += b;
      }
    }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const bool bx = i == 0 || i == 2, by = j == 0 || j == 2;
      const double dX = bx ? dx / 2 : dx, dY = by ? dy / 2 : dy;
      const double m = rho * h * dX * dY;
      const Vector3d c((i == 0   ? 1
                        : i == 2 ? -1
                                 : 0) *
                           dx / 4,
                       (j == 0   ? 1
                        : j == 2 ? -1
                                 : 0) *
                           dy / 4,
                       0.0);
      const Matrix3d Jcm =
          (m / 12.0) *
          Vector3d(dY * dY, dX * dX, dX * dX + dY * dY).asDiagonal().toDenseMatrix();
      const Matrix3d Jo =
          Jcm + m * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
      Eigen::Matrix<double, 6, 6> expected;
      expected << m * Matrix3d::Identity(), -m * alula::so3::skew(c),
          m * alula::so3::skew(c), Jo;
      // Rounding only: the quadrant integrals are exact (2x2 Gauss of cubic integrands).
      EXPECT_LE((M[{i, j}] - expected).cwiseAbs().maxCoeff(), 1e-13 * m)
          << "node " << i << j << "\n"
          << M[{i, j}] << "\nvs\n"
          << expected;
    }
}

// The constitutive-law contract (shell_material.hpp) that any ShellLaw must meet, on the
// isotropic plate of seed eq. 16: resultants = dW/de and tangent = d resultants/de by
// central differences, and the analytic membrane values. W is quadratic, so central
// differences have no truncation error: what is left is rounding, eps |W| / step ~ 1e-12
// of the largest resultant here; 1e-8 leaves margin.
TEST(Shell4Law, LinearLawMeetsTheLawContract) {
  const double E = 2.0e5, nu = 0.3, h = 0.05;
  const shell4::LinearShellLaw law(shell4::isotropic_plate(E, nu, h, 5.0 / 6.0, 1.0));
  shell4::Vec12 e;
  e << 0.011, -0.004, 0.002, 0.003, -0.007, 0.001, 0.05, -0.02, 0.01, 0.03, 0.04, -0.06;
  const shell4::Vec12 s = law.resultants(e);
  const shell4::Mat12 D = law.tangent(e);
  const double scale = s.cwiseAbs().maxCoeff(), step = 1e-4;
  EXPECT_EQ(law.energy_density(shell4::Vec12::Zero()), 0.0);
  for (int i = 0; i < 12; ++i) {
    shell4::Vec12 ep = e, em = e;
    ep[i] += step;
    em[i] -= step;
    const double dW = (law.energy_density(ep) - law.energy_density(em)) / (2 * step);
    EXPECT_NEAR(s[i], dW, 1e-8 * scale) << "resultant " << i;
    const shell4::Vec12 ds = (law.resultants(ep) - law.resultants(em)) / (2 * step);
    EXPECT_LE((D.col(i) - ds).cwiseAbs().maxCoeff(), 1e-8 * D.cwiseAbs().maxCoeff())
        << "tangent column " << i;
  }
  // Uniaxial membrane strain eps_11 = a: n_11 = C a, n_22 = nu C a, W = C a^2 / 2 with
  // C = E h / (1 - nu^2) (seed eq. 16).
  const double C = E * h / (1 - nu * nu), a = 0.01;
  shell4::Vec12 u = shell4::Vec12::Zero();
  u[0] = a;
  EXPECT_NEAR(law.resultants(u)[0], C * a, 1e-12 * C * a);
  EXPECT_NEAR(law.resultants(u)[4], nu * C * a, 1e-12 * C * a);
  EXPECT_NEAR(law.energy_density(u), 0.5 * C * a * a, 1e-12 * C * a * a);
}

}  // namespace
