// rbf_global_operator: the dense global radial-basis interpolation operator H with a
// linear polynomial, x_a = H x_s (README.md has the derivation). A plain function of the
// two point clouds, independent of the SDK registration, so that bench/ can include it.
//
//   s(x) = sum_j a_j phi(|x - x_j|) + c_0 + c^T (x - x_c) / L,
//   [Phi P; P^T 0] [a; c] = [f; 0]   =>   H = [Phi_as P_a] M^-1 [I; 0].
//
// Duplicated support points are merged for the solve and their column split equally;
// coplanar or collinear supports drop the linear terms (order 0) with a warning.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <alula/errors.hpp>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace alula::rbf_global {

enum class Kernel { thin_plate, wendland };

struct Options {
  Kernel kernel = Kernel::wendland;  // the plugin's default (README.md, Kernels)
  double radius = 0.0;  // wendland support radius, m; 0: the cloud size L (README.md)
  std::size_t max_support_points = 3000;
};

// The built operator: H dense, row-major (n_a x n_s), and what the build found.
struct Operator {
  std::size_t n_s = 0, n_a = 0;
  std::vector<double> H;              // H[p * n_s + j]
  int built_order = -1;               // 1, or 0 when the supports are flat/collinear
  std::size_t n_unique = 0;           // support points after merging duplicates
  double radius = 0.0;                // wendland radius used (0 for thin_plate)
  double rcond = 0.0;                 // LU estimate of 1 / cond_1(M)
  std::vector<std::string> warnings;  // to be logged once each by the caller
};

// Support points closer than this fraction of the cloud size are one point.
inline constexpr double duplicate_tolerance = 1e-12;
// The linear polynomial is dropped when the smallest singular value of the centred,
// scaled support coordinates is below this fraction of the largest (README.md).
inline constexpr double flatness_tolerance = 1e-6;
// Below this reciprocal condition number of M the solve is refused.
inline constexpr double rcond_floor = 1e-14;

namespace detail {

inline Eigen::Vector3d point(std::span<const double> x, std::size_t i) {
  return {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
}

inline std::string format_point(const Eigen::Vector3d& x) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << x[0] << ", " << x[1] << ", " << x[2] << ")";
  return s.str();
}

inline void require_finite(std::span<const double> x, const char* cloud) {
  for (std::size_t k = 0; k < x.size(); ++k)
    if (!std::isfinite(x[k]))
      throw alula::Error(std::string("rbf_global: ") + cloud + " point " +
                         std::to_string(k / 3) + " has a non-finite coordinate (" +
                         std::to_string(x[k]) + "): H cannot be built on it");
}

// phi(r) for r already divided by the kernel's length (L for thin_plate, rho for
// wendland).
inline double phi(Kernel k, double r) {
  if (k == Kernel::thin_plate) return r > 0.0 ? r * r * std::log(r) : 0.0;
  if (r >= 1.0) return 0.0;
  const double u = 1.0 - r, u2 = u * u;
  return u2 * u2 * (4.0 * r + 1.0);
}

}  // namespace detail

