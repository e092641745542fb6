// Rotations: the exponential map of SO(3), its logarithm, unit quaternions and the
// tangent operator, templated over the scalar S (double or alula::ad::Dual).
//
// Conventions (those of alula/abi.h and alula/node.hpp)
//   - A rotation vector theta (global components) has angle t = |theta|, axis
//     theta / t; R = exp(theta) rotates vectors by t about that axis, and the columns of
//     a node's R are its axes in global components.
//   - Virtual rotations are spatial (left): a perturbed orientation is
//     exp(delta) R, i.e. delta R R^T = [delta x], delta in global components.
//   - The tangent operator Gamma is the spatial (left) one: for a rotation vector theta
//     and an increment d,
//         exp(theta + d) exp(theta)^T = exp([ (Gamma(theta) d) x ]) + O(|d|^2),
//         Gamma(theta) = I + b(t) [theta x] + c(t) [theta x]^2,
//         b = (1 - cos t) / t^2,  c = (t - sin t) / t^3.
//     So d(theta) = Gamma^{-1}(theta) delta converts a spatial virtual rotation delta of
//     exp(theta) into the increment of its rotation vector.
//   - The right (material) form: exp(theta)^T exp(theta + d) = exp([(Gamma_R d) x]) to
//     first order, with Gamma_R(theta) = Gamma(theta)^T = Gamma(-theta)
//     = exp(-theta) Gamma(theta).
//   - Gamma^{-1}(theta) = I - 1/2 [theta x] + e(t) [theta x]^2,
//     e = (1 - (t/2) cot(t/2)) / t^2; it is singular at t = 2 pi (and 4 pi, ...), where
//     exp stops being a local diffeomorphism. Rotation vectors from log() have
//     t <= pi, far from it.
//   - Quaternions are (s, v) with s the scalar part: R = (s^2 - v.v) I + 2 v v^T
//     + 2 s [v x], q(theta) = (cos(t/2), sin(t/2) theta / t); q and -q are the same R.
//     compose(p, q) is the Hamilton product, R(compose(p, q)) = R(p) R(q).
//
// Accuracy and differentiability. Every coefficient (b, c, e, sin t / t and their
// derivatives in t^2) is a function of s = theta.theta, evaluated by its power series
// in s for small s and by the closed form above a threshold; the thresholds are chosen
// so that both branches are accurate to a few 1e-16 relative, values and first
// s-derivatives alike (checked against 50-digit references in the tests), and the
// series have enough terms to be exact to round-off at their threshold. Because the
// small-angle branch never takes sqrt(s), the functions are smooth at theta = 0 for
// dual numbers too, to any nesting order.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "alula/node.hpp"

