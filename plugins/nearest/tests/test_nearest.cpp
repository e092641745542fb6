// nearest through the C boundary: the choice against brute force, ties to the lowest
// index (and so frame invariance on a lattice full of exact ties), the transpose and
// partition of unity, degenerate clouds, the refusals, first-order convergence of a
// smooth field, and the build time at 10^4 points.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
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
  Mapper() : MapperFixture("nearest") {}
  // The support point each aero point took (its row's only non-zero).
  std::vector<Eigen::Index> chosen(Eigen::Index na, Eigen::Index ns) {
    const MatrixXd H = weights(na, ns);
    std::vector<Eigen::Index> c(na);
    for (Eigen::Index p = 0; p < na; ++p) {
      EXPECT_EQ(H.row(p).sum(), 1.0) << p;
      EXPECT_EQ((H.row(p).array() != 0.0).count(), 1) << p;
      H.row(p).maxCoeff(&c[p]);
    }
    return c;
  }
};

VectorXd random_cloud(Eigen::Index n, unsigned seed, double scale = 1.0) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd x(3 * n);
  for (Eigen::Index i = 0; i < 3 * n; ++i) x[i] = u(g);
  return x;
}

using alula::test::moved;

const Matrix3d kQ =
    Eigen::AngleAxisd(M_PI / 6, Vector3d(1, -2, 0.7).normalized()).toRotationMatrix();
const Vector3d kT(0.7, -1.3, 2.1);

TEST(Nearest, ChoosesTheNearestSupportPoint) {
  const VectorXd xs = random_cloud(300, 1), xa = random_cloud(500, 2, 1.3);
  Mapper m;
  EXPECT_EQ(m.order(), std::make_pair(0, -1));
  ASSERT_EQ(m.build(xs, xa), ALULA_OK) << m.msg.text;
  EXPECT_EQ(m.order(), std::make_pair(0, 0));
  const auto c = m.chosen(500, 300);
  for (Eigen::Index p = 0; p < 500; ++p) {
    Eigen::Index best = 0;
    for (Eigen::Index j = 1; j < 300; ++j)
      if ((xs.segment<3>(3 * j) - xa.segment<3>(3 * p)).squaredNorm() <
          (xs.segment<3>(3 * best) - xa.segment<3>(3 * p)).squaredNorm())
        best = j;
    EXPECT_EQ(c[p], best) << p;
  }
}

TEST(Nearest, TiesKeepTheLowestIndexSoRigidCopiesGiveTheSameH) {
  Mapper m;
  // A point exactly half-way between supports 0 and 1 (exact binary coordinates), the
  // higher index placed first in space: support 0 still wins.
  VectorXd xs(9), xa(3);
  xs << 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 5.0, 5.0;
  xa << 1.0, 0.5, 0.25;
  ASSERT_EQ(m.build(xs, xa), ALULA_OK);
  EXPECT_EQ(m.chosen(1, 3)[0], 0);
  // A lattice of 11 x 11 x 3 supports (spacing 0.1) and aero points at the centres of
  // its cells and of its faces: every choice a tie of 4 or 8 equal distances. The
  // rigidly moved copy (distances now differ by round-off) must choose the same.
  VectorXd lattice(3 * 363), centres(3 * 200);
  int k = 0;
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j)
      for (int l = 0; l < 3; ++l) lattice.segment<3>(3 * k++) = 0.1 * Vector3d(i, j, l);
  k = 0;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int l = 0; l < 2; ++l)
        centres.segment<3>(3 * k++) =
            0.1 * Vector3d(i + 0.5, j + 0.5, l == 0 ? 0.5 : 1.0);
  ASSERT_EQ(m.build(lattice, centres), ALULA_OK);
  const MatrixXd H = m.weights(200, 363);
  // The lowest index of the cell's corners: (i, j, l) with the lowest i, j, l.
  const auto c = m.chosen(200, 363);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int l = 0; l < 2; ++l)
        EXPECT_EQ(c[(i * 10 + j) * 2 + l], (i * 11 + j) * 3 + l);
  ASSERT_EQ(m.build(moved(lattice, kQ, 10 * kT), moved(centres, kQ, 10 * kT)), ALULA_OK);
  EXPECT_EQ((m.weights(200, 363) - H).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Nearest, TransposeAndPartitionOfUnity) {
  const VectorXd xs = random_cloud(40, 3), xa = random_cloud(70, 4);
  Mapper m;
  ASSERT_EQ(m.build(xs, xa), ALULA_OK);
  const VectorXd dx = VectorXd::LinSpaced(120, -1.0, 2.0).array().sin();
  const VectorXd fa = VectorXd::LinSpaced(210, 0.5, -3.0).array().cos();
  const VectorXd fs = m.transpose(fa, 40);
  EXPECT_NEAR(fa.dot(m.apply(dx, 70)), fs.dot(dx), 1e-13);
  // Total force: each load handed whole to one support point.
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(fs(Eigen::seqN(c, 40, 3)).sum(), fa(Eigen::seqN(c, 70, 3)).sum(), 1e-13);
  // A translation is reproduced exactly (rows sum to one, chosen() checks each row).
  const auto ch = m.chosen(70, 40);
  const VectorXd y = m.apply(xs, 70);
  for (Eigen::Index p = 0; p < 70; ++p)
    EXPECT_EQ(Vector3d(y.segment<3>(3 * p)), Vector3d(xs.segment<3>(3 * ch[p])));
}

