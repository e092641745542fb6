// The typical section's flutter speed from Theodorsen's theory (Theodorsen 1935;
// Bisplinghoff, Ashley and Halfman 1955, sections 5-6 and 9-4; Hodges and Pierce 2011,
// chapter 5), the reference of the flutter validation (docs/coupling.md).
//
// A rigid airfoil of semichord b on a plunge spring K_h and a pitch spring K_alpha at
// the elastic axis, which lies a b behind mid-chord; the centre of mass lies x_alpha b
// behind the elastic axis; h positive down, alpha nose up; per unit span
//     m h'' + S alpha'' + K_h h = -L,      S h'' + I alpha'' + K_alpha alpha = M,
// S = m x_alpha b, I = m r_alpha^2 b^2, with Theodorsen's lift (up) and moment (nose up,
// about the elastic axis), C = C(k), k = omega b / U:
//     L = pi rho b^2 (h'' + U alpha' - b a alpha'')
//         + 2 pi rho U b C [h' + U alpha + b (1/2 - a) alpha'],
//     M = pi rho b^2 [b a h'' - U b (1/2 - a) alpha' - b^2 (1/8 + a^2) alpha'']
//         + 2 pi rho U b^2 (a + 1/2) C [h' + U alpha + b (1/2 - a) alpha'].
// With h = b h^ e^{i omega t}, alpha = alpha^ e^{i omega t}, divided by pi rho b^3
// omega^2 (force) and pi rho b^4 omega^2 (moment), mu = m / (pi rho b^2), sigma = omega_h
// / omega_alpha and Z = (omega_alpha / omega)^2 (1 + i g) (the V-g method: g is the
// structural damping the harmonic motion needs; g = 0 is flutter):
//     [mu (sigma^2 Z - 1) + l_h] h^ + [l_a - mu x_alpha] alpha^ = 0,
//     [-mu x_alpha - m_h] h^ + [mu r_alpha^2 (Z - 1) - m_a] alpha^ = 0,
//     l_h = -1 + 2 i C / k,    l_a = a + i / k + 2 C / k^2 + 2 i C (1/2 - a) / k,
//     m_h = -a + 2 i (a + 1/2) C / k,
//     m_a = 1/8 + a^2 - i (1/2 - a) / k + 2 (a + 1/2) C [1 / k^2 + i (1/2 - a) / k],
// a quadratic in Z for each k. Flutter: the k where a root's g crosses zero; there
// omega_F / omega_alpha = 1 / sqrt(Z) and U_F / (b omega_alpha) = (omega_F / omega_alpha)
// / k_F.
//
// Checks of this solver (tests/validation/test_flutter.cpp): with C = 1 (quasi-steady
// aerodynamics) the same solver must give the speed at which the time-domain ODE (the
// equations above with C = 1, whose coefficients are real) first has an eigenvalue with
// a positive real part, found from its 4 x 4 state matrix: an independent path through
// the algebra; and as k -> 0 the root's speed tends to the divergence speed
// U_D / (b omega_alpha) = sqrt(mu r_alpha^2 / (1 + 2 a)).
#pragma once

#include <cmath>
#include <complex>
#include <functional>
#include <utility>

#include "unsteady_aero.hpp"

