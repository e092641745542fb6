// The generalized-alpha step of the dynamic driver (generalized_alpha.hpp) on Dahlquist's
// test equation y' = lambda y, against the method's published properties (Jansen,
// Whiting and Hulbert 2000): the spectral radius rho_inf at h lambda -> -infinity,
// second-order accuracy, no numerical damping at rho_inf = 1, and damping that grows
// with h omega for rho_inf < 1 while staying below BDF2's where the step resolves the
// motion.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "alula/kernel/analysis/generalized_alpha.hpp"

namespace {

using alula::kernel::GeneralizedAlpha;
using cd = std::complex<double>;

struct StepState {
  cd y, yp, w;
};

// One step of the driver's scheme on y' = lambda y, using the driver's own pieces:
// predict() is affine in the guess of y'_{n+1} with slope 1 / c(h) (the iteration
// matrix's weight), so y'_{n+1} = lambda y_{n+1} is solved exactly; next_w() moves w on.
StepState step(const GeneralizedAlpha& g, const StepState& s, cd lambda, double h) {
  auto predict = [&](cd yp1) {
    return cd(g.predict(s.y.real(), s.yp.real(), s.w.real(), h, yp1.real()),
              g.predict(s.y.imag(), s.yp.imag(), s.w.imag(), h, yp1.imag()));
  };
  const cd p0 = predict(0.0);
  const cd yp1 = lambda * p0 / (1.0 - lambda / g.c(h));
  StepState n;
  n.y = predict(yp1);
  n.yp = yp1;
  n.w = cd(g.next_w(yp1.real(), s.yp.real(), s.w.real()),
           g.next_w(yp1.imag(), s.yp.imag(), s.w.imag()));
  return n;
}

// The amplification matrix of the state (y, y', w) over one step, and its spectral
// radius.
double spectral_radius(const GeneralizedAlpha& g, cd lambda, double h) {
  Eigen::Matrix3cd A;
  for (int j = 0; j < 3; ++j) {
    StepState e{j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0};
    const StepState n = step(g, e, lambda, h);
    A(0, j) = n.y;
    A(1, j) = n.yp;
    A(2, j) = n.w;
  }
  return Eigen::ComplexEigenSolver<Eigen::Matrix3cd>(A)
      .eigenvalues()
      .cwiseAbs()
      .maxCoeff();
}

// BDF2's loss per step on y' = i omega y: 1 - |r| of the principal root of
// (3/2 - i h omega) r^2 - 2 r + 1/2 = 0.
double bdf2_loss(double hw) {
  const cd a(1.5, -hw);
  const cd d = std::sqrt(cd(4.0, 0.0) - 2.0 * a);
  const double r =
      std::max(std::abs((2.0 + d) / (2.0 * a)), std::abs((2.0 - d) / (2.0 * a)));
  return 1.0 - r;
}

// y(1) of y' = lambda y, y(0) = 1, in steps of h (w_0 = y'_0, as the driver starts).
cd integrate(const GeneralizedAlpha& g, cd lambda, double h) {
  StepState s{1.0, lambda, lambda};
  const int n = static_cast<int>(std::lround(1.0 / h));
  for (int k = 0; k < n; ++k) s = step(g, s, lambda, h);
  return s.y;
}

TEST(GeneralizedAlpha, SpectralRadiusAtInfiniteStepIsTheAskedOne) {
  for (double rho : {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}) {
    const GeneralizedAlpha g = GeneralizedAlpha::from_spectral_radius(rho);
    // h lambda = -1e12 stands for infinity: the radius moves by O(1 / (h lambda)), and
    // by O(1 / sqrt(h lambda)) for rho_inf = 0, where the two roots meet at zero.
    EXPECT_NEAR(spectral_radius(g, -1e12, 1.0), rho, 1e-5) << "rho_inf " << rho;
    // Unconditionally stable along the imaginary axis (undamped oscillators).
    for (double hw : {0.1, 1.0, 10.0, 1e3})
      EXPECT_LE(spectral_radius(g, cd(0.0, hw), 1.0), 1.0 + 1e-12)
          << "rho_inf " << rho << ", h omega " << hw;
  }
}

TEST(GeneralizedAlpha, IsSecondOrderAccurate) {
  for (double rho : {0.0, 0.4, 0.8, 1.0}) {
    const GeneralizedAlpha g = GeneralizedAlpha::from_spectral_radius(rho);
    for (cd lambda : {cd(-1.0, 0.0), cd(0.0, 2.0 * M_PI)}) {
      const cd exact = std::exp(lambda);
      const double e1 = std::abs(integrate(g, lambda, 1.0 / 200) - exact);
      const double e2 = std::abs(integrate(g, lambda, 1.0 / 400) - exact);
      // Second order: halving h divides the error by 4 (to within the next term,
      // O(h), here a few percent).
      EXPECT_NEAR(e1 / e2, 4.0, 0.15) << "rho_inf " << rho << ", lambda " << lambda;
    }
  }
}

TEST(GeneralizedAlpha, DampsOnlyWhatTheStepDoesNotResolve) {
  // rho_inf = 1 is the trapezoidal rule: no numerical damping at any h omega.
  const GeneralizedAlpha trapezoid = GeneralizedAlpha::from_spectral_radius(1.0);
  for (double hw : {0.01, 0.1, 1.0, 10.0})
    EXPECT_NEAR(spectral_radius(trapezoid, cd(0.0, hw), 1.0), 1.0, 1e-12) << hw;
  // rho_inf = 0.4: the loss per step, 1 - radius, grows with h omega towards 1 - rho_inf
  // = 0.6, and in the range the step resolves it stays below BDF2's (IDA's order cap),
  // whose damping of the response is what generalized-alpha is here to avoid.
  const GeneralizedAlpha g = GeneralizedAlpha::from_spectral_radius(0.4);
  double last = 0.0;
  for (double hw : {0.05, 0.1, 0.2, 0.5}) {
    const double loss = 1.0 - spectral_radius(g, cd(0.0, hw), 1.0);
    EXPECT_GT(loss, last) << hw;
    EXPECT_LT(loss, 0.5 * bdf2_loss(hw)) << hw;
    last = loss;
  }
  for (double hw : {1.0, 5.0, 50.0, 1e4}) {
    const double loss = 1.0 - spectral_radius(g, cd(0.0, hw), 1.0);
    EXPECT_GT(loss, last) << hw;
    last = loss;
  }
  EXPECT_NEAR(last, 0.6, 0.01);  // h omega = 1e4
}

}  // namespace
