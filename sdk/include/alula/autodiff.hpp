// Forward-mode automatic differentiation: the dual number Dual<N, T>.
//
// A Dual<N, T> carries a value of type T and the N partial derivatives of that value
// with respect to N independent directions (a fixed-size Eigen vector, so nothing is
// allocated and every operation inlines to straight-line code). T is double for first
// derivatives; T = Dual<M> nests a second differentiation (hyper-dual numbers), which
// is how the SDK forms total time derivatives of a residual that is itself being
// differentiated (see alula/ad_jacobian.hpp).
//
// Rules of use
//   - Comparisons look at values only, so `if (x < eps)` branches on the value and the
//     derivative is that of the branch taken. Write branches so that each one is a
//     differentiable formula of the same function (see alula/rotation.hpp).
//   - Math functions are found by argument-dependent lookup: write `using std::sin;
//     sin(x)` (or let Eigen do it), never `std::sin(x)`.
//   - Where a derivative is infinite (sqrt, pow, hypot, atan2 at the origin; asin, acos
//     at +-1; log at 0) the gradient is the derivative times the incoming gradient
//     entry, except that an entry whose incoming gradient is exactly zero stays zero
//     instead of becoming 0 * inf = NaN. The typical case is a norm |d| = sqrt(d.d)
//     at d = 0: d.d has a zero gradient there, so |d| gets a zero gradient, and code
//     that branches on the value of |d| (a series near zero) never sees a NaN.
//   - Mixed arithmetic with double (and int, through double) is overloaded directly,
//     without promoting the double to a dual, and Eigen expressions may mix
//     Matrix<Dual<N>> with Matrix<double> (ScalarBinaryOpTraits below).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <type_traits>

namespace alula::ad {

template <int N, class T = double>
class Dual;

template <class X>
struct is_dual : std::false_type {};
template <int N, class T>
struct is_dual<Dual<N, T>> : std::true_type {};
template <class X>
inline constexpr bool is_dual_v = is_dual<std::remove_cv_t<X>>::value;

namespace detail {
// Finite test on the innermost value (used by Dual's guarded chain rule).
inline bool finite_value(double x) {
  return std::isfinite(x);
}
template <int N, class T>
bool finite_value(const Dual<N, T>& x) {
  return finite_value(x.val);
}
}  // namespace detail

template <int N, class T>
class Dual {
  static_assert(N > 0, "Dual<N>: N must be a positive compile-time size");
  static_assert(std::is_same_v<T, double> || is_dual_v<T>,
                "Dual<N, T>: T is double or another Dual");

 public:
  using Value = T;
  using Grad = Eigen::Matrix<T, N, 1>;
  static constexpr int size = N;

  T val;      // value
  Grad grad;  // d val / d (direction k), k < N

  // Zero, not uninitialised: Eigen default-constructs scalars in temporaries and a
  // garbage gradient would silently corrupt a Jacobian.
  Dual() : val(0.0), grad(Grad::Constant(T(0.0))) {}
  // A constant. Implicit, so literals and Eigen's Scalar(0) / Scalar(1) work.
  template <class U>
  requires std::is_arithmetic_v<U> Dual(U x)
      : val(static_cast<double>(x)), grad(Grad::Constant(T(0.0))) {}
  // A constant of the inner type (nested duals only).
  Dual(const T& x) requires is_dual_v<T> : val(x), grad(Grad::Constant(T(0.0))) {}
  template <class Derived>
  Dual(const T& x, const Eigen::MatrixBase<Derived>& g) : val(x), grad(g) {}

  // The k-th independent variable at value x: gradient e_k.
  static Dual variable(const T& x, int k) {
    Dual r(x, Grad::Constant(T(0.0)));
    r.grad[k] = T(1.0);
    return r;
  }

