// The Moving Least Squares interface operator H (x_a = H x_s, f_s = H^T f_a) with
// compactly supported Wendland C2 weights, independent of the SDK registration so that
// a benchmark can include it alone (it needs Eigen, nanoflann and alula/errors.hpp).
// README.md has the derivation; in short, for aero point p:
//
//   neighbourhood: d_k the distance to the k-th nearest support point, rho =
//     radius_factor 1.5 d_k (fewer than k points, or d_k = 0: rho = radius_factor
//     2 d_max); the support points with d < rho;
//   weights: w_j = phi(|x_j - x_p| / rho), phi(r) = (1 - r)^4 (4 r + 1) on [0, 1);
//   basis: b(x) = [1, u, (quadratic) u_i u_k], u = (x - x_p) / rho;
//   row: H_pj = e_1^T A^-1 b_j w_j with A = sum_j w_j b_j b_j^T, computed from the
//     column-pivoted QR of the weighted basis matrix sqrt(W) B (not from A, whose
//     condition number is the square of that matrix's);
//   fallback: a rank-deficient or ill-conditioned row drops to the next lower order
//     (quadratic -> linear -> constant = Shepard, w_j / sum w).
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <alula/errors.hpp>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <nanoflann.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace alula::mls {

// Number of terms of the complete polynomial basis of degree `order` in 3-D.
inline constexpr int basis_size(int order) {
  return order == 0 ? 1 : order == 1 ? 4 : 10;
}

// Wendland's C2 function, compactly supported on [0, 1): phi(0) = 1, phi, phi' and phi''
// vanish at r = 1, so a point leaving the neighbourhood takes its weight with it
// continuously.
inline double wendland_c2(double r) {
  if (!(r < 1.0)) return 0.0;
  const double s = 1.0 - r;
  return s * s * s * s * (4.0 * r + 1.0);
}

struct Options {
  int order = 1;               // 1 = linear, 2 = quadratic
  std::size_t neighbours = 0;  // k; 0 = automatic (10 linear, 20 quadratic)
  double radius_factor = 1.0;  // >= 1, multiplies rho
};

inline std::size_t effective_neighbours(const Options& o) {
  return o.neighbours != 0 ? o.neighbours : (o.order >= 2 ? 20 : 10);
}

// What the fallbacks did in one build: rows per order reached, the first row that fell
// back (the lowest index), its point and the reciprocal condition estimate that sent it
// down.
struct BuildReport {
  std::array<std::size_t, 3> rows_at_order{0, 0, 0};
  int built_order = -1;  // lowest order any row reached (-1: no row)
  std::size_t first_fallback = std::numeric_limits<std::size_t>::max();
  std::array<double, 3> first_point{0, 0, 0};
  int first_order = -1;      // the order that first row ended at
  double first_rcond = 0.0;  // its estimate at the declared order
  std::size_t fallbacks(int declared) const {
    std::size_t n = 0;
    for (int o = 0; o < declared; ++o) n += rows_at_order[static_cast<std::size_t>(o)];
    return n;
  }
  // The WARN line: how many rows fell back, to which order, the first such point.
  std::string summary(int declared, std::size_t rows) const {
    static const char* names[3] = {"constant (Shepard)", "linear", "quadratic"};
    std::string s = std::to_string(fallbacks(declared)) + " of " + std::to_string(rows) +
                    " rows fell back from " + names[declared] + ":";
    for (int o = declared - 1; o >= 0; --o)
      if (rows_at_order[static_cast<std::size_t>(o)] != 0)
        s += " " + std::to_string(rows_at_order[static_cast<std::size_t>(o)]) + " to " +
             names[o] + " (order " + std::to_string(o) + ")";
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "; first: aero point %zu at (%.6g, %.6g, %.6g), order %d, moment "
                  "matrix reciprocal condition ~%.2g",
                  first_fallback, first_point[0], first_point[1], first_point[2],
                  first_order, first_rcond * first_rcond);
    return s + buf +
           " (rank-deficient neighbourhood: coplanar or collinear support points, too "
           "few distinct points, or a point far outside the cloud)";
  }
};