namespace alula::test {

struct TypicalSection {
  double a = -0.2;       // elastic axis, semichords behind mid-chord
  double x_alpha = 0.1;  // centre of mass, semichords behind the elastic axis
  double r2 = 0.25;      // r_alpha^2: I / (m b^2) about the elastic axis
  double sigma = 0.4;    // omega_h / omega_alpha
  double mu = 20.0;      // m / (pi rho b^2) per unit span
};

struct FlutterPoint {
  double speed = 0.0;      // U_F / (b omega_alpha)
  double k = 0.0;          // omega_F b / U_F
  double frequency = 0.0;  // omega_F / omega_alpha
  bool found = false;
};

// The two roots Z of the flutter determinant at reduced frequency k, with the
// circulation function C (Theodorsen's by default; a constant 1 for quasi-steady).
inline std::pair<std::complex<double>, std::complex<double>> flutter_roots(
    const TypicalSection& p, double k, std::complex<double> C) {
  using cd = std::complex<double>;
  const cd i(0.0, 1.0);
  const double a = p.a, mu = p.mu;
  const cd lh = -1.0 + 2.0 * i * C / k;
  const cd la = a + i / k + 2.0 * C / (k * k) + 2.0 * i * C * (0.5 - a) / k;
  const cd mh = -a + 2.0 * i * (a + 0.5) * C / k;
  const cd ma = 0.125 + a * a - i * (0.5 - a) / k +
                2.0 * (a + 0.5) * C * (1.0 / (k * k) + i * (0.5 - a) / k);
  // (mu sigma^2 Z + A)(mu r2 Z + D) - B E = 0.
  const cd A = lh - mu, B = la - mu * p.x_alpha, E = -mu * p.x_alpha - mh,
           D = -(mu * p.r2 + ma);
  const cd q2 = mu * mu * p.sigma * p.sigma * p.r2;
  const cd q1 = mu * (p.sigma * p.sigma * D + p.r2 * A);
  const cd q0 = A * D - B * E;
  const cd s = std::sqrt(q1 * q1 - 4.0 * q2 * q0);
  return {(-q1 + s) / (2.0 * q2), (-q1 - s) / (2.0 * q2)};
}

// g = Im Z / Re Z of a root.
inline double vg_damping(std::complex<double> Z) {
  return Z.imag() / Z.real();
}

// Sweeps k downwards from k_hi (low speed, both branches damped: g < 0) in n log steps
// to k_lo, tracking each branch by continuity, and returns the first g = 0 crossing
// (largest k, lowest speed) refined by bisection to 1e-12 in k.
inline FlutterPoint flutter(const TypicalSection& p,
                            const std::function<std::complex<double>(double)>& Cfun,
                            double k_hi = 3.0, double k_lo = 1e-3, int n = 4000) {
  auto roots = [&](double k) { return flutter_roots(p, k, Cfun(k)); };
  auto [z1, z2] = roots(k_hi);
  double k_prev = k_hi;
  for (int j = 1; j <= n; ++j) {
    const double k = k_hi * std::pow(k_lo / k_hi, static_cast<double>(j) / n);
    auto [w1, w2] = roots(k);
    // Continuity: keep the pairing that moves the roots least.
    if (std::abs(w1 - z1) + std::abs(w2 - z2) > std::abs(w2 - z1) + std::abs(w1 - z2))
      std::swap(w1, w2);
    const std::complex<double> prev[2] = {z1, z2}, cur[2] = {w1, w2};
    for (int b = 0; b < 2; ++b) {
      if (prev[b].real() <= 0.0 || cur[b].real() <= 0.0) continue;
      const double g0 = vg_damping(prev[b]), g1 = vg_damping(cur[b]);
      if (g0 < 0.0 && g1 >= 0.0) {
        // Bisection on this branch: the root nearest the tracked one.
        double lo = k, hi = k_prev;  // g(lo) >= 0, g(hi) < 0
        std::complex<double> z = cur[b];
        while (hi - lo > 1e-12 * hi) {
          const double km = 0.5 * (lo + hi);
          const auto [m1, m2] = roots(km);
          const std::complex<double> zm = std::abs(m1 - z) < std::abs(m2 - z) ? m1 : m2;
          if (vg_damping(zm) >= 0.0)
            lo = km;
          else
            hi = km;
          z = zm;
        }
        FlutterPoint f;
        f.k = 0.5 * (lo + hi);
        f.frequency = 1.0 / std::sqrt(z.real());
        f.speed = f.frequency / f.k;
        f.found = true;
        return f;
      }
    }
    z1 = w1;
    z2 = w2;
    k_prev = k;
  }
  return {};
}

inline FlutterPoint theodorsen_flutter(const TypicalSection& p) {
  return flutter(p, [](double k) { return theodorsen(k); });
}

inline FlutterPoint quasi_steady_flutter(const TypicalSection& p) {
  return flutter(p, [](double) { return std::complex<double>(1.0, 0.0); });
}

// Divergence: 2 pi rho U^2 b^2 (a + 1/2) = K_alpha, in units of b omega_alpha.
inline double divergence_speed(const TypicalSection& p) {
  return std::sqrt(p.mu * p.r2 / (1.0 + 2.0 * p.a));
}

}  // namespace alula::test