namespace alula::so3 {

namespace detail {

// Power-series coefficients, exact to double rounding (generated with 40 digits).
// sin t / t = sum kSinc[k] s^k (s = t^2); its tail also gives (t - sin t) / t^3.
inline constexpr double kSinc[] = {
    1.0,
    -1.6666666666666667e-1,
    8.3333333333333333e-3,
    -1.9841269841269841e-4,
    2.7557319223985891e-6,
    -2.5052108385441719e-8,
    1.6059043836821615e-10,
    -7.6471637318198165e-13,
    2.8114572543455208e-15,
    -8.2206352466243297e-18,
    1.9572941063391261e-20,
    -3.868170170630684e-23,
    6.4469502843844734e-26,
    -9.1836898637955461e-29,
    1.1309962886447717e-31,
    -1.2161250415535179e-34,
    1.151633562077195e-37,
    -9.677592958631891e-41,
    7.2654601791530713e-44,
    -4.9024697565135434e-47,
    2.9893108271424045e-50,
    -1.6552108677421952e-53,
    8.359650847182804e-57,
    -3.8666285139605939e-60,
};
// (1 - cos t) / t^2 = sum kOneMinusCos[k] s^k.
inline constexpr double kOneMinusCos[] = {
    5.0e-1,
    -4.1666666666666667e-2,
    1.3888888888888889e-3,
    -2.4801587301587302e-5,
    2.7557319223985891e-7,
    -2.0876756987868099e-9,
    1.1470745597729725e-11,
    -4.7794773323873853e-14,
    1.5619206968586226e-16,
    -4.1103176233121649e-19,
    8.8967913924505733e-22,
    -1.6117375710961183e-24,
    2.4795962632247975e-27,
    -3.2798892370698379e-30,
    3.7699876288159056e-33,
    -3.8003907548547436e-36,
    3.3871575355211618e-39,
    -2.6882202662866364e-42,
    1.9119632050402819e-45,
    -1.2256174391283858e-48,
    7.1174067312914393e-52,
    -3.7618428812322618e-55,
    1.8173154015614791e-58,
    -8.0554760707512373e-62,
};
// (1 - (t/2) cot(t/2)) / t^2 = sum |B_{2k+2}| / (2k+2)! s^k (radius s = 4 pi^2).
inline constexpr double kTanInv[] = {
    8.3333333333333333e-2,  1.3888888888888889e-3,  3.3068783068783069e-5,
    8.2671957671957672e-7,  2.0876756987868099e-8,  5.2841901386874932e-10,
    1.3382536530684679e-11, 3.3896802963225829e-13, 8.5860620562778446e-15,
    2.1748686985580619e-16, 5.5090028283602295e-18, 1.3954464685812523e-19,
    3.5347070396294675e-21, 8.9535174270375469e-23, 2.2679524523376831e-24,
    5.7447906688722024e-26, 1.4551724756148649e-27, 3.6859949406653102e-29,
    9.3367342570950447e-31, 2.3650224157006299e-32, 5.9906717624821343e-34,
    1.5174548844682903e-35, 3.8437581254541882e-37, 9.736353072646691e-39,
    2.466247044200681e-40,  6.2470767418207437e-42, 1.5824030244644914e-43,
    4.008273685948936e-45,  1.0153075855569556e-46, 2.5718041582418717e-48,
    6.5144560352338149e-50, 1.6501309906896525e-51, 4.1798306285394759e-53,
    1.0587634667702909e-54, 2.6818791912607707e-56, 6.7932793511074212e-58,
};

// Number of terms of sum c[first + k] s^k (or of its s-derivative when deriv) whose
// truncation at s = s_max is below 1e-18 of the leading term: computed at compile time
// so that a change of threshold cannot leave a series too short.
template <std::size_t K>
constexpr int series_terms(const double (&c)[K], int first, double s_max, bool deriv) {
  const int lead = deriv ? 1 : 0;
  const double c0 = (c[first + lead] < 0 ? -c[first + lead] : c[first + lead]);
  double p = 1.0;
  for (int k = lead; first + k < static_cast<int>(K); ++k) {
    const double ck = c[first + k] < 0 ? -c[first + k] : c[first + k];
    const double term = (deriv ? k : 1) * ck * p;
    if (k > lead + 1 && term < 1e-18 * c0) return k;
    p *= s_max;
  }
  return -1;  // not enough coefficients: caught by the static_asserts below
}

// sum_{k<n} c[first + k] s^k, Horner.
template <class S, std::size_t K>
S series(const S& s, const double (&c)[K], int first, int n) {
  S r(c[first + n - 1]);
  for (int k = n - 2; k >= 0; --k) r = r * s + c[first + k];
  return r;
}
// d/ds of the same series (n terms of the series, n - 1 of the derivative).
template <class S, std::size_t K>
S series_ds(const S& s, const double (&c)[K], int first, int n) {
  S r(static_cast<double>(n - 1) * c[first + n - 1]);
  for (int k = n - 2; k >= 1; --k) r = r * s + static_cast<double>(k) * c[first + k];
  return r;
}

// Thresholds on s = t^2 between the series and the closed form. A closed form loses
// accuracy to cancellation, worst at small t (sin t / t only in its derivative; the
// s-derivatives like 1/s^2); a series loses it to its alternating terms growing with
// t. Each threshold sits where the closed form is back to a few ulps. Measured against
// 50-digit references over t in [0.05, 20], as |error| / (|f| + |s f_s|) (the error the
// function's own conditioning allows): <= 3.3 eps for all values and s-derivatives,
// which is what test_rotation.cpp (CoefficientsMatchReference) checks with margin.
inline constexpr double kSincMax = 1.0;           // a = sin t / t (b uses a(s/4))
inline constexpr double kTailMax = 9.0;           // c = (t - sin t) / t^3
inline constexpr double kTanInvMax = 9.0;         // e, radius of convergence 4 pi^2
inline constexpr double kOneMinusCosDsMax = 9.0;  // b_s
inline constexpr double kTailDsMax = 16.0;        // c_s
inline constexpr double kTanInvDsMax = 9.0;       // e_s

inline constexpr int kSincTerms = series_terms(kSinc, 0, kSincMax, false);
inline constexpr int kTailTerms = series_terms(kSinc, 1, kTailMax, false);
inline constexpr int kTanInvTerms = series_terms(kTanInv, 0, kTanInvMax, false);
inline constexpr int kOneMinusCosDsTerms =
    series_terms(kOneMinusCos, 0, kOneMinusCosDsMax, true);
inline constexpr int kTailDsTerms = series_terms(kSinc, 1, kTailDsMax, true);
inline constexpr int kTanInvDsTerms = series_terms(kTanInv, 0, kTanInvDsMax, true);
static_assert(kSincTerms > 0 && kTailTerms > 0 && kTanInvTerms > 0 &&
                  kOneMinusCosDsTerms > 0 && kTailDsTerms > 0 && kTanInvDsTerms > 0,
              "so3: a series table is too short for its threshold");

// a(s) = sin t / t.
template <class S>
S coef_a(const S& s) {
  using std::sin;
  using std::sqrt;
  if (s < kSincMax) return series(s, kSinc, 0, kSincTerms);
  const S t = sqrt(s);
  return sin(t) / t;
}
// b(s) = (1 - cos t) / t^2 = (1/2) (sin(t/2) / (t/2))^2: no cancellation at all.
template <class S>
S coef_b(const S& s) {
  const S h = coef_a(S(s * 0.25));
  return 0.5 * (h * h);
}
// c(s) = (t - sin t) / t^3 = (1 - a) / s.
template <class S>
S coef_c(const S& s) {
  if (s < kTailMax) return -series(s, kSinc, 1, kTailTerms);
  return (1.0 - coef_a(s)) / s;
}
// Half-angle quantities: cos(t/2) = 1 - (s/4) b(s/4), h = sin(t/2) / (t/2) = a(s/4).
template <class S>
S cos_half(const S& s) {
  const S q = s * 0.25;
  return 1.0 - q * coef_b(q);
}
// e(s) = (1 - g) / s with g = (t/2) cot(t/2) = cos(t/2) / h.
template <class S>
S coef_e(const S& s) {
  if (s < kTanInvMax) return series(s, kTanInv, 0, kTanInvTerms);
  const S g = cos_half(s) / coef_a(S(s * 0.25));
  return (1.0 - g) / s;
}
// s-derivatives, for the derivative of the tangent operators.
// b_s = (a - 2 b) / (2 s).
template <class S>
S coef_b_ds(const S& s) {
  if (s < kOneMinusCosDsMax) return series_ds(s, kOneMinusCos, 0, kOneMinusCosDsTerms);
  return (coef_a(s) - 2.0 * coef_b(s)) / (2.0 * s);
}
// c_s = (b - 3 c) / (2 s).
template <class S>
S coef_c_ds(const S& s) {
  if (s < kTailDsMax) return -series_ds(s, kSinc, 1, kTailDsTerms);
  return (coef_b(s) - 3.0 * coef_c(s)) / (2.0 * s);
}
// e_s = -(g_s + e) / s with g_s = (cos(t/2) h - 1) / (2 s h^2).
template <class S>
S coef_e_ds(const S& s) {
  if (s < kTanInvDsMax) return series_ds(s, kTanInv, 0, kTanInvDsTerms);
  const S h = coef_a(S(s * 0.25));
  const S gs = (cos_half(s) * h - 1.0) / (2.0 * s * h * h);
  return -(gs + coef_e(s)) / s;
}

}  // namespace detail

// ------------------------------------------------------------------ skew matrices

// [v x]: skew(v) * u = v x u.
template <class Derived>
Mat3T<typename Derived::Scalar> skew(const Eigen::MatrixBase<Derived>& v) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using S = typename Derived::Scalar;
  Mat3T<S> m;
  m << S(0.0), -v(2), v(1),  //
      v(2), S(0.0), -v(0),   //
      -v(1), v(0), S(0.0);
  return m;
}

