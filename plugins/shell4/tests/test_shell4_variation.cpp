// shell4's hand-written strain variations (shell_variation.hpp) against the dual-number
// differentiation of the strains of shell_strain.hpp, the element's reference
// formulas: the strains, B = de/dq, the forces B^T sigma formed in reverse, and their
// derivative along the nodal rotations with sigma fixed (the geometric stiffness), at
// deformed states of a warped, non-rectangular element, every formulation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "../shell_material.hpp"
#include "../shell_strain.hpp"
#include "../shell_variation.hpp"
#include "alula/rotation.hpp"
#include "model_fixture.hpp"
#include "warped_element.hpp"
// make_geometry() and point_data() are defined in the plugin's source, which the test
// executable does not link: compile that one file in.
#include "../shell_geometry.cpp"

namespace {

using alula::ad::Dual;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using shell4::kEasParameters;
using shell4::kNodalDirections;
using shell4::kNodeDirections;
using shell4::M3;
using shell4::V3;

struct Case {
  shell4::ElementGeometry g;
  std::array<Matrix3d, 4> A;  // R_0n^T t
  std::array<V3<double>, 4> x;
  std::array<M3<double>, 4> R;
  std::array<double, kEasParameters> alpha{};
};

// The element of test_shell4.cpp (node c 0.08 off the plane, node c's reference frame
// turned), deformed: nodes moved and turned by up to ~0.5 rad relative to each other,
// then the whole element turned by `turn` rad.
Case make_case(int seed, double turn) {
  Case c;
  const std::array<Vector3d, 4> X = {Vector3d(0, 0, 0), Vector3d(1.2, 0.1, 0.02),
                                     Vector3d(1.0, 0.9, 0.08),
                                     Vector3d(-0.1, 1.1, -0.03)};
  std::array<Matrix3d, 4> R0;
  for (auto& r : R0) r.setIdentity();
  R0[2] = alula::so3::exp(Vector3d(1, 2, 3).normalized() * 0.7);
  c.g = shell4::make_geometry(X, Vector3d::Zero());
  const Matrix3d Q = alula::so3::exp(Vector3d(1.3, -2.0, 1.1).normalized() * turn);
  for (std::size_t n = 0; n < 4; ++n) {
    const double k = static_cast<double>(n) + 1.0 + 0.37 * seed;
    c.A[n] = R0[n].transpose() * c.g.t;
    c.x[n] = Q * (X[n] + Vector3d(0.03 * k, -0.02 * k * k, 0.05 * std::sin(k)));
    c.R[n] =
        Q * alula::so3::exp(Vector3d(0.2 * std::cos(k), 0.3 * std::sin(2 * k), 0.1 * k)) *
        R0[n];
  }
  for (int k = 0; k < kEasParameters; ++k)
    c.alpha[static_cast<std::size_t>(k)] = 0.01 * std::sin(1.0 + 3.0 * k + seed);
  return c;
}

// The dual of R along the spatial virtual rotations, directions 3n + k (of Dual<12, T>).
template <class D, class T>
std::array<M3<D>, 4> seeded_rotations(const std::array<M3<T>, 4>& R) {
  std::array<M3<D>, 4> Rd;
  for (std::size_t n = 0; n < 4; ++n) {
    for (int i = 0; i < 3; ++i)
      for (int m = 0; m < 3; ++m) Rd[n](i, m) = D(R[n](i, m));
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m < 3; ++m) {
        const V3<T> d = V3<T>(V3<T>::Unit(k)).cross(V3<T>(R[n].col(m)));
        for (int i = 0; i < 3; ++i) Rd[n](i, m).grad[3 * static_cast<int>(n) + k] = d[i];
      }
  }
  return Rd;
}

template <class D, class T>
std::array<V3<D>, 4> seeded_positions(const std::array<V3<T>, 4>& x) {
  std::array<V3<D>, 4> xd;
  for (std::size_t n = 0; n < 4; ++n)
    for (int i = 0; i < 3; ++i) {
      xd[n][i] = D(x[n][i]);
      xd[n][i].grad[3 * static_cast<int>(n) + i] = T(1.0);
    }
  return xd;
}

