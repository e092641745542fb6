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

}  // namespace alula::test