// Axial vector of the skew-symmetric part of M: unskew(skew(v)) = v for any v, and
// unskew(M) = unskew((M - M^T) / 2).
template <class Derived>
Vec3T<typename Derived::Scalar> unskew(const Eigen::MatrixBase<Derived>& M) {
  EIGEN_STATIC_ASSERT_MATRIX_SPECIFIC_SIZE(Derived, 3, 3);
  using S = typename Derived::Scalar;
  return Vec3T<S>(0.5 * (M(2, 1) - M(1, 2)), 0.5 * (M(0, 2) - M(2, 0)),
                  0.5 * (M(1, 0) - M(0, 1)));
}

// --------------------------------------------------------------- exponential map

// R = exp([theta x]) = I + a [theta x] + b [theta x]^2 (Rodrigues), any angle.
template <class Derived>
Mat3T<typename Derived::Scalar> exp(const Eigen::MatrixBase<Derived>& theta) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using S = typename Derived::Scalar;
  const Vec3T<S> th = theta;
  const S s = th.squaredNorm();
  const S a = detail::coef_a(s);
  const S b = detail::coef_b(s);
  // [theta x]^2 = theta theta^T - s I, so R = (1 - b s) I + a [theta x] + b theta
  // theta^T.
  Mat3T<S> R = (b * th) * th.transpose();
  const S diag = 1.0 - b * s;
  for (int i = 0; i < 3; ++i) R(i, i) += diag;
  const Vec3T<S> at = a * th;
  R(1, 0) += at(2);
  R(0, 1) -= at(2);
  R(0, 2) += at(1);
  R(2, 0) -= at(1);
  R(2, 1) += at(0);
  R(1, 2) -= at(0);
  return R;
}

