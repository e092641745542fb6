// rigid_attachment: exact reproduction of a finite rigid motion (1 rad about a skew axis
// plus a translation), apply_transpose the exact transpose of apply, weights equal to
// apply, nearest-node choice (ties: lowest index), the refusals.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "mapper_fixture.hpp"

namespace {

using alula::test::ModelFixture;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

struct Mapper : alula::test::MapperFixture {
  Mapper() : MapperFixture("rigid_attachment") {}
};

// Two nodes, each with a triad of offsets of different lengths and orientations (so
// the weights are not trivially 1/4), and seven aero points around them.
struct Clouds {
  VectorXd xs, xa;
  Clouds() {
    const Vector3d nodes[2] = {{0.2, -0.1, 0.05}, {1.3, 0.4, -0.2}};
    const Matrix3d R[2] = {
        Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
        Eigen::AngleAxisd(-1.1, Vector3d(-2, 1, 0.5).normalized()).toRotationMatrix()};
    const double l[2] = {0.1, 0.25};
    xs.resize(24);
    for (int n = 0; n < 2; ++n) {
      xs.segment<3>(12 * n) = nodes[n];
      for (int k = 0; k < 3; ++k)
        xs.segment<3>(12 * n + 3 + 3 * k) = nodes[n] + l[n] * R[n].col(k);
    }
    const double pts[7][3] = {{0.3, 0.0, 0.1},  {0.1, -0.3, 0.0}, {0.5, 0.2, -0.1},
                              {1.2, 0.5, -0.3}, {1.6, 0.1, 0.0},  {1.0, 0.9, 0.2},
                              {0.0, 0.0, 0.0}};
    xa.resize(21);
    for (int p = 0; p < 7; ++p) xa.segment<3>(3 * p) = Vector3d(pts[p]);
  }
};

TEST(RigidAttachment, ReproducesAFiniteRigidMotionExactly) {
  Mapper m;
  const Clouds c;
  ASSERT_EQ(m.build(c.xs, c.xa), ALULA_OK) << m.msg.text;
  // On the reference the map returns the aero points (c solves D c = x_p - x_g).
  EXPECT_LT((m.apply(c.xs, 7) - c.xa).cwiseAbs().maxCoeff(), 1e-15 * 8);
  // 1 rad about the skew axis (1, -2, 0.5) and a translation, applied to the support
  // points: the aero points must follow the same motion. The weights are O(10) at most
  // (the points lie within a few offset lengths of their node) and the coordinates
  // O(1), so the round-off is a few 1e-15; 1e-13 leaves a margin.
  const Matrix3d Q =
      Eigen::AngleAxisd(1.0, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vector3d t(0.7, -1.3, 2.1);
  VectorXd xs = c.xs, expected = c.xa;
  for (int i = 0; i < 8; ++i) xs.segment<3>(3 * i) = Q * c.xs.segment<3>(3 * i) + t;
  for (int p = 0; p < 7; ++p) expected.segment<3>(3 * p) = Q * c.xa.segment<3>(3 * p) + t;
  EXPECT_LT((m.apply(xs, 7) - expected).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(RigidAttachment, TransposeIsExactAndWeightsAgreeWithApply) {
  Mapper m;
  const Clouds c;
  ASSERT_EQ(m.build(c.xs, c.xa), ALULA_OK) << m.msg.text;
  const VectorXd xs = VectorXd::LinSpaced(24, -1.0, 2.0).array().sin();
  const VectorXd fa = VectorXd::LinSpaced(21, 0.5, -3.0).array().cos();
  // f_a . H x_s = H^T f_a . x_s: the same products summed in another order, so equal
  // to a few ulps of the sum of |terms| (~ 50): 1e-13.
  const double lhs = fa.dot(m.apply(xs, 7)), rhs = m.transpose(fa, 8).dot(xs);
  EXPECT_NEAR(lhs, rhs, 1e-13);
  const MatrixXd H = m.weights(7, 8);
  // Each row sums to one (partition of unity: translations reproduced), 4 non-zeros.
  for (int p = 0; p < 7; ++p) {
    EXPECT_NEAR(H.row(p).sum(), 1.0, 1e-14) << p;
    EXPECT_LE((H.row(p).array() != 0.0).count(), 4) << p;
  }
  VectorXd Hx(21);
  for (int cc = 0; cc < 3; ++cc)
    for (int p = 0; p < 7; ++p) {
      double v = 0.0;
      for (int j = 0; j < 8; ++j) v += H(p, j) * xs[3 * j + cc];
      Hx[3 * p + cc] = v;
    }
  EXPECT_LT((Hx - m.apply(xs, 7)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(RigidAttachment, NearestNodeWithTiesToTheLowestIndex) {
  Mapper m;
  const Clouds c;
  ASSERT_EQ(m.build(c.xs, c.xa), ALULA_OK);
  const MatrixXd H = m.weights(7, 8);
  // Points 0..2 and 6 are nearest to node 0 (support 0..3), 3..5 to node 1 (4..7).
  for (int p : {0, 1, 2, 6}) EXPECT_EQ(H.row(p).segment(4, 4).norm(), 0.0) << p;
  for (int p : {3, 4, 5}) EXPECT_EQ(H.row(p).segment(0, 4).norm(), 0.0) << p;
  // A point exactly half-way between two nodes (exact binary coordinates, so the two
  // distances are equal bit for bit) goes to the first.
  VectorXd xs(24);
  for (int n = 0; n < 2; ++n) {
    xs.segment<3>(12 * n) = Vector3d(2.0 * n, 0, 0);
    for (int k = 0; k < 3; ++k)
      xs.segment<3>(12 * n + 3 + 3 * k) =
          Vector3d(2.0 * n, 0, 0) + 0.125 * Vector3d::Unit(k);
  }
  const VectorXd xa = Vector3d(1.0, 0.5, 0.25);
  ASSERT_EQ(m.build(xs, xa), ALULA_OK);
  const MatrixXd H1 = m.weights(1, 8);
  EXPECT_EQ(H1.row(0).segment(4, 4).norm(), 0.0);
  EXPECT_NEAR(H1.row(0).sum(), 1.0, 1e-15);
}

TEST(RigidAttachment, RefusesDegenerateGroupsAndTheNormalLayout) {
  Mapper m;
  Clouds c;
  // Offsets 1 and 3 of node 1 made coplanar with it (offset 3 = offset 1 + offset 2
  // relative to the node).
  c.xs.segment<3>(21) = c.xs.segment<3>(15) + c.xs.segment<3>(18) - c.xs.segment<3>(12);
  EXPECT_EQ(m.build(c.xs, c.xa), ALULA_FATAL);
  EXPECT_NE(std::string(m.msg.text).find("support group 1"), std::string::npos)
      << m.msg.text;
  EXPECT_NE(std::string(m.msg.text).find("coplanar"), std::string::npos);
  // 7 support points are not whole groups of 4.
  EXPECT_EQ(m.build(c.xs.head(21), c.xa), ALULA_FATAL);
  EXPECT_NE(std::string(m.msg.text).find("whole groups"), std::string::npos);
  // points_per_node 3 (aero_coupling's "normal" layout) is refused at create.
  try {
    ModelFixture f(
        {"rigid_attachment"},
        alula::test::mapper_config("rigid_attachment", R"(, "points_per_node": 3)"));
    ADD_FAILURE() << "points_per_node 3 accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("three non-coplanar offsets"), std::string::npos)
        << e.what();
  }
}

}  // namespace