  // ----------------------------------------------------------- compound assignment
  Dual& operator+=(const Dual& b) {
    val += b.val;
    grad += b.grad;
    return *this;
  }
  Dual& operator-=(const Dual& b) {
    val -= b.val;
    grad -= b.grad;
    return *this;
  }
  Dual& operator*=(const Dual& b) {
    grad = grad * b.val + b.grad * val;  // uses the old val: keep this order
    val *= b.val;
    return *this;
  }
  Dual& operator/=(const Dual& b) {
    const T inv = T(1.0) / b.val;
    val *= inv;
    grad = (grad - b.grad * val) * inv;  // val is already the quotient here
    return *this;
  }
  Dual& operator+=(double b) {
    val += b;
    return *this;
  }
  Dual& operator-=(double b) {
    val -= b;
    return *this;
  }
  Dual& operator*=(double b) {
    val *= b;
    grad *= b;
    return *this;
  }
  Dual& operator/=(double b) {
    val /= b;
    grad /= b;
    return *this;
  }

  // ------------------------------------------------------------------ arithmetic
  friend Dual operator+(const Dual& a) { return a; }
  friend Dual operator-(const Dual& a) { return Dual(-a.val, -a.grad); }

  friend Dual operator+(const Dual& a, const Dual& b) {
    return Dual(a.val + b.val, a.grad + b.grad);
  }
  friend Dual operator+(const Dual& a, double b) { return Dual(a.val + b, a.grad); }
  friend Dual operator+(double a, const Dual& b) { return Dual(a + b.val, b.grad); }

  friend Dual operator-(const Dual& a, const Dual& b) {
    return Dual(a.val - b.val, a.grad - b.grad);
  }
  friend Dual operator-(const Dual& a, double b) { return Dual(a.val - b, a.grad); }
  friend Dual operator-(double a, const Dual& b) { return Dual(a - b.val, -b.grad); }

  friend Dual operator*(const Dual& a, const Dual& b) {
    return Dual(a.val * b.val, a.grad * b.val + b.grad * a.val);
  }
  friend Dual operator*(const Dual& a, double b) { return Dual(a.val * b, a.grad * b); }
  friend Dual operator*(double a, const Dual& b) { return Dual(a * b.val, b.grad * a); }

  friend Dual operator/(const Dual& a, const Dual& b) {
    const T inv = T(1.0) / b.val;
    const T q = a.val * inv;
    return Dual(q, (a.grad - b.grad * q) * inv);
  }
  friend Dual operator/(const Dual& a, double b) { return Dual(a.val / b, a.grad / b); }
  friend Dual operator/(double a, const Dual& b) {
    const T inv = T(1.0) / b.val;
    const T q = a * inv;
    return Dual(q, b.grad * (-q * inv));
  }

  // ------------------------------------------------------------- comparisons (values)
  friend bool operator==(const Dual& a, const Dual& b) { return a.val == b.val; }
  friend bool operator!=(const Dual& a, const Dual& b) { return a.val != b.val; }
  friend bool operator<(const Dual& a, const Dual& b) { return a.val < b.val; }
  friend bool operator>(const Dual& a, const Dual& b) { return a.val > b.val; }
  friend bool operator<=(const Dual& a, const Dual& b) { return a.val <= b.val; }
  friend bool operator>=(const Dual& a, const Dual& b) { return a.val >= b.val; }
  friend bool operator==(const Dual& a, double b) { return a.val == b; }
  friend bool operator!=(const Dual& a, double b) { return a.val != b; }
  friend bool operator<(const Dual& a, double b) { return a.val < b; }
  friend bool operator>(const Dual& a, double b) { return a.val > b; }
  friend bool operator<=(const Dual& a, double b) { return a.val <= b; }
  friend bool operator>=(const Dual& a, double b) { return a.val >= b; }
  friend bool operator==(double a, const Dual& b) { return a == b.val; }
  friend bool operator!=(double a, const Dual& b) { return a != b.val; }
  friend bool operator<(double a, const Dual& b) { return a < b.val; }
  friend bool operator>(double a, const Dual& b) { return a > b.val; }
  friend bool operator<=(double a, const Dual& b) { return a <= b.val; }
  friend bool operator>=(double a, const Dual& b) { return a >= b.val; }