// ------------------------------------------------------------------- quaternions

template <class S>
struct Quat {
  S s = S(1.0);                             // scalar part
  Vec3T<S> v = Vec3T<S>::Constant(S(0.0));  // vector part
};

// R from a unit quaternion.
template <class S>
Mat3T<S> to_matrix(const Quat<S>& q) {
  Mat3T<S> R = (2.0 * q.v) * q.v.transpose();
  const S diag = q.s * q.s - q.v.squaredNorm();
  for (int i = 0; i < 3; ++i) R(i, i) += diag;
  const Vec3T<S> sv = 2.0 * q.s * q.v;
  R(1, 0) += sv(2);
  R(0, 1) -= sv(2);
  R(0, 2) += sv(1);
  R(2, 0) -= sv(1);
  R(2, 1) += sv(0);
  R(1, 2) -= sv(0);
  return R;
}

// Unit quaternion of R with s >= 0, by Shepperd's method: of 1 + trace and the
// 1 + 2 R_ii - trace it takes the square root of the largest (>= 1), so no division is
// ill-conditioned, at any angle.
template <class Derived>
Quat<typename Derived::Scalar> from_matrix(const Eigen::MatrixBase<Derived>& R) {
  EIGEN_STATIC_ASSERT_MATRIX_SPECIFIC_SIZE(Derived, 3, 3);
  using S = typename Derived::Scalar;
  using std::sqrt;
  const S tr = R(0, 0) + R(1, 1) + R(2, 2);
  int best = -1;  // -1: the trace
  S big = tr;
  for (int i = 0; i < 3; ++i)
    if (R(i, i) > big) {
      big = R(i, i);
      best = i;
    }
  Quat<S> q;
  if (best < 0) {
    const S r = sqrt(1.0 + tr);  // = 2 |s|
    const S f = 0.5 / r;
    q.s = 0.5 * r;
    q.v = Vec3T<S>((R(2, 1) - R(1, 2)) * f, (R(0, 2) - R(2, 0)) * f,
                   (R(1, 0) - R(0, 1)) * f);
  } else {
    const int i = best, j = (best + 1) % 3, k = (best + 2) % 3;
    const S r = sqrt(1.0 + 2.0 * R(i, i) - tr);  // = 2 |v_i|
    const S f = 0.5 / r;
    q.v(i) = 0.5 * r;
    q.v(j) = (R(i, j) + R(j, i)) * f;
    q.v(k) = (R(i, k) + R(k, i)) * f;
    q.s = (R(k, j) - R(j, k)) * f;
  }
  if (q.s < 0.0) {
    q.s = -q.s;
    q.v = -q.v;
  }
  return q;
}

