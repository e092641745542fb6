// Constitutive laws of the shell: the stress resultants sigma = (n_1, n_2, m_1, m_2) of
// the strains e = (eps_1, eps_2, kappa_1, kappa_2) in the element frame (seed eqs.
// 15-16), behind one interface, ShellLaw, that the element calls wherever it needs the
// law: residual, Jacobian, energy and outputs (shell4.cpp). A new law (a nonlinear or
// a laminated film) is one new class derived from ShellLaw, chosen in Shell4's
// constructor (README.md, "Constitutive law").
#pragma once

#include <Eigen/Core>
#include <span>

namespace shell4 {

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;  // the type of Strain<double>

// The law is evaluated on the values of the strains only: the element differentiates
// the strains (B = de/dq, and dB/dq for the geometric stiffness) with dual numbers and
// combines them with sigma and the tangent in double, so the interface needs no AD
// scalar and can be virtual. The contract of a (hyperelastic) law:
//   resultants(e) = dW/de,  tangent(e) = d resultants / de (symmetric),
//   energy_density(e) = W(e), the strain energy per unit reference area, W(0) = 0.
class ShellLaw {
 public:
  virtual ~ShellLaw() = default;
  virtual Vec12 resultants(const Vec12& e) const = 0;
  virtual Mat12 tangent(const Vec12& e) const = 0;
  virtual double energy_density(const Vec12& e) const = 0;
};

// sigma = D e with a constant symmetric positive semi-definite D: the isotropic plate
// and the general 12x12 law below. The arithmetic is that of the element before the
// interface existed (D e, 1/2 e^T D e), so results are unchanged to the bit.
class LinearShellLaw final : public ShellLaw {
 public:
  explicit LinearShellLaw(const Mat12& D) : D_(D) {}
  Vec12 resultants(const Vec12& e) const override { return D_ * e; }
  Mat12 tangent(const Vec12& /*e*/) const override { return D_; }
  double energy_density(const Vec12& e) const override { return 0.5 * e.dot(D_ * e); }

 private:
  Mat12 D_;
};

// Seed eq. (16): isotropic plate of thickness h. alpha: transverse shear factor (5/6
// for a homogeneous section); beta: factor of the drilling-curvature stiffness
// beta G h^3 / 12 (a regularisation: README.md, "Drilling").
//   C = E h / (1 - nu^2),  D = C h^2 / 12,  F = G h^3 / 12,  G = E / (2 (1 + nu)).
// The in-plane rows give n_12 = 2 G h eps_12 and n_21 = 2 G h eps_21: the usual
// shear energy G h gamma^2 / 2 (gamma = eps_12 + eps_21) plus a drilling penalty
// G h (eps_12 - eps_21)^2 / 2 on the skew part that ties the drilling rotation to the
// in-plane rotation of the surface.
// gamma_d: the factor of that skew penalty, G h (eps_12 - eps_21)^2 / 2 times gamma_d;
// 1 is eq. 16 as printed.
inline Mat12 isotropic_plate(double E, double nu, double h, double alpha, double beta,
                             double gamma_d = 1.0) {
  const double G = E / (2.0 * (1.0 + nu));
  const double C = E / (1.0 - nu * nu) * h;
  const double D = C * h * h / 12.0;
  const double F = G * h * h * h / 12.0;
  Mat12 m = Mat12::Zero();
  m(0, 0) = C;
  m(0, 4) = C * nu;
  // W = G h (eps_12 + eps_21)^2 / 2 + gamma_d G h (eps_12 - eps_21)^2 / 2.
  m(1, 1) = (1.0 + gamma_d) * G * h;
  m(1, 3) = (1.0 - gamma_d) * G * h;
  m(2, 2) = alpha * G * h;
  m(3, 1) = (1.0 - gamma_d) * G * h;
  m(3, 3) = (1.0 + gamma_d) * G * h;
  m(4, 0) = C * nu;
  m(4, 4) = C;
  m(5, 5) = alpha * G * h;
  m(6, 6) = 2.0 * F;
  m(7, 7) = D;
  m(7, 9) = -D * nu;
  m(8, 8) = beta * F;
  m(9, 7) = -D * nu;
  m(9, 9) = D;
  m(10, 10) = 2.0 * F;
  m(11, 11) = beta * F;
  return m;
}

// A general 12 x 12 law given row by row (144 entries). Throws std::invalid_argument
// when it is not symmetric (the element's energy needs a symmetric D) or has a negative
// eigenvalue.
Mat12 general_law(std::span<const double> entries);

}  // namespace shell4
