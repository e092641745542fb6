#include "shell_material.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace shell4 {

Mat12 general_law(std::span<const double> entries) {
  if (entries.size() != 144)
    throw std::invalid_argument(
        "'stiffness' takes the 144 entries of the 12x12 matrix "
        "row by row, got " +
        std::to_string(entries.size()));
  Mat12 m;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) m(i, j) = entries[static_cast<std::size_t>(12 * i + j)];
  if (!m.allFinite()) throw std::invalid_argument("'stiffness' has a non-finite entry");
  const double scale = m.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) throw std::invalid_argument("'stiffness' is zero");
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < i; ++j)
      if (std::abs(m(i, j) - m(j, i)) > 1e-9 * scale)
        throw std::invalid_argument("'stiffness' is not symmetric: entry (" +
                                    std::to_string(i) + ", " + std::to_string(j) +
                                    ") differs from (" + std::to_string(j) + ", " +
                                    std::to_string(i) + ")");
  m = 0.5 * (m + m.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Mat12> eig(m, Eigen::EigenvaluesOnly);
  if (eig.eigenvalues()[0] < -1e-12 * scale)
    throw std::invalid_argument("'stiffness' is not positive semidefinite (eigenvalue " +
                                std::to_string(eig.eigenvalues()[0]) + ")");
  return m;
}

}  // namespace shell4
