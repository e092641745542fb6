// What either eigen solver (dense_eigen.cpp, sparse_eigen.cpp) hands back to the eigen
// analysis: the reported modes, ascending in Re omega^2, and their shapes on the node
// unknowns.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

namespace alula::kernel {

// The reduced problem both solvers take: the static-layout K = dF/dy and M = dF/da at
// the state the modes are about, with the unknowns sorted by what they are.
struct EigenProblem {
  std::vector<int> node, internal, mult;  // indices of the static-layout unknowns
  int modes = 10;
  bool prestressed = false;  // about a static state: K may be non-symmetric
  double shift = 0.0;        // sparse: sigma
};

struct EigenModes {
  Eigen::VectorXcd omega2;  // the reported modes, ascending real part
  Eigen::MatrixXd shapes;   // node unknowns (EigenProblem::node order) x modes
  double asymmetry = 0.0;   // max |K_r - K_r^T| / max |K_r| of the reduced stiffness
  bool general = false;     // non-symmetric solver
  // reduced_unknowns, condensed_internal, condensed_massless, constraint_rank, and the
  // solver's own figures.
  nlohmann::json statistics = nlohmann::json::object();
};

}  // namespace alula::kernel