// The reference: the strains of shell_strain.hpp as Dual<32, T> over the 24 node
// directions and the 8 EAS parameters (the element's former residual path).
template <class T>
std::array<shell4::Strain<Dual<32, T>>, 4> reference_strains(
    const Case& c, const shell4::Formulation& form, const std::array<V3<T>, 4>& x,
    const std::array<M3<T>, 4>& R) {
  using SN = Dual<kNodalDirections, T>;
  using SX = Dual<32, T>;
  const auto xd = seeded_positions<SN>(x);
  const auto Rd = seeded_rotations<SN>(R);
  std::array<SX, kEasParameters> a;
  for (int k = 0; k < kEasParameters; ++k) {
    a[static_cast<std::size_t>(k)] = SX(T(c.alpha[static_cast<std::size_t>(k)]));
    a[static_cast<std::size_t>(k)].grad[kNodeDirections + k] = T(1.0);
  }
  const shell4::OrientationField<SN> f = shell4::orientation_field(Rd, c.A);
  return shell4::gauss_strains<SN, SN, SX>(c.g, form, xd, f, a.data());
}

std::array<shell4::EasRows, 4> eas_of(const shell4::ElementGeometry& g) {
  std::array<shell4::EasRows, 4> e;
  for (std::size_t q = 0; q < 4; ++q) e[q] = shell4::eas_rows(g, g.gauss[q]);
  return e;
}

// A stress state to contract with, of the size of the element's: not the law's (any
// sigma tests the same identities), different at every Gauss point.
std::array<shell4::Strain<double>, 4> some_stresses() {
  std::array<shell4::Strain<double>, 4> s;
  for (std::size_t q = 0; q < 4; ++q)
    for (int i = 0; i < 12; ++i)
      s[q][i] = std::cos(0.7 * i + 1.3 * static_cast<double>(q));
  return s;
}

class Variation : public ::testing::TestWithParam<int> {
 protected:
  shell4::Formulation form() const {
    shell4::Formulation f;
    f.eas = GetParam() == 0 || GetParam() == 1;
    f.ans = GetParam() == 0 || GetParam() == 2;
    return f;
  }
};

// Strains and B against the dual numbers. Tolerance: both are the same formulas in a
// different order (B by the chain rule through the polar factor and log), so rounding
// of O(1) quantities: 1e-12 of the largest entry.
TEST_P(Variation, StrainsAndBMatchTheDualNumbers) {
  const auto eas = eas_of(make_case(0, 0.0).g);
  for (int seed = 0; seed < 3; ++seed) {
    const Case c = make_case(seed, 2.8 * seed);
    const auto ref = reference_strains<double>(c, form(), c.x, c.R);
    shell4::StrainVariations<double> s;
    shell4::strain_variations<double>(c.g, form(), c.x, c.R, c.A,
                                      form().eas ? c.alpha.data() : nullptr, eas, s);
    double scale = 0.0;
    for (std::size_t q = 0; q < 4; ++q)
      for (int i = 0; i < 12; ++i)
        scale = std::max(scale, ref[q][i].grad.cwiseAbs().maxCoeff());
    for (std::size_t q = 0; q < 4; ++q)
      for (int i = 0; i < 12; ++i) {
        EXPECT_NEAR(s.e[q][i], ref[q][i].val, 1e-12) << "gp " << q << " strain " << i;
        for (int d = 0; d < kNodeDirections; ++d)
          EXPECT_NEAR(s.B[q](i, d), ref[q][i].grad[d], 1e-12 * scale)
              << "gp " << q << " strain " << i << " direction " << d;
        if (form().eas) {
          for (int k = 0; k < kEasParameters; ++k)
            EXPECT_NEAR(eas[q](i, k), ref[q][i].grad[kNodeDirections + k], 1e-12 * scale);
        }
      }
  }
}

