// Linear interpolation on a table, shared by the validation tests that compare paths
// and histories sampled at different abscissae.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace alula::test {

// y(x) by linear interpolation on a table with increasing x; outside its range, the
// end values.
inline double interpolate(const std::vector<double>& x, const std::vector<double>& y,
                          double at) {
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  if (it == x.begin()) return y.front();
  if (it == x.end()) return y.back();
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  const double w = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return (1.0 - w) * y[k - 1] + w * y[k];
}

}  // namespace alula::test
