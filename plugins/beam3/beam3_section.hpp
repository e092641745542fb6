// beam3 section properties: the section law (N, Q2, Q3, T, M2, M3) = sigma(Gamma_1,
// Gamma_2, Gamma_3, K_1, K_2, K_3) in the section frame (e1 along the beam, e2, e3
// across), with the linear one's 6x6 stiffness C for the circle, the rectangle or a
// given matrix, the mass properties per unit length, and the transform of C to a
// reference line offset from the elastic centre (README.md).
#pragma once

#include <Eigen/Eigenvalues>
#include <alula/errors.hpp>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "beam3_kinematics.hpp"

namespace beam3 {

// The elastic section law, behind which beam3 calls it at every site (residual, Jacobian,
// energy, output: beam3.cpp). A law is a class with
//   template <class S> Vec6T<S> resultants(const Vec6T<S>& eps) const;  // dW/deps
//   Mat6 tangent(const Vec6& eps) const;         // d resultants / d eps, symmetric
//   double energy_density(const Vec6& eps) const;  // W per unit reference length
// about the node line (strains eps of the node line; an offset elastic centre is the
// law's business: eps_c = T eps, sigma = T^T sigma_c(T eps), offset_transform below
// for the linear one). resultants is templated on the scalar because the SDK also runs
// residual_t in dual numbers (the tests' Jacobian check); the Jacobian itself takes
// tangent in double. A new law (a nonlinear or a composite section) is such a class,
// and Beam3's `section_` member becomes that type (or a std::variant of the laws).
// Kelvin-Voigt damping is not part of the law: beam3 adds Cd eps_dot, with
// Cd = damping_time tangent(0) plus the optional `damping` matrix.
class LinearSection {
 public:
  LinearSection() = default;
  explicit LinearSection(const Mat6& C) : C_(C) {}
  template <class S>
  Vec6T<S> resultants(const Vec6T<S>& eps) const {
    return C_.template cast<S>() * eps;
  }
  const Mat6& tangent(const Vec6& /*eps*/) const { return C_; }
  double energy_density(const Vec6& eps) const { return 0.5 * eps.dot(C_ * eps); }

 private:
  Mat6 C_ = Mat6::Zero();
};

// Geometric properties of a section: area and second moments of area
// I22 = int x3^2 dA (bending about e2), I33 = int x2^2 dA (about e3).
struct SectionGeometry {
  double area = 0.0, I22 = 0.0, I33 = 0.0;
};

inline Mat6 diagonal_stiffness(double EA, double GA2, double GA3, double GJ, double EI2,
                               double EI3) {
  Mat6 C = Mat6::Zero();
  C.diagonal() << EA, GA2, GA3, GJ, EI2, EI3;
  return C;
}

// Solid circle of diameter d: A = pi d^2/4, I22 = I33 = pi d^4/64, J = pi d^4/32.
inline SectionGeometry circle_geometry(double d) {
  const double pi = std::numbers::pi;
  return {pi * d * d / 4.0, pi * std::pow(d, 4) / 64.0, pi * std::pow(d, 4) / 64.0};
}
inline Mat6 circle_stiffness(double d, double E, double G, double kappa) {
  const SectionGeometry g = circle_geometry(d);
  const double J = std::numbers::pi * std::pow(d, 4) / 32.0;
  return diagonal_stiffness(E * g.area, kappa * G * g.area, kappa * G * g.area, G * J,
                            E * g.I22, E * g.I33);
}

// Rectangle: `width` b along e2, `thickness` h along e3. I22 = b h^3/12 (bending about
// e2, the thin direction when h < b), I33 = h b^3/12.
inline SectionGeometry rectangle_geometry(double b, double h) {
  return {b * h, b * h * h * h / 12.0, h * b * b * b / 12.0};
}
// St Venant torsion constant of a solid rectangle with sides a >= c (Roark, Table 10.7
// case 4): J = a c^3 (1/3 - 0.21 (c/a) (1 - c^4 / (12 a^4))), within 0.5 % of the
// series solution for every aspect ratio.
inline double rectangle_torsion_constant(double b, double h) {
  const double a = std::max(b, h), c = std::min(b, h);
  const double r = c / a;
  return a * c * c * c * (1.0 / 3.0 - 0.21 * r * (1.0 - std::pow(r, 4) / 12.0));
}
inline Mat6 rectangle_stiffness(double b, double h, double E, double G, double kappa) {
  const SectionGeometry g = rectangle_geometry(b, h);
  return diagonal_stiffness(E * g.area, kappa * G * g.area, kappa * G * g.area,
                            G * rectangle_torsion_constant(b, h), E * g.I22, E * g.I33);
}

// A 6x6 matrix given row by row, refused unless symmetric (to 1e-12 of its largest
// entry: a matrix typed with 12+ digits) and positive semi-definite (eigenvalues above
// -1e-12 of the largest: rounding of a singular, e.g. rigid-shear, matrix is allowed).
inline Mat6 symmetric_psd_matrix(std::span<const double> v, const char* name) {
  if (v.size() != 36)
    throw alula::Error(std::string("'") + name + "' takes 36 numbers (6x6 row by row)");
  Mat6 C;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) C(i, j) = v[static_cast<std::size_t>(6 * i + j)];
  const double big = C.cwiseAbs().maxCoeff();
  if ((C - C.transpose()).cwiseAbs().maxCoeff() > 1e-12 * big)
    throw alula::Error(std::string("'") + name + "' is not symmetric");
  C = 0.5 * (C + C.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Mat6> es(C);
  if (es.eigenvalues().minCoeff() < -1e-12 * big)
    throw alula::Error(std::string("'") + name +
                       "' is not positive semi-definite (smallest eigenvalue " +
                       std::to_string(es.eigenvalues().minCoeff()) + ")");
  return C;
}

// C about a reference line offset from the elastic centre: the centre lies at
// x + Lambda d, d = (0, d2, d3), so its strains are (Gamma + K x d, K) = T eps with
// T = [[I, -[d x]], [0, I]], and W = 1/2 eps^T (T^T C T) eps.
inline Mat6 offset_transform(const Mat6& C, double d2, double d3) {
  Mat6 T = Mat6::Identity();
  T.block<3, 3>(0, 3) = -alula::so3::skew(Vec3(0.0, d2, d3));
  return T.transpose() * C * T;
}

}  // namespace beam3
