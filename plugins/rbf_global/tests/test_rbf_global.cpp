// rbf_global through the C boundary: linear reproduction and a finite rigid motion,
// the transpose (force and moment conserved), frame invariance, duplicated points
// merged, flat and collinear supports falling back to constants with one warning, a
// far aerodynamic point, the refusals, and the convergence of a smooth field.
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../rbf_global_operator.hpp"
#include "alula/kernel/log.hpp"
#include "mapper_fixture.hpp"

namespace {

using alula::test::ModelFixture;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

using alula::test::CapturedLog;

// An rbf_global instance with extra parameters (e.g. R"(, "kernel": "wendland")").
struct Mapper : alula::test::MapperFixture {
  explicit Mapper(const std::string& extra = "") : MapperFixture("rbf_global", extra) {}
};

// A curved shell (z = 0.3 u^2 over [0, a] x [0, b], shifted off the origin) of nx x ny
// nodes, each followed by its normal offsets x + l n, x - l n (aero_coupling's
// "normal" layout, l = the node spacing), and an ax x ay aerodynamic grid on the
// mid-surface that shares no point with it.
struct Shell {
  VectorXd xs, xa;
  double h = 0.0;
  Shell(int nx, int ny, int ax, int ay, double a = 1.0, double b = 3.0,
        bool offsets = true) {
    const Vector3d o(0.4, -0.2, 0.1);
    auto surface = [&](double u, double v, Vector3d& n) -> Vector3d {
      n = Vector3d(-0.6 * u, 0.0, 1.0).normalized();
      return Vector3d(u, v, 0.3 * u * u) + o;
    };
    const double hu = a / (nx - 1), hv = b / (ny - 1);
    h = std::min(hu, hv);
    const int per = offsets ? 3 : 1;
    xs.resize(3 * nx * ny * per);
    int k = 0;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        Vector3d n;
        const Vector3d x = surface(i * hu, j * hv, n);
        xs.segment<3>(3 * k++) = x;
        if (offsets) {
          xs.segment<3>(3 * k++) = x + h * n;
          xs.segment<3>(3 * k++) = x - h * n;
        }
      }
    xa.resize(3 * ax * ay);
    k = 0;
    for (int i = 0; i < ax; ++i)
      for (int j = 0; j < ay; ++j) {
        Vector3d n;
        xa.segment<3>(3 * k++) = surface(a * (i + 0.5) / ax, b * (j + 0.5) / ay, n);
      }
  }
};

using alula::test::moved;

// 30 deg about an oblique axis, and a translation: the contract's finite rigid motion.
const Matrix3d kQ =
    Eigen::AngleAxisd(M_PI / 6, Vector3d(1, -2, 0.7).normalized()).toRotationMatrix();
const Vector3d kT(0.7, -1.3, 2.1);

// Row sums, and the largest error of each linear monomial of the scaled, centred
// coordinates (x - x_c) / L reproduced by H.
struct Reproduction {
  double rowsum = 0.0, linear = 0.0;
};
Reproduction reproduction(const MatrixXd& H, const VectorXd& xs, const VectorXd& xa) {
  Reproduction r;
  const Eigen::Index ns = xs.size() / 3;
  Vector3d c = Vector3d::Zero();
  for (Eigen::Index j = 0; j < ns; ++j) c += xs.segment<3>(3 * j) / double(ns);
  double L = 0.0;
  for (Eigen::Index j = 0; j < ns; ++j)
    L = std::max(L, (xs.segment<3>(3 * j) - c).norm());
  for (Eigen::Index p = 0; p < H.rows(); ++p) {
    r.rowsum = std::max(r.rowsum, std::abs(H.row(p).sum() - 1.0));
    for (int d = 0; d < 3; ++d) {
      double s = 0.0;
      for (Eigen::Index j = 0; j < ns; ++j) s += H(p, j) * (xs[3 * j + d] - c[d]) / L;
      r.linear = std::max(r.linear, std::abs(s - (xa[3 * p + d] - c[d]) / L));
    }
  }
  return r;
}