// Reciprocal condition estimate of the weighted basis matrix below which a row falls
// back: |R_mm / R_11| of the column-pivoted QR, so the moment matrix A = (sqrt(W) B)^T
// (sqrt(W) B) has rcond ~ its square: 1e-5 here is rcond(A) ~ 1e-10. Above it the
// weights carry a relative round-off of at most ~ eps / 1e-5 ~ 2e-11, inside the
// 1e-10 reproduction contract; below it the cloud is flat (or collinear) to 1e-5 of the
// radius in some direction and the polynomial coefficient in that direction is noise.
inline constexpr double kMinRcond = 1e-5;
// A-posteriori check of the same contract: the row must reproduce its basis at the
// evaluation point, sum_j H_pj b_j = e_1, to this (scaled coordinates, |b| <= 1).
inline constexpr double kMomentTolerance = 1e-11;
// rho = kSpread d_k (times radius_factor): the k nearest points keep a weight of at
// least phi(1 / kSpread) = phi(2/3) = 0.045 (the k-th one would have none at rho = d_k,
// and only ~0 midway to a (k+1)-th distance just above it), and rho is continuous in
// the evaluation point (README.md: why not "midway to the next distinct distance").
inline constexpr double kSpread = 1.5;

namespace detail {

// nanoflann's dataset adaptor over an interleaved xyz array.
struct Cloud {
  const double* p;
  std::size_t n;
  std::size_t kdtree_get_point_count() const { return n; }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return p[3 * i + d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                        Cloud, 3, std::uint32_t>;

// Basis at local scaled coordinates u: [1, u_0, u_1, u_2, u_0^2, u_1^2, u_2^2, u_0 u_1,
// u_0 u_2, u_1 u_2], the first basis_size(order) of them.
inline void basis(int order, const double* u, double* b) {
  b[0] = 1.0;
  if (order < 1) return;
  b[1] = u[0];
  b[2] = u[1];
  b[3] = u[2];
  if (order < 2) return;
  b[4] = u[0] * u[0];
  b[5] = u[1] * u[1];
  b[6] = u[2] * u[2];
  b[7] = u[0] * u[1];
  b[8] = u[0] * u[2];
  b[9] = u[1] * u[2];
}

}  // namespace detail

// H in compressed rows: row p's support indices (ascending) and weights.
class MlsOperator {
 public:
  // Builds H on the reference clouds (x_s: n_s xyz triples, x_a: n_a triples). Throws
  // alula::Error on an empty support cloud or a non-finite coordinate.
  void build(std::span<const double> x_s, std::span<const double> x_a, const Options& o) {
    if (o.order < 1 || o.order > 2)
      throw Error("mls_rbf: basis order " + std::to_string(o.order) +
                  " (1 = linear, 2 = quadratic)");
    const std::size_t k = effective_neighbours(o);
    if (k < static_cast<std::size_t>(basis_size(o.order)))
      throw Error("mls_rbf: neighbours = " + std::to_string(k) + " is below the " +
                  std::to_string(basis_size(o.order)) +
                  " terms of the basis: the moment matrix would be singular everywhere");
    if (!(o.radius_factor >= 1.0) || !std::isfinite(o.radius_factor))
      throw Error("mls_rbf: radius_factor must be a finite number >= 1");
    const std::size_t ns = x_s.size() / 3, na = x_a.size() / 3;
    if (ns == 0) throw Error("mls_rbf: the support cloud is empty: no point to map from");
    check_finite(x_s, "support");
    check_finite(x_a, "aerodynamic");
    if (ns > std::numeric_limits<std::uint32_t>::max())
      throw Error("mls_rbf: more than 2^32 support points");

    const detail::Cloud cloud{x_s.data(), ns};
    detail::Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));

    report_ = BuildReport{};
    order_ = o.order;
    ns_ = ns;
    na_ = na;
    row_.assign(na + 1, 0);
    col_.clear();
    w_.clear();
    col_.reserve(na * (k + 4));
    w_.reserve(na * (k + 4));

