// beam3 kinematics: the quadratic reference line, the section triads, the objective
// interpolation of rotations (Crisfield & Jelenic 1999) and the material strains of the
// geometrically exact (Simo-Reissner) beam. Templated on the scalar so that the same
// code gives the strains (double), their gradient with respect to the nodal positions
// and spatial virtual rotations (Dual<18>) and its derivative (nested duals). README.md
// derives the formulas.
#pragma once

#include <alula/errors.hpp>
#include <alula/node.hpp>
#include <alula/rotation.hpp>
#include <array>
#include <cmath>
#include <string>

namespace beam3 {

using alula::Mat3;
using alula::Mat3T;
using alula::Vec3;
using alula::Vec3T;
template <class T>
using Vec6T = Eigen::Matrix<T, 6, 1>;
using Vec6 = Vec6T<double>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// Quadratic Lagrange shape functions on xi in [-1, 1], nodes at xi = -1, 0, 1 (end,
// middle, end), and their xi-derivatives.
struct Shape {
  std::array<double, 3> N{}, dN{};
};
inline Shape shape(double xi) {
  Shape s;
  s.N = {0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)};
  s.dN = {xi - 0.5, -2.0 * xi, xi + 0.5};
  return s;
}

// dX/dxi of the reference line.
inline Vec3 line_derivative(const std::array<Vec3, 3>& X, double xi) {
  const Shape s = shape(xi);
  return s.dN[0] * X[0] + s.dN[1] * X[1] + s.dN[2] * X[2];
}

// The section triad of the reference at a point with unit tangent t: columns
// (e1, e2, e3) = (t, orientation made orthogonal to t, t x e2). Refuses an orientation
// within 1e-3 rad of the tangent (e2 would be ill-defined).
inline Mat3 section_triad(const Vec3& t, const Vec3& orientation, const char* where) {
  const Vec3 o = orientation.normalized();
  const Vec3 p = o - o.dot(t) * t;
  if (p.norm() < 1e-3)
    throw alula::Error(std::string("'orientation' is parallel to the beam tangent at ") +
                       where + ": choose a direction across the beam");
  Mat3 E;
  E.col(0) = t;
  E.col(1) = p.normalized();
  E.col(2) = t.cross(E.col(1));
  return E;
}

// The nodal section triads Lambda_i = R_i T_i relative to the middle one:
//   Lambda_r = Lambda_2,  psi_i = log(Lambda_r^T Lambda_i),  psi_2 = 0 (not computed).
template <class T>
struct Triads {
  Mat3T<T> Lr;
  std::array<Vec3T<T>, 3> psi;
};

template <class T>
Triads<T> relative_rotations(const std::array<Mat3T<T>, 3>& R,
                             const std::array<Mat3, 3>& offsets) {
  Triads<T> tr;
  tr.Lr = R[1] * offsets[1].template cast<T>();
  const Mat3T<T> LrT = tr.Lr.transpose();
  for (std::size_t i : {std::size_t{0}, std::size_t{2}}) {
    const Mat3T<T> rel = LrT * (R[i] * offsets[i].template cast<T>());
    tr.psi[i] = alula::so3::log(rel);
  }
  tr.psi[1] = Vec3T<T>::Constant(T(0.0));
  return tr;
}

// Interpolated rotation vector psi(xi) and its xi-derivative.
template <class T>
void interpolate(const Triads<T>& tr, const Shape& s, Vec3T<T>& psi, Vec3T<T>& dpsi) {
  psi = s.N[0] * tr.psi[0] + s.N[2] * tr.psi[2];
  dpsi = s.dN[0] * tr.psi[0] + s.dN[2] * tr.psi[2];
}

// The section triad Lambda(xi) = Lambda_r exp(psi(xi)).
template <class T>
Mat3T<T> triad_at(const Triads<T>& tr, const Shape& s) {
  Vec3T<T> psi, dpsi;
  interpolate(tr, s, psi, dpsi);
  return tr.Lr * alula::so3::exp(psi);
}

// Material curvature per unit xi: Lambda^T dLambda/dxi = [k x], k = Gamma_R(psi) psi'
// with Gamma_R the right tangent operator (alula::so3::tangent_right).
template <class T>
Vec3T<T> curvature_per_xi(const Vec3T<T>& psi, const Vec3T<T>& dpsi) {
  return alula::so3::tangent_right(psi) * dpsi;
}

// Material strains per unit reference arc length (J = |dX/dxi|) minus the reference
// strains eps0: eps = (Lambda^T x' - Gamma_0, K - K_0), ' = d/ds.
template <class T>
Vec6T<T> strain(const Triads<T>& tr, const std::array<Vec3T<T>, 3>& x, const Shape& s,
                double J, const Vec6& eps0) {
  Vec3T<T> psi, dpsi;
  interpolate(tr, s, psi, dpsi);
  const Mat3T<T> Lam = tr.Lr * alula::so3::exp(psi);
  const Vec3T<T> xp = s.dN[0] * x[0] + s.dN[1] * x[1] + s.dN[2] * x[2];
  const double inv = 1.0 / J;
  Vec6T<T> e;
  e.template head<3>() = (Lam.transpose() * xp) * inv;
  e.template tail<3>() = curvature_per_xi(psi, dpsi) * inv;
  for (int i = 0; i < 6; ++i) e[i] -= eps0[i];
  return e;
}

}  // namespace beam3