  // ------------------------------------------------------------------ functions
  // Chain rule with the 0 * inf = 0 guard described at the top of the file. The
  // common (finite) case is one vector-scalar product.
  static Dual chain(const T& value, const Grad& g, const T& derivative) {
    if (detail::finite_value(derivative)) return Dual(value, g * derivative);
    Grad r;
    for (int i = 0; i < N; ++i) r[i] = (g[i] == 0.0) ? T(0.0) : T(g[i] * derivative);
    return Dual(value, r);
  }

  friend Dual abs(const Dual& x) { return x.val < 0.0 ? -x : x; }
  friend Dual fabs(const Dual& x) { return x.val < 0.0 ? -x : x; }
  friend Dual square(const Dual& x) { return x * x; }

  friend Dual sqrt(const Dual& x) {
    using std::sqrt;
    const T s = sqrt(x.val);
    return chain(s, x.grad, T(0.5) / s);
  }
  friend Dual cbrt(const Dual& x) {
    using std::cbrt;
    const T c = cbrt(x.val);
    return chain(c, x.grad, T(1.0) / (3.0 * c * c));
  }
  friend Dual exp(const Dual& x) {
    using std::exp;
    const T e = exp(x.val);
    return Dual(e, x.grad * e);
  }
  friend Dual expm1(const Dual& x) {
    using std::exp;
    using std::expm1;
    return Dual(expm1(x.val), x.grad * exp(x.val));
  }
  friend Dual log(const Dual& x) {
    using std::log;
    return chain(log(x.val), x.grad, T(1.0) / x.val);
  }
  friend Dual log1p(const Dual& x) {
    using std::log1p;
    return chain(log1p(x.val), x.grad, T(1.0) / (1.0 + x.val));
  }

  friend Dual sin(const Dual& x) {
    using std::cos;
    using std::sin;
    return Dual(sin(x.val), x.grad * cos(x.val));
  }
  friend Dual cos(const Dual& x) {
    using std::cos;
    using std::sin;
    return Dual(cos(x.val), x.grad * (-sin(x.val)));
  }
  friend Dual tan(const Dual& x) {
    using std::tan;
    const T t = tan(x.val);
    return Dual(t, x.grad * (1.0 + t * t));
  }
  friend Dual asin(const Dual& x) {
    using std::asin;
    using std::sqrt;
    return chain(asin(x.val), x.grad, T(1.0) / sqrt(1.0 - x.val * x.val));
  }
  friend Dual acos(const Dual& x) {
    using std::acos;
    using std::sqrt;
    return chain(acos(x.val), x.grad, T(-1.0) / sqrt(1.0 - x.val * x.val));
  }
  friend Dual atan(const Dual& x) {
    using std::atan;
    return Dual(atan(x.val), x.grad * (T(1.0) / (1.0 + x.val * x.val)));
  }
  friend Dual sinh(const Dual& x) {
    using std::cosh;
    using std::sinh;
    return Dual(sinh(x.val), x.grad * cosh(x.val));
  }
  friend Dual cosh(const Dual& x) {
    using std::cosh;
    using std::sinh;
    return Dual(cosh(x.val), x.grad * sinh(x.val));
  }
  friend Dual tanh(const Dual& x) {
    using std::tanh;
    const T t = tanh(x.val);
    return Dual(t, x.grad * (1.0 - t * t));
  }