// Builds H on the reference clouds x_s (n_s points) and x_a (n_a points), xyz
// interleaved. Throws alula::Error on an empty or non-finite cloud, above
// max_support_points, and when M is singular even with the constant polynomial.
inline Operator build_operator(std::span<const double> x_s, std::span<const double> x_a,
                               const Options& opt) {
  using Eigen::MatrixXd;
  using Eigen::Vector3d;
  Operator op;
  op.n_s = x_s.size() / 3;
  op.n_a = x_a.size() / 3;
  if (op.n_s == 0)
    throw alula::Error(
        "rbf_global: the support cloud is empty: there is nothing to "
        "interpolate from");
  detail::require_finite(x_s, "support");
  detail::require_finite(x_a, "aerodynamic");
  if (op.n_s > opt.max_support_points) {
    const double n = static_cast<double>(op.n_s + 4);
    std::ostringstream s;
    s.precision(3);
    s << "rbf_global: " << op.n_s
      << " support points exceed max_support_points = " << opt.max_support_points
      << ": the dense solve would take " << 8.0 * n * n / 1e6 << " MB and about "
      << (2.0 / 3.0) * n * n * n / 1e9 << " GFLOP (plus "
      << 2.0 * n * n * static_cast<double>(op.n_a) / 1e9
      << " GFLOP for the aerodynamic points); use mls_rbf (local, sparse) instead";
    throw alula::Error(s.str());
  }

  // Centroid and size of the support cloud (rotation invariant: the largest distance
  // from the centroid), for the scaled polynomial basis and the duplicate test.
  Vector3d xc = Vector3d::Zero();
  for (std::size_t j = 0; j < op.n_s; ++j) xc += detail::point(x_s, j);
  xc /= static_cast<double>(op.n_s);
  double size = 0.0;
  for (std::size_t j = 0; j < op.n_s; ++j)
    size = std::max(size, (detail::point(x_s, j) - xc).norm());
  double L = size > 0.0 ? size : 1.0;

  // Merge duplicates: support j maps to unique point rep[j]; the lowest index of a
  // group of coincident points is its representative.
  std::vector<std::size_t> rep(op.n_s), first;  // first[u]: support index of unique u
  std::vector<std::size_t> copies;
  const double tol2 = (duplicate_tolerance * L) * (duplicate_tolerance * L);
  for (std::size_t j = 0; j < op.n_s; ++j) {
    const Vector3d xj = detail::point(x_s, j);
    std::size_t u = 0;
    while (u < first.size() && (detail::point(x_s, first[u]) - xj).squaredNorm() > tol2)
      ++u;
    if (u == first.size()) {
      first.push_back(j);
      copies.push_back(0);
    }
    rep[j] = u;
    ++copies[u];
  }
  const std::size_t nu = first.size();
  op.n_unique = nu;
  if (nu < op.n_s) {
    std::size_t groups = 0, j = 0;
    for (std::size_t c : copies) groups += c > 1 ? 1 : 0;
    while (first[rep[j]] == j) ++j;  // the first copy
    op.warnings.push_back(
        "rbf_global: " + std::to_string(op.n_s - nu) +
        " duplicated support point(s) in " + std::to_string(groups) +
        " group(s) (within 1e-12 of the cloud size; the first: support point " +
        std::to_string(j) + " on support point " + std::to_string(first[rep[j]]) +
        " at " + detail::format_point(detail::point(x_s, j)) +
        ") merged for the solve, each copy taking an equal share of the weight");
  }

  // The centroid and size again, over the unique points: copies must not move them (the
  // Wendland radius and the basis scaling depend on them, and a duplicated point must
  // leave H's other columns as they were).
  if (nu < op.n_s) {
    xc.setZero();
    for (std::size_t u = 0; u < nu; ++u) xc += detail::point(x_s, first[u]);
    xc /= static_cast<double>(nu);
    size = 0.0;
    for (std::size_t u = 0; u < nu; ++u)
      size = std::max(size, (detail::point(x_s, first[u]) - xc).norm());
    L = size > 0.0 ? size : 1.0;
  }

  // Scaled centred coordinates of the unique supports and their singular values.
  MatrixXd Q(static_cast<Eigen::Index>(nu), 3);
  for (std::size_t u = 0; u < nu; ++u)
    Q.row(static_cast<Eigen::Index>(u)) =
        ((detail::point(x_s, first[u]) - xc) / L).transpose();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<MatrixXd>(Q).singularValues();
  const bool linear = nu >= 4 && sv[2] > flatness_tolerance * sv[0];
  op.built_order = linear ? 1 : 0;
  const Eigen::Index m = linear ? 4 : 1;
  if (!linear) {
    std::ostringstream s;
    s.precision(3);
    s << "rbf_global: the " << nu << " unique support points are "
      << (sv[1] <= flatness_tolerance * sv[0] ? "collinear (or one point)" : "coplanar")
      << " (singular values of the centred coordinates / L: " << sv[0] << ", " << sv[1]
      << ", " << sv[2] << "; threshold " << flatness_tolerance
      << " of the largest), so the linear polynomial is not unisolvent on them: all "
      << op.n_a << " rows fall back to order 0 (constants only)";
    if (op.n_a > 0)
      s << ", the first aerodynamic point 0 at "
        << detail::format_point(detail::point(x_a, 0));
    op.warnings.push_back(s.str());
  }

  // Kernel length: L for thin_plate (conditioning only), rho for wendland.
  double ell = L;
  if (opt.kernel == Kernel::wendland) {
    ell = opt.radius > 0.0 ? opt.radius : L;
    op.radius = ell;
  }
  const double kscale = L / ell;  // |q_i - q_j| * kscale = r / ell

  // M = [Phi P; P^T 0] and the right-hand sides B = [Phi_sa; P_a^T].
  const Eigen::Index n = static_cast<Eigen::Index>(nu),
                     na = static_cast<Eigen::Index>(op.n_a);
  MatrixXd M = MatrixXd::Zero(n + m, n + m);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < i; ++j) {
      const double v = detail::phi(opt.kernel, kscale * (Q.row(i) - Q.row(j)).norm());
      M(i, j) = v;
      M(j, i) = v;
    }
    M(i, i) = detail::phi(opt.kernel, 0.0);
    M(i, n) = M(n, i) = 1.0;
    if (linear)
      for (Eigen::Index k = 0; k < 3; ++k) M(i, n + 1 + k) = M(n + 1 + k, i) = Q(i, k);
  }
  MatrixXd B(n + m, na);
  MatrixXd Qa(na, 3);
  for (Eigen::Index p = 0; p < na; ++p) {
    const Eigen::RowVector3d qa =
        ((detail::point(x_a, static_cast<std::size_t>(p)) - xc) / L).transpose();
    Qa.row(p) = qa;
    for (Eigen::Index i = 0; i < n; ++i)
      B(i, p) = detail::phi(opt.kernel, kscale * (Q.row(i) - qa).norm());
    B(n, p) = 1.0;
    if (linear) B.block<3, 1>(n + 1, p) = qa.transpose();
  }

  const Eigen::PartialPivLU<MatrixXd> lu(M);
  op.rcond = lu.rcond();
  if (!(op.rcond > rcond_floor)) {
    std::ostringstream s;
    s.precision(3);
    s << "rbf_global: the interpolation matrix of the " << nu
      << " unique support points is singular (reciprocal condition " << op.rcond
      << ", order " << op.built_order << " polynomial)"
      << (linear ? ""
                 : ": the supports are flat or collinear and the kernel alone does "
                   "not interpolate on them; use mls_rbf or nearest");
    throw alula::Error(s.str());
  }
  const MatrixXd Y = lu.solve(B);  // (n + m) x n_a; the rows 0..n-1 are H_u^T

  // Restore the polynomial reproduction exactly: the rows of H_u satisfy
  // P^T h_p = p(x_p) in exact arithmetic; round-off (amplified by cond M) leaves a
  // residual r_p, removed by the least-norm correction h_p -= P (P^T P)^-1 r_p. It
  // changes H by the round-off only and keeps partition of unity (and, for order 1,
  // linear reproduction) to a few ulps whatever the conditioning.
  MatrixXd P(n, m);
  P.col(0).setOnes();
  if (linear) P.rightCols(3) = Q;
  const MatrixXd PtP_inv = (P.transpose() * P).inverse();
  MatrixXd Pa(m, na);
  Pa.row(0).setOnes();
  if (linear) Pa.bottomRows(3) = Qa.transpose();
  MatrixXd Hu_t = Y.topRows(n);  // n x n_a
  const MatrixXd R = P.transpose() * Hu_t - Pa;
  Hu_t.noalias() -= P * (PtP_inv * R);
  if (!Hu_t.allFinite())
    throw alula::Error(
        "rbf_global: the solve produced non-finite weights (reciprocal "
        "condition " +
        std::to_string(op.rcond) + ")");

  // Expand to every support point: a merged group shares its column equally.
  op.H.assign(op.n_a * op.n_s, 0.0);
  for (std::size_t p = 0; p < op.n_a; ++p)
    for (std::size_t j = 0; j < op.n_s; ++j)
      op.H[p * op.n_s + j] =
          Hu_t(static_cast<Eigen::Index>(rep[j]), static_cast<Eigen::Index>(p)) /
          static_cast<double>(copies[rep[j]]);
  return op;
}

}  // namespace alula::rbf_global
