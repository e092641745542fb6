// max |a - b| over max |b|: how far a solution is from a reference one.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

inline double relative_difference(const std::vector<double>& a,
                                  const std::vector<double>& b) {
  double d = 0.0, s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::abs(a[i] - b[i]));
    s = std::max(s, std::abs(b[i]));
  }
  return d / s;
}

inline double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}