  // atan2(y, x): d = (x dy - y dx) / (x^2 + y^2); zero gradient at the origin when
  // both incoming gradients are zero (the guard), otherwise infinite like the truth.
  friend Dual atan2(const Dual& y, const Dual& x) {
    using std::atan2;
    const T r2 = x.val * x.val + y.val * y.val;
    const T value = atan2(y.val, x.val);
    if (r2 == 0.0) return Dual(value, Grad::Constant(T(0.0)));
    return Dual(value, (y.grad * x.val - x.grad * y.val) * (T(1.0) / r2));
  }
  friend Dual atan2(const Dual& y, double x) {
    using std::atan2;
    const T r2 = x * x + y.val * y.val;
    const T value = atan2(y.val, T(x));
    if (r2 == 0.0) return Dual(value, Grad::Constant(T(0.0)));
    return Dual(value, y.grad * (x / r2));
  }
  friend Dual atan2(double y, const Dual& x) {
    using std::atan2;
    const T r2 = x.val * x.val + y * y;
    const T value = atan2(T(y), x.val);
    if (r2 == 0.0) return Dual(value, Grad::Constant(T(0.0)));
    return Dual(value, x.grad * (-y / r2));
  }

  friend Dual hypot(const Dual& a, const Dual& b) {
    using std::hypot;
    const T h = hypot(a.val, b.val);
    if (h == 0.0) return Dual(h, Grad::Constant(T(0.0)));
    return Dual(h, (a.grad * a.val + b.grad * b.val) * (T(1.0) / h));
  }
  friend Dual hypot(const Dual& a, double b) { return hypot(a, Dual(b)); }
  friend Dual hypot(double a, const Dual& b) { return hypot(Dual(a), b); }

  // x^p for a constant exponent. At x = 0 the derivative p x^(p-1) is taken from its
  // limit (0 for p > 1, 1 for p = 1, +inf with the guard for p < 1).
  friend Dual pow(const Dual& x, double p) {
    using std::pow;
    const T value = pow(x.val, p);
    if (p == 0.0) return Dual(value, Grad::Constant(T(0.0)));
    if (x.val == 0.0) {
      if (p > 1.0) return Dual(value, Grad::Constant(T(0.0)));
      if (p == 1.0) return x;
      return chain(value, x.grad, T(std::numeric_limits<double>::infinity()));
    }
    return Dual(value, x.grad * (p * pow(x.val, p - 1.0)));
  }
  // b^y for a constant base b > 0.
  friend Dual pow(double b, const Dual& y) {
    using std::log;
    using std::pow;
    const T value = pow(T(b), y.val);
    return Dual(value, y.grad * (value * log(b)));
  }
  // x^y, both varying: d = y x^(y-1) dx + x^y log(x) dy; the log term is dropped at
  // x = 0 where x^y log x -> 0 for y > 0.
  friend Dual pow(const Dual& x, const Dual& y) {
    using std::log;
    using std::pow;
    if (x.val == 0.0) {
      const T value = pow(x.val, y.val);
      if (y.val == 1.0) return Dual(value, x.grad);
      if (y.val > 1.0 || y.val == 0.0) return Dual(value, Grad::Constant(T(0.0)));
      return chain(value, x.grad, T(std::numeric_limits<double>::infinity()));
    }
    const T value = pow(x.val, y.val);
    return Dual(value, x.grad * (y.val * pow(x.val, y.val - 1.0)) +
                           y.grad * (value * log(x.val)));
  }

  // Selection by value; the derivative is that of the argument selected.
  friend Dual min(const Dual& a, const Dual& b) { return b < a ? b : a; }
  friend Dual max(const Dual& a, const Dual& b) { return a < b ? b : a; }
  friend Dual min(const Dual& a, double b) { return b < a ? Dual(b) : a; }
  friend Dual max(const Dual& a, double b) { return a < b ? Dual(b) : a; }
  friend Dual min(double a, const Dual& b) { return b < a ? b : Dual(a); }
  friend Dual max(double a, const Dual& b) { return a < b ? b : Dual(a); }
  friend Dual fmin(const Dual& a, const Dual& b) { return min(a, b); }
  friend Dual fmax(const Dual& a, const Dual& b) { return max(a, b); }

  // Piecewise constant: zero derivative.
  friend Dual floor(const Dual& x) {
    using std::floor;
    return Dual(floor(x.val));
  }
  friend Dual ceil(const Dual& x) {
    using std::ceil;
    return Dual(ceil(x.val));
  }

