// Unit tests of alula/autodiff.hpp (Dual numbers) and alula/ad_jacobian.hpp (exact
// Jacobian blocks and time derivatives of a residual written once over its scalar).
//
// The Jacobian tests compare the AD blocks against blocks derived by hand (derivations
// in the comments) for a translational spring-damper and a rotational spring between
// two nodes; the time-derivative tests compare against finite differences along the
// node motion.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <vector>

#include "alula/ad_jacobian.hpp"
#include "alula/autodiff.hpp"
#include "alula/rotation.hpp"

// Every heap allocation of this test program is counted, to show that the helpers do
// not allocate once their workspace exists.
namespace {
std::atomic<long> g_allocations{0};
void* counted_alloc(std::size_t n, std::size_t align) {
  ++g_allocations;
  const std::size_t size = (n + align - 1) / align * align;
  void* p = align > alignof(std::max_align_t)
                ? std::aligned_alloc(align, size ? size : align)
                : std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace
void* operator new(std::size_t n) {
  return counted_alloc(n, alignof(std::max_align_t));
}
void* operator new[](std::size_t n) {
  return counted_alloc(n, alignof(std::max_align_t));
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace {

using alula::Mat3;
using alula::Mat3T;
using alula::Node;
using alula::Vec3;
using alula::Vec3T;
using alula::ad::Dual;
namespace ad = alula::ad;
namespace so3 = alula::so3;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();

double max_abs(const MatrixXd& m) {
  return m.size() ? m.cwiseAbs().maxCoeff() : 0.0;
}

// ================================================================== Dual numbers

TEST(Dual, ArithmeticAndFunctionsMatchAnalyticDerivatives) {
  using D = Dual<2>;
  const double xv = 0.6, yv = 1.7;
  const D x = D::variable(xv, 0), y = D::variable(yv, 1);
  struct Case {
    const char* name;
    D got;
    double f, fx, fy;
  };
  using std::acos, std::asin, std::atan, std::atan2, std::cbrt, std::cos, std::cosh,
      std::exp, std::expm1, std::hypot, std::log, std::log1p, std::pow, std::sin,
      std::sinh, std::sqrt, std::tan, std::tanh;
  const double h = hypot(xv, yv), r2 = xv * xv + yv * yv;
  const Case cases[] = {
      {"x+y", x + y, xv + yv, 1, 1},
      {"x-y", x - y, xv - yv, 1, -1},
      {"x*y", x * y, xv * yv, yv, xv},
      {"x/y", x / y, xv / yv, 1 / yv, -xv / (yv * yv)},
      {"2/x", 2.0 / x, 2 / xv, -2 / (xv * xv), 0},
      {"x*3+1", x * 3.0 + 1.0, 3 * xv + 1, 3, 0},
      {"3-y", 3.0 - y, 3 - yv, 0, -1},
      {"-x/4", -x / 4.0, -xv / 4, -0.25, 0},
      {"sqrt", sqrt(y), sqrt(yv), 0, 0.5 / sqrt(yv)},
      {"cbrt", cbrt(y), cbrt(yv), 0, 1 / (3 * cbrt(yv) * cbrt(yv))},
      {"exp", exp(x), exp(xv), exp(xv), 0},
      {"expm1", expm1(x), expm1(xv), exp(xv), 0},
      {"log", log(y), log(yv), 0, 1 / yv},
      {"log1p", log1p(x), log1p(xv), 1 / (1 + xv), 0},
      {"sin", sin(x), sin(xv), cos(xv), 0},
      {"cos", cos(x), cos(xv), -sin(xv), 0},
      {"tan", tan(x), tan(xv), 1 / (cos(xv) * cos(xv)), 0},
      {"asin", asin(x), asin(xv), 1 / sqrt(1 - xv * xv), 0},
      {"acos", acos(x), acos(xv), -1 / sqrt(1 - xv * xv), 0},
      {"atan", atan(y), atan(yv), 0, 1 / (1 + yv * yv)},
      {"sinh", sinh(x), sinh(xv), cosh(xv), 0},
      {"cosh", cosh(x), cosh(xv), sinh(xv), 0},
      {"tanh", tanh(x), tanh(xv), 1 - tanh(xv) * tanh(xv), 0},
      {"atan2", atan2(x, y), atan2(xv, yv), yv / r2, -xv / r2},
      {"atan2(x,c)", atan2(x, 1.7), atan2(xv, yv), yv / r2, 0},
      {"atan2(c,y)", atan2(0.6, y), atan2(xv, yv), 0, -xv / r2},
      {"hypot", hypot(x, y), h, xv / h, yv / h},
      {"pow(x,2.5)", pow(x, 2.5), pow(xv, 2.5), 2.5 * pow(xv, 1.5), 0},
      {"pow(x,y)", pow(x, y), pow(xv, yv), yv * pow(xv, yv - 1), pow(xv, yv) * log(xv)},
      {"pow(2,y)", pow(2.0, y), pow(2.0, yv), 0, pow(2.0, yv) * log(2.0)},
      {"abs(-x)", abs(-x), xv, 1, 0},
      {"fabs(x)", fabs(x), xv, 1, 0},
      {"square", square(y), yv * yv, 0, 2 * yv},
      {"min", min(x, y), xv, 1, 0},
      {"max", max(x, y), yv, 0, 1},
      {"max(x,c)", max(x, 5.0), 5.0, 0, 0},
      {"fmin", fmin(y, x), xv, 1, 0},
      {"floor", floor(y), 1.0, 0, 0},
  };
  for (const Case& c : cases) {
    // Each is one or two correctly rounded library calls and products: 8 ulps.
    const double tol = 8 * kEps;
    EXPECT_NEAR(c.got.val, c.f, tol * (1 + std::abs(c.f))) << c.name;
    EXPECT_NEAR(c.got.grad[0], c.fx, tol * (1 + std::abs(c.fx))) << c.name;
    EXPECT_NEAR(c.got.grad[1], c.fy, tol * (1 + std::abs(c.fy))) << c.name;
  }
  // Compound assignment agrees with the binary operators (to an ulp or two).
  D z = x;
  z *= y;
  z += x;
  z /= y;
  z -= 2.0;
  const D ref = (x * y + x) / y - 2.0;
  EXPECT_NEAR(z.val, ref.val, 4 * kEps);  // FMA contraction may differ by an ulp
  EXPECT_NEAR((z.grad - ref.grad).norm(), 0.0, 4 * kEps);
}

TEST(Dual, ComparisonsUseValuesOnly) {
  using D = Dual<1>;
  const D a = D::variable(1.0, 0);
  const D b(1.0);
  EXPECT_TRUE(a == b);  // same value, different gradient
  EXPECT_TRUE(a <= 1.0 && a >= 1.0 && !(a < 1.0) && 0.5 < a && a != 2.0);
  EXPECT_TRUE(D(2.0) > a && 3 > a);
}

// 0 * inf must not poison a norm at zero when the code branches on its value.
TEST(Dual, SingularDerivativesAreGuarded) {
  using D = Dual<3>;
  const Vec3T<D> zero = ad::variables<3>(Vec3::Zero());
  const D n2 = zero.squaredNorm();
  const D n = sqrt(n2);
  EXPECT_EQ(n.val, 0.0);
  EXPECT_TRUE(n.grad.allFinite());
  EXPECT_EQ(n.grad.norm(), 0.0);
  EXPECT_TRUE(zero.norm().grad.allFinite());  // Eigen's norm() goes through sqrt too
  EXPECT_EQ(atan2(D(0.0), D(0.0)).grad.norm(), 0.0);
  EXPECT_EQ(hypot(zero[0], zero[1]).grad.norm(), 0.0);
  // Where the derivative really is infinite it stays so (no silent zero).
  const D s = sqrt(D::variable(0.0, 1));
  EXPECT_EQ(s.grad[0], 0.0);
  EXPECT_TRUE(std::isinf(s.grad[1]));
  EXPECT_EQ(pow(zero[0], 2.0).grad.norm(), 0.0);
  EXPECT_EQ(pow(zero[0], 1.0).grad[0], 1.0);
}

TEST(Dual, EigenMatricesMixWithDouble) {
  using D = Dual<3>;
  const Vec3 xv(0.3, -1.2, 0.8);
  const Vec3T<D> x = ad::variables<3>(xv);
  Mat3 A;
  A << 1, 2, 3, -1, 0.5, 4, 2, -3, 1;
  const Vec3T<D> y = A * x;  // Matrix<double> * Matrix<Dual>
  EXPECT_LE(max_abs(ad::jacobian_of(y) - A), 0.0);
  const Vec3T<D> z = x * 2.0 + 3.0 * x - x / 2.0;
  EXPECT_LE(max_abs(ad::jacobian_of(z) - 4.5 * Mat3::Identity()), 0.0);
  const D dot = x.dot(A * x);  // d(x.Ax) = x^T (A + A^T)
  EXPECT_LE((dot.grad - (A + A.transpose()) * xv).norm(), 8 * kEps * 10);
  const Vec3T<D> nx = x.normalized();  // d(x/|x|) = (I - n n^T)/|x|
  const Vec3 nv = xv.normalized();
  EXPECT_LE(
      max_abs(ad::jacobian_of(nx) - (Mat3::Identity() - nv * nv.transpose()) / xv.norm()),
      8 * kEps);
  const Vec3T<D> c = x.cross(Vec3(A.col(0)).cast<D>());  // d(x x a) = -[a x]
  EXPECT_LE(max_abs(ad::jacobian_of(c) + so3::skew(Vec3(A.col(0)))), 0.0);
  // Inverse and determinant of a dual matrix: d(det M) = det M tr(M^{-1} dM).
  Mat3T<D> M = A.cast<D>();
  M(0, 0) = x[0] + 1.0;
  const D det = M.determinant();
  const Mat3 Mv = ad::values(M);
  EXPECT_NEAR(det.grad[0], Mv.determinant() * Mv.inverse()(0, 0), 64 * kEps);
  const Mat3T<D> Mi = M.inverse();
  EXPECT_LE(max_abs(ad::values(Mi * M) - Mat3::Identity()), 64 * kEps);
}

TEST(Dual, NestedDualsGiveSecondDerivatives) {
  // f = sin(x y) + x^3: H = [[-y^2 sin(xy) + 6x, cos(xy) - xy sin(xy)], [.., -x^2 sin]].
  using I = Dual<2>;
  using H = Dual<2, I>;
  const double xv = 0.7, yv = -1.3;
  H x(I::variable(xv, 0)), y(I::variable(yv, 1));
  x.grad[0] = I(1.0);
  y.grad[1] = I(1.0);
  const H f = sin(x * y) + x * x * x;
  const double s = std::sin(xv * yv), c = std::cos(xv * yv);
  EXPECT_NEAR(ad::value(f), s + xv * xv * xv, 4 * kEps);
  EXPECT_NEAR(f.grad[0].val, yv * c + 3 * xv * xv, 8 * kEps);
  EXPECT_NEAR(f.grad[0].grad[0], -yv * yv * s + 6 * xv, 8 * kEps);
  EXPECT_NEAR(f.grad[0].grad[1], c - xv * yv * s, 8 * kEps);
  EXPECT_NEAR(f.grad[1].grad[0], c - xv * yv * s, 8 * kEps);
  EXPECT_NEAR(f.grad[1].grad[1], -xv * xv * s, 8 * kEps);
  // value() and grad<N>() accept doubles too.
  EXPECT_EQ(ad::value(2.5), 2.5);
  EXPECT_EQ(ad::grad<3>(2.5), Vec3::Zero());
  EXPECT_EQ(ad::grad<2>(I::variable(1.0, 1))[1], 1.0);
}

// ============================================================ Jacobian machinery

// The kernel-side view of a state, and the alula_eval pointing into it.
struct State {
  std::vector<alula_node_state> nodes;
  std::vector<double> q, q_dot;
  double t = 0.37;
  int level = 0;
  alula_eval eval() const {
    alula_eval ev{};
    ev.t = t;
    ev.lambda = 1.0;
    ev.analysis = ALULA_ANALYSIS_DYNAMIC;
    ev.level = level;
    ev.n_nodes = static_cast<alula_index>(nodes.size());
    ev.nodes = nodes.data();
    ev.n_internal = static_cast<alula_index>(q.size());
    ev.q = q.empty() ? nullptr : q.data();
    ev.q_dot = q_dot.empty() ? nullptr : q_dot.data();
    return ev;
  }
  Node node(int n) const { return alula::to_node(nodes[static_cast<std::size_t>(n)]); }
};

Vec3 random_vec(std::mt19937& g, double scale) {
  std::normal_distribution<double> nd(0.0, scale);
  return Vec3(nd(g), nd(g), nd(g));
}

Node random_node(std::mt19937& g) {
  Node n;
  n.x = random_vec(g, 1.0);
  n.R = so3::exp(random_vec(g, 1.0));
  n.v = random_vec(g, 1.0);
  n.w = random_vec(g, 1.0);
  n.a = random_vec(g, 1.0);
  n.w_dot = random_vec(g, 1.0);
  return n;
}

// Two random nodes whose relative rotation R2 R1^T has the angle `rel` about a random
// axis.
State random_pair(std::mt19937& g, double rel) {
  State s;
  Node n1 = random_node(g), n2 = random_node(g);
  n2.R = so3::exp(Vec3(rel * random_vec(g, 1.0).normalized())) * n1.R;
  s.nodes = {alula::to_state(n1), alula::to_state(n2)};
  return s;
}

// Collects add / add_block into a dense local matrix and records what was written.
struct DenseWriter {
  MatrixXd J;
  int calls = 0;
  bool wrote_zero_column = false;
  DenseWriter(alula_index rows, alula_index cols) : J(MatrixXd::Zero(rows, cols)) {}
  alula_jacobian_writer writer() { return {this, &add, &add_block}; }
  static void add(void* ctx, alula_index r, alula_index c, alula_real v) {
    static_cast<DenseWriter*>(ctx)->J(r, c) += v;
  }
  static void add_block(void* ctx, alula_index r0, alula_index c0, alula_index nr,
                        alula_index nc, const alula_real* v, alula_index ld) {
    auto* w = static_cast<DenseWriter*>(ctx);
    ++w->calls;
    for (alula_index j = 0; j < nc; ++j) {
      bool all_zero = true;
      for (alula_index i = 0; i < nr; ++i) {
        w->J(r0 + i, c0 + j) += v[j * ld + i];
        all_zero = all_zero && v[j * ld + i] == 0.0;
      }
      w->wrote_zero_column = w->wrote_zero_column || all_zero;
    }
  }
};

template <int N, class F>
MatrixXd ad_jacobian(const State& s, double alpha, double beta, F&& f,
                     DenseWriter* record = nullptr) {
  const alula_eval ev = s.eval();
  ad::Workspace<N> ws(ev.n_nodes, ev.n_internal);
  DenseWriter w(ws.n_rows(), ws.n_cols());
  const alula_jacobian_writer jw = w.writer();
  EXPECT_EQ(ad::jacobian(ws, ev, alpha, beta, jw, f), ALULA_OK);
  if (record) *record = w;
  return w.J;
}

template <class F>
VectorXd residual(const State& s, F&& f) {
  const alula_eval ev = s.eval();
  ad::Workspace<1> ws(ev.n_nodes, ev.n_internal);
  VectorXd r = VectorXd::Zero(ws.n_rows());
  EXPECT_EQ(ad::evaluate(ws, ev, f, r.data()), ALULA_OK);
  return r;
}

// Perturb local column `col` of the state by eps: in the unknowns y (rate = false) or
// in their rates y' (rate = true; position and rotation columns have none).
void perturb(State& s, alula_index col, double eps, bool rate) {
  const auto nn = static_cast<alula_index>(s.nodes.size());
  if (col >= 12 * nn) {
    const auto k = static_cast<std::size_t>(col - 12 * nn);
    (rate ? s.q_dot : s.q)[k] += eps;
    return;
  }
  Node n = s.node(static_cast<int>(col / 12));
  const int c = static_cast<int>(col % 12), k = c % 3;
  switch (c / 3) {
    case 0:
      if (!rate) n.x[k] += eps;
      break;
    case 1:
      if (!rate) n.R = so3::exp(Vec3(eps * Vec3::Unit(k))) * n.R;  // spatial
      break;
    case 2:
      (rate ? n.a : n.v)[k] += eps;
      break;
    default:
      (rate ? n.w_dot : n.w)[k] += eps;
      break;
  }
  s.nodes[static_cast<std::size_t>(col / 12)] = alula::to_state(n);
}

// alpha dF/dy + beta dF/dy' by central differences of a residual map State -> VectorXd.
template <class R>
MatrixXd fd_jacobian(const State& s, double alpha, double beta, R&& res, double h) {
  const VectorXd r0 = res(s);
  const auto cols = static_cast<alula_index>(12 * s.nodes.size() + s.q.size());
  MatrixXd J(r0.size(), cols);
  for (alula_index c = 0; c < cols; ++c) {
    VectorXd col = VectorXd::Zero(r0.size());
    for (int rate = 0; rate < 2; ++rate) {
      State p = s, m = s;
      perturb(p, c, h, rate);
      perturb(m, c, -h, rate);
      col += (rate ? beta : alpha) * (res(p) - res(m)) / (2 * h);
    }
    J.col(c) = col;
  }
  return J;
}

// ------------------------------------------------------------- spring-damper
// Nodes 1, 2; d = x2 - x1, l = |d|, dv = v2 - v1. The force the spring-damper exerts
// on node 2 is -P and on node 1 +P, with
//     P = k (l - L0) d / l + c (d . dv) d / l^2,
// so its residual (internal force the node supplies, plus inertia m a) is
//     r1 = m1 a1 - P,   r2 = m2 a2 + P   (force rows; moment rows 0).
struct SpringDamper {
  double k = 40.0, c = 3.0, L0 = 0.8, m1 = 1.5, m2 = 2.5;
  template <class E, class S>
  void operator()(const E& e, S* r) const {
    using std::sqrt;
    const auto& n1 = e.nodes[0];
    const auto& n2 = e.nodes[1];
    const Vec3T<S> d = n2.x - n1.x, dv = n2.v - n1.v;
    const S l2 = d.squaredNorm();
    const S l = sqrt(l2);
    const Vec3T<S> P = (k * (l - L0) / l + c * d.dot(dv) / l2) * d;
    for (int i = 0; i < 3; ++i) {
      r[i] += m1 * n1.a[i] - P[i];
      r[6 + i] += m2 * n2.a[i] + P[i];
    }
  }
};

// Hand derivation. With n = d / l:
//   dP/dd  = k (1 - L0/l) I + k L0/l n n^T                        (elastic)
//          + c [ d dv^T + (d . dv) I ] / l^2 - 2 c (d . dv) d d^T / l^4   (damping)
//   dP/ddv = c d d^T / l^2
// and dd/dx1 = -I, dd/dx2 = I (same for dv / v). So with K = dP/dd, C = dP/ddv:
//   r1: x1 -> +alpha K, x2 -> -alpha K, v1 -> +alpha C + beta m1 I, v2 -> -alpha C
//   r2: x1 -> -alpha K, x2 -> +alpha K, v1 -> -alpha C, v2 -> +alpha C + beta m2 I
// and nothing in the rotation or angular-velocity columns.
MatrixXd hand_spring(const SpringDamper& sd, const State& s, double alpha, double beta) {
  const Node n1 = s.node(0), n2 = s.node(1);
  const Vec3 d = n2.x - n1.x, dv = n2.v - n1.v;
  const double l = d.norm(), dd = d.dot(dv);
  const Vec3 n = d / l;
  const Mat3 I = Mat3::Identity();
  const Mat3 K = sd.k * (1 - sd.L0 / l) * I + sd.k * sd.L0 / l * n * n.transpose() +
                 sd.c * (d * dv.transpose() + dd * I) / (l * l) -
                 2 * sd.c * dd * d * d.transpose() / std::pow(l, 4);
  const Mat3 C = sd.c * d * d.transpose() / (l * l);
  MatrixXd J = MatrixXd::Zero(12, 24);
  J.block<3, 3>(0, 0) = alpha * K;
  J.block<3, 3>(0, 12) = -alpha * K;
  J.block<3, 3>(6, 0) = -alpha * K;
  J.block<3, 3>(6, 12) = alpha * K;
  J.block<3, 3>(0, 6) = alpha * C + beta * sd.m1 * I;
  J.block<3, 3>(0, 18) = -alpha * C;
  J.block<3, 3>(6, 6) = -alpha * C;
  J.block<3, 3>(6, 18) = alpha * C + beta * sd.m2 * I;
  return J;
}

// ---------------------------------------------------------- rotational spring
// theta = log(R2 R1^T), the rotation vector of the relative rotation in global
// components; M = kr theta + cr (w2 - w1); the residual adds rotary inertia j w_dot:
//     r1 (moment rows) = j1 w_dot1 - M,   r2 = j2 w_dot2 + M.
struct RotationalSpring {
  double kr = 25.0, cr = 1.7, j1 = 0.3, j2 = 0.7;
  template <class E, class S>
  void operator()(const E& e, S* r) const {
    const auto& n1 = e.nodes[0];
    const auto& n2 = e.nodes[1];
    const Mat3T<S> Rrel = n2.R * n1.R.transpose();
    const Vec3T<S> M = kr * so3::log(Rrel) + cr * (n2.w - n1.w);
    for (int i = 0; i < 3; ++i) {
      r[3 + i] += j1 * n1.w_dot[i] - M[i];
      r[9 + i] += j2 * n2.w_dot[i] + M[i];
    }
  }
};

// Hand derivation (spatial virtual rotations delta_i: R_i -> exp(delta_i) R_i).
//   Node 2: R2 R1^T -> exp(delta2) R2 R1^T, a spatial rotation delta2 of Rrel.
//   Node 1: R2 R1^T -> R2 R1^T exp(-delta1) = exp(-Rrel delta1) Rrel (R exp(a) R^T =
//           exp(R a)), a spatial rotation -Rrel delta1 of Rrel, NOT -delta1.
// With d theta = Gamma^{-1}(theta) (spatial rotation of Rrel) (rotation.hpp):
//   d theta = Gamma^{-1}(theta) (delta2 - Rrel delta1)
//           = Gamma^{-1}(theta) delta2 - Gamma^{-T}(theta) delta1,
// using Gamma^{-1}(theta) exp(theta) = Gamma_R^{-1}(theta) = Gamma^{-T}(theta). The
// brief's "Gamma^{-1} (d theta_2 - d theta_1)" holds only when delta1 is along theta
// (checked to be wrong below). So, with Gi = Gamma^{-1}(theta):
//   r2: rot2 -> +alpha kr Gi, rot1 -> -alpha kr Gi Rrel (= -alpha kr Gi^T),
//       w2 -> +alpha cr I + beta j2 I, w1 -> -alpha cr I;
//   r1: the negatives, with beta j1 I on w1.
MatrixXd hand_rotational(const RotationalSpring& rs, const State& s, double alpha,
                         double beta, bool naive = false) {
  const Node n1 = s.node(0), n2 = s.node(1);
  const Mat3 Rrel = n2.R * n1.R.transpose();
  const Vec3 th = so3::log(Rrel);
  const Mat3 Gi = so3::tangent_inverse(th);
  const Mat3 I = Mat3::Identity();
  const Mat3 K2 = rs.kr * Gi;
  const Mat3 K1 = naive ? Mat3(-rs.kr * Gi) : Mat3(-rs.kr * Gi * Rrel);  // dM/ddelta1
  MatrixXd J = MatrixXd::Zero(12, 24);
  J.block<3, 3>(9, 15) = alpha * K2;
  J.block<3, 3>(9, 3) = alpha * K1;
  J.block<3, 3>(3, 15) = -alpha * K2;
  J.block<3, 3>(3, 3) = -alpha * K1;
  J.block<3, 3>(9, 21) = alpha * rs.cr * I + beta * rs.j2 * I;
  J.block<3, 3>(9, 9) = -alpha * rs.cr * I;
  J.block<3, 3>(3, 21) = -alpha * rs.cr * I;
  J.block<3, 3>(3, 9) = alpha * rs.cr * I + beta * rs.j1 * I;
  return J;
}

// Both in one element, as a generic callable (the form plugins use).
struct Both {
  SpringDamper sd;
  RotationalSpring rs;
  template <class E, class S>
  void operator()(const E& e, S* r) const {
    sd(e, r);
    rs(e, r);
  }
};

// Blocks of size O(k + c) = O(40); AD and hand formulas differ by round-off only:
// 1e-12 of the largest entry (a few hundred ulps) is the stated bound.
void expect_blocks_equal(const MatrixXd& ad_J, const MatrixXd& hand, const char* what) {
  const double scale = std::max(1.0, max_abs(hand));
  EXPECT_LE(max_abs(ad_J - hand), 1e-12 * scale) << what << "\nAD:\n"
                                                 << ad_J << "\nhand:\n"
                                                 << hand;
}

TEST(AdJacobian, SpringDamperMatchesHandDerivation) {
  std::mt19937 g(11u);
  const SpringDamper sd;
  for (int trial = 0; trial < 5; ++trial) {
    const State s = random_pair(g, 1.0);
    const double alpha = 0.9, beta = 13.0;
    const MatrixXd hand = hand_spring(sd, s, alpha, beta);
    expect_blocks_equal(ad_jacobian<1>(s, alpha, beta, sd), hand, "N=1");
    expect_blocks_equal(ad_jacobian<5>(s, alpha, beta, sd), hand, "N=5");  // last chunk 4
    expect_blocks_equal(ad_jacobian<8>(s, alpha, beta, sd), hand, "N=8");
    expect_blocks_equal(ad_jacobian<24>(s, alpha, beta, sd), hand, "N=24");
    // Sanity of the hand derivation itself: central differences, h = 1e-6, truncation
    // h^2 ~ 1e-12 and round-off eps |r| / h ~ 1e-9 of the O(10) residual: 1e-7 scale.
    const MatrixXd fd = fd_jacobian(
        s, alpha, beta, [&](const State& x) { return residual(x, sd); }, 1e-6);
    EXPECT_LE(max_abs(fd - hand), 1e-7 * std::max(1.0, max_abs(hand)));
  }
}

TEST(AdJacobian, RotationalSpringMatchesHandDerivation) {
  std::mt19937 g(12u);
  const RotationalSpring rs;
  for (double rel : {2.5, 2.5, 2.5, 1e-3, 0.7, 3.1}) {
    const State s = random_pair(g, rel);
    const Node n1 = s.node(0), n2 = s.node(1);
    ASSERT_NEAR(so3::log(Mat3(n2.R * n1.R.transpose())).norm(), rel, 1e-12);
    const double alpha = 1.3, beta = 7.0;
    const MatrixXd hand = hand_rotational(rs, s, alpha, beta);
    expect_blocks_equal(ad_jacobian<1>(s, alpha, beta, rs), hand, "N=1");
    expect_blocks_equal(ad_jacobian<8>(s, alpha, beta, rs), hand, "N=8");
    const MatrixXd fd = fd_jacobian(
        s, alpha, beta, [&](const State& x) { return residual(x, rs); }, 1e-6);
    EXPECT_LE(max_abs(fd - hand), 1e-7 * std::max(1.0, max_abs(hand)));
    // Gamma^{-1} (delta2 - delta1) is not the derivative for a general delta1.
    if (rel > 0.5) {
      EXPECT_GT(max_abs(ad_jacobian<8>(s, alpha, beta, rs) -
                        hand_rotational(rs, s, alpha, beta, true)),
                1e-2);
    }
  }
}

TEST(AdJacobian, CombinedElementAndLinearityInAlphaBeta) {
  std::mt19937 g(13u);
  const Both both;
  for (int trial = 0; trial < 3; ++trial) {
    const State s = random_pair(g, 2.5);
    const double alpha = 0.4, beta = 21.0;
    const MatrixXd hand =
        hand_spring(both.sd, s, alpha, beta) + hand_rotational(both.rs, s, alpha, beta);
    expect_blocks_equal(ad_jacobian<6>(s, alpha, beta, both), hand, "both, N=6");
    // alpha dF/dy + beta dF/dy' is linear in (alpha, beta): the seeds are scaled, so
    // only round-off separates the two sides (1e-13 of the largest entry).
    const MatrixXd J = ad_jacobian<6>(s, alpha, beta, both);
    const MatrixXd Jy = ad_jacobian<6>(s, 1.0, 0.0, both);
    const MatrixXd Jyp = ad_jacobian<6>(s, 0.0, 1.0, both);
    EXPECT_LE(max_abs(J - (alpha * Jy + beta * Jyp)), 1e-13 * max_abs(J));
    EXPECT_LE(max_abs(ad_jacobian<6>(s, 0.0, 0.0, both)), 0.0);
  }
}

// One node and two internal unknowns:
//   r[0..2] = k x - q0 e_x,  r[6] = q0 - x.x + c q1',  r[7] = q1^2 + m q0'.
// Hand: r[0..2]/x = alpha k I, r[0]/q0 = -alpha; r[6]/x = -2 alpha x^T,
// r[6]/q0 = alpha, r[6]/q1 = beta c; r[7]/q0 = beta m, r[7]/q1 = 2 alpha q1.
TEST(AdJacobian, InternalUnknownColumnsSeedQAndQDot) {
  const double k = 3.0, c = 0.25, m = 4.0;
  auto f = [&](const auto& e, auto* r) {
    const auto& n = e.nodes[0];
    for (int i = 0; i < 3; ++i) r[i] = k * n.x[i];
    r[0] -= e.q[0];
    r[6] = e.q[0] - n.x.squaredNorm() + c * e.q_dot[1];
    r[7] = e.q[1] * e.q[1] + m * e.q_dot[0];
  };
  std::mt19937 g(14u);
  State s;
  s.nodes = {alula::to_state(random_node(g))};
  s.q = {0.3, -1.1};
  s.q_dot = {2.0, 0.5};
  const double alpha = 1.1, beta = 3.0;
  const Vec3 x = s.node(0).x;
  MatrixXd hand = MatrixXd::Zero(8, 14);
  hand.block<3, 3>(0, 0) = alpha * k * Mat3::Identity();
  hand(0, 12) = -alpha;
  hand.block<1, 3>(6, 0) = -2 * alpha * x.transpose();
  hand(6, 12) = alpha;
  hand(6, 13) = beta * c;
  hand(7, 12) = beta * m;
  hand(7, 13) = 2 * alpha * s.q[1];
  expect_blocks_equal(ad_jacobian<3>(s, alpha, beta, f), hand, "internal, N=3");
  expect_blocks_equal(ad_jacobian<14>(s, alpha, beta, f), hand, "internal, N=14");
}

TEST(AdJacobian, WritesOnlyNonZeroColumnRuns) {
  std::mt19937 g(15u);
  const State s = random_pair(g, 1.0);
  DenseWriter rec(12, 24);
  const SpringDamper sd;
  const MatrixXd J = ad_jacobian<8>(s, 1.0, 0.0, sd, &rec);
  EXPECT_FALSE(rec.wrote_zero_column);
  // Non-zero columns x1, v1, x2, v2 = 0-2, 6-8, 12-14, 18-20; chunks of 8 split them
  // into the runs 0-2, 6-7 | 8, 12-14 | 18-20.
  EXPECT_EQ(rec.calls, 5);
  expect_blocks_equal(J, hand_spring(sd, s, 1.0, 0.0), "statics");
}

TEST(AdJacobian, EvaluateAddsAndStatusesPropagate) {
  std::mt19937 g(16u);
  const State s = random_pair(g, 1.0);
  const alula_eval ev = s.eval();
  ad::Workspace<4> ws(2, 0);
  const Both both;
  std::vector<double> out(12, 1.0);
  ASSERT_EQ(ad::evaluate(ws, ev, both, out.data()), ALULA_OK);
  const VectorXd r = residual(s, both);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], 1.0 + r[i]);
  // A callable may refuse the state; the helper hands its status back.
  auto refuse = [](const auto&, auto*) { return ALULA_RECOVERABLE; };
  DenseWriter w(12, 24);
  const alula_jacobian_writer jw = w.writer();
  EXPECT_EQ(ad::evaluate(ws, ev, refuse, out.data()), ALULA_RECOVERABLE);
  EXPECT_EQ(ad::jacobian(ws, ev, 1.0, 1.0, jw, refuse), ALULA_RECOVERABLE);
  // A workspace of other sizes is refused.
  ad::Workspace<4> wrong(3, 0);
  EXPECT_EQ(ad::evaluate(wrong, ev, both, out.data()), ALULA_FATAL);
  EXPECT_EQ(ad::jacobian(wrong, ev, 1.0, 1.0, jw, both), ALULA_FATAL);
}

// ------------------------------------------------------------- time derivatives
// A constraint between two nodes with 3 multipliers lambda = q: node 2 sits at the
// driven offset p(t) from node 1, measured in node 1's frame,
//     g = R1^T (x2 - x1 - p(t)),  p = (A sin(om t), B t^2, 0.1) (global components),
// and the node rows hold the reactions G^T lambda. With D = x2 - x1 - p and
// R1 -> exp(delta) R1: g -> R1^T exp(-delta) D = g + R1^T [D x] delta, so
//     G = [ -R1^T, R1^T [D x], R1^T, 0 ]  and  G^T lambda =
//     ( -R1 lambda, -D x (R1 lambda), R1 lambda, 0 ).
// dg/dt then has the explicit term -R1^T p'(t), which depends on R1: the level-1
// Jacobian needs the time direction. The drive goes through
// drive_value(time_of(e), p, p', p''), as a host drive would.
struct OffsetConstraint {
  double A = 0.3, om = 2.0, B = 0.5;
  template <class E, class S>
  void operator()(const E& e, S* r) const {
    const auto& n1 = e.nodes[0];
    const auto& n2 = e.nodes[1];
    const S t = ad::time_of(e);
    const double tv = ad::value(t);
    const S p0 = ad::drive_value(t, A * std::sin(om * tv), A * om * std::cos(om * tv),
                                 -A * om * om * std::sin(om * tv));
    const S p1 = ad::drive_value(t, B * tv * tv, 2 * B * tv, 2 * B);
    const Vec3T<S> D = n2.x - n1.x - Vec3T<S>(p0, p1, S(0.1));
    const Vec3T<S> g = n1.R.transpose() * D;
    const Vec3T<S> lam(e.q[0], e.q[1], e.q[2]);
    const Vec3T<S> f = n1.R * lam;
    const Vec3T<S> m = -D.cross(f);
    for (int i = 0; i < 3; ++i) {
      r[i] += -f[i];
      r[3 + i] += m[i];
      r[6 + i] += f[i];
      r[12 + i] += g[i];
    }
  }
};

State constraint_state(std::mt19937& g) {
  State s = random_pair(g, 1.2);
  s.q = {0.4, -0.8, 1.3};
  s.q_dot = {0.2, 0.6, -0.3};
  return s;
}

// The state a time h later along the motion the SDK assumes: x'' = a, R = exp(h w +
// h^2/2 w_dot) R (so R' = [w x] R, R'' = ([w_dot x] + [w x]^2) R), v' = a, w' = w_dot,
// q' = q_dot, and no jerk.
State advance(const State& s, double h) {
  State o = s;
  o.t += h;
  for (std::size_t n = 0; n < s.nodes.size(); ++n) {
    Node a = s.node(static_cast<int>(n));
    Node b = a;
    b.x = a.x + h * a.v + 0.5 * h * h * a.a;
    b.R = so3::exp(Vec3(h * a.w + 0.5 * h * h * a.w_dot)) * a.R;
    b.v = a.v + h * a.a;
    b.w = a.w + h * a.w_dot;
    o.nodes[n] = alula::to_state(b);
  }
  for (std::size_t k = 0; k < s.q.size(); ++k) o.q[k] += h * s.q_dot[k];
  return o;
}

TEST(AdTime, DerivativesAlongTheMotionMatchFiniteDifferences) {
  std::mt19937 g(21u);
  const OffsetConstraint f;
  for (int trial = 0; trial < 3; ++trial) {
    const State s = constraint_state(g);
    const alula_eval ev = s.eval();
    ad::Workspace<4> ws(2, 3);
    VectorXd d1(15), d2(15), d1_only(15);
    ASSERT_EQ(ad::time_derivatives(ws, ev, f, d1.data(), d2.data()), ALULA_OK);
    ASSERT_EQ(ad::time_derivatives(ws, ev, f, d1_only.data()), ALULA_OK);
    EXPECT_LE(max_abs(d1 - d1_only), 1e-14 * max_abs(d1));  // two routes, same numbers
    auto res = [&](double h) { return residual(advance(s, h), f); };
    // First derivative: central differences, h = 1e-5: truncation h^2/6 |F'''| ~ 1e-10,
    // round-off eps |F| / h ~ 1e-10 for the O(10) rows: 1e-8.
    const double h1 = 1e-5;
    const VectorXd fd1 = (res(h1) - res(-h1)) / (2 * h1);
    EXPECT_LE(max_abs(d1 - fd1), 1e-8 * std::max(1.0, max_abs(d1))) << d1.transpose();
    // Second derivative: h = 1e-4: truncation h^2/12 |F''''| ~ 1e-9, round-off
    // 4 eps |F| / h^2 ~ 1e-7: 1e-6.
    const double h2 = 1e-4;
    const VectorXd fd2 = (res(h2) - 2 * res(0.0) + res(-h2)) / (h2 * h2);
    EXPECT_LE(max_abs(d2 - fd2), 1e-6 * std::max(1.0, max_abs(d2))) << d2.transpose();
  }
}

TEST(AdTime, ConstraintResidualLevels) {
  std::mt19937 g(22u);
  const OffsetConstraint f;
  State s = constraint_state(g);
  ad::Workspace<4> ws(2, 3);
  const VectorXd r0 = residual(s, f);
  VectorXd d1(15), d2(15);
  ASSERT_EQ(ad::time_derivatives(ws, s.eval(), f, d1.data(), d2.data()), ALULA_OK);
  for (int level = 0; level <= 2; ++level) {
    s.level = level;
    VectorXd out = VectorXd::Zero(15);
    ASSERT_EQ(ad::constraint_residual(ws, s.eval(), f, out.data()), ALULA_OK);
    const VectorXd& want = level == 0 ? r0 : (level == 1 ? d1 : d2);
    // Node rows are the reactions at every level; constraint rows the level-th
    // derivative. Same arithmetic up to the nesting: a few ulps.
    EXPECT_LE(max_abs(out.head(12) - r0.head(12)), 8 * kEps * max_abs(r0));
    EXPECT_LE(max_abs(out.tail(3) - want.tail(3)),
              8 * kEps * std::max(1.0, max_abs(want)));
  }
  s.level = 3;
  VectorXd out = VectorXd::Zero(15);
  EXPECT_EQ(ad::constraint_residual(ws, s.eval(), f, out.data()), ALULA_FATAL);
}

TEST(AdTime, ConstraintJacobianAtLevelOne) {
  std::mt19937 g(23u);
  const OffsetConstraint f;
  for (int trial = 0; trial < 3; ++trial) {
    State s = constraint_state(g);
    const double alpha = 1.0, beta = 5.0;
    // Level 0 is the ordinary Jacobian.
    ad::Workspace<5> ws(2, 3);
    DenseWriter w0(15, 27), w1(15, 27);
    s.level = 0;
    ASSERT_EQ(ad::constraint_jacobian(ws, s.eval(), alpha, beta, w0.writer(), f),
              ALULA_OK);
    EXPECT_LE(max_abs(w0.J - ad_jacobian<5>(s, alpha, beta, f)), 0.0);
    // Level 1 against central differences of the level-1 residual (h = 1e-6:
    // truncation ~1e-12, round-off eps |F| / h ~ 1e-9 of O(10) rows: 1e-7).
    s.level = 1;
    ASSERT_EQ(ad::constraint_jacobian(ws, s.eval(), alpha, beta, w1.writer(), f),
              ALULA_OK);
    auto level1 = [&](const State& x) {
      State y = x;
      y.level = 1;
      VectorXd out = VectorXd::Zero(15);
      EXPECT_EQ(ad::constraint_residual(ws, y.eval(), f, out.data()), ALULA_OK);
      return out;
    };
    const MatrixXd fd = fd_jacobian(s, alpha, beta, level1, 1e-6);
    EXPECT_LE(max_abs(w1.J - fd), 1e-7 * std::max(1.0, max_abs(fd)));
    // The level-1 rows depend on velocities (G v): those columns are not empty.
    EXPECT_GT(w1.J.block(12, 6, 3, 3).norm(), 0.1);
    s.level = 2;
    DenseWriter w2(15, 27);
    EXPECT_EQ(ad::constraint_jacobian(ws, s.eval(), alpha, beta, w2.writer(), f),
              ALULA_FATAL);
  }
}

// No helper allocates once the workspace exists (the brief: workspaces allocated once).
TEST(AdJacobian, HelpersDoNotAllocate) {
  std::mt19937 g(31u);
  State s = constraint_state(g);
  const Both both;
  const OffsetConstraint con;
  const long at_start = g_allocations.load();
  ad::Workspace<8> ws(2, 3);
  EXPECT_GT(g_allocations.load(),
            at_start);  // the counter works: the workspace allocates
  DenseWriter w(15, 27);
  const alula_jacobian_writer jw = w.writer();
  std::vector<double> out(15, 0.0), d1(15), d2(15);
  auto element = [&](const auto& e, auto* r) { both(e, r); };
  auto run_all = [&] {
    alula_eval ev = s.eval();
    ev.level = 0;
    ad::evaluate(ws, ev, element, out.data());
    ad::jacobian(ws, ev, 1.0, 2.0, jw, element);
    ad::time_derivatives(ws, ev, con, d1.data(), d2.data());
    ad::time_derivatives(ws, ev, con, d1.data());
    for (int level = 0; level <= 2; ++level) {
      ev.level = level;
      ad::constraint_residual(ws, ev, con, out.data());
      if (level < 2) ad::constraint_jacobian(ws, ev, 1.0, 2.0, jw, con);
    }
  };
  run_all();
  const long before = g_allocations.load();
  run_all();
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