// The reverse forces sum B^T sigma against the dual numbers' B, and the state's
// strains; tolerance as above, relative to the largest force.
TEST_P(Variation, ReverseForcesAreBTransposeSigma) {
  const auto sigma = some_stresses();
  for (int seed = 0; seed < 3; ++seed) {
    const Case c = make_case(seed, 2.8 * seed);
    const auto eas = eas_of(c.g);
    const double* alpha = form().eas ? c.alpha.data() : nullptr;
    const auto ref = reference_strains<double>(c, form(), c.x, c.R);
    Eigen::Matrix<double, kNodeDirections, 1> f_ref =
        Eigen::Matrix<double, 24, 1>::Zero();
    for (std::size_t q = 0; q < 4; ++q)
      for (int i = 0; i < 12; ++i) f_ref += sigma[q][i] * ref[q][i].grad.head<24>();
    shell4::ElementState<double> st;
    shell4::element_state<double>(c.g, form(), c.x, c.R, c.A, alpha, eas, st);
    std::array<double, kNodeDirections> f{};
    shell4::add_node_forces<double>(c.g, form(), st, sigma, f.data());
    const double scale = f_ref.cwiseAbs().maxCoeff();
    for (int d = 0; d < kNodeDirections; ++d)
      EXPECT_NEAR(f[static_cast<std::size_t>(d)], f_ref[d], 1e-12 * scale) << "row " << d;
    for (std::size_t q = 0; q < 4; ++q)
      for (int i = 0; i < 12; ++i) EXPECT_NEAR(st.e[q][i], ref[q][i].val, 1e-12);
  }
}

// The geometric stiffness: d(B^T sigma)/d theta_j with sigma fixed, one Dual<12> pass
// of the reverse forces, against nested duals of the reference strains (outer dual
// over the 12 rotations, as the element's former Jacobian): the pass over the whole
// state in duals (element_state()) and the element's, seeded from the double pass
// (seeded_element_state()). Tolerance: second derivatives through the polar factor's
// iteration, 1e-10 of the largest entry; the two passes are the same derivatives by
// two routes (the polar iteration in duals against omega), 1e-12 of each other.
TEST_P(Variation, GeometricStiffnessMatchesNestedDuals) {
  using S = Dual<kNodalDirections>;
  const auto sigma = some_stresses();
  for (int seed = 0; seed < 3; ++seed) {
    const Case c = make_case(seed, 2.8 * seed);
    const auto eas = eas_of(c.g);
    std::array<V3<S>, 4> xs;
    for (std::size_t n = 0; n < 4; ++n)
      for (int i = 0; i < 3; ++i) xs[n][i] = S(c.x[n][i]);
    const auto Rs = seeded_rotations<S>(c.R);
    const auto ref = reference_strains<S>(c, form(), xs, Rs);
    Eigen::Matrix<double, kNodeDirections, kNodalDirections> G_ref =
        Eigen::Matrix<double, kNodeDirections, kNodalDirections>::Zero();
    for (std::size_t q = 0; q < 4; ++q)
      for (int i = 0; i < 12; ++i)
        for (int d = 0; d < kNodeDirections; ++d)
          G_ref.row(d) += sigma[q][i] * ref[q][i].grad[d].grad.transpose();
    shell4::ElementState<S> st;
    shell4::element_state<S>(c.g, form(), c.x, Rs, c.A, nullptr, eas, st);
    std::array<S, kNodeDirections> f{};
    shell4::add_node_forces<S>(c.g, form(), st, sigma, f.data());
    shell4::StrainVariations<double> v;
    shell4::strain_variations<double>(c.g, form(), c.x, c.R, c.A,
                                      form().eas ? c.alpha.data() : nullptr, eas, v);
    shell4::ElementState<S> ss;
    shell4::seeded_element_state<S>(form(), v, c.R, c.A, ss);
    std::array<S, kNodeDirections> fs{};
    shell4::add_node_forces<S>(c.g, form(), ss, sigma, fs.data());
    const double scale = G_ref.cwiseAbs().maxCoeff();
    for (int d = 0; d < kNodeDirections; ++d)
      for (int j = 0; j < kNodalDirections; ++j) {
        const auto dd = static_cast<std::size_t>(d);
        EXPECT_NEAR(f[dd].grad[j], G_ref(d, j), 1e-10 * scale)
            << "row " << d << " rotation " << j;
        EXPECT_NEAR(fs[dd].grad[j], G_ref(d, j), 1e-10 * scale)
            << "seeded: row " << d << " rotation " << j;
        EXPECT_NEAR(fs[dd].grad[j], f[dd].grad[j], 1e-12 * scale)
            << "seeded against duals: row " << d << " rotation " << j;
      }
  }
}