  friend bool isfinite(const Dual& x) { return detail::finite_value(x.val); }
  friend bool isnan(const Dual& x) {
    using std::isnan;
    return isnan(x.val);
  }
  friend bool isinf(const Dual& x) {
    using std::isinf;
    return isinf(x.val);
  }
};

// ---------------------------------------------------------------- value / grad
// value(x): the innermost double value (of a double, a Dual, or a nested Dual).
inline double value(double x) {
  return x;
}
template <int N, class T>
double value(const Dual<N, T>& x) {
  return value(x.val);
}

// grad<N>(x): the N first-level partial derivatives; zero for a double so generic code
// can ask any scalar. The gradient of a nested Dual<N, Dual<M>> has Dual<M> entries.
template <int N>
Eigen::Matrix<double, N, 1> grad(double) {
  return Eigen::Matrix<double, N, 1>::Zero();
}
template <int N, class T>
const Eigen::Matrix<T, N, 1>& grad(const Dual<N, T>& x) {
  return x.grad;
}

// Values of an Eigen matrix of duals (or doubles) as a double matrix.
template <class Derived>
Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> values(
    const Eigen::MatrixBase<Derived>& m) {
  Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> r(
      m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) r(i, j) = value(m(i, j));
  return r;
}

// Jacobian of a fixed-size column vector of Dual<N>: row i is grad(v[i])^T.
template <int N, int R>
Eigen::Matrix<double, R, N> jacobian_of(const Eigen::Matrix<Dual<N>, R, 1>& v) {
  Eigen::Matrix<double, R, N> J;
  for (int i = 0; i < R; ++i) J.row(i) = v[i].grad.transpose();
  return J;
}

// A vector of N independent variables at x (identity gradient).
template <int N>
Eigen::Matrix<Dual<N>, N, 1> variables(const Eigen::Matrix<double, N, 1>& x) {
  Eigen::Matrix<Dual<N>, N, 1> r;
  for (int i = 0; i < N; ++i) r[i] = Dual<N>::variable(x[i], i);
  return r;
}

}  // namespace alula::ad

// ------------------------------------------------------------------------ Eigen glue
namespace Eigen {

template <int N, class T>
struct NumTraits<alula::ad::Dual<N, T>> {
  using Self = alula::ad::Dual<N, T>;
  using Real = Self;
  using NonInteger = Self;
  using Nested = Self;
  using Literal = double;  // constants in Eigen's kernels use the mixed overloads
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = (N + 1) * NumTraits<T>::ReadCost,
    AddCost = (N + 1) * NumTraits<T>::AddCost,
    MulCost = (2 * N + 1) * NumTraits<T>::MulCost + N * NumTraits<T>::AddCost
  };
  static inline Self epsilon() { return Self(std::numeric_limits<double>::epsilon()); }
  static inline Self dummy_precision() { return Self(1e-12); }
  static inline Self highest() { return Self(std::numeric_limits<double>::max()); }
  static inline Self lowest() { return Self(std::numeric_limits<double>::lowest()); }
  static inline Self infinity() { return Self(std::numeric_limits<double>::infinity()); }
  static inline Self quiet_NaN() {
    return Self(std::numeric_limits<double>::quiet_NaN());
  }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
  static inline int digits() { return std::numeric_limits<double>::digits; }
  static inline int min_exponent() { return std::numeric_limits<double>::min_exponent; }
  static inline int max_exponent() { return std::numeric_limits<double>::max_exponent; }
};

// Matrix<Dual> op Matrix<double> (and the reverse) yield Matrix<Dual>.
template <int N, class T, typename BinaryOp>
struct ScalarBinaryOpTraits<alula::ad::Dual<N, T>, double, BinaryOp> {
  using ReturnType = alula::ad::Dual<N, T>;
};
template <int N, class T, typename BinaryOp>
struct ScalarBinaryOpTraits<double, alula::ad::Dual<N, T>, BinaryOp> {
  using ReturnType = alula::ad::Dual<N, T>;
};

}  // namespace Eigen
