// The pendulum's analytic period and its measure from probe rows, shared by the tests
// that run configs/mechanisms/pendulum.json with either integrator.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

namespace alula::test {

// Complete elliptic integral of the first kind K(k) by the arithmetic-geometric mean.
inline double elliptic_K(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 40; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  return std::numbers::pi / (2.0 * a);
}

// Times where a sampled signal changes sign, by linear interpolation.
inline std::vector<double> sign_changes(const std::vector<double>& t,
                                        const std::vector<double>& y) {
  std::vector<double> z;
  for (std::size_t i = 1; i < t.size(); ++i)
    if ((y[i - 1] < 0.0) != (y[i] < 0.0) && y[i] != y[i - 1])
      z.push_back(t[i - 1] - y[i - 1] * (t[i] - t[i - 1]) / (y[i] - y[i - 1]));
  return z;
}

}  // namespace alula::test
