// Cycle means of the MAV wing's hover runs (configs/mav_wing/hover_*.json), read from
// the `air_impulse` probe (the time integral of uvlm's force over the accepted steps):
// the mean of column c over cycle k (k = 1 is the first) is
//     (I_c(k/f) - I_c((k-1)/f)) f,
// from two output rows, exact to the steps whatever the output interval.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace alula::test {

using HoverProbes = std::map<std::string, std::vector<double>>;

// The row at time t (output rows land on multiples of the interval); -1 if none.
inline long row_at(const HoverProbes& p, double t) {
  const auto& ts = p.at("t");
  for (std::size_t i = 0; i < ts.size(); ++i)
    if (std::abs(ts[i] - t) <= 1e-9 * (1.0 + std::abs(t))) return static_cast<long>(i);
  return -1;
}

// Mean of air_force_<axis> (axis "y": thrust, "z": lift) over cycle k at frequency f.
inline double cycle_mean(const HoverProbes& p, const std::string& axis, double f, int k) {
  const long a = row_at(p, (k - 1) / f), b = row_at(p, k / f);
  EXPECT_GE(a, 0) << "no output row at the start of cycle " << k;
  EXPECT_GE(b, 0) << "no output row at the end of cycle " << k;
  if (a < 0 || b < 0) return NAN;
  const auto& I = p.at("air_impulse_" + axis);
  return (I[static_cast<std::size_t>(b)] - I[static_cast<std::size_t>(a)]) * f;
}

// Harmonic n of probe column `col` over cycle k: the amplitude a_n and where in the
// cycle (t f in [0, 1/n)) its maximum falls, from the cycle's rows by trapezoids
//     c_n = 2 f int y cos(2 pi n f t) dt,  s_n = 2 f int y sin(2 pi n f t) dt.
// The rows must resolve the cycle (1/200 of it: the film's oscillations at 26 to 38 Hz
// are harmonics 3 or 4 at 10 Hz, far below the rows' Nyquist frequency).
struct Harmonic {
  double amplitude = 0.0, peak_tf = 0.0;
};
// Over cycles k .. last (last > k): the harmonic of the phase average of those cycles
// (the coefficients are linear in y, so this is the mean of each cycle's).
inline Harmonic harmonic(const HoverProbes& p, const std::string& col, double f, int k,
                         int n, int last = 0) {
  if (last < k) last = k;
  const auto& t = p.at("t");
  const auto& y = p.at(col);
  constexpr double pi = 3.14159265358979323846;
  double c = 0.0, s = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i - 1] < (k - 1) / f - 1e-12 || t[i] > last / f + 1e-12) continue;
    const double w = 2 * pi * n * f, h = t[i] - t[i - 1];
    c += 0.5 * h * (y[i] * std::cos(w * t[i]) + y[i - 1] * std::cos(w * t[i - 1]));
    s += 0.5 * h * (y[i] * std::sin(w * t[i]) + y[i - 1] * std::sin(w * t[i - 1]));
  }
  c *= 2 * f / (last - k + 1);
  s *= 2 * f / (last - k + 1);
  Harmonic h;
  h.amplitude = std::hypot(c, s);
  const double phase = std::atan2(s, c);  // y_n = a cos(2 pi n f t - phase)
  h.peak_tf = std::fmod(phase / (2 * pi * n) + 1.0, 1.0 / n);
  return h;
}

}  // namespace alula::test