TEST(RbfGlobal, ReproducesLinearFieldsAndAFiniteRigidMotion) {
  // The brief's conditioning cloud: 6 x 16 nodes x 3 (normal offsets), 9 x 25 grid.
  const Shell s(6, 16, 9, 25);
  for (const char* kernel : {"thin_plate", "wendland"}) {
    SCOPED_TRACE(kernel);
    CapturedLog log;
    Mapper m(std::string(R"(, "kernel": ")") + kernel + "\"");
    EXPECT_EQ(m.order(), std::make_pair(1, -1));  // nothing built yet
    ASSERT_EQ(m.build(s.xs, s.xa), ALULA_OK) << m.msg.text;
    EXPECT_EQ(m.order(), std::make_pair(1, 1));  // no fallback on a well-posed cloud
    EXPECT_TRUE(log.warnings().empty()) << log.warnings().front();
    const MatrixXd H = m.weights(s.xa.size() / 3, s.xs.size() / 3);
    ASSERT_TRUE(H.allFinite());
    const Reproduction r = reproduction(H, s.xs, s.xa);
    const auto direct = alula::rbf_global::build_operator(
        std::span<const double>(s.xs.data(), size_t(s.xs.size())),
        std::span<const double>(s.xa.data(), size_t(s.xa.size())),
        {kernel[0] == 'w' ? alula::rbf_global::Kernel::wendland
                          : alula::rbf_global::Kernel::thin_plate,
         0.0, 3000});
    std::printf(
        "[%s] 288 supports, 225 aero: rcond(M) %.2e, |row sum - 1| %.1e, "
        "linear %.1e\n",
        kernel, direct.rcond, r.rowsum, r.linear);
    EXPECT_LT(r.rowsum, 1e-12);
    EXPECT_LT(r.linear, 1e-10);
    // H x_s on the reference is the aero cloud; the rigidly moved supports move the
    // aero points rigidly (relative to the cloud's extent).
    EXPECT_LT((m.apply(s.xs, s.xa.size() / 3) - s.xa).cwiseAbs().maxCoeff(), 1e-10 * 3);
    const VectorXd xa = m.apply(moved(s.xs, kQ, kT), s.xa.size() / 3);
    EXPECT_LT((xa - moved(s.xa, kQ, kT)).cwiseAbs().maxCoeff(), 1e-10 * 3);
  }
}