    Scratch s;
    for (std::size_t p = 0; p < na; ++p) {
      const double* xp = &x_a[3 * p];
      const double rho = o.radius_factor * radius(tree, ns, xp, k, s);
      neighbourhood(tree, xp, rho, s);
      const RowResult r = row(x_s, xp, rho, o.order, s);
      report_.rows_at_order[static_cast<std::size_t>(r.order)] += 1;
      if (r.order < o.order && p < report_.first_fallback) {
        report_.first_fallback = p;
        report_.first_point = {xp[0], xp[1], xp[2]};
        report_.first_order = r.order;
        report_.first_rcond = r.rcond_declared;
      }
      for (std::size_t j = 0; j < s.idx.size(); ++j) {
        if (s.h[static_cast<Eigen::Index>(j)] == 0.0) continue;
        col_.push_back(s.idx[j]);
        w_.push_back(s.h[static_cast<Eigen::Index>(j)]);
      }
      row_[p + 1] = col_.size();
    }
    report_.built_order = -1;
    for (int ord = 0; ord <= 2; ++ord)
      if (report_.rows_at_order[static_cast<std::size_t>(ord)] != 0) {
        report_.built_order = ord;
        break;
      }
    for (double v : w_)
      if (!std::isfinite(v))  // a safety net: the construction above never divides by 0
        throw Error("mls_rbf: a non-finite weight was computed (coordinates too large?)");
  }

  std::size_t n_support() const { return ns_; }
  std::size_t n_target() const { return na_; }
  int declared_order() const { return order_; }
  const BuildReport& report() const { return report_; }
  const std::vector<std::size_t>& row_offsets() const { return row_; }
  const std::vector<std::size_t>& columns() const { return col_; }
  const std::vector<double>& values() const { return w_; }

  // x_a = H x_s per coordinate; every entry of x_a written. No allocation.
  void apply(std::span<const double> x_s, std::span<double> x_a) const {
    for (std::size_t p = 0; p < na_; ++p) {
      double v[3] = {0.0, 0.0, 0.0};
      for (std::size_t e = row_[p]; e < row_[p + 1]; ++e) {
        const double* x = &x_s[3 * col_[e]];
        v[0] += w_[e] * x[0];
        v[1] += w_[e] * x[1];
        v[2] += w_[e] * x[2];
      }
      x_a[3 * p] = v[0];
      x_a[3 * p + 1] = v[1];
      x_a[3 * p + 2] = v[2];
    }
  }

  // f_s = H^T f_a per coordinate; f_s overwritten (zeroed, then scattered into).
  void apply_transpose(std::span<const double> f_a, std::span<double> f_s) const {
    std::fill(f_s.begin(), f_s.begin() + static_cast<std::ptrdiff_t>(3 * ns_), 0.0);
    for (std::size_t p = 0; p < na_; ++p) {
      const double* f = &f_a[3 * p];
      for (std::size_t e = row_[p]; e < row_[p + 1]; ++e) {
        double* out = &f_s[3 * col_[e]];
        out[0] += w_[e] * f[0];
        out[1] += w_[e] * f[1];
        out[2] += w_[e] * f[2];
      }
    }
  }

 private:
  // Per-row work arrays, reused across rows (build only).
  struct Scratch {
    std::vector<std::uint32_t> knn_idx;
    std::vector<double> knn_d2;
    std::vector<std::pair<std::uint32_t, double>> found;
    std::vector<std::size_t> idx;  // neighbourhood, ascending index
    Eigen::VectorXd h;             // the row's weights on idx
    Eigen::VectorXd w;             // the Wendland weights on idx
    Eigen::VectorXd sw;            // their square roots
    Eigen::MatrixXd B;             // basis rows at the neighbours (unweighted)
  };
  struct RowResult {
    int order;
    double rcond_declared;
  };

