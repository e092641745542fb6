// The rotation maps the geometric pass evaluates in Dual<12> (Gamma, Gamma^{-1} and
// the transpose of D(theta, v) = d(Gamma(theta) v)/d theta applied to a vector), with
// their scalar coefficients lifted: a coefficient f(s) of alula::so3 (s = theta.theta)
// evaluated in Dual<12> runs its power series or closed form with 12 derivatives at
// every operation; lifted, it is evaluated once in Dual<1> (its value and f'(s), by the
// same branch and formula) and chained with the gradient of s. Same derivative, up to
// rounding, for a twelfth of the work. In double these are the plain formulas.
//
// The matrix forms are those of alula/rotation.hpp:
//   Gamma      = (1 - c s) I + c theta theta^T + b [theta x]
//   Gamma^{-1} = (1 - e s) I + e theta theta^T - 1/2 [theta x]
// b, c, e the coefficients of alula::so3::detail and b_s, c_s their s-derivatives.
#pragma once

#include <alula/autodiff.hpp>
#include <alula/rotation.hpp>
#include <type_traits>

#include "orientation_field.hpp"

namespace shell4 {

// f(s) for a double or dual s; f: a generic callable of the scalar.
template <class S, class F>
S lifted(F f, const S& s) {
  if constexpr (std::is_same_v<S, double>) {
    return f(s);
  } else {
    static_assert(std::is_same_v<typename S::Value, double>, "first-order duals only");
    using D1 = alula::ad::Dual<1>;
    const D1 r = f(D1::variable(s.val, 0));
    return S(r.val, s.grad * r.grad[0]);
  }
}

namespace lifted_coef {
namespace co = alula::so3::detail;
template <class S>
S b(const S& s) {
  return lifted([](const auto& x) { return co::coef_b(x); }, s);
}
template <class S>
S c(const S& s) {
  return lifted([](const auto& x) { return co::coef_c(x); }, s);
}
template <class S>
S e(const S& s) {
  return lifted([](const auto& x) { return co::coef_e(x); }, s);
}
template <class S>
S b_s(const S& s) {
  return lifted([](const auto& x) { return co::coef_b_ds(x); }, s);
}
template <class S>
S c_s(const S& s) {
  return lifted([](const auto& x) { return co::coef_c_ds(x); }, s);
}
}  // namespace lifted_coef

// a x b for a double b: no products with b's (zero) gradient.
template <class S>
V3<S> cross_double(const V3<S>& a, const V3<double>& b) {
  if constexpr (std::is_same_v<S, double>) {
    return a.cross(b);
  } else {
    return V3<S>(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                 a[0] * b[1] - a[1] * b[0]);
  }
}

// (1 - k s) I + k theta theta^T + m [theta x].
template <class S>
M3<S> rotation_map(const V3<S>& th, const S& s, const S& k, const S& m) {
  const V3<S> kth = k * th;
  const V3<S> mth = m * th;
  const S diag = 1.0 - k * s;
  M3<S> G;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) G(i, j) = kth[i] * th[j];
  for (int i = 0; i < 3; ++i) G(i, i) += diag;
  G(1, 0) += mth[2];
  G(2, 0) -= mth[1];
  G(0, 1) -= mth[2];
  G(2, 1) += mth[0];
  G(0, 2) += mth[1];
  G(1, 2) -= mth[0];
  return G;
}

template <class S>
M3<S> lifted_tangent(const V3<S>& th) {
  const S s = th.squaredNorm();
  return rotation_map<S>(th, s, lifted_coef::c(s), lifted_coef::b(s));
}

template <class S>
M3<S> lifted_tangent_inverse(const V3<S>& th) {
  const S s = th.squaredNorm();
  return rotation_map<S>(th, s, lifted_coef::e(s), S(-0.5));
}

// D(theta, v)^T l, D(theta, v) = d(Gamma(theta) v)/d theta (alula::so3::d_tangent),
// as vectors. alula::so3::d_tangent writes
//   D = -b [v x] - c ([u x] + [theta x][v x]) + 2 (b_s u + c_s w) theta^T,
// u = theta x v, w = theta x u; with [a x]^T = -[a x],
//   D^T l = 2 (b_s u.l + c_s w.l) theta + b v x l + c (u x l - v x (theta x l)):
// five cross products instead of a 3 x 3 matrix of products (l is a double).
template <class S>
V3<S> d_tangent_transpose_times(const V3<S>& theta, const V3<S>& v, const V3<double>& l) {
  const S s = theta.squaredNorm();
  const V3<S> u = theta.cross(v);
  const V3<S> w = theta.cross(u);
  const S radial =
      2.0 * (lifted_coef::b_s(s) * u.dot(l) + lifted_coef::c_s(s) * w.dot(l));
  return radial * theta + lifted_coef::b(s) * cross_double(v, l) +
         lifted_coef::c(s) * (cross_double(u, l) - v.cross(cross_double(theta, l)));
}

}  // namespace shell4