// q(theta) = (cos(t/2), sin(t/2)/t theta), smooth at theta = 0.
template <class Derived>
Quat<typename Derived::Scalar> from_rotation_vector(
    const Eigen::MatrixBase<Derived>& theta) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using S = typename Derived::Scalar;
  const S s = theta.squaredNorm();
  Quat<S> q;
  q.s = detail::cos_half(s);
  q.v = (0.5 * detail::coef_a(S(0.25 * s))) * theta;
  return q;
}

// Rotation vector of a quaternion (any norm: only its direction in R^4 matters), the
// one with |theta| <= pi: theta = 2 atan2(|v|, s) v / |v| after making s >= 0.
template <class S>
Vec3T<S> to_rotation_vector(const Quat<S>& q_in) {
  using std::atan2;
  using std::sqrt;
  const S sgn = q_in.s < 0.0 ? S(-1.0) : S(1.0);
  const S s = sgn * q_in.s;
  const Vec3T<S> v = sgn * q_in.v;
  const S n2 = v.squaredNorm();
  // Near the identity: 2 atan(n/s)/n = (2/s) sum (-x)^k / (2k+1), x = n^2/s^2 < 1e-2,
  // 8 terms (truncation < x^8/17 ~ 1e-18), no sqrt so smooth at v = 0.
  if (n2 < 1e-2 * s * s) {
    const S x = n2 / (s * s);
    S f(1.0 / 15.0);
    f = 1.0 / 13.0 - x * f;
    f = 1.0 / 11.0 - x * f;
    f = 1.0 / 9.0 - x * f;
    f = 1.0 / 7.0 - x * f;
    f = 1.0 / 5.0 - x * f;
    f = 1.0 / 3.0 - x * f;
    f = 1.0 - x * f;
    return (2.0 * f / s) * v;
  }
  const S n = sqrt(n2);
  return (2.0 * atan2(n, s) / n) * v;
}

// Hamilton product: R(compose(p, q)) = R(p) R(q).
template <class S>
Quat<S> compose(const Quat<S>& p, const Quat<S>& q) {
  Quat<S> r;
  r.s = p.s * q.s - p.v.dot(q.v);
  r.v = p.s * q.v + q.s * p.v + p.v.cross(q.v);
  return r;
}

template <class S>
Quat<S> conjugate(const Quat<S>& q) {
  Quat<S> r;
  r.s = q.s;
  r.v = -q.v;
  return r;
}

// ------------------------------------------------------------------ logarithm

// theta = log(R) with |theta| <= pi, accurate at every angle: near 0 through the series
// of atan, near pi because Shepperd's quaternion is accurate there and atan2 is
// well-conditioned. At exactly pi either of +-theta may come out.
template <class Derived>
Vec3T<typename Derived::Scalar> log(const Eigen::MatrixBase<Derived>& R) {
  return to_rotation_vector(from_matrix(R));
}

// ------------------------------------------------------------ tangent operators

// Gamma(theta) = I + b [theta x] + c [theta x]^2 (spatial / left form).
template <class Derived>
Mat3T<typename Derived::Scalar> tangent(const Eigen::MatrixBase<Derived>& theta) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using S = typename Derived::Scalar;
  const Vec3T<S> th = theta;
  const S s = th.squaredNorm();
  const S b = detail::coef_b(s);
  const S c = detail::coef_c(s);
  Mat3T<S> G = (c * th) * th.transpose();  // c [theta x]^2 = c (theta theta^T - s I)
  const S diag = 1.0 - c * s;
  for (int i = 0; i < 3; ++i) G(i, i) += diag;
  G += b * skew(th);
  return G;
}