  static void check_finite(std::span<const double> x, const char* which) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!std::isfinite(x[i]))
        throw Error(std::string("mls_rbf: ") + which + " point " + std::to_string(i / 3) +
                    " has a non-finite coordinate (" + std::to_string(x[i]) + ")");
  }

  // rho / radius_factor = kSpread d_k: a continuous function of x_p (the k-th
  // distance is), whatever ties or crossings the distances have.
  static double radius(const detail::Tree& tree, std::size_t ns, const double* xp,
                       std::size_t k, Scratch& s) {
    if (ns >= k) {
      s.knn_idx.resize(k);
      s.knn_d2.resize(k);
      const std::size_t got = tree.knnSearch(xp, k, s.knn_idx.data(), s.knn_d2.data());
      if (got == k && s.knn_d2[k - 1] > 0.0) return kSpread * std::sqrt(s.knn_d2[k - 1]);
    }
    // Fewer than k points, or k of them on x_p: the whole cloud, with room to spare.
    double dmax2 = 0.0;
    for (std::size_t j = 0; j < ns; ++j) {
      const double* x = &tree.dataset.p[3 * j];
      const double d[3] = {x[0] - xp[0], x[1] - xp[1], x[2] - xp[2]};
      dmax2 = std::max(dmax2, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    return dmax2 > 0.0 ? 2.0 * std::sqrt(dmax2) : 1.0;  // all points on x_p: Shepard
  }

  // The support points with d < rho, ascending index (a deterministic summation order,
  // whatever the tree's layout).
  static void neighbourhood(const detail::Tree& tree, const double* xp, double rho,
                            Scratch& s) {
    s.found.clear();
    tree.radiusSearch(xp, rho * rho, s.found, nanoflann::SearchParams(32, 0.0f, false));
    s.idx.clear();
    for (const auto& f : s.found) s.idx.push_back(f.first);
    std::sort(s.idx.begin(), s.idx.end());
  }

  // The row's weights at the highest order from `order` down whose weighted basis
  // matrix is well conditioned and reproduces the basis; order 0 is Shepard.
  static RowResult row(std::span<const double> x_s, const double* xp, double rho,
                       int order, Scratch& s) {
    const auto n = static_cast<Eigen::Index>(s.idx.size());
    s.w.resize(n);
    s.sw.resize(n);
    s.B.resize(n, basis_size(order));
    double wsum = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double* x = &x_s[3 * s.idx[static_cast<std::size_t>(j)]];
      const double u[3] = {(x[0] - xp[0]) / rho, (x[1] - xp[1]) / rho,
                           (x[2] - xp[2]) / rho};
      const double w = wendland_c2(std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
      wsum += w;
      s.w[j] = w;
      s.sw[j] = std::sqrt(w);
      double b[10];
      detail::basis(order, u, b);
      for (int c = 0; c < basis_size(order); ++c) s.B(j, c) = b[c];
    }
    RowResult res{0, 0.0};
    for (int o = order; o >= 1; --o) {
      const int m = basis_size(o);
      double rcond = 0.0;
      if (n >= m && solve(o, rcond, s)) {
        if (o == order) res.rcond_declared = rcond;
        res.order = o;
        return res;
      }
      if (o == order) res.rcond_declared = rcond;
    }
    // Shepard: the nearest point is always inside (d_1 <= d_k < rho), so wsum > 0.
    s.h.resize(n);
    for (Eigen::Index j = 0; j < n; ++j) s.h[j] = s.w[j] / wsum;
    res.order = 0;
    return res;
  }

  // Weighted basis M = sqrt(W) B (first m columns), M P = Q R. Then
  // A = M^T M = P R^T R P^T and the row H_p = e_1^T A^-1 B^T W = (Q z)^T sqrt(W) with
  // R^T z = P^T e_1: the sensitivity is cond(M), not cond(A) = cond(M)^2.
  static bool solve(int o, double& rcond, Scratch& s) {
    const int m = basis_size(o);
    const Eigen::Index n = s.B.rows();
    const Eigen::MatrixXd M = s.sw.asDiagonal() * s.B.leftCols(m);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
    const auto R = qr.matrixR().topLeftCorner(m, m);
    const double r0 = std::abs(R(0, 0));
    rcond = r0 > 0.0 ? std::abs(R(m - 1, m - 1)) / r0 : 0.0;
    if (!(rcond >= kMinRcond)) return false;
    const Eigen::VectorXd e1 = Eigen::VectorXd::Unit(m, 0);
    const Eigen::VectorXd u = qr.colsPermutation().transpose() * e1;
    const Eigen::VectorXd z =
        R.template triangularView<Eigen::Upper>().transpose().solve(u);
    Eigen::VectorXd t = Eigen::VectorXd::Zero(n);
    t.head(m) = z;
    const Eigen::VectorXd qz = qr.householderQ() * t;
    s.h = qz.cwiseProduct(s.sw);
    // The moment conditions sum_j H_pj b_j = e_1: what the contract asks, checked.
    const Eigen::VectorXd moments = s.B.leftCols(m).transpose() * s.h - e1;
    return moments.cwiseAbs().maxCoeff() <= kMomentTolerance;
  }

  int order_ = 1;
  std::size_t ns_ = 0, na_ = 0;
  BuildReport report_;
  std::vector<std::size_t> row_{0};
  std::vector<std::size_t> col_;
  std::vector<double> w_;
};

}  // namespace alula::mls