TEST(Nearest, DegenerateCloudsGiveAFiniteH) {
  Mapper m;
  // Duplicates: support 3 repeated as 5 and 7 (and nearest to the aero point): 3 wins.
  VectorXd xs = random_cloud(8, 5);
  xs.segment<3>(15) = xs.segment<3>(9);
  xs.segment<3>(21) = xs.segment<3>(9);
  VectorXd xa(6);
  xa << xs.segment<3>(9) + Vector3d(1e-3, 0, 0), Vector3d(30.0, -20.0, 25.0);  // + far
  ASSERT_EQ(m.build(xs, xa), ALULA_OK) << m.msg.text;
  const auto c = m.chosen(2, 8);
  EXPECT_EQ(c[0], 3);
  EXPECT_TRUE(m.apply(xs, 2).allFinite());
  // Collinear supports: the choice is still defined.
  VectorXd axis(30);
  for (int i = 0; i < 10; ++i) axis.segment<3>(3 * i) = Vector3d(0.1 * i, 0, 0);
  xa << 0.33, 0.2, 0.0, 0.35, -0.1, 0.1;  // 0.33 -> support 3; 0.35 ties 3 and 4: 3
  ASSERT_EQ(m.build(axis, xa), ALULA_OK);
  EXPECT_EQ(m.chosen(2, 10), (std::vector<Eigen::Index>{3, 3}));
  EXPECT_EQ(m.order(), std::make_pair(0, 0));
}

TEST(Nearest, Refusals) {
  Mapper m;
  const VectorXd xa = random_cloud(3, 6);
  ASSERT_EQ(m.build(random_cloud(5, 7), xa), ALULA_OK);
  EXPECT_EQ(m.build(VectorXd(0), xa), ALULA_FATAL);
  EXPECT_EQ(m.order(), std::make_pair(0, -1));  // unbuilt again, not the stale H
  EXPECT_NE(std::string(m.msg.text).find("support cloud is empty"), std::string::npos)
      << m.msg.text;
  VectorXd xs = random_cloud(5, 7);
  xs[7] = NAN;
  EXPECT_EQ(m.build(xs, xa), ALULA_FATAL);
  EXPECT_NE(std::string(m.msg.text).find("support point 2 has a non-finite"),
            std::string::npos)
      << m.msg.text;
  VectorXd bad = xa;
  bad[5] = -INFINITY;
  EXPECT_EQ(m.build(random_cloud(5, 7), bad), ALULA_FATAL);
  EXPECT_NE(std::string(m.msg.text).find("aerodynamic point 1 has a non-finite"),
            std::string::npos)
      << m.msg.text;
}