// Gamma_R(theta) = Gamma(theta)^T (right / material form).
template <class Derived>
Mat3T<typename Derived::Scalar> tangent_right(const Eigen::MatrixBase<Derived>& theta) {
  return tangent(theta).transpose();
}

// Gamma^{-1}(theta) = I - 1/2 [theta x] + e [theta x]^2. Singular at |theta| = 2 pi.
template <class Derived>
Mat3T<typename Derived::Scalar> tangent_inverse(const Eigen::MatrixBase<Derived>& theta) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using S = typename Derived::Scalar;
  const Vec3T<S> th = theta;
  const S s = th.squaredNorm();
  const S e = detail::coef_e(s);
  Mat3T<S> G = (e * th) * th.transpose();
  const S diag = 1.0 - e * s;
  for (int i = 0; i < 3; ++i) G(i, i) += diag;
  G -= 0.5 * skew(th);
  return G;
}

// Gamma_R^{-1}(theta) = Gamma^{-1}(theta)^T.
template <class Derived>
Mat3T<typename Derived::Scalar> tangent_inverse_right(
    const Eigen::MatrixBase<Derived>& theta) {
  return tangent_inverse(theta).transpose();
}

// d (Gamma(theta) b) / d theta for a fixed vector b. With u = theta x b,
// w = theta x u and the coefficients' s-derivatives (s = theta.theta, ds = 2
// theta.dtheta):
//   d(Gamma b) = b(s) dtheta x b + c(s) (dtheta x u + theta x (dtheta x b))
//              + (2 b_s u + 2 c_s w) theta^T dtheta
//   =>  D = -b [b x] - c ([u x] + [theta x][b x]) + 2 (b_s u + c_s w) theta^T.
template <class D1, class D2>
Mat3T<std::common_type_t<typename D1::Scalar, typename D2::Scalar>> d_tangent(
    const Eigen::MatrixBase<D1>& theta, const Eigen::MatrixBase<D2>& b) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(D1, 3);
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(D2, 3);
  using S = std::common_type_t<typename D1::Scalar, typename D2::Scalar>;
  const Vec3T<S> th = theta.template cast<S>();
  const Vec3T<S> bb = b.template cast<S>();
  const S s = th.squaredNorm();
  const S cb = detail::coef_b(s);
  const S cc = detail::coef_c(s);
  const S cbs = detail::coef_b_ds(s);
  const S ccs = detail::coef_c_ds(s);
  const Vec3T<S> u = th.cross(bb);
  const Vec3T<S> w = th.cross(u);
  const Mat3T<S> Kb = skew(bb);
  Mat3T<S> D = (2.0 * (cbs * u + ccs * w)) * th.transpose();
  D -= cb * Kb;
  D -= cc * (skew(u) + skew(th) * Kb);
  return D;
}

// d (Gamma^{-1}(theta) b) / d theta:
//   D = 1/2 [b x] - e ([u x] + [theta x][b x]) + 2 e_s w theta^T.
template <class D1, class D2>
Mat3T<std::common_type_t<typename D1::Scalar, typename D2::Scalar>> d_tangent_inverse(
    const Eigen::MatrixBase<D1>& theta, const Eigen::MatrixBase<D2>& b) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(D1, 3);
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(D2, 3);
  using S = std::common_type_t<typename D1::Scalar, typename D2::Scalar>;
  const Vec3T<S> th = theta.template cast<S>();
  const Vec3T<S> bb = b.template cast<S>();
  const S s = th.squaredNorm();
  const S ce = detail::coef_e(s);
  const S ces = detail::coef_e_ds(s);
  const Vec3T<S> u = th.cross(bb);
  const Vec3T<S> w = th.cross(u);
  const Mat3T<S> Kb = skew(bb);
  Mat3T<S> D = (2.0 * ces * w) * th.transpose();
  D += 0.5 * Kb;
  D -= ce * (skew(u) + skew(th) * Kb);
  return D;
}

}  // namespace alula::so3