// The element's whole stiffness through the C boundary (the plugin's grouped blocks,
// shell_stiffness.hpp, and its geometric pass) against the tangent assembled here from
// the reference formulas: sum_gp det J (B^T D B + (dB/dtheta)^T sigma), B from
// Dual<32> strains, the geometric part from the nested duals of the test above, its
// rotation-position block the transpose of its position-rotation one. The element is
// make_case()'s (same nodes, node c's frame turned) as a config, without inertia.
// Tolerance: the geometric part's 1e-10 of the largest entry (above); the material
// part agrees to rounding.
TEST_P(Variation, ElementStiffnessIsTheReferenceTangent) {
  using S = Dual<kNodalDirections>;
  static const char* names[] = {"eas_ans", "eas", "ans", "displacement"};
  const double E = 2.0e5, nu = 0.3, h = 0.05;
  alula::test::ModelFixture f(
      {"shell4"}, warped_element_config(R"(, "formulation": ")" +
                                        std::string(names[GetParam()]) + R"(")"));
  const shell4::Mat12 D = shell4::isotropic_plate(E, nu, h, 5.0 / 6.0, 1.0, 1.0);
  const int ne = form().eas ? kEasParameters : 0;
  for (int seed = 0; seed < 3; ++seed) {
    const Case c = make_case(seed, 2.8 * seed);
    auto in = f.input("s");
    for (std::size_t n = 0; n < 4; ++n) {
      Eigen::Map<Vector3d>(in.nodes[n].x) = c.x[n];
      Eigen::Map<Matrix3d>(in.nodes[n].R) = c.R[n];
    }
    for (int k = 0; k < ne; ++k)
      in.q[static_cast<std::size_t>(k)] = c.alpha[static_cast<std::size_t>(k)];
    const Eigen::MatrixXd J = f.jacobian("s", in, 1.0, 0.0);
    // Reference, rows and columns: the 24 node directions (6n + i), then the EAS ones.
    const auto ref = reference_strains<double>(c, form(), c.x, c.R);
    std::array<shell4::Strain<double>, 4> sigma;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(24 + ne, 24 + ne);
    for (std::size_t q = 0; q < 4; ++q) {
      const double w = c.g.gauss[q].det_J;
      Eigen::Matrix<double, 12, 32> B;
      shell4::Strain<double> e;
      for (int i = 0; i < 12; ++i) {
        B.row(i) = ref[q][i].grad.transpose();
        e[i] = ref[q][i].val;
      }
      sigma[q] = w * D * e;
      const Eigen::MatrixXd Bq = B.leftCols(24 + ne);
      K += w * Bq.transpose() * D * Bq;
    }
    std::array<V3<S>, 4> xs;
    for (std::size_t n = 0; n < 4; ++n)
      for (int i = 0; i < 3; ++i) xs[n][i] = S(c.x[n][i]);
    const auto refd = reference_strains<S>(c, form(), xs, seeded_rotations<S>(c.R));
    for (std::size_t q = 0; q < 4; ++q)
      for (int i = 0; i < 12; ++i)
        for (int d = 0; d < kNodeDirections; ++d)
          for (int j = 0; j < kNodalDirections; ++j) {
            const double g = sigma[q][i] * refd[q][i].grad[d].grad[j];
            const int col = 6 * (j / 3) + 3 + j % 3;
            K(d, col) += g;
            if (d % 6 < 3) K(col, d) += g;
          }
    const double scale = K.cwiseAbs().maxCoeff();
    ASSERT_EQ(J.rows(), 24 + ne);
    ASSERT_EQ(J.cols(), 48 + ne);
    for (int r = 0; r < 24 + ne; ++r)
      for (int cc = 0; cc < 48 + ne; ++cc) {
        const bool node = cc < 48;
        const bool pose = node && cc % 12 < 6;
        const double expect = !node  ? K(r, 24 + cc - 48)
                              : pose ? K(r, 6 * (cc / 12) + cc % 12)
                                     : 0.0;
        EXPECT_NEAR(J(r, cc), expect, 1e-10 * scale)
            << "seed " << seed << " row " << r << " column " << cc;
      }
  }
}

std::string formulation_name(const ::testing::TestParamInfo<int>& info) {
  const char* names[] = {"eas_ans", "eas", "ans", "displacement"};
  return names[info.param];
}

INSTANTIATE_TEST_SUITE_P(Shell4, Variation, ::testing::Values(0, 1, 2, 3),
                         formulation_name);

}  // namespace