// A curved shell z = 0.3 u^2 over [0, 1] x [0, 3] with nx x (3 (nx - 1) + 1) nodes and
// normal offsets +- h, and an aerodynamic grid on its mid-surface at (i + 1/3, j + 1/4)
// h in the parameter plane: no point shared, and the same position relative to the
// nodes at every refinement (so the largest distance to a node scales exactly with h).
void shell(int nx, VectorXd& xs, VectorXd& xa, double& h) {
  const int ny = 3 * (nx - 1) + 1, ax = nx - 1, ay = ny - 1;
  h = 1.0 / (nx - 1);
  auto surface = [](double u, double v, Vector3d& n) -> Vector3d {
    n = Vector3d(-0.6 * u, 0.0, 1.0).normalized();
    return Vector3d(u, v, 0.3 * u * u);
  };
  xs.resize(9 * nx * ny);
  int k = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      Vector3d n;
      const Vector3d x = surface(i * h, j * h, n);
      xs.segment<3>(3 * k++) = x;
      xs.segment<3>(3 * k++) = x + h * n;
      xs.segment<3>(3 * k++) = x - h * n;
    }
  xa.resize(3 * ax * ay);
  k = 0;
  for (int i = 0; i < ax; ++i)
    for (int j = 0; j < ay; ++j) {
      Vector3d n;
      xa.segment<3>(3 * k++) = surface((i + 1.0 / 3.0) * h, (j + 0.25) * h, n);
    }
}

TEST(Nearest, ConvergesAtFirstOrder) {
  auto f = [](const Vector3d& x) {
    return std::sin(2 * x[0] + 0.5) * std::cos(1.3 * x[1]) + 0.5 * std::sin(x[1] + x[2]);
  };
  Mapper m;
  std::vector<double> lh, le;
  for (int nx : {6, 11, 21, 41}) {
    VectorXd xs, xa;
    double h;
    shell(nx, xs, xa, h);
    ASSERT_EQ(m.build(xs, xa), ALULA_OK);
    const Eigen::Index ns = xs.size() / 3, na = xa.size() / 3;
    VectorXd fs = VectorXd::Zero(3 * ns);
    for (Eigen::Index j = 0; j < ns; ++j) fs[3 * j] = f(xs.segment<3>(3 * j));
    const VectorXd fa = m.apply(fs, na);
    double e = 0.0;
    for (Eigen::Index p = 0; p < na; ++p)
      e = std::max(e, std::abs(fa[3 * p] - f(xa.segment<3>(3 * p))));
    std::printf("[nearest] %ld supports, %ld aero, h %.4f: max error %.3e\n", long(ns),
                long(na), h, e);
    lh.push_back(std::log(h));
    le.push_back(std::log(e));
  }
  // Least-squares slope of log e against log h.
  const double n = double(lh.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < lh.size(); ++i)
    sx += lh[i], sy += le[i], sxx += lh[i] * lh[i], sxy += lh[i] * le[i];
  const double rate = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::printf("[nearest] fitted rate %.2f\n", rate);
  // Order 0: the error is grad f . (x_nearest - x_a) + O(h^2), the offset scaling
  // with h: rate 1 (the O(h^2) term and where the max falls move it by a few
  // hundredths): 0.9 .. 1.1.
  EXPECT_GT(rate, 0.9);
  EXPECT_LT(rate, 1.1);
}

TEST(Nearest, BuildTimeAtTenThousandPoints) {
  const VectorXd xs = random_cloud(10000, 8), xa = random_cloud(10000, 9);
  Mapper m;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(m.build(xs, xa), ALULA_OK);
  const double build =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  VectorXd y(3 * 10000);
  const auto t1 = std::chrono::steady_clock::now();
  for (int r = 0; r < 100; ++r) y = m.apply(xs, 10000);
  const double apply =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() / 100;
  std::printf("[nearest] 10^4 x 10^4: build %.3f s, apply %.2e s\n", build, apply);
  EXPECT_LT(build, 2.0);  // a k-d tree: n log n, about 10 ms here; generous for CI
}

}  // namespace
