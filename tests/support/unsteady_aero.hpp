// Classical unsteady thin-airfoil results the vortex-lattice validation compares with:
// Theodorsen's function C(k) = H1(k) / (H1(k) + i H0(k)) (Hankel functions of the second
// kind, H_n = J_n - i Y_n), the lift of a plunging flat plate, Garrick's mean thrust of
// pure plunge, and R. T. Jones' approximation of Wagner's function.
#pragma once

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace alula::test {

inline std::complex<double> theodorsen(double k) {
  const std::complex<double> H0(std::cyl_bessel_j(0.0, k), -std::cyl_neumann(0.0, k));
  const std::complex<double> H1(std::cyl_bessel_j(1.0, k), -std::cyl_neumann(1.0, k));
  return H1 / (H1 + std::complex<double>(0.0, 1.0) * H0);
}

// Complex amplitude of C_L = L / (q c) for h = (h0/b) b e^{i omega t} (h up, lift up):
// L = -pi rho b^2 h'' - 2 pi rho U b C(k) h', per unit span, so
// C_L / (h0/b) = pi k^2 - 2 pi i k C(k). The imaginary unit is a quarter period ahead.
inline std::complex<double> plunge_lift_per_amplitude(double k) {
  const double pi = std::numbers::pi;
  return pi * k * k - 2.0 * pi * std::complex<double>(0.0, 1.0) * k * theodorsen(k);
}

// Garrick (1936): mean thrust coefficient T / (q c) of a plate in pure plunge of
// amplitude h0 = (h0/b) b: pi k^2 (h0/b)^2 (F^2 + G^2).
inline double garrick_plunge_thrust(double k, double h0_over_b) {
  const std::complex<double> C = theodorsen(k);
  return std::numbers::pi * k * k * h0_over_b * h0_over_b * std::norm(C);
}

// Wagner's function by R. T. Jones' approximation, s = U t / b (semichords travelled).
inline double wagner(double s) {
  return 1.0 - 0.165 * std::exp(-0.0455 * s) - 0.335 * std::exp(-0.3 * s);
}

// Least-squares fit of y = a0 + a cos(w t) + b sin(w t) over the samples; returns the
// complex amplitude a - i b of y = Re[(a - i b) e^{i w t}] + a0, and a0.
struct HarmonicFit {
  std::complex<double> amplitude;
  double mean = 0.0;
};
inline HarmonicFit fit_harmonic(const std::vector<double>& t,
                                const std::vector<double>& y, double w) {
  double S[3][3] = {}, r[3] = {};
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double f[3] = {1.0, std::cos(w * t[i]), std::sin(w * t[i])};
    for (int a = 0; a < 3; ++a) {
      r[a] += f[a] * y[i];
      for (int b = 0; b < 3; ++b) S[a][b] += f[a] * f[b];
    }
  }
  // 3x3 solve by Cramer's rule (well conditioned over whole cycles).
  auto det = [](double M[3][3]) {
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
           M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  };
  const double D = det(S);
  double x[3];
  for (int c = 0; c < 3; ++c) {
    double M[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) M[a][b] = b == c ? r[a] : S[a][b];
    x[c] = det(M) / D;
  }
  return {{x[1], -x[2]}, x[0]};
}

}  // namespace alula::test
