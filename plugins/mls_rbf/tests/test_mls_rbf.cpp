// mls_rbf: the operator (mls_rbf_operator.hpp) on the shell cloud (a 6 x 16 node grid of
// a 0.1 x 0.3 m plate, each node with offsets +- l n, l = the node spacing) against the
// 9 x 25 corner grid of an 8 x 24 lattice on the mid-surface, and on a beam (nodes on a
// line with triad offsets l e_1, l e_2, l e_3) against a chordwise strip: partition of
// unity, polynomial reproduction, a finite rigid motion and the moment through H^T,
// transpose, frame invariance, the radius rule and its ties, continuity as neighbours
// change, duplicated/flat/collinear/far clouds, the refusals, convergence rates; then
// the plugin through its C function table (parameters, order hook, the WARN line).
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "../mls_rbf_operator.hpp"
#include "alula/kernel/log.hpp"
#include "mapper_fixture.hpp"

namespace {

using alula::mls::MlsOperator;
using alula::mls::Options;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

// A rigid placement of the test geometry, oblique to every axis, so no coordinate is
// special (the plate is not in z = 0, the beam not along x).
struct Placement {
  Matrix3d R =
      Eigen::AngleAxisd(0.7, Vector3d(0.3, -1.0, 0.6).normalized()).toRotationMatrix();
  Vector3d t{0.41, -0.23, 0.17};
  Vector3d operator()(const Vector3d& x) const { return R * x + t; }
};

VectorXd flatten(const std::vector<Vector3d>& pts) {
  VectorXd v(3 * static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i)
    v.segment<3>(3 * static_cast<Eigen::Index>(i)) = pts[i];
  return v;
}

// Support points of a plate a x b with ex x ey elements: per node (row-major), the node,
// then node + l n, node - l n (aero_coupling's "normal" layout), l = the spacing.
std::vector<Vector3d> shell_support(int ex, int ey, double a, double b, double l) {
  const Placement P;
  const Vector3d n = P.R.col(2);
  std::vector<Vector3d> s;
  for (int j = 0; j <= ey; ++j)
    for (int i = 0; i <= ex; ++i) {
      const Vector3d x = P(Vector3d(a * i / ex, b * j / ey, 0.0));
      s.push_back(x);
      s.push_back(x + l * n);
      s.push_back(x - l * n);
    }
  return s;
}
// The (cx + 1) x (cy + 1) corner grid of a cx x cy lattice on the plate's mid-surface.
std::vector<Vector3d> shell_aero(int cx, int cy, double a, double b) {
  const Placement P;
  std::vector<Vector3d> s;
  for (int j = 0; j <= cy; ++j)
    for (int i = 0; i <= cx; ++i) s.push_back(P(Vector3d(a * i / cx, b * j / cy, 0.0)));
  return s;
}
struct Shell {
  VectorXd xs = flatten(shell_support(5, 15, 0.1, 0.3, 0.02));
  VectorXd xa = flatten(shell_aero(8, 24, 0.1, 0.3));
};

// Beam: 13 nodes along the span (e_1 of the placement), spacing h = 0.05, each with the
// triad l e_1, l e_2, l e_3 (l = h); aero points: 4 chordwise x 25 spanwise over a chord
// of 0.08 m centred on the axis (in the e_1, e_2 plane).
struct Beam {
  VectorXd xs, xa;
  Beam() {
    const Placement P;
    const double h = 0.05;
    std::vector<Vector3d> s, a;
    for (int i = 0; i <= 12; ++i) {
      const Vector3d x(h * i, 0, 0);
      s.push_back(P(x));
      for (int k = 0; k < 3; ++k) s.push_back(P(x + h * Vector3d::Unit(k)));
    }
    for (int j = 0; j <= 24; ++j)
      for (int c = 0; c < 4; ++c)
        a.push_back(P(Vector3d(0.6 * j / 24, -0.04 + 0.08 * c / 3, 0)));
    xs = flatten(s);
    xa = flatten(a);
  }
};

MatrixXd dense(const MlsOperator& op) {
  MatrixXd H = MatrixXd::Zero(static_cast<Eigen::Index>(op.n_target()),
                              static_cast<Eigen::Index>(op.n_support()));
  for (std::size_t p = 0; p < op.n_target(); ++p)
    for (std::size_t e = op.row_offsets()[p]; e < op.row_offsets()[p + 1]; ++e)
      H(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(op.columns()[e])) +=
          op.values()[e];
  return H;
}

// The operator takes spans (it is SDK-side code); the tests hold Eigen vectors.
std::span<const double> in(const VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}
std::span<double> out(VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

// Point i of a flat xyz vector.
Vector3d pt(const VectorXd& x, Eigen::Index i) {
  return x.segment<3>(3 * i);
}

// Monomials of degree <= order in coordinates scaled to the support cloud (centre c,
// size L): the worst |H q(x_s) - q(x_a)| over all of them.
double reproduction_error(const MatrixXd& H, const VectorXd& xs, const VectorXd& xa,
                          int order) {
  const Eigen::Index ns = xs.size() / 3, na = xa.size() / 3;
  Vector3d lo = pt(xs, 0), hi = pt(xs, 0);
  for (Eigen::Index i = 0; i < ns; ++i) {
    lo = lo.cwiseMin(pt(xs, i));
    hi = hi.cwiseMax(pt(xs, i));
  }
  const Vector3d c = 0.5 * (lo + hi);
  const double L = 0.5 * (hi - lo).norm();
  double worst = 0.0;
  for (int e0 = 0; e0 <= order; ++e0)
    for (int e1 = 0; e0 + e1 <= order; ++e1)
      for (int e2 = 0; e0 + e1 + e2 <= order; ++e2) {
        auto q = [&](const Vector3d& x) {
          const Vector3d u = (x - c) / L;
          return std::pow(u[0], e0) * std::pow(u[1], e1) * std::pow(u[2], e2);
        };
        VectorXd qs(ns), qa(na);
        for (Eigen::Index i = 0; i < ns; ++i) qs[i] = q(pt(xs, i));
        for (Eigen::Index p = 0; p < na; ++p) qa[p] = q(pt(xa, p));
        worst = std::max(worst, (H * qs - qa).cwiseAbs().maxCoeff());
      }
  return worst;
}

double row_sum_error(const MatrixXd& H) {
  return (H.rowwise().sum().array() - 1.0).abs().maxCoeff();
}

MlsOperator built(const VectorXd& xs, const VectorXd& xa, int order, std::size_t k = 0,
                  double rf = 1.0) {
  MlsOperator op;
  op.build(in(xs), in(xa), Options{order, k, rf});
  return op;
}

// --------------------------------------------------------------- the contract

TEST(MlsRbf, ShellPartitionOfUnityAndPolynomialsWithoutFallback) {
  const Shell c;
  for (int order : {1, 2}) {
    const MlsOperator op = built(c.xs, c.xa, order);
    // No row falls back on the standard cloud (the whole point of the offsets).
    EXPECT_EQ(op.report().built_order, order);
    EXPECT_EQ(op.report().fallbacks(order), 0u);
    const MatrixXd H = dense(op);
    EXPECT_LT(row_sum_error(H), 1e-12) << order;
    const double rep = reproduction_error(H, c.xs, c.xa, order);
    std::printf(
        "shell, order %d: row sums %.2e, degree <= %d reproduced to %.2e, "
        "%zu non-zeros for %zu rows\n",
        order, row_sum_error(H), order, rep, op.values().size(), op.n_target());
    EXPECT_LT(rep, 1e-10) << order;
    // A quadratic is not reproduced by the linear basis (the test can fail).
    if (order == 1) {
      EXPECT_GT(reproduction_error(H, c.xs, c.xa, 2), 1e-4);
    }
  }
}

TEST(MlsRbf, BeamLinearWithoutFallbackAndQuadraticFallsBackToLinear) {
  const Beam c;
  const MlsOperator op = built(c.xs, c.xa, 1);
  EXPECT_EQ(op.report().built_order, 1);
  const MatrixXd H = dense(op);
  EXPECT_LT(row_sum_error(H), 1e-12);
  EXPECT_LT(reproduction_error(H, c.xs, c.xa, 1), 1e-10);
  // The triad's offsets are one-sided (+l e_2 only): on the cloud u_2^2 = (l / rho) u_2
  // exactly, so the quadratic moment matrix is singular in every row: each row falls
  // back to linear, and reproduces linear fields still.
  const MlsOperator q = built(c.xs, c.xa, 2);
  EXPECT_EQ(q.report().built_order, 1);
  EXPECT_EQ(q.report().rows_at_order[1], q.n_target());
  EXPECT_EQ(q.report().first_fallback, 0u);
  const MatrixXd Hq = dense(q);
  EXPECT_LT(row_sum_error(Hq), 1e-12);
  EXPECT_LT(reproduction_error(Hq, c.xs, c.xa, 1), 1e-10);
}

// 30 deg about an oblique axis plus a translation of the supports moves the aero points
// rigidly (order 1 reproduces every affine map), and H^T conserves force and moment.
TEST(MlsRbf, FiniteRigidMotionAndMomentThroughTheTranspose) {
  const Matrix3d Q = Eigen::AngleAxisd(M_PI / 6, Vector3d(1.0, 2.0, -0.7).normalized())
                         .toRotationMatrix();
  const Vector3d t(0.3, -1.1, 0.8);
  const Shell sh;
  const Beam bm;
  for (const auto* c : {&sh.xs, &bm.xs}) {
    const VectorXd& xs = *c;
    const VectorXd& xa = (c == &sh.xs) ? sh.xa : bm.xa;
    for (int order : {1, 2}) {
      const MlsOperator op = built(xs, xa, order);
      const Eigen::Index ns = xs.size() / 3, na = xa.size() / 3;
      VectorXd moved = xs, expected = xa, got(xa.size());
      for (Eigen::Index i = 0; i < ns; ++i) moved.segment<3>(3 * i) = Q * pt(xs, i) + t;
      for (Eigen::Index p = 0; p < na; ++p)
        expected.segment<3>(3 * p) = Q * pt(xa, p) + t;
      op.apply(in(moved), out(got));
      const double scale = expected.cwiseAbs().maxCoeff();
      EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-10 * scale) << order;
      // Loads: total force and moment about an arbitrary point o are the same on both
      // sides (sum_j H_pj = 1 and sum_j H_pj x_j = x_p).
      VectorXd fa(xa.size()), fs(xs.size());
      for (Eigen::Index i = 0; i < fa.size(); ++i) fa[i] = std::sin(0.7 * i + 0.3);
      op.apply_transpose(in(fa), out(fs));
      const Vector3d o(0.2, -0.5, 1.3);
      Vector3d Fa = Vector3d::Zero(), Ma = Vector3d::Zero(), Fs = Vector3d::Zero(),
               Ms = Vector3d::Zero();
      for (Eigen::Index p = 0; p < na; ++p) {
        Fa += fa.segment<3>(3 * p);
        Ma += (pt(xa, p) - o).cross(Vector3d(fa.segment<3>(3 * p)));
      }
      for (Eigen::Index j = 0; j < ns; ++j) {
        Fs += fs.segment<3>(3 * j);
        Ms += (pt(xs, j) - o).cross(Vector3d(fs.segment<3>(3 * j)));
      }
      EXPECT_LT((Fa - Fs).norm(), 1e-10 * Fa.norm() + 1e-12) << order;
      EXPECT_LT((Ma - Ms).norm(), 1e-10 * Ma.norm() + 1e-12) << order;
    }
  }
}

TEST(MlsRbf, TransposeIsTheTransposeAndOverwrites) {
  const Shell c;
  const MlsOperator op = built(c.xs, c.xa, 2);
  const VectorXd xs = VectorXd::LinSpaced(c.xs.size(), -1.0, 2.0).array().sin();
  const VectorXd fa = VectorXd::LinSpaced(c.xa.size(), 0.5, -3.0).array().cos();
  VectorXd xa(c.xa.size()), fs = VectorXd::Constant(c.xs.size(), 99.0);
  op.apply(in(xs), out(xa));
  op.apply_transpose(in(fa), out(fs));
  EXPECT_NEAR(fa.dot(xa), fs.dot(xs), 1e-12 * fa.cwiseAbs().sum());
  // Against the dense H: the same H^T f_a, so nothing of the 99 survived.
  const MatrixXd H = dense(op);
  const Eigen::Index ns = c.xs.size() / 3, na = c.xa.size() / 3;
  for (int k = 0; k < 3; ++k) {
    VectorXd fk(na), sk(ns);
    for (Eigen::Index p = 0; p < na; ++p) fk[p] = fa[3 * p + k];
    for (Eigen::Index j = 0; j < ns; ++j) sk[j] = fs[3 * j + k];
    EXPECT_LT((H.transpose() * fk - sk).cwiseAbs().maxCoeff(), 1e-13);
  }
}

// H from rigidly moved copies of both clouds equals H: the basis is centred and scaled
// at the evaluation point and the radius is a continuous function of the distances
// (no comparison of distances decides anything).
TEST(MlsRbf, FrameInvariance) {
  const Matrix3d Q =
      Eigen::AngleAxisd(2.1, Vector3d(-0.4, 0.9, 0.2).normalized()).toRotationMatrix();
  const Vector3d t(3.7, -2.2, 1.9);
  auto moved = [&](const VectorXd& x) {
    VectorXd y(x.size());
    for (Eigen::Index i = 0; i < x.size() / 3; ++i)
      y.segment<3>(3 * i) = Q * pt(x, i) + t;
    return y;
  };
  const Shell sh;
  const Beam bm;
  for (int cloud = 0; cloud < 2; ++cloud) {
    const VectorXd& xs = cloud == 0 ? sh.xs : bm.xs;
    const VectorXd& xa = cloud == 0 ? sh.xa : bm.xa;
    for (int order : {1, 2}) {
      const MatrixXd H = dense(built(xs, xa, order)),
                     Hm = dense(built(moved(xs), moved(xa), order));
      const double d = (H - Hm).cwiseAbs().maxCoeff();
      std::printf("frame invariance, %s, order %d: max |H - H_moved| = %.2e\n",
                  cloud == 0 ? "shell" : "beam", order, d);
      EXPECT_LT(d, 1e-12) << cloud << " " << order;
    }
  }
}

// ----------------------------------------------------------- the radius rule

// Support points in general position (no weight vanishes by symmetry) at distances 1
// (x4), 1.2, 2 (x2), 3.5 from the origin; rho = 1.5 d_k. k = 4: rho = 1.5, the four at
// 1 and the one at 1.2 inside (not just the k nearest); k = 5: rho = 1.8, the same
// five; k = 6 and k = 7 (the 6th tied with the 7th): the same rho = 3, the same H, seven
// inside; k = 8: rho = 5.25, all eight.
TEST(MlsRbf, RadiusFromTheKthDistanceIndependentOfTies) {
  const std::vector<Vector3d> s = {{1, 0, 0},       {0, 1, 0},        {0, 0.6, 0.8},
                                   {-0.6, 0, -0.8}, {0, -0.72, 0.96}, {1.2, 1.6, 0},
                                   {0, -1.2, -1.6}, {2.1, 0, 2.8}};
  const VectorXd xs = flatten(s), xa = Vector3d::Zero();
  auto nonzeros = [&](std::size_t k) {
    return (dense(built(xs, xa, 1, k)).row(0).array() != 0.0).count();
  };
  EXPECT_EQ(nonzeros(4), 5);
  EXPECT_EQ(nonzeros(5), 5);
  EXPECT_EQ(nonzeros(6), 7);
  EXPECT_LT((dense(built(xs, xa, 1, 6)) - dense(built(xs, xa, 1, 7))).norm(), 1e-14);
  EXPECT_EQ(nonzeros(8), 8);
  // Each row reproduces the (linear) position of the aero point.
  for (std::size_t k : {4, 5, 6, 8})
    EXPECT_LT(reproduction_error(dense(built(xs, xa, 1, k)), xs, xa, 1), 1e-14) << k;
  // A tiny cloud: one node and its three triad offsets, k = 10 > 4 points: rho = 2 d_max,
  // all four inside, and the affine map through four points is exact.
  const std::vector<Vector3d> triad = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
  const VectorXd xt = flatten(triad), xp = Vector3d(0.03, -0.02, 0.05);
  const MlsOperator t = built(xt, xp, 1);
  EXPECT_EQ(t.report().built_order, 1);
  const MatrixXd Ht = dense(t);
  EXPECT_NEAR(Ht(0, 0), 1.0 - 0.3 + 0.2 - 0.5, 1e-13);
  EXPECT_NEAR(Ht(0, 1), 0.3, 1e-13);
  EXPECT_NEAR(Ht(0, 2), -0.2, 1e-13);
  EXPECT_NEAR(Ht(0, 3), 0.5, 1e-13);
}

// H is continuous in the aero point as neighbours enter and leave: a sweep across two
// cells of the shell in steps of 1e-4 of the spacing, the largest change of any weight
// per step stays at the size of the step (a weight not vanishing at the edge of the
// neighbourhood would jump by ~1e-2 where a neighbour leaves).
TEST(MlsRbf, ContinuousAsNeighboursChange) {
  const Placement P;
  const VectorXd xs = flatten(shell_support(5, 15, 0.1, 0.3, 0.02));
  for (int order : {1, 2}) {
    const int steps = 4000;
    VectorXd xa(3 * (steps + 1));
    for (int i = 0; i <= steps; ++i)
      xa.segment<3>(3 * i) =
          P(Vector3d(0.021 + 0.04 * i / steps, 0.13 + 0.03 * i / steps, 0));
    const MatrixXd H = dense(built(xs, xa, order));
    double jump = 0.0;
    int changes = 0;
    for (int i = 0; i < steps; ++i) {
      jump = std::max(jump, (H.row(i + 1) - H.row(i)).cwiseAbs().maxCoeff());
      changes += ((H.row(i + 1).array() != 0.0) != (H.row(i).array() != 0.0)).any();
    }
    std::printf(
        "continuity, order %d: %d neighbourhood changes along the sweep, largest "
        "weight change per step %.2e\n",
        order, changes, jump);
    EXPECT_GT(changes, 4);  // the sweep does cross neighbourhood changes
    EXPECT_LT(jump, 2e-3);
  }
}

// The offset length against the node spacing h (aero_coupling's offset_length): no
// fallback for 0.1 h <= l <= 2 h at either order. Outside it, printed: a much shorter
// offset leaves the quadratic's u_n^2 column at (l / rho)^2 (rows to linear), a much
// longer one leaves the k nearest all in the mid-plane (rows to constant).
TEST(MlsRbf, OffsetLengthWindowWithoutFallback) {
  const double h = 0.02;
  const VectorXd xa = flatten(shell_aero(8, 24, 0.1, 0.3));
  for (int order : {1, 2})
    for (double f : {0.01, 0.1, 0.3, 1.0, 2.0, 4.0}) {
      const MlsOperator op =
          built(flatten(shell_support(5, 15, 0.1, 0.3, f * h)), xa, order);
      std::printf(
          "offsets l = %.2f h, order %d: built order %d, %zu of %zu rows fell back\n", f,
          order, op.report().built_order, op.report().fallbacks(order), op.n_target());
      if (f >= 0.1 && f <= 2.0) {
        EXPECT_EQ(op.report().fallbacks(order), 0u) << f;
      }
    }
}

// ------------------------------------------------------------- degenerate clouds

TEST(MlsRbf, DuplicatedSupportPointsAddWeight) {
  const Shell c;
  VectorXd xs(2 * c.xs.size());
  xs << c.xs, c.xs;  // every point twice
  for (int order : {1, 2}) {
    const MlsOperator op = built(xs, c.xa, order);
    EXPECT_EQ(op.report().built_order, order);
    const MatrixXd H = dense(op);
    EXPECT_TRUE(H.allFinite());
    EXPECT_LT(row_sum_error(H), 1e-12);
    EXPECT_LT(reproduction_error(H, xs, c.xa, order), 1e-10);
    // With k doubled, each copy takes half of what the single point took.
    const MatrixXd H1 = dense(built(c.xs, c.xa, order));
    const MatrixXd H2 = dense(built(xs, c.xa, order, 2 * (order == 1 ? 10 : 20)));
    const Eigen::Index ns = c.xs.size() / 3;
    EXPECT_LT((H2.leftCols(ns) - 0.5 * H1).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((H2.rightCols(ns) - 0.5 * H1).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(MlsRbf, FlatAndCollinearSupportsFallBackFinite) {
  // Flat: the shell's nodes alone (no offsets), aero points on the plane: the linear
  // basis' normal coordinate is 0 on every point, so every row is Shepard.
  const Shell c;
  const Eigen::Index nn = c.xs.size() / 9;
  VectorXd flat(3 * nn);
  for (Eigen::Index i = 0; i < nn; ++i) flat.segment<3>(3 * i) = pt(c.xs, 3 * i);
  for (int order : {1, 2}) {
    const MlsOperator op = built(flat, c.xa, order);
    const MatrixXd H = dense(op);
    EXPECT_TRUE(H.allFinite());
    EXPECT_EQ(op.report().built_order, 0);
    EXPECT_EQ(op.report().rows_at_order[0], op.n_target());
    EXPECT_LT(row_sum_error(H), 1e-12);
    EXPECT_TRUE((H.array() >= 0.0).all());  // Shepard: convex weights
  }
  // Collinear: the beam's nodes alone.
  const Beam b;
  VectorXd line(3 * 13);
  for (Eigen::Index i = 0; i < 13; ++i) line.segment<3>(3 * i) = pt(b.xs, 4 * i);
  const MlsOperator op = built(line, b.xa, 1);
  EXPECT_TRUE(dense(op).allFinite());
  EXPECT_EQ(op.report().built_order, 0);
  // One point alone, at the aero point and away from it: Shepard, weight 1.
  const MlsOperator one =
      built(Vector3d(1, 2, 3),
            flatten(std::vector<Vector3d>{Vector3d(1, 2, 3), Vector3d(4, 5, 6)}), 2);
  EXPECT_EQ(dense(one), MatrixXd::Ones(2, 1));
}

TEST(MlsRbf, FarAeroPointStaysFinite) {
  const Shell c;
  VectorXd xa = c.xa;
  xa.conservativeResize(xa.size() + 3);
  // 10 x the cloud size outside, along the plate normal and sideways.
  xa.tail(3) = pt(c.xs, 0) + 3.0 * Vector3d(1.0, 0.5, 0.8);
  for (int order : {1, 2}) {
    const MlsOperator op = built(c.xs, xa, order);
    const MatrixXd H = dense(op);
    EXPECT_TRUE(H.allFinite());
    EXPECT_LT(row_sum_error(H), 1e-10);
    // Whatever order the far row reached, it reproduces that order.
    EXPECT_LT(reproduction_error(H, c.xs, xa, op.report().built_order), 1e-10);
    std::printf("far point, order %d: built order %d, %zu rows fell back\n", order,
                op.report().built_order, op.report().fallbacks(order));
  }
}

TEST(MlsRbf, RefusesEmptyAndNonFiniteClouds) {
  MlsOperator op;
  const Shell c;
  auto message = [&](const VectorXd& xs, const VectorXd& xa, Options o) {
    try {
      op.build(in(xs), in(xa), o);
    } catch (const alula::Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(VectorXd(), c.xa, {}).find("support cloud is empty"),
            std::string::npos);
  VectorXd bad = c.xs;
  bad[3 * 7 + 1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(bad, c.xa, {}).find("support point 7 has a non-finite"),
            std::string::npos);
  VectorXd bada = c.xa;
  bada[3 * 4] = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(c.xs, bada, {}).find("aerodynamic point 4 has a non-finite"),
            std::string::npos);
  EXPECT_NE(message(c.xs, c.xa, {2, 9, 1.0}).find("below the 10 terms"),
            std::string::npos);
}

// ------------------------------------------------------------------ convergence

// f = sin(20 x + 0.3) cos(15 y - 0.2) exp(5 z) in the plate's frame; both clouds
// refined (5 x 15 elements with an 8 x 24 lattice, then twice, four times finer), the
// offsets l = h, k fixed, so the radius scales with h: the max error at the aero points
// falls as h^(order + 1).
TEST(MlsRbf, ConvergesAtOrderPlusOne) {
  const Placement P;
  auto field = [&](const Vector3d& x) {
    const Vector3d u = P.R.transpose() * (x - P.t);
    return std::sin(20 * u[0] + 0.3) * std::cos(15 * u[1] - 0.2) * std::exp(5 * u[2]);
  };
  for (int order : {1, 2}) {
    std::vector<double> err;
    for (int r : {1, 2, 4, 8}) {
      const VectorXd xs = flatten(shell_support(5 * r, 15 * r, 0.1, 0.3, 0.02 / r));
      const VectorXd xa = flatten(shell_aero(8 * r, 24 * r, 0.1, 0.3));
      const MlsOperator op = built(xs, xa, order);
      ASSERT_EQ(op.report().built_order, order);
      const Eigen::Index ns = xs.size() / 3, na = xa.size() / 3;
      // The scalar field through the 3-component apply: the field in every coordinate.
      VectorXd fs(3 * ns), fa(3 * na);
      for (Eigen::Index j = 0; j < ns; ++j)
        fs.segment<3>(3 * j).setConstant(field(pt(xs, j)));
      op.apply(in(fs), out(fa));
      double e = 0.0;
      for (Eigen::Index p = 0; p < na; ++p)
        e = std::max(e, std::abs(fa[3 * p] - field(pt(xa, p))));
      err.push_back(e);
    }
    for (std::size_t i = 0; i + 1 < err.size(); ++i) {
      const double rate = std::log2(err[i] / err[i + 1]);
      std::printf("convergence, order %d: h/%d error %.3e, h/%d error %.3e, rate %.2f\n",
                  order, 1 << i, err[i], 1 << (i + 1), err[i + 1], rate);
    }
    // The last two refinements (asymptotic range): within 0.3 of order + 1. Max-norm
    // errors of a structured sweep converge cleanly; the margin covers the pre-
    // asymptotic drift of the finest pair observed (README lists the figures).
    const double rate = std::log2(err[err.size() - 2] / err.back());
    EXPECT_NEAR(rate, order + 1, 0.3) << order;
  }
}

// Not an assertion: the cost of a build and an apply at 10^4 points on each side.
TEST(MlsRbf, CostAtTenThousandPoints) {
  const VectorXd xs = flatten(shell_support(57, 57, 1.0, 1.0, 1.0 / 57));  // 58^2 x 3
  const VectorXd xa = flatten(shell_aero(99, 99, 1.0, 1.0));               // 100^2
  for (int order : {1, 2}) {
    const auto t0 = std::chrono::steady_clock::now();
    const MlsOperator op = built(xs, xa, order);
    const auto t1 = std::chrono::steady_clock::now();
    VectorXd mapped(xa.size());
    for (int rep = 0; rep < 100; ++rep) op.apply(in(xs), out(mapped));
    const auto t2 = std::chrono::steady_clock::now();
    std::printf(
        "cost, order %d: %zu support, %zu aero points: build %.1f ms, apply %.3f "
        "ms, %zu non-zeros, built order %d\n",
        order, op.n_support(), op.n_target(),
        std::chrono::duration<double, std::milli>(t1 - t0).count(),
        std::chrono::duration<double, std::milli>(t2 - t1).count() / 100,
        op.values().size(), op.report().built_order);
    EXPECT_EQ(op.report().built_order, order);
  }
}

// ---------------------------------------------------------------- the plugin

using Captured = alula::test::CapturedLog;

TEST(MlsRbf, PluginHooksOrderAndOneWarningPerBuild) {
  using alula::test::ModelFixture;
  ModelFixture f({"mls_rbf"},
                 alula::test::mapper_config("mls_rbf", R"(, "basis": "quadratic")"));
  auto& inst = f.instance("map");
  alula_message msg{};
  int32_t declared = 0, got = 0;
  ASSERT_EQ(inst.vt().mapper_order(inst.self, &declared, &got, &msg), ALULA_OK);
  EXPECT_EQ(declared, 2);
  EXPECT_EQ(got, -1);  // before build
  const Shell c;
  const auto ns = c.xs.size() / 3, na = c.xa.size() / 3;
  {
    Captured cap;
    ASSERT_EQ(inst.vt().mapper_build(inst.self, ns, c.xs.data(), na, c.xa.data(), &msg),
              ALULA_OK)
        << msg.text;
    EXPECT_TRUE(cap.lines().empty());  // no fallback, no warning
  }
  ASSERT_EQ(inst.vt().mapper_order(inst.self, &declared, &got, &msg), ALULA_OK);
  EXPECT_EQ(got, 2);
  // apply_transpose through the C table overwrites f_s; weights agree with apply.
  VectorXd fa = VectorXd::LinSpaced(c.xa.size(), -1.0, 1.0),
           fs = VectorXd::Constant(c.xs.size(), 7.0);
  ASSERT_EQ(inst.vt().mapper_apply_transpose(inst.self, fa.data(), fs.data(), &msg),
            ALULA_OK);
  MatrixXd H = MatrixXd::Zero(na, ns);
  alula_jacobian_writer w{&H,
                          [](void* ctx, alula_index r, alula_index col, alula_real v) {
                            (*static_cast<MatrixXd*>(ctx))(r, col) += v;
                          },
                          nullptr};
  ASSERT_EQ(inst.vt().mapper_weights(inst.self, &w, &msg), ALULA_OK);
  EXPECT_EQ(H, dense(built(c.xs, c.xa, 2)));
  VectorXd f0(na), s0(ns);
  for (Eigen::Index p = 0; p < static_cast<Eigen::Index>(na); ++p) f0[p] = fa[3 * p];
  for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(ns); ++j) s0[j] = fs[3 * j];
  EXPECT_LT((H.transpose() * f0 - s0).cwiseAbs().maxCoeff(), 1e-13);
  // Flat supports: one WARN line saying how many rows, to which order, the first point.
  const Eigen::Index nn = c.xs.size() / 9;
  VectorXd flat(3 * nn);
  for (Eigen::Index i = 0; i < nn; ++i) flat.segment<3>(3 * i) = pt(c.xs, 3 * i);
  {
    Captured cap;
    ASSERT_EQ(inst.vt().mapper_build(inst.self, nn, flat.data(), na, c.xa.data(), &msg),
              ALULA_OK);
    const auto lines = cap.lines();
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0].rfind("warning|map: 225 of 225 rows fell back from quadratic: 225 "
                             "to constant (Shepard) (order 0); first: aero point 0 at (",
                             0),
              0u)
        << lines[0];
  }
  ASSERT_EQ(inst.vt().mapper_order(inst.self, &declared, &got, &msg), ALULA_OK);
  EXPECT_EQ(got, 0);
  // An empty support cloud: refused, named.
  EXPECT_EQ(inst.vt().mapper_build(inst.self, 0, nullptr, na, c.xa.data(), &msg),
            ALULA_FATAL);
  EXPECT_NE(std::string(msg.text).find("empty"), std::string::npos) << msg.text;
}

TEST(MlsRbf, PluginRefusesTooFewNeighbours) {
  try {
    alula::test::ModelFixture f(
        {"mls_rbf"}, alula::test::mapper_config("mls_rbf", R"(, "neighbours": 3)"));
    ADD_FAILURE() << "neighbours 3 accepted for the linear basis";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("below the 4 terms of the linear basis"),
              std::string::npos)
        << e.what();
  }
  try {
    alula::test::ModelFixture f(
        {"mls_rbf"}, alula::test::mapper_config(
                         "mls_rbf", R"(, "basis": "quadratic", "neighbours": 9)"));
    ADD_FAILURE() << "neighbours 9 accepted for the quadratic basis";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("below the 10 terms"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(alula::test::ModelFixture(
      {"mls_rbf"}, alula::test::mapper_config("mls_rbf", R"(, "neighbours": 4)")));
}

}  // namespace