TEST(RbfGlobal, TransposeConservesForceAndMoment) {
  const Shell s(5, 15, 8, 24);
  Mapper m;
  ASSERT_EQ(m.build(s.xs, s.xa), ALULA_OK) << m.msg.text;
  const Eigen::Index ns = s.xs.size() / 3, na = s.xa.size() / 3;
  const VectorXd dx = VectorXd::LinSpaced(3 * ns, -1.0, 2.0).array().sin();
  const VectorXd fa = VectorXd::LinSpaced(3 * na, 0.5, -3.0).array().cos();
  const VectorXd fs = m.transpose(fa, ns);
  // Virtual work: the same products summed in another order (|terms| ~ 600).
  const double lhs = fa.dot(m.apply(dx, na)), rhs = fs.dot(dx);
  EXPECT_NEAR(lhs, rhs, 1e-12 * 600);
  // Total force (rows sum to one) and moment about an arbitrary point (linear
  // reproduction): sum_j x_j x f_j = sum_p (H x_s)_p x f_p = sum_p x_p x f_p.
  const Vector3d o(0.3, 1.1, -0.4);
  Vector3d Fa = Vector3d::Zero(), Fs = Vector3d::Zero(), Ma = Vector3d::Zero(),
           Ms = Vector3d::Zero();
  for (Eigen::Index p = 0; p < na; ++p) {
    Fa += fa.segment<3>(3 * p);
    Ma += (s.xa.segment<3>(3 * p) - o).cross(Vector3d(fa.segment<3>(3 * p)));
  }
  for (Eigen::Index j = 0; j < ns; ++j) {
    Fs += fs.segment<3>(3 * j);
    Ms += (s.xs.segment<3>(3 * j) - o).cross(Vector3d(fs.segment<3>(3 * j)));
  }
  EXPECT_LT((Fs - Fa).norm(), 1e-10 * Fa.norm());
  EXPECT_LT((Ms - Ma).norm(), 1e-10 * Ma.norm());
  // The weights are H: H x_s from the triplets against apply.
  const MatrixXd H = m.weights(na, ns);
  VectorXd Hx(3 * na);
  for (int c = 0; c < 3; ++c)
    for (Eigen::Index p = 0; p < na; ++p) {
      double v = 0.0;
      for (Eigen::Index j = 0; j < ns; ++j) v += H(p, j) * dx[3 * j + c];
      Hx[3 * p + c] = v;
    }
  EXPECT_LT((Hx - m.apply(dx, na)).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(RbfGlobal, FrameInvariance) {
  // The conformance cloud: a 5 x 15 shell with normal offsets, an 8 x 24 lattice.
  const Shell s(5, 15, 8, 24);
  const Eigen::Index ns = s.xs.size() / 3, na = s.xa.size() / 3;
  for (const char* kernel : {"thin_plate", "wendland"}) {
    SCOPED_TRACE(kernel);
    Mapper m(std::string(R"(, "kernel": ")") + kernel + "\"");
    ASSERT_EQ(m.build(s.xs, s.xa), ALULA_OK) << m.msg.text;
    const MatrixXd H = m.weights(na, ns);
    ASSERT_EQ(m.build(moved(s.xs, kQ, 10.0 * kT), moved(s.xa, kQ, 10.0 * kT)), ALULA_OK);
    const double d = (m.weights(na, ns) - H).cwiseAbs().maxCoeff();
    std::printf("[%s] frame invariance: max |H' - H| = %.2e\n", kernel, d);
    EXPECT_LT(d, 1e-12);
  }
}

TEST(RbfGlobal, DuplicatedSupportsShareTheirWeightEqually) {
  const Shell s(5, 15, 8, 24);
  const Eigen::Index ns = s.xs.size() / 3, na = s.xa.size() / 3;
  Mapper m;
  ASSERT_EQ(m.build(s.xs, s.xa), ALULA_OK);
  const MatrixXd H = m.weights(na, ns);
  // Support points 7 and 100 repeated: 7 twice more (one copy moved by 1e-14 of the
  // cloud size), 100 once, appended.
  VectorXd xs(s.xs.size() + 9);
  xs << s.xs, s.xs.segment<3>(21), s.xs.segment<3>(21) + Vector3d(1e-14, 0, 0),
      s.xs.segment<3>(300);
  CapturedLog log;
  ASSERT_EQ(m.build(xs, s.xa), ALULA_OK) << m.msg.text;
  EXPECT_EQ(m.order(), std::make_pair(1, 1));
  const auto w = log.warnings();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("3 duplicated support point(s) in 2 group(s)"), std::string::npos)
      << w[0];
  EXPECT_NE(w[0].find("support point 225 on support point 7"), std::string::npos) << w[0];
  const MatrixXd Hd = m.weights(na, ns + 3);
  ASSERT_TRUE(Hd.allFinite());
  const Reproduction r = reproduction(Hd, xs, s.xa);
  EXPECT_LT(r.rowsum, 1e-12);
  EXPECT_LT(r.linear, 1e-10);
  // The unique solve is the one without copies; each copy takes an equal share.
  for (Eigen::Index p = 0; p < na; ++p) {
    EXPECT_NEAR(Hd(p, 7), H(p, 7) / 3.0, 1e-12);
    EXPECT_EQ(Hd(p, ns), Hd(p, 7));
    EXPECT_EQ(Hd(p, ns + 1), Hd(p, 7));
    EXPECT_NEAR(Hd(p, 100), H(p, 100) / 2.0, 1e-12);
    EXPECT_EQ(Hd(p, ns + 2), Hd(p, 100));
  }
  EXPECT_LT((Hd.leftCols(7) - H.leftCols(7)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RbfGlobal, FlatAndCollinearSupportsFallBackToConstants) {
  for (const char* kernel : {"thin_plate", "wendland"}) {
    SCOPED_TRACE(kernel);
    // The shell's nodes alone on a flat plate (z = 0.1 + round-off of a rotation):
    // coplanar, the linear polynomial not unisolvent.
    const Shell plate(5, 15, 8, 24, 1.0, 3.0, false);
    VectorXd xs = plate.xs, xa = plate.xa;
    for (Eigen::Index i = 0; i < xs.size() / 3; ++i) xs[3 * i + 2] = 0.1;
    for (Eigen::Index i = 0; i < xa.size() / 3; ++i) xa[3 * i + 2] = 0.1;
    xs = moved(xs, kQ, kT);
    xa = moved(xa, kQ, kT);
    CapturedLog log;
    Mapper m(std::string(R"(, "kernel": ")") + kernel + "\"");
    ASSERT_EQ(m.build(xs, xa), ALULA_OK) << m.msg.text;
    EXPECT_EQ(m.order(), std::make_pair(1, 0));
    auto w = log.warnings();
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("coplanar"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("all 192 rows fall back to order 0"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("the first aerodynamic point 0 at ("), std::string::npos) << w[0];
    MatrixXd H = m.weights(xa.size() / 3, xs.size() / 3);
    ASSERT_TRUE(H.allFinite());
    EXPECT_LT(reproduction(H, xs, xa).rowsum, 1e-12);

    // A beam axis: 20 collinear nodes, aero points around it.
    VectorXd axis(60), around(3 * 12);
    for (int i = 0; i < 20; ++i) axis.segment<3>(3 * i) = Vector3d(0.1, 0.05 * i, -0.2);
    for (int p = 0; p < 12; ++p)
      around.segment<3>(3 * p) =
          Vector3d(0.1 + 0.02 * std::cos(p), 0.08 * p + 0.03, -0.2 + 0.02 * std::sin(p));
    ASSERT_EQ(m.build(moved(axis, kQ, kT), moved(around, kQ, kT)), ALULA_OK)
        << m.msg.text;
    EXPECT_EQ(m.order(), std::make_pair(1, 0));
    w = log.warnings();
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NE(w[1].find("collinear"), std::string::npos) << w[1];
    H = m.weights(12, 20);
    ASSERT_TRUE(H.allFinite());
    EXPECT_LT(reproduction(H, axis, around).rowsum, 1e-12);

    // Every support point the same: one unique point, each copy weight 1/4.
    VectorXd one(12);
    for (int i = 0; i < 4; ++i) one.segment<3>(3 * i) = Vector3d(0.5, 0.5, 0.5);
    ASSERT_EQ(m.build(one, around), ALULA_OK) << m.msg.text;
    H = m.weights(12, 4);
    EXPECT_LT((H.array() - 0.25).abs().maxCoeff(), 1e-15);
    EXPECT_EQ(log.warnings().size(), 4u);  // duplicates, and order 0
  }
}

TEST(RbfGlobal, FarAerodynamicPointStaysFiniteAndLinear) {
  const Shell s(5, 15, 8, 24);
  VectorXd xa(s.xa.size() + 3);
  // 10 times the cloud's size (about 1.6 m) away from it.
  xa << s.xa, Vector3d(17.0, -9.0, 8.0);
  for (const char* kernel : {"thin_plate", "wendland"}) {
    SCOPED_TRACE(kernel);
    CapturedLog log;
    Mapper m(std::string(R"(, "kernel": ")") + kernel + "\"");
    ASSERT_EQ(m.build(s.xs, xa), ALULA_OK) << m.msg.text;
    EXPECT_EQ(m.order(), std::make_pair(1, 1));
    EXPECT_TRUE(log.warnings().empty());
    const MatrixXd H = m.weights(xa.size() / 3, s.xs.size() / 3);
    ASSERT_TRUE(H.allFinite());
    const Reproduction r = reproduction(H, s.xs, xa);
    EXPECT_LT(r.rowsum, 1e-12);
    EXPECT_LT(r.linear, 1e-10);
    const VectorXd y = m.apply(moved(s.xs, kQ, kT), xa.size() / 3);
    EXPECT_LT((y - moved(xa, kQ, kT)).cwiseAbs().maxCoeff(), 1e-10 * 20);
  }
}

TEST(RbfGlobal, Refusals) {
  const Shell s(3, 5, 2, 2);
  Mapper m;
  auto refused = [&](const VectorXd& xs, const VectorXd& xa, const std::string& what) {
    EXPECT_EQ(m.build(xs, xa), ALULA_FATAL);
    EXPECT_NE(std::string(m.msg.text).find(what), std::string::npos) << m.msg.text;
  };
  ASSERT_EQ(m.build(s.xs, s.xa), ALULA_OK);
  refused(VectorXd(0), s.xa, "support cloud is empty");
  EXPECT_EQ(m.order(), std::make_pair(1, -1));  // unbuilt again, not the stale H
  VectorXd bad = s.xs;
  bad[3 * 4 + 1] = NAN;
  refused(bad, s.xa, "support point 4 has a non-finite coordinate");
  bad = s.xa;
  bad[3 * 2] = INFINITY;
  refused(s.xs, bad, "aerodynamic point 2 has a non-finite coordinate");
  // Above max_support_points: the count, the dense cost and where to go.
  Mapper small(R"(, "max_support_points": 40)");
  EXPECT_EQ(small.build(s.xs, s.xa), ALULA_FATAL);
  const std::string text = small.msg.text;
  EXPECT_NE(text.find("45 support points exceed max_support_points = 40"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("MB"), std::string::npos) << text;
  EXPECT_NE(text.find("use mls_rbf"), std::string::npos) << text;
  // A radius with the thin-plate spline (which has none).
  try {
    Mapper r(R"(, "kernel": "thin_plate", "radius": 0.5)");
    ADD_FAILURE() << "radius with thin_plate accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("thin-plate spline has no support radius"),
              std::string::npos)
        << e.what();
  }
}

// Max interpolation error of f = sin(2x + 0.5) cos(1.3y) + 0.5 sin(y + z) on the
// aerodynamic grid, the supports sampled from f, on shells refined together.
struct Errors {
  std::vector<double> h, all, interior;
};
Errors refine(const std::string& params, std::initializer_list<int> nxs) {
  auto f = [](const Vector3d& x) {
    return std::sin(2 * x[0] + 0.5) * std::cos(1.3 * x[1]) + 0.5 * std::sin(x[1] + x[2]);
  };
  Errors e;
  Mapper m(params);
  for (int nx : nxs) {
    const int ny = 3 * (nx - 1) + 1;
    const Shell s(nx, ny, nx + 3, ny + 7);
    EXPECT_EQ(m.build(s.xs, s.xa), ALULA_OK) << m.msg.text;
    const Eigen::Index ns = s.xs.size() / 3, na = s.xa.size() / 3;
    VectorXd fs = VectorXd::Zero(3 * ns);  // f carried in the first coordinate
    for (Eigen::Index j = 0; j < ns; ++j) fs[3 * j] = f(s.xs.segment<3>(3 * j));
    const VectorXd fa = m.apply(fs, na);
    double all = 0.0, interior = 0.0;
    for (Eigen::Index p = 0; p < na; ++p) {
      const Vector3d x = s.xa.segment<3>(3 * p);
      const double err = std::abs(fa[3 * p] - f(x));
      all = std::max(all, err);
      // The middle half of the plate in both directions (0.4 + [0.25, 0.75], -0.2 +
      // [0.75, 2.25]).
      if (x[0] > 0.65 && x[0] < 1.15 && x[1] > 0.55 && x[1] < 2.05)
        interior = std::max(interior, err);
    }
    e.h.push_back(s.h);
    e.all.push_back(all);
    e.interior.push_back(interior);
  }
  return e;
}
// Least-squares slope of log e against log h.
double fitted_rate(const std::vector<double>& h, const std::vector<double>& e) {
  const std::size_t n = h.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = std::log(h[i]), y = std::log(e[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}
void print(const char* what, const Errors& e) {
  for (std::size_t i = 0; i < e.h.size(); ++i)
    std::printf("[%s] h %.4f  max error %.3e  interior %.3e\n", what, e.h[i], e.all[i],
                e.interior[i]);
  std::printf("[%s] fitted rate: max %.2f, interior %.2f\n", what,
              fitted_rate(e.h, e.all), fitted_rate(e.h, e.interior));
}

TEST(RbfGlobal, ThinPlateConvergesAtAboutOrderPlusOne) {
  // 288 .. 1935 support points (h = 1/5 .. 1/14).
  const Errors e = refine("", {6, 8, 11, 15});
  print("thin_plate", e);
  // Measured: max 1.69 (the edges of the cloud limit it), interior 4.0 (h^2 and
  // better away from the edges). Order 1 + 1 = 2 expected in the interior; the
  // boundary layer of surface splines lowers the max-norm rate below 2: assert
  // 1.4 .. 2.4 on the max error and >= 1.8 inside.
  EXPECT_GT(fitted_rate(e.h, e.all), 1.4);
  EXPECT_LT(fitted_rate(e.h, e.all), 2.4);
  EXPECT_GT(fitted_rate(e.h, e.interior), 1.8);
}

TEST(RbfGlobal, WendlandConvergesWithTheDefaultRadius) {
  // The default radius is the cloud's size, fixed under refinement.
  const Errors e = refine(R"(, "kernel": "wendland")", {6, 8, 11, 15});
  print("wendland", e);
  EXPECT_GT(fitted_rate(e.h, e.all), 1.7);
  EXPECT_LT(fitted_rate(e.h, e.all), 2.8);
  // A radius scaled with the spacing (stationary, rho = 6 h) saturates: the error
  // stops decreasing (printed; README.md "Kernels" says why).
  Errors st;
  for (int nx : {6, 8, 11}) {
    const double h = 1.0 / (nx - 1);
    const Errors one =
        refine(R"(, "kernel": "wendland", "radius": )" + std::to_string(6 * h), {nx});
    st.h.push_back(one.h[0]);
    st.all.push_back(one.all[0]);
    st.interior.push_back(one.interior[0]);
  }
  print("wendland rho = 6h", st);
  EXPECT_LT(fitted_rate(st.h, st.all), 0.8);
}

}  // namespace
